// Body frame, head and spine (paper §3.1, §3.2) on synthetic humans: frame axes, skull base, the torso's
// characteristic points and the vertebral joints against the generator's skeleton.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "skelfit.hpp"
#include "tests/synth.hpp"
#include "tests/test_data.hpp"
#include "tests/test_util.hpp"

namespace {

skelfit_synth::Human body(double yaw_deg = 0, int tris = 30000, double arms = 45) {
	skelfit_synth::Params p;
	p.target_triangles = tris;
	p.arm_abduction_deg = arms;
	double y = yaw_deg * 3.14159265358979 / 180;
	double R[9] = {std::cos(y), 0, std::sin(y), 0, 1, 0, -std::sin(y), 0, std::cos(y)};
	for (int i = 0; i < 9; ++i) p.rotation[i] = R[i];
	return skelfit_synth::generate(p);
}

double gt_height(const skelfit_synth::Human& h, const char* n) {
	return h.find(n)->position[1];
}

} // namespace

TEST_CASE("spine: the body frame from the head slices is within 1 degree on synthetic humans at any yaw") {
	for (double yaw : {0.0, 30.0, 100.0, -150.0}) {
		CAPTURE(yaw);
		skelfit_synth::Human h = body(yaw);
		skelfit_test::Fit f = skelfit_test::fit(h.positions, h.indices);
		REQUIRE(f.status == SKELFIT_OK);
		double y = yaw * 3.14159265358979 / 180;
		const float* u = f.report.frame.up;
		const float* fr = f.report.frame.front;
		CHECK(u[1] > std::cos(1.0 * 3.14159265 / 180));
		// The front's direction in the transverse plane (its yaw) within 1 degree.
		double fx = fr[0], fz = fr[2], n = std::sqrt(fx * fx + fz * fz);
		CHECK((fx * std::sin(y) + fz * std::cos(y)) / n > std::cos(1.0 * 3.14159265 / 180));
		CHECK(f.report.frame.front_cue == uint32_t(SKELFIT_CUE_FACE));
		CHECK(f.report.front_votes[0] > 0.15f);
		CHECK(f.report.head_stop_reason >= 1u);
		CHECK(f.report.head_slice_count >= 20u);
	}
}

TEST_CASE("spine: skull base at nose height in the head, skull tip on the cranial roof") {
	skelfit_synth::Human h = body();
	skelfit_test::Fit f = skelfit_test::fit(h.positions, h.indices);
	REQUIRE(f.status == SKELFIT_OK);
	// 20 mm: the generator puts the skull base 16 mm below the slice of the nose tip that §3.1 uses.
	CHECK(skelfit_test::distance(f.joints[SKELFIT_JOINT_SKULLBASE].position, h.find("skullbase")->position) < 0.020);
	CHECK(f.joints[SKELFIT_JOINT_SKULL_TIP].position[1] == doctest::Approx(h.height).epsilon(0.005));
	CHECK(std::fabs(f.joints[SKELFIT_JOINT_SKULL_TIP].position[0] - f.joints[SKELFIT_JOINT_SKULLBASE].position[0]) <
	      1e-4);
	// The occipital circle's centre lies behind the head centroid and in front of the back of the head.
	CHECK(f.report.points[SKELFIT_POINT_OCCIPITAL_CENTER].valid == 1u);
	CHECK(f.report.points[SKELFIT_POINT_OCCIPITAL_CENTER].position[2] <
	      f.report.points[SKELFIT_POINT_HEAD_CENTROID].position[2]);
}

TEST_CASE("spine: the skull base moves continuously with a tilt of the up axis") {
	// Up hints tilted forwards and back by 0.06..0.23 degrees: the head slices' forward extents change by
	// hundredths of a millimetre, which moved the middle of the nose's run of slices, and the skull base with it,
	// by 7 mm on this body (and 6.4 mm on two MakeHuman bodies). Its height now follows the tilt smoothly.
	skelfit_synth::Params p;
	p.target_triangles = 30000;
	skelfit_synth::Human h = skelfit_synth::generate(p);
	double lo = 1e9, hi = -1e9;
	for (double tz : {0.0, 0.001, 0.002, 0.004, -0.002, -0.004}) {
		CAPTURE(tz);
		skelfit_options o = {};
		o.struct_size = sizeof o;
		o.up[1] = 1;
		o.up[2] = float(tz);
		o.front[2] = 1;
		skelfit_test::Fit f = skelfit_test::fit(h.positions, h.indices, &o);
		REQUIRE(f.status == SKELFIT_OK);
		double y = f.joints[SKELFIT_JOINT_SKULLBASE].position[1];
		lo = std::min(lo, y);
		hi = std::max(hi, y);
	}
	CHECK(hi - lo < 0.002);
}

TEST_CASE("spine: the back and lumbar points sit at the generator's kyphosis and lordosis (T6/T7, L3/L4)") {
	skelfit_synth::Human h = body();
	skelfit_test::Fit f = skelfit_test::fit(h.positions, h.indices);
	REQUIRE(f.status == SKELFIT_OK);
	const skelfit_point* p = f.report.points;
	REQUIRE(p[SKELFIT_POINT_BACK].valid == 1u);
	REQUIRE(p[SKELFIT_POINT_LUMBAR].valid == 1u);
	// The generator builds the back bulge exactly behind T6/T7 and the hollow behind L3/L4.
	CHECK(std::fabs(p[SKELFIT_POINT_BACK].position[1] - gt_height(h, "vt6")) < 0.02);
	CHECK(std::fabs(p[SKELFIT_POINT_LUMBAR].position[1] - gt_height(h, "vl3")) < 0.01);
	// Order of the characteristic points from the crotch up.
	CHECK(p[SKELFIT_POINT_CROTCH].position[1] < p[SKELFIT_POINT_SACROILIAC].position[1]);
	CHECK(p[SKELFIT_POINT_SACROILIAC].position[1] < p[SKELFIT_POINT_LUMBAR].position[1]);
	CHECK(p[SKELFIT_POINT_LUMBAR].position[1] < p[SKELFIT_POINT_BACK].position[1]);
	CHECK(p[SKELFIT_POINT_BACK].position[1] < p[SKELFIT_POINT_NECK].position[1]);
	// Back points behind, throat in front of the median line.
	CHECK(p[SKELFIT_POINT_BACK].position[2] < p[SKELFIT_POINT_LUMBAR].position[2]);
	CHECK(p[SKELFIT_POINT_THROAT].position[2] > p[SKELFIT_POINT_NECK].position[2]);
	// L3/L4 as a control point: within 10 mm of the generator's joint.
	CHECK(skelfit_test::distance(f.joints[SKELFIT_JOINT_VL3].position, h.find("vl3")->position) < 0.010);
	// T6/T7: within 25 mm (the fit's thoracic depth 0.032 H against the generator's 0.040 H).
	CHECK(skelfit_test::distance(f.joints[SKELFIT_JOINT_VT6].position, h.find("vt6")->position) < 0.025);
}

TEST_CASE("spine: the 24 vertebral joints descend in the median plane, inside the torso, spaced as Eq. (1) wants") {
	for (int tris : {2000, 30000, 200000}) {
		CAPTURE(tris);
		skelfit_synth::Human h = body(0, tris);
		skelfit_test::Fit f = skelfit_test::fit(h.positions, h.indices);
		REQUIRE(f.status == SKELFIT_OK);
		CHECK(f.report.spine_control_count == 6u);
		std::vector<double> seg;
		for (int id = SKELFIT_JOINT_SACROILIAC; id < SKELFIT_JOINT_SKULLBASE; ++id) {
			CAPTURE(skelfit_joint_name(id));
			const float* a = f.joints[id].position;
			const float* b = f.joints[id + 1].position;
			CHECK(a[1] < b[1]);
			CHECK(std::fabs(a[0]) < 0.002); // the median plane of a symmetric body is x = 0
			seg.push_back(skelfit_test::distance(a, b));
			if (tris == 30000) {
				double q[3] = {a[0], a[1], a[2]};
				CHECK(skelfit_test::winding_number(h.positions, h.indices, q) > 0.5);
			}
		}
		// Between fixed joints the spacing varies smoothly: neighbours within a factor 1.6.
		for (size_t i = 1; i < seg.size(); ++i)
			CHECK(std::max(seg[i], seg[i - 1]) < 1.6 * std::min(seg[i], seg[i - 1]));
	}
}

TEST_CASE("spine: C7/T1 at the cervicale height and a third of the neck's depth from the back") {
	skelfit_synth::Human h = body();
	skelfit_test::Fit f = skelfit_test::fit(h.positions, h.indices);
	REQUIRE(f.status == SKELFIT_OK);
	// ANSUR II cervicale height 0.856 of stature (the generator puts C7/T1 lower, at 0.838 H).
	CHECK(f.joints[SKELFIT_JOINT_VC7].position[1] == doctest::Approx(0.856 * h.height).epsilon(0.003));
	CHECK(skelfit_test::distance(f.joints[SKELFIT_JOINT_VC7].position, h.find("vc7")->position) < 0.035);
	double q[3] = {f.joints[SKELFIT_JOINT_VC7].position[0], f.joints[SKELFIT_JOINT_VC7].position[1],
	               f.joints[SKELFIT_JOINT_VC7].position[2]};
	CHECK(skelfit_test::winding_number(h.positions, h.indices, q) > 0.5);
}

TEST_CASE("spine: a head open at the crown (a scan without the top of the head) still gives the head and spine") {
	// The triangles nearest the top of the head removed, 0.5% and 1% of them: the rim is too large for the hole
	// filler, and the top slices are arcs of it. Before, the head sweep stopped on those arcs ("no head found" at
	// 0.5% on MakeHuman bodies, skull base 119 mm off at 1%). The body's top is then the rim, so the joints placed
	// by proportions of the height (C7/T1) move with it; the skull base, a feature of the head's slices, stays.
	skelfit_synth::Human h = body();
	skelfit_test::Fit intact = skelfit_test::fit(h.positions, h.indices);
	REQUIRE(intact.status == SKELFIT_OK);
	double top[3] = {0, 0, 0};
	for (size_t i = 1; i < h.positions.size(); i += 3)
		if (h.positions[i] > top[1]) top[0] = h.positions[i - 1], top[1] = h.positions[i], top[2] = h.positions[i + 1];
	for (double fraction : {0.005, 0.01}) {
		CAPTURE(fraction);
		std::vector<uint32_t> kept = skelfit_test::without_patch(h.positions, h.indices, top, fraction);
		skelfit_test::Fit f = skelfit_test::fit(h.positions, kept);
		REQUIRE(f.status == SKELFIT_OK);
		CHECK(f.report.open_edges > 16); // the crown's rim is left open
		CHECK(skelfit_test::distance(f.joints[SKELFIT_JOINT_SKULLBASE].position,
		                             intact.joints[SKELFIT_JOINT_SKULLBASE].position) < 0.015);
		CHECK(skelfit_test::distance(f.joints[SKELFIT_JOINT_VC7].position, intact.joints[SKELFIT_JOINT_VC7].position) <
		      0.045);
		for (int id :
		     {SKELFIT_JOINT_L_HIP, SKELFIT_JOINT_L_KNEE, SKELFIT_JOINT_L_SHOULDER, SKELFIT_JOINT_L_RADIOCARPAL})
			CHECK(skelfit_test::distance(f.joints[id].position, intact.joints[id].position) < 0.045);
	}
}

namespace {

// The body's most forward point in its top 8% (the nose), where a hole over the face is centred.
void nose_of(const std::vector<float>& pos, double height, double out[3]) {
	double top = -1e9;
	for (size_t i = 1; i < pos.size(); i += 3) top = std::max(top, double(pos[i]));
	double best = -1e9;
	for (size_t i = 0; i + 2 < pos.size(); i += 3)
		if (pos[i + 1] > top - 0.08 * height && pos[i + 2] > best) {
			best = pos[i + 2];
			out[0] = pos[i], out[1] = pos[i + 1], out[2] = pos[i + 2];
		}
}

} // namespace

TEST_CASE("spine: a hole over the face leaves the head, its front and the skull base") {
	// The triangles nearest the nose removed: the head's slices through the face are open chains. Before, the
	// sweep took closed loops only and found no head ("no head found" on MakeHuman bodies with 5% of their
	// triangles gone there), or a head cut short whose skull base lay up to 71 mm high. Now the chains that are
	// most of an outline count, closed by their chords; they neither end the sweep nor give the face's sign, and
	// the skull base's height comes from the head's proportions when the nose may be gone.
	skelfit_synth::Human h = body();
	skelfit_test::Fit intact = skelfit_test::fit(h.positions, h.indices);
	REQUIRE(intact.status == SKELFIT_OK);
	double nose[3];
	nose_of(h.positions, h.height, nose);
	for (double fraction : {0.005, 0.01, 0.02}) {
		CAPTURE(fraction);
		std::vector<uint32_t> kept = skelfit_test::without_patch(h.positions, h.indices, nose, fraction);
		skelfit_test::Fit f = skelfit_test::fit(h.positions, kept); // no hints: the front must still be found
		REQUIRE(f.status == SKELFIT_OK);
		CHECK(f.report.open_edges > 16);
		CHECK(f.report.frame.front[2] > 0.95f);
		CHECK(skelfit_test::distance(f.joints[SKELFIT_JOINT_SKULLBASE].position, h.find("skullbase")->position) <
		      0.030);
		for (int id : {SKELFIT_JOINT_L_HIP, SKELFIT_JOINT_L_SHOULDER, SKELFIT_JOINT_R_SHOULDER, SKELFIT_JOINT_L_KNEE})
			CHECK(skelfit_test::distance(f.joints[id].position, intact.joints[id].position) < 0.030);
	}
}

TEST_CASE("spine: a hole over the face of MakeHuman bodies: fitted, the front right, the skull base within 35 mm") {
	if (skelfit_test::data_dir().empty()) {
		MESSAGE("skipped: ../shared/data is absent");
		return;
	}
	for (const auto& b : skelfit_test::truth_meshes("makehuman/corpus")) {
		if (b.name != "male_average" && b.name != "female_average" && b.name != "male_old_thin") continue;
		CAPTURE(b.name);
		double nose[3];
		nose_of(b.mesh.positions, b.height, nose);
		for (double fraction : {0.02, 0.05}) {
			CAPTURE(fraction);
			std::vector<uint32_t> kept = skelfit_test::without_patch(b.mesh.positions, b.mesh.indices, nose, fraction);
			skelfit_test::Fit f = skelfit_test::fit(b.mesh.positions, kept);
			REQUIRE(f.status == SKELFIT_OK);
			CHECK(f.report.frame.front[2] > 0.95f);
			CHECK(skelfit_test::distance(f.joints[SKELFIT_JOINT_SKULLBASE].position, b.truth.at("skullbase").data()) <
			      0.035);
			for (const char* j : {"l_hip", "r_hip", "l_shoulder", "r_shoulder", "l_radiocarpal", "r_radiocarpal"})
				CHECK(skelfit_test::distance(f.joints[skelfit_joint_from_name(j)].position, b.truth.at(j).data()) <
				      0.045);
		}
	}
}

TEST_CASE("spine: a crown cut away is extrapolated: the body's height and C7/T1 as with the head whole") {
	// All triangles above a plane 1% and 2% of H below the top removed (a scan without the top of the head).
	// Before, the body's top was the cut's rim: the height 17 and 35 mm short on MakeHuman bodies and C7/T1,
	// placed at 0.856 of it, 15 and 30 mm low. The generator's head is less round than a skull: its vertex comes
	// back within 5 and 15 mm.
	skelfit_synth::Human h = body();
	skelfit_test::Fit intact = skelfit_test::fit(h.positions, h.indices);
	REQUIRE(intact.status == SKELFIT_OK);
	double top = -1e9, bottom = 1e9;
	for (size_t i = 1; i < h.positions.size(); i += 3) {
		top = std::max(top, double(h.positions[i]));
		bottom = std::min(bottom, double(h.positions[i]));
	}
	for (double depth : {0.01, 0.02}) {
		CAPTURE(depth);
		const double cut = top - depth * (top - bottom);
		std::vector<uint32_t> kept;
		for (size_t t = 0; t + 2 < h.indices.size(); t += 3) {
			bool below = true;
			for (int k = 0; k < 3; ++k) below = below && h.positions[3 * h.indices[t + size_t(k)] + 1] < cut;
			if (below) kept.insert(kept.end(), {h.indices[t], h.indices[t + 1], h.indices[t + 2]});
		}
		skelfit_test::Fit f = skelfit_test::fit(h.positions, kept);
		REQUIRE(f.status == SKELFIT_OK);
		CHECK(f.report.open_edges > 16);
		CHECK(std::fabs(f.report.frame.height - intact.report.frame.height) < 0.018);
		CHECK(std::fabs(f.joints[SKELFIT_JOINT_SKULL_TIP].position[1] - float(top)) < 0.018);
		CHECK(skelfit_test::distance(f.joints[SKELFIT_JOINT_VC7].position, intact.joints[SKELFIT_JOINT_VC7].position) <
		      0.016);
		CHECK(skelfit_test::distance(f.joints[SKELFIT_JOINT_SKULLBASE].position,
		                             intact.joints[SKELFIT_JOINT_SKULLBASE].position) < 0.015);
	}
}

TEST_CASE("spine: a heavy body's thick neck still ends the head: fitted, the skull base and limbs near the truth") {
	// The synthetic body at girth 1.35..1.45: a round head (its widest slice only 1.13 times longer than wide) on a
	// neck 86% as wide, so neither the chin -> throat shrink nor the turned axes end the sweep, which ran on into the
	// shoulders: refused as "the top of the body is too wide to be a head". Now the outline widening again past the
	// head's width ends it at the neck.
	for (double girth : {1.35, 1.45}) {
		CAPTURE(girth);
		skelfit_synth::Params p;
		p.girth = girth;
		skelfit_synth::Human h = skelfit_synth::generate(p);
		skelfit_test::Fit f = skelfit_test::fit(h.positions, h.indices);
		REQUIRE(f.status == SKELFIT_OK);
		CHECK(f.report.head_max_diameter < 0.15f * float(h.height));
		CHECK(skelfit_test::distance(f.joints[SKELFIT_JOINT_SKULLBASE].position, h.find("skullbase")->position) <
		      0.030);
		// Their thighs touch: the crotch is the top of the contact strip, where the girth-1 body has it (it was
		// taken 85 mm lower at girth 1.45, the hips 128 mm off). The hips themselves are not checked here: the
		// half-sections' centroids of so heavy a pelvis lie 50 mm outside the generator's joints.
		skelfit_synth::Params q;
		skelfit_synth::Human slim = skelfit_synth::generate(q);
		skelfit_test::Fit g = skelfit_test::fit(slim.positions, slim.indices);
		REQUIRE(g.status == SKELFIT_OK);
		CHECK(std::fabs(f.report.points[SKELFIT_POINT_CROTCH].position[1] -
		                g.report.points[SKELFIT_POINT_CROTCH].position[1]) < 0.020f);
		for (const char* j : {"l_talocrural", "l_shoulder", "r_shoulder", "r_elbow", "l_radiocarpal"}) {
			CAPTURE(std::string(j));
			CHECK(skelfit_test::distance(f.joints[skelfit_joint_from_name(j)].position, h.find(j)->position) < 0.045);
		}
	}
}

TEST_CASE("spine: a hole that takes most of the head is refused as such, not as a top too wide for a head") {
	// The triangles nearest a point inside the head removed until the hole spans the crown and the face: the
	// slices left are open arcs down to the shoulders, the first wide closed one. The refusal says why.
	skelfit_synth::Human h = body();
	double top = -1e9;
	for (size_t i = 1; i < h.positions.size(); i += 3) top = std::max(top, double(h.positions[i]));
	const double centre[3] = {0, top - 0.05 * h.height, 0.05};
	bool saw = false;
	for (double fraction : {0.04, 0.06, 0.08}) {
		CAPTURE(fraction);
		std::vector<uint32_t> kept = skelfit_test::without_patch(h.positions, h.indices, centre, fraction);
		skelfit_test::Fit f = skelfit_test::fit(h.positions, kept);
		std::string why = f.report.message;
		CHECK(why.find("too wide to be a head") == std::string::npos);
		if (f.status == SKELFIT_OK) continue;
		CHECK(f.status == SKELFIT_ERROR_FRAME);
		CHECK(why.find("no head found") != std::string::npos);
		saw = true;
	}
	CHECK(saw);
}
