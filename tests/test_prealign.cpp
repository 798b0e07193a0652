// The automatic pre-alignment and the body frame on synthetic humans with exact ground truth: A- to T-pose,
// legs together to spread, any yaw, with and without hints, coarse to fine tessellation.
#include <doctest/doctest.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "skelfit.hpp"
#include "tests/synth.hpp"
#include "tests/test_util.hpp"

namespace {

const char* const kLimbJoints[] = {"l_hip",      "r_hip",      "l_knee",  "r_knee",  "l_talocrural",  "r_talocrural",
                                   "l_shoulder", "r_shoulder", "l_elbow", "r_elbow", "l_radiocarpal", "r_radiocarpal"};

struct Case {
	double arms, legs, yaw_deg;
	int triangles;
	bool hints;
};

skelfit_synth::Human make(const Case& c, double scale = 1.0) {
	skelfit_synth::Params p;
	p.arm_abduction_deg = c.arms;
	p.leg_spread_deg = c.legs;
	p.target_triangles = c.triangles;
	p.scale = scale;
	double y = c.yaw_deg * 3.14159265358979 / 180;
	double R[9] = {std::cos(y), 0, std::sin(y), 0, 1, 0, -std::sin(y), 0, std::cos(y)};
	for (int i = 0; i < 9; ++i) p.rotation[i] = R[i];
	return skelfit_synth::generate(p);
}

skelfit_test::Fit run(const skelfit_synth::Human& h, const Case& c) {
	skelfit_options o = {};
	if (c.hints) {
		double y = c.yaw_deg * 3.14159265358979 / 180;
		o.up[1] = 1;
		o.front[0] = float(std::sin(y));
		o.front[2] = float(std::cos(y));
	}
	return skelfit_test::fit(h.positions, h.indices, &o);
}

// Largest distance of a pre-aligned limb joint from the ground truth, as a fraction of the body height.
double worst_seed(const skelfit_synth::Human& h, const skelfit_test::Fit& f, std::string* which) {
	double worst = 0;
	for (const char* name : kLimbJoints) {
		int id = skelfit_joint_from_name(name);
		const auto* g = h.find(name);
		REQUIRE(g != nullptr);
		REQUIRE((f.report.prealign_mask >> id & 1) != 0);
		double d = skelfit_test::distance(f.report.prealign[id], g->position) / h.height;
		if (d > worst) {
			worst = d;
			*which = name;
		}
	}
	return worst;
}

double angle_deg(const float* a, double x, double y, double z) {
	double d = (a[0] * x + a[1] * y + a[2] * z) / std::sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]);
	return std::acos(std::min(1.0, std::max(-1.0, d))) * 180 / 3.14159265358979;
}

void check_case(const Case& c) {
	char label[160];
	std::snprintf(label, sizeof(label), "arms %.0f legs %.0f yaw %.0f tris %d hints %d", c.arms, c.legs, c.yaw_deg,
	              c.triangles, int(c.hints));
	CAPTURE(label);
	skelfit_synth::Human h = make(c);
	skelfit_test::Fit f = run(h, c);
	REQUIRE(f.status == SKELFIT_OK);
	std::string which;
	double worst = worst_seed(h, f, &which);
	CAPTURE(which);
	// Issue bar: every limb seed within 5% of the body height.
	CHECK(worst < 0.05);
	double y = c.yaw_deg * 3.14159265358979 / 180;
	// Frame: up within 1.5 degrees without hints (principal axes refined by the soles), exact with them;
	// front within 3 degrees, and never flipped.
	double up_err = angle_deg(f.report.frame.up, 0, 1, 0);
	double front_err = angle_deg(f.report.frame.front, std::sin(y), 0, std::cos(y));
	CHECK(up_err < (c.hints ? 0.05 : 1.5)); // 0.05: acos of a float dot product near 1
	CHECK(front_err < (c.hints ? 0.05 : 3.0));
	CHECK(f.report.frame.up_cue == uint32_t(c.hints ? SKELFIT_CUE_HINT : SKELFIT_CUE_LOOP_STRUCTURE));
	if (!c.hints) CHECK(f.report.frame.front_cue == uint32_t(SKELFIT_CUE_FACE));
	CHECK(f.report.frame.height == doctest::Approx(h.height).epsilon(0.01));
}

} // namespace

TEST_CASE("prealign: limb seeds within 5% of height in A-pose, with and without hints") {
	check_case({45, 4, 0, 30000, false});
	check_case({45, 4, 0, 30000, true});
	check_case({40, 7, 0, 30000, false});
}

TEST_CASE("prealign: limb seeds within 5% of height from 30 to 90 degrees of arm abduction") {
	for (double arms : {30.0, 55.0, 65.0, 75.0, 90.0}) {
		check_case({arms, 4, 0, 30000, false});
		check_case({arms, 4, 0, 30000, true});
	}
}

TEST_CASE("prealign: limb seeds within 5% of height with the legs together or spread to 15 degrees") {
	for (double legs : {0.0, 8.0, 15.0}) {
		check_case({45, legs, 0, 30000, false});
		check_case({90, legs, 0, 30000, true});
	}
}

TEST_CASE("prealign: the frame and the seeds follow the body at any yaw") {
	for (double yaw : {37.0, 90.0, 135.0, 180.0, -120.0}) {
		check_case({45, 4, yaw, 30000, false});
		check_case({90, 8, yaw, 30000, true});
	}
}

TEST_CASE("prealign: coarse (2k) and fine (200k) tessellations") {
	check_case({45, 4, 0, 2000, false});
	check_case({90, 4, 0, 2000, true});
	check_case({45, 4, 20, 200000, false});
}

TEST_CASE("prealign: a body lying along another axis is found without hints (up detected from the loops)") {
	skelfit_synth::Params p;
	p.target_triangles = 20000;
	p.arm_abduction_deg = 90; // T-pose: the arm span equals the height, principal axes alone are ambiguous
	double R[9];
	// +Y (up) -> +Z, so the body lies along Z; then it faces -Y.
	skelfit_test::rotation_matrix(1, 0, 0, 3.14159265358979 / 2, R);
	for (int i = 0; i < 9; ++i) p.rotation[i] = R[i];
	skelfit_synth::Human h = skelfit_synth::generate(p);
	skelfit_test::Fit f = skelfit_test::fit(h.positions, h.indices);
	REQUIRE(f.status == SKELFIT_OK);
	CHECK(angle_deg(f.report.frame.up, 0, 0, 1) < 1.5);
	CHECK(angle_deg(f.report.frame.front, 0, -1, 0) < 3.0);
	std::string which;
	CHECK(worst_seed(h, f, &which) < 0.05);
}

TEST_CASE("prealign: units do not matter (a body in centimetres)") {
	Case c = {45, 4, 0, 20000, false};
	skelfit_synth::Human h = make(c, 100.0);
	skelfit_test::Fit f = run(h, c);
	REQUIRE(f.status == SKELFIT_OK);
	std::string which;
	CHECK(worst_seed(h, f, &which) < 0.05);
	CHECK(f.report.frame.height == doctest::Approx(175.0).epsilon(0.01));
}

TEST_CASE("prealign: the sweep finds the legs, then the head, in every pose") {
	for (double arms : {30.0, 90.0}) {
		Case c = {arms, 4, 0, 20000, false};
		skelfit_synth::Human h = make(c);
		skelfit_test::Fit f = run(h, c);
		REQUIRE(f.status == SKELFIT_OK);
		CHECK(f.report.sweep_slices >= 100u);
		// Hips above knees above ankles; shoulders above elbows above wrists (arms at most horizontal).
		const float(*s)[3] = f.report.prealign;
		for (int side = 0; side < 2; ++side) {
			int hip = side ? SKELFIT_JOINT_R_HIP : SKELFIT_JOINT_L_HIP;
			int sh = side ? SKELFIT_JOINT_R_SHOULDER : SKELFIT_JOINT_L_SHOULDER;
			CHECK(s[hip][1] > s[hip + 1][1]);
			CHECK(s[hip + 1][1] > s[hip + 2][1]);
			CHECK(s[sh][1] >= s[sh + 1][1] - 0.02f);
			CHECK(s[sh + 1][1] >= s[sh + 2][1] - 0.02f);
		}
		// The person's left is +X in the generator's frame.
		CHECK(s[SKELFIT_JOINT_L_HIP][0] > 0);
		CHECK(s[SKELFIT_JOINT_R_HIP][0] < 0);
		CHECK(s[SKELFIT_JOINT_L_RADIOCARPAL][0] > s[SKELFIT_JOINT_L_ELBOW][0]);
	}
}
