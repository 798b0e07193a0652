// Hips and limbs (paper §3.3): Plumber slices and the joints found on them, on the MakeHuman corpus (with the
// issue's bars) and on synthetic humans across poses, tessellations and placements.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <string>
#include <vector>

#include "examples/decimate.hpp"
#include "examples/obj_io.hpp"
#include "skelfit.hpp"
#include "tests/synth.hpp"
#include "tests/test_data.hpp"
#include "tests/test_util.hpp"

namespace {

const char* const kLimbs[] = {"l_hip",      "r_hip",      "l_knee",  "r_knee",  "l_talocrural",  "r_talocrural",
                              "l_shoulder", "r_shoulder", "l_elbow", "r_elbow", "l_radiocarpal", "r_radiocarpal"};

using Mesh = skelfit_test::TruthMesh;

std::vector<Mesh> load(const char* sub) {
	return skelfit_test::truth_meshes(sub);
}

skelfit_synth::Human synth(double arms, double legs, int tris = 30000, double girth = 1.0, bool one_body = false,
                           double shoulders = 1.0) {
	skelfit_synth::Params p;
	p.height_is_stature = one_body;
	p.shoulder_width = shoulders;
	p.arm_abduction_deg = arms;
	p.leg_spread_deg = legs;
	p.target_triangles = tris;
	p.girth = girth;
	return skelfit_synth::generate(p);
}

// The synthetic body with the arms at `arms` degrees and the elbows bent `elbows` degrees forward, and its fit.
struct Posed {
	skelfit_synth::Human human;
	skelfit_test::Fit fit;
};
Posed bent_arms(double arms, double elbows, double legs = 4.0) {
	skelfit_synth::Params p;
	p.arm_abduction_deg = arms;
	p.elbow_flexion_deg = elbows;
	p.leg_spread_deg = legs;
	Posed r{skelfit_synth::generate(p), {}};
	r.fit = skelfit_test::fit(r.human.positions, r.human.indices);
	return r;
}

struct Vec3d {
	double x = 0, y = 0, z = 0;
};

double seg(const skelfit_test::Fit& f, int a, int b) {
	return skelfit_test::distance(f.joints[a].position, f.joints[b].position);
}

} // namespace

TEST_CASE("limbs: MakeHuman corpus and posed bodies within 20 mm mean and 45 mm max, with and without hints") {
	if (skelfit_test::data_dir().empty()) {
		MESSAGE("skipped: ../shared/data is absent");
		return;
	}
	std::vector<Mesh> all = load("makehuman/corpus");
	std::vector<Mesh> posed = load("makehuman/posed");
	for (auto& m : posed) all.push_back(std::move(m));
	REQUIRE(all.size() >= 19);
	for (bool hints : {true, false}) {
		CAPTURE(hints);
		double sum = 0, worst = 0;
		int n = 0;
		for (const Mesh& m : all) {
			CAPTURE(m.name);
			skelfit_options o = {};
			if (hints) {
				o.up[1] = 1;
				o.front[2] = 1;
			}
			skelfit_test::Fit f = skelfit_test::fit(m.mesh.positions, m.mesh.indices, &o);
			REQUIRE(f.status == SKELFIT_OK);
			for (const char* j : kLimbs) {
				CAPTURE(j);
				double e = skelfit_test::distance(f.joints[skelfit_joint_from_name(j)].position, m.truth.at(j).data());
				CHECK(e < 0.045);
				sum += e;
				worst = std::max(worst, e);
				++n;
			}
			// The limbs were sliced (Plumber) and the report says how.
			for (int l = 0; l < 4; ++l) CHECK(f.report.limbs[l].slice_count >= 5u);
			// The 1.5k proxy's armpit is a single coarse corner; from 3k triangles up it is found.
			if (m.mesh.indices.size() / 3 >= 2500) {
				CHECK(f.report.points[SKELFIT_POINT_L_ARMPIT].valid == 1u);
				CHECK(f.report.points[SKELFIT_POINT_R_ARMPIT].valid == 1u);
			}
		}
		MESSAGE("limb joints ", std::string(hints ? "hinted" : "unhinted"), ": mean ", sum / n * 1000, " mm, max ",
		        worst * 1000, " mm");
		CHECK(sum / n < 0.020);
	}
}

TEST_CASE("limbs: MakeHuman's T-pose shoulders within 18 mm, its skin web under the arm notwithstanding") {
	if (skelfit_test::data_dir().empty()) {
		MESSAGE("skipped: ../shared/data is absent");
		return;
	}
	std::vector<Mesh> posed = load("makehuman/posed");
	const Mesh* tpose = nullptr;
	for (const Mesh& m : posed)
		if (m.name == "male_average__tpose") tpose = &m;
	REQUIRE(tpose != nullptr);
	// Without the armpit's bound the sharpest turn of the outline lay out on the web and both shoulders were
	// 22 mm off (along the arm); 10.6 mm with it.
	for (bool hints : {true, false}) {
		CAPTURE(hints);
		skelfit_options o = {};
		if (hints) {
			o.up[1] = 1;
			o.front[2] = 1;
		}
		skelfit_test::Fit f = skelfit_test::fit(tpose->mesh.positions, tpose->mesh.indices, &o);
		REQUIRE(f.status == SKELFIT_OK);
		for (const char* j : {"l_shoulder", "r_shoulder"}) {
			CAPTURE(j);
			CHECK(skelfit_test::distance(f.joints[skelfit_joint_from_name(j)].position, tpose->truth.at(j).data()) <
			      0.018);
		}
	}
}

TEST_CASE("limbs: tessellation moves the limb joints little (paper Table 1, male_average 3k and 107k vs 27k)") {
	if (skelfit_test::data_dir().empty()) {
		MESSAGE("skipped: ../shared/data is absent");
		return;
	}
	std::vector<Mesh> all = load("makehuman/corpus");
	auto find = [&](const char* n) -> const Mesh* {
		for (const Mesh& m : all)
			if (m.name == n) return &m;
		return nullptr;
	};
	const Mesh* base = find("male_average");
	REQUIRE(base != nullptr);
	skelfit_options o = {};
	o.up[1] = 1;
	o.front[2] = 1;
	skelfit_test::Fit ref = skelfit_test::fit(base->mesh.positions, base->mesh.indices, &o);
	REQUIRE(ref.status == SKELFIT_OK);
	for (const char* other : {"male_average__male1591", "male_average__sub1"}) {
		const Mesh* m = find(other);
		REQUIRE(m != nullptr);
		CAPTURE(other);
		skelfit_test::Fit f = skelfit_test::fit(m->mesh.positions, m->mesh.indices, &o);
		REQUIRE(f.status == SKELFIT_OK);
		double sum = 0;
		for (const char* j : kLimbs) {
			int id = skelfit_joint_from_name(j);
			sum += skelfit_test::distance(f.joints[id].position, ref.joints[id].position);
		}
		MESSAGE(std::string(other), ": mean limb-joint difference to 27k ", sum / 12 * 1000, " mm");
		// 3k proxies differ in shape, not only in tessellation (they are fitted to the body, not subdivided).
		CHECK(sum / 12 < (std::string(other) == "male_average__sub1" ? 0.003 : 0.012));
	}
	// The same surface at 3000 triangles (quadric edge-collapse decimation): the paper's bar, a mean difference of
	// at most 5 mm over all joints, with the hints and without (the reference then fitted without them too).
	skelfit_io::ObjMesh low = skelfit_io::decimate(base->mesh, 3000);
	skelfit_test::Fit ref_auto = skelfit_test::fit(base->mesh.positions, base->mesh.indices);
	REQUIRE(ref_auto.status == SKELFIT_OK);
	for (bool hints : {true, false}) {
		CAPTURE(hints);
		skelfit_test::Fit f = skelfit_test::fit(low.positions, low.indices, hints ? &o : nullptr);
		REQUIRE(f.status == SKELFIT_OK);
		const skelfit_test::Fit& r = hints ? ref : ref_auto;
		double sum = 0;
		for (int id = 0; id < SKELFIT_JOINT_COUNT; ++id)
			sum += skelfit_test::distance(f.joints[id].position, r.joints[id].position);
		MESSAGE("male_average decimated to 3000 triangles, ", std::string(hints ? "hinted" : "unhinted"),
		        ": mean joint difference to 27k ", sum / SKELFIT_JOINT_COUNT * 1000, " mm");
		CHECK(sum / SKELFIT_JOINT_COUNT < 0.005);
	}
}

TEST_CASE("limbs: synthetic humans from 30 to 90 degrees of abduction keep every limb joint near the truth") {
	for (double arms : {30.0, 45.0, 60.0, 90.0})
		for (double legs : {0.0, 10.0}) {
			CAPTURE(arms);
			CAPTURE(legs);
			skelfit_synth::Human h = synth(arms, legs);
			skelfit_test::Fit f = skelfit_test::fit(h.positions, h.indices);
			REQUIRE(f.status == SKELFIT_OK);
			for (const char* j : kLimbs) {
				CAPTURE(j);
				const auto* g = h.find(j);
				REQUIRE(g != nullptr);
				// 4% of H: the generator's shoulder sits 5 cm lateral of its armpit and its segment proportions are
				// Winter's landmark lengths, not de Leva's joint-centre lengths the fit assumes for straight limbs.
				CHECK(skelfit_test::distance(f.joints[skelfit_joint_from_name(j)].position, g->position) <
				      0.04 * h.height);
			}
			// Order along the limbs: hip above knee above ankle; elbow between shoulder and wrist.
			for (int s = 0; s < 2; ++s) {
				int hip = s ? SKELFIT_JOINT_R_HIP : SKELFIT_JOINT_L_HIP;
				int sh = s ? SKELFIT_JOINT_R_SHOULDER : SKELFIT_JOINT_L_SHOULDER;
				CHECK(f.joints[hip].position[1] > f.joints[hip + 1].position[1]);
				CHECK(f.joints[hip + 1].position[1] > f.joints[hip + 2].position[1]);
				CHECK(seg(f, sh, sh + 1) + seg(f, sh + 1, sh + 2) < 1.05 * seg(f, sh, sh + 2) + 0.01);
			}
		}
}

TEST_CASE("limbs: knees, ankles and wrists on synthetic humans are found by their features within 3 cm") {
	skelfit_synth::Human h = synth(45, 4);
	skelfit_test::Fit f = skelfit_test::fit(h.positions, h.indices);
	REQUIRE(f.status == SKELFIT_OK);
	for (const char* j : {"l_knee", "r_knee", "l_talocrural", "r_talocrural", "l_radiocarpal", "r_radiocarpal"}) {
		CAPTURE(j);
		int id = skelfit_joint_from_name(j);
		CHECK(skelfit_test::distance(f.joints[id].position, h.find(j)->position) < 0.03);
	}
	// Straight limbs: knees and elbows come from the anthropometric ratio, flagged as such; the report keeps the
	// smallest angle found (close to straight).
	CHECK((f.joints[SKELFIT_JOINT_L_KNEE].flags & SKELFIT_JOINT_FLAG_FALLBACK) != 0);
	CHECK(f.report.limbs[0].knee_or_elbow_angle_degrees > 150.0f);
	CHECK(f.report.limbs[2].knee_or_elbow_angle_degrees > 150.0f);
	CHECK((f.joints[SKELFIT_JOINT_L_TALOCRURAL].flags & SKELFIT_JOINT_FLAG_FEATURE) != 0);
	CHECK((f.joints[SKELFIT_JOINT_L_RADIOCARPAL].flags & SKELFIT_JOINT_FLAG_FEATURE) != 0);
	CHECK((f.joints[SKELFIT_JOINT_L_SHOULDER].flags & SKELFIT_JOINT_FLAG_FEATURE) != 0);
	CHECK((f.joints[SKELFIT_JOINT_L_HIP].flags & SKELFIT_JOINT_FLAG_FEATURE) != 0);
}

TEST_CASE("limbs: a bent elbow is found at its bend (smallest angle on the centroid curve)") {
	// Arms at 20 and 45 degrees and in the T-pose, forearms bent forward by 30..90 degrees. In the T-pose with the
	// elbows at 60 degrees the arm trace once stopped at the elbow and took it for the shoulder (293 mm off); at
	// 90 degrees the elbow is the most lateral point, and the trace starts from the hand instead.
	for (double arms : {20.0, 45.0, 90.0})
		for (double elbows : {30.0, 60.0, 75.0, 90.0}) {
			CAPTURE(arms);
			CAPTURE(elbows);
			skelfit_synth::Params p;
			p.arm_abduction_deg = arms;
			p.elbow_flexion_deg = elbows;
			p.target_triangles = 30000;
			skelfit_synth::Human h = skelfit_synth::generate(p);
			skelfit_test::Fit f = skelfit_test::fit(h.positions, h.indices);
			REQUIRE(f.status == SKELFIT_OK);
			for (int id : {SKELFIT_JOINT_L_ELBOW, SKELFIT_JOINT_R_ELBOW}) {
				CAPTURE(id);
				CHECK((f.joints[id].flags & SKELFIT_JOINT_FLAG_FEATURE) != 0);
				CHECK(skelfit_test::distance(f.joints[id].position, h.find(skelfit_joint_name(id))->position) < 0.025);
			}
			for (int id : {SKELFIT_JOINT_L_SHOULDER, SKELFIT_JOINT_R_SHOULDER, SKELFIT_JOINT_L_RADIOCARPAL,
			               SKELFIT_JOINT_R_RADIOCARPAL})
				CHECK(skelfit_test::distance(f.joints[id].position, h.find(skelfit_joint_name(id))->position) < 0.040);
			CHECK(f.report.limbs[2].knee_or_elbow_angle_degrees < 150.0f);
		}
}

// Segment lengths (mean of left and right) over arms 30..90 degrees x legs 0..15 degrees of one body (the stature
// stays fixed, a spread lowers the head): spread = max - min, per segment.
struct PoseSpread {
	double lo[4] = {1e9, 1e9, 1e9, 1e9}, hi[4] = {-1e9, -1e9, -1e9, -1e9};
	double spread(int k) const {
		return hi[k] - lo[k];
	}
};

PoseSpread pose_spread(double girth, double shoulders) {
	static const int seg_joints[4][4] = {
	    {SKELFIT_JOINT_L_HIP, SKELFIT_JOINT_L_KNEE, SKELFIT_JOINT_R_HIP, SKELFIT_JOINT_R_KNEE},
	    {SKELFIT_JOINT_L_KNEE, SKELFIT_JOINT_L_TALOCRURAL, SKELFIT_JOINT_R_KNEE, SKELFIT_JOINT_R_TALOCRURAL},
	    {SKELFIT_JOINT_L_SHOULDER, SKELFIT_JOINT_L_ELBOW, SKELFIT_JOINT_R_SHOULDER, SKELFIT_JOINT_R_ELBOW},
	    {SKELFIT_JOINT_L_ELBOW, SKELFIT_JOINT_L_RADIOCARPAL, SKELFIT_JOINT_R_ELBOW, SKELFIT_JOINT_R_RADIOCARPAL}};
	PoseSpread ps;
	for (double arms : {30.0, 60.0, 90.0})
		for (double legs : {0.0, 7.0, 15.0}) {
			skelfit_synth::Human h = synth(arms, legs, 30000, girth, true, shoulders);
			skelfit_test::Fit f = skelfit_test::fit(h.positions, h.indices);
			REQUIRE(f.status == SKELFIT_OK);
			for (int k = 0; k < 4; ++k) {
				const int* j = seg_joints[k];
				double len = 0.5 * (seg(f, j[0], j[1]) + seg(f, j[2], j[3]));
				ps.lo[k] = std::min(ps.lo[k], len);
				ps.hi[k] = std::max(ps.hi[k], len);
			}
		}
	MESSAGE("girth ", girth, ": thigh spread ", ps.spread(0) * 1000, " mm, shank ", ps.spread(1) * 1000,
	        " mm, upper arm ", ps.spread(2) * 1000, " mm, forearm ", ps.spread(3) * 1000, " mm");
	return ps;
}

TEST_CASE("limbs: segment lengths do not depend on the pose (legs 0..15 degrees, arms 30..90)") {
	// The paper's 9 mm, on one body.
	PoseSpread ps = pose_spread(1.0, 1.0);
	for (int k = 0; k < 4; ++k) CHECK(ps.spread(k) < 0.009);
}

TEST_CASE("limbs: segment lengths of a heavy body across poses") {
	// Legs within the paper's 9 mm (4.4..5.0 mm over the 20 poses of `make eval`). The arms are not yet (issue 4):
	// 12..14 mm, the heavy body's armpit moving 13 mm outwards from 30 to 60 degrees; regression guards there.
	PoseSpread ps = pose_spread(1.3, 1.1);
	CHECK(ps.spread(0) < 0.009);
	CHECK(ps.spread(1) < 0.009);
	CHECK(ps.spread(2) < 0.016);
	CHECK(ps.spread(3) < 0.016);
}

TEST_CASE("limbs: touching thighs still give the crotch, and the hips of the same body with the legs apart") {
	// Heavy body, legs together: the thighs touch, the median section runs down between them.
	skelfit_synth::Human together = synth(45, 0, 30000, 1.3, true, 1.1);
	skelfit_synth::Human apart = synth(45, 5, 30000, 1.3, true, 1.1);
	skelfit_test::Fit a = skelfit_test::fit(together.positions, together.indices);
	skelfit_test::Fit b = skelfit_test::fit(apart.positions, apart.indices);
	REQUIRE(a.status == SKELFIT_OK);
	REQUIRE(b.status == SKELFIT_OK);
	// The report's crotch is the one the hips were built on: at the top of the contact strip, level with the
	// crotch of the legs apart (their spread lowers it by ~2 mm).
	const skelfit_point &ca = a.report.points[SKELFIT_POINT_CROTCH], &cb = b.report.points[SKELFIT_POINT_CROTCH];
	CHECK(ca.valid == 1);
	CHECK(cb.valid == 1);
	MESSAGE("crotch height, legs together - apart: ", (ca.position[1] - cb.position[1]) * 1000, " mm");
	CHECK(std::fabs(ca.position[1] - cb.position[1]) < 0.008);
	for (int id : {SKELFIT_JOINT_L_HIP, SKELFIT_JOINT_R_HIP}) {
		CHECK((a.joints[id].flags & SKELFIT_JOINT_FLAG_FEATURE) != 0);
		CHECK((a.joints[id].flags & SKELFIT_JOINT_FLAG_FALLBACK) == 0);
		// Same body: the hip heights move as the truth does (spreading the legs lowers the pelvis by 3 mm) within
		// 5 mm (the anthropometric fallback was 12 mm off).
		const char* name = skelfit_joint_name(id);
		double fitted = a.joints[id].position[1] - b.joints[id].position[1];
		double truth = together.find(name)->position[1] - apart.find(name)->position[1];
		MESSAGE(std::string(name), " height, legs together - apart: fitted ", fitted * 1000, " mm, truth ",
		        truth * 1000, " mm");
		CHECK(std::fabs(fitted - truth) < 0.005);
	}
}

TEST_CASE("limbs: heavy arms hanging close and bent: shoulders near the truth or a refusal, never far down the arm") {
	// Girth 1.3..1.4, arms at 16..22 degrees, elbows bent 25..45 degrees: the arm's trace took the thick upper arm
	// past the elbow for the torso and stopped there. Before, 8 of these 16 bodies were fitted with the shoulders
	// 155..270 mm off, down the arm; now a shoulder under 0.73 H is refused.
	int fitted = 0;
	for (double girth : {1.3, 1.4})
		for (double shoulders : {0.85, 1.0})
			for (double arms : {16.0, 22.0})
				for (double elbows : {25.0, 45.0}) {
					CAPTURE(girth);
					CAPTURE(shoulders);
					CAPTURE(arms);
					CAPTURE(elbows);
					skelfit_synth::Params p;
					p.girth = girth;
					p.shoulder_width = shoulders;
					p.arm_abduction_deg = arms;
					p.elbow_flexion_deg = elbows;
					p.leg_spread_deg = 10;
					skelfit_synth::Human h = skelfit_synth::generate(p);
					skelfit_test::Fit f = skelfit_test::fit(h.positions, h.indices);
					if (f.status != SKELFIT_OK) {
						CHECK(f.status == SKELFIT_ERROR_NOT_HUMAN);
						CHECK(f.count == 0);
						continue;
					}
					++fitted;
					for (const char* j : {"l_shoulder", "r_shoulder"}) {
						CAPTURE(j);
						CHECK(skelfit_test::distance(f.joints[skelfit_joint_from_name(j)].position,
						                             h.find(j)->position) < 0.035 * h.height);
					}
				}
	CHECK(fitted >= 2); // girth 1.3 with average shoulders at 22 degrees: 25 mm off
	// Legs 10% long raise the shoulders above 0.73 H: such a trace left them at 0.74 H, 138..173 mm off, and only
	// their height above the hips (0.18..0.20 H, against 0.25..0.30 H on MakeHuman) gives them away.
	for (double girth : {1.3, 1.4})
		for (double legs : {10.0, 20.0}) {
			CAPTURE(girth);
			CAPTURE(legs);
			skelfit_synth::Params p;
			p.girth = girth;
			p.leg_length = 1.1;
			p.arm_abduction_deg = 20;
			p.elbow_flexion_deg = 30;
			p.leg_spread_deg = legs;
			skelfit_synth::Human h = skelfit_synth::generate(p);
			skelfit_test::Fit f = skelfit_test::fit(h.positions, h.indices);
			if (f.status != SKELFIT_OK) {
				CHECK(f.status == SKELFIT_ERROR_NOT_HUMAN);
				continue;
			}
			for (const char* j : {"l_shoulder", "r_shoulder"}) {
				CAPTURE(j);
				CHECK(skelfit_test::distance(f.joints[skelfit_joint_from_name(j)].position, h.find(j)->position) <
				      0.035 * h.height);
			}
		}
}

TEST_CASE("limbs: heavy thighs touching up to a high crotch give the hips of the same body with the legs apart") {
	// Girth 1.3..1.45 and long legs (crotch at 0.49..0.52 H), legs together. Before, the lowest point of the
	// median section, where the thighs' contact began (0.42..0.45 H), was taken for the crotch: the hips
	// 58..128 mm lower than with the legs apart (truth: 8..9 mm), or, at girth 1.45 with the legs spread 8
	// degrees, refused. Now a contact strip longer than 2% of H gives its top up to 0.53 H, and a contact that
	// itself spans half the section's depth ends where the median crossing climbs onto the pelvis.
	struct Body {
		double girth, legs;
	};
	// Girth 1.5 with normal legs: the knees touch too, and the median crossing stays at half the depth for
	// 0.06 H and more above its first crossing (a search cut off there put the hips 153 mm off, found in
	// review); girth 1.2, short legs: a strip below a gap.
	for (Body b : {Body{1.3, 1.05}, Body{1.3, 1.1}, Body{1.45, 1.0}, Body{1.45, 1.05}, Body{1.45, 1.1}, Body{1.5, 1.0},
	               Body{1.2, 0.9}}) {
		CAPTURE(b.girth);
		CAPTURE(b.legs);
		skelfit_synth::Human body[2];
		skelfit_test::Fit fit[2];
		for (int k = 0; k < 2; ++k) {
			skelfit_synth::Params p;
			p.height_is_stature = true;
			p.girth = b.girth;
			p.leg_length = b.legs;
			p.leg_spread_deg = k == 0 ? 0 : 8;
			body[k] = skelfit_synth::generate(p);
			fit[k] = skelfit_test::fit(body[k].positions, body[k].indices);
			REQUIRE(fit[k].status == SKELFIT_OK);
			CHECK(fit[k].report.points[SKELFIT_POINT_CROTCH].valid == 1);
		}
		for (int id : {SKELFIT_JOINT_L_HIP, SKELFIT_JOINT_R_HIP}) {
			const char* name = skelfit_joint_name(id);
			CAPTURE(name);
			CHECK((fit[0].joints[id].flags & SKELFIT_JOINT_FLAG_FEATURE) != 0);
			double fitted = fit[0].joints[id].position[1] - fit[1].joints[id].position[1];
			double truth = body[0].find(name)->position[1] - body[1].find(name)->position[1];
			// 2..17 mm measured: the wider the thighs, the higher their contact reaches into the spread pelvis.
			CHECK(std::fabs(fitted - truth) < 0.025);
		}
	}
}

TEST_CASE("limbs: arms above horizontal: fitted up to where the hands stay below the head, refused beyond") {
	// 110 degrees: the hands are still below the top of the head; frame, head and arms as in the T-pose.
	skelfit_synth::Human raised = synth(110, 5);
	skelfit_test::Fit a = skelfit_test::fit(raised.positions, raised.indices);
	REQUIRE(a.status == SKELFIT_OK);
	CHECK(a.report.frame.front[2] > 0.99f);
	CHECK(skelfit_test::distance(a.joints[SKELFIT_JOINT_SKULLBASE].position, raised.find("skullbase")->position) <
	      0.025);
	for (int id : {SKELFIT_JOINT_L_SHOULDER, SKELFIT_JOINT_L_ELBOW, SKELFIT_JOINT_L_RADIOCARPAL})
		CHECK(skelfit_test::distance(a.joints[id].position, raised.find(skelfit_joint_name(id))->position) < 0.045);
	// 135 and 180 degrees: the top of the body is a hand (or both hands beside the head); no skeleton.
	for (double arms : {135.0, 180.0}) {
		skelfit_synth::Human up = synth(arms, 5);
		skelfit_test::Fit b = skelfit_test::fit(up.positions, up.indices);
		CAPTURE(arms);
		CHECK(b.status == SKELFIT_ERROR_NOT_HUMAN);
		CHECK(b.report.status == SKELFIT_ERROR_NOT_HUMAN);
		CHECK(b.count == 0);
	}
}

// The same body (legs at 4 degrees) with the arms at two abductions, both fitted without hints.
static void fit_two_poses(double arms_a, double arms_b, skelfit_test::Fit& a, skelfit_test::Fit& b) {
	skelfit_synth::Human ha = synth(arms_a, 4), hb = synth(arms_b, 4);
	a = skelfit_test::fit(ha.positions, ha.indices);
	b = skelfit_test::fit(hb.positions, hb.indices);
	REQUIRE(a.status == SKELFIT_OK);
	REQUIRE(b.status == SKELFIT_OK);
}

TEST_CASE("limbs: hands hanging beside the hips do not move the hip joints") {
	// Arms at 12 degrees put the hands beside the hips in the hips' transverse section; the hips must come out
	// where they do with the arms at 45 degrees (same body, same legs).
	skelfit_test::Fit a, b;
	fit_two_poses(12, 45, a, b);
	for (int id : {SKELFIT_JOINT_L_HIP, SKELFIT_JOINT_R_HIP})
		CHECK(skelfit_test::distance(a.joints[id].position, b.joints[id].position) < 0.003);
}

TEST_CASE("limbs: hands against the thighs (arms at 8 degrees): the arm's length as with the arms at 20") {
	// The pre-alignment's trace ends where the hands meet the thighs, mid-forearm; the wrist comes from the
	// arm's own thickness minimum, a hand's length before its end.
	skelfit_test::Fit a, b;
	fit_two_poses(8, 20, a, b);
	for (int sh : {SKELFIT_JOINT_L_SHOULDER, SKELFIT_JOINT_R_SHOULDER}) {
		double la = skelfit_test::distance(a.joints[sh].position, a.joints[sh + 2].position),
		       lb = skelfit_test::distance(b.joints[sh].position, b.joints[sh + 2].position);
		CHECK(fabs(la - lb) < 0.012);
		CHECK((a.joints[sh + 2].flags & SKELFIT_JOINT_FLAG_FALLBACK) == 0);
	}
}

TEST_CASE("limbs: arms lying against a narrow torso: no armpit, the shoulders at the stature's shoulder height") {
	// Arms hanging at 10..20 degrees beside narrow shoulders touch the torso up to the shoulder: no armpit on the
	// outline. The shoulder then fell back to where the arm's trace left the torso, far down the arm: 121..189 mm
	// off, the elbows 35..73 mm. Now it is the upper arm's axis at 0.80 H, flagged as a fallback.
	struct Body {
		double height, girth, shoulders, arms;
		int triangles;
	};
	for (Body b : {Body{1.75, 1.0, 0.85, 12, 30000}, Body{2.0, 1.0, 0.9, 10, 30000}, Body{1.5, 1.15, 0.85, 22, 5000}}) {
		CAPTURE(b.height);
		CAPTURE(b.arms);
		skelfit_synth::Params p;
		p.height = b.height;
		p.girth = b.girth;
		p.shoulder_width = b.shoulders;
		p.arm_abduction_deg = b.arms;
		p.target_triangles = b.triangles;
		skelfit_synth::Human h = skelfit_synth::generate(p);
		skelfit_test::Fit f = skelfit_test::fit(h.positions, h.indices);
		REQUIRE(f.status == SKELFIT_OK);
		for (const char* j : {"l_shoulder", "r_shoulder"}) {
			CAPTURE(j);
			const skelfit_joint& got = f.joints[skelfit_joint_from_name(j)];
			CHECK((got.flags & SKELFIT_JOINT_FLAG_FALLBACK) != 0);
			CHECK(skelfit_test::distance(got.position, h.find(j)->position) < 0.045);
		}
		CHECK(skelfit_test::distance(f.joints[SKELFIT_JOINT_L_ELBOW].position, h.find("l_elbow")->position) < 0.025);
		CHECK((f.report.warnings & SKELFIT_WARNING_FALLBACK_USED) != 0);
	}
}

TEST_CASE("limbs: a heavy torso that meets the arm far out: the shoulders by their feature, not refused") {
	// Girth 1.4: the planes across the raised arm cut the chest wall 0.2 H out from the median plane, where the
	// arm's trace ended. The armpit was then sought below the armpit, and the shoulder fell back to that seed
	// ("a shoulder joint far out from the torso" at 65 and 80 degrees, 30..34 mm off at 40 and 52). The seed now
	// goes on along the upper arm to 0.13 H (7..29 mm off with the shoulders 1.0 and 1.2 wide). The hips of
	// these bodies (68 mm off: the half-sections' centroids lie out in the flesh) are not checked here.
	for (double shoulders : {1.0, 1.2})
		for (double arms : {40.0, 65.0, 80.0}) {
			CAPTURE(shoulders);
			CAPTURE(arms);
			skelfit_synth::Human h = synth(arms, 10, 30000, 1.4, false, shoulders);
			skelfit_test::Fit f = skelfit_test::fit(h.positions, h.indices);
			REQUIRE(f.status == SKELFIT_OK);
			for (const char* j : {"l_shoulder", "r_shoulder"}) {
				CAPTURE(j);
				const skelfit_joint& got = f.joints[skelfit_joint_from_name(j)];
				CHECK((got.flags & SKELFIT_JOINT_FLAG_FEATURE) != 0);
				CHECK(skelfit_test::distance(got.position, h.find(j)->position) < 0.02 * h.height);
			}
			for (const char* j : {"l_elbow", "r_elbow", "l_radiocarpal", "r_radiocarpal"}) {
				CAPTURE(j);
				CHECK(skelfit_test::distance(f.joints[skelfit_joint_from_name(j)].position, h.find(j)->position) <
				      0.04 * h.height);
			}
		}
	// Arms hanging at 20 degrees beside broad shoulders (joints 0.13 H out): the seed stays where the trace
	// left the torso. Carried along the arm by the excess over sin(20 degrees), 0.1 H up, it got the fit
	// refused (found in review); 8 and 9 mm off as before.
	for (double girth : {1.2, 1.5}) {
		CAPTURE(girth);
		skelfit_synth::Human h = synth(20, 4, 30000, girth, false, girth == 1.2 ? 1.3 : 1.2);
		skelfit_test::Fit f = skelfit_test::fit(h.positions, h.indices);
		REQUIRE(f.status == SKELFIT_OK);
		for (const char* j : {"l_shoulder", "r_shoulder"}) {
			CAPTURE(j);
			CHECK(skelfit_test::distance(f.joints[skelfit_joint_from_name(j)].position, h.find(j)->position) <
			      0.012 * h.height);
		}
	}
}
TEST_CASE("limbs: the elbow moves smoothly as the arm bends through the straight-limb threshold") {
	// Elbows bent 20..40 degrees: the smallest angle along the arm's centre curve crosses 150 degrees, where the
	// joint changes from the anthropometric ratio point to the bend's point. A hard switch moved the fitted elbow
	// by 55 mm (against the generator's) between 28 and 30 degrees of flexion; blended over 140..160 degrees,
	// successive fits' errors differ by under 7 mm.
	Vec3d prev_err;
	bool have_prev = false, have_conf = false;
	float prev_conf = 0;
	for (double elbows = 20; elbows <= 40; elbows += 2) {
		CAPTURE(elbows);
		Posed b = bent_arms(45, elbows);
		REQUIRE(b.fit.status == SKELFIT_OK);
		const float* got = b.fit.joints[SKELFIT_JOINT_L_ELBOW].position;
		const double* truth = b.human.find("l_elbow")->position;
		Vec3d err{got[0] - truth[0], got[1] - truth[1], got[2] - truth[2]};
		CHECK(std::sqrt(err.x * err.x + err.y * err.y + err.z * err.z) < 0.040);
		if (have_prev) {
			double dx = err.x - prev_err.x, dy = err.y - prev_err.y, dz = err.z - prev_err.z;
			CHECK(std::sqrt(dx * dx + dy * dy + dz * dz) < 0.012);
		}
		prev_err = err;
		have_prev = true;
		// The flag still says which side of 150 degrees the bend is (a fallback while nearly straight); the
		// confidence follows the blend, without the flag's step of 0.2.
		const skelfit_joint& elbow = b.fit.joints[SKELFIT_JOINT_L_ELBOW];
		double angle = b.fit.report.limbs[2].knee_or_elbow_angle_degrees;
		bool fallback = (elbow.flags & SKELFIT_JOINT_FLAG_FALLBACK) != 0;
		if (std::fabs(angle - 150) > 0.01) CHECK(fallback == (angle > 150));
		CHECK(elbow.confidence >= 0.6f);
		CHECK(elbow.confidence <= 0.8f);
		if (have_conf) CHECK(std::fabs(elbow.confidence - prev_conf) < 0.08);
		prev_conf = elbow.confidence;
		have_conf = true;
	}
}

TEST_CASE("limbs: forearms folded back past 90 degrees are refused, not fitted") {
	// The arm trace takes the elbow for the hand there; the skeleton's proportions give it away.
	for (double elbows : {105.0, 120.0}) {
		CAPTURE(elbows);
		skelfit_test::Fit f = bent_arms(45, elbows).fit;
		CHECK(f.status == SKELFIT_ERROR_NOT_HUMAN);
		CHECK(f.report.failed_stage == SKELFIT_STAGE_JOINTS);
		CHECK(f.count == 0);
	}
	// Folded forward with the arms horizontal or hanging at 20 degrees: the trace takes the elbow's corner for
	// the hand and the proportions look right, but the real forearm and hand lie far from every bone.
	struct Pose {
		double arms, elbows, legs;
	};
	for (Pose pose : {Pose{90, 120, 0}, Pose{90, 90, 25}, Pose{20, 120, 0}}) {
		CAPTURE(pose.arms);
		CAPTURE(pose.elbows);
		skelfit_test::Fit f = bent_arms(pose.arms, pose.elbows, pose.legs).fit;
		CHECK(f.status == SKELFIT_ERROR_NOT_HUMAN);
		CHECK(f.report.failed_stage == SKELFIT_STAGE_JOINTS);
		// The coverage check or the shoulder's distance from the torso, whichever sees it first, says why.
		std::string why = f.report.message;
		CHECK((why.find("far from every limb") != std::string::npos ||
		       why.find("shoulder joint far out") != std::string::npos));
	}
	// Folded further, up towards the shoulder: the trace follows the whole arm but the bend's slices take in both
	// segments. Before, 130 degrees was fitted with the elbow 64 mm off, and 140 degrees with the shoulder on the
	// neck (170 mm off) and the elbow 341 mm off, both without a refusal.
	for (double elbows : {130.0, 140.0}) {
		CAPTURE(elbows);
		skelfit_test::Fit f = bent_arms(45, elbows).fit;
		CHECK(f.status == SKELFIT_ERROR_NOT_HUMAN);
		CHECK(f.report.failed_stage == SKELFIT_STAGE_JOINTS);
		std::string why = f.report.message;
		CHECK((why.find("elbow bent past 105 degrees") != std::string::npos ||
		       why.find("shoulder joint inside the neck") != std::string::npos));
	}
	// Bent 90 degrees (forearms forward) is within the method's reach: fitted, the elbow within 20 mm.
	Posed right = bent_arms(45, 90);
	REQUIRE(right.fit.status == SKELFIT_OK);
	CHECK(skelfit_test::distance(right.fit.joints[SKELFIT_JOINT_L_ELBOW].position,
	                             right.human.find("l_elbow")->position) < 0.020);
}

TEST_CASE("limbs: a box held at the fingertips (a separate part) is dropped: the arms are fitted as without it") {
	skelfit_synth::Params p;
	p.arm_abduction_deg = 90;
	skelfit_synth::Human h = skelfit_synth::generate(p);
	skelfit_test::Fit plain = skelfit_test::fit(h.positions, h.indices);
	REQUIRE(plain.status == SKELFIT_OK);
	// A 12 cm box just beyond the left hand's tip (the vertex farthest along +x, the body's left).
	float tip[3] = {-1e30f, 0, 0};
	for (size_t v = 0; v + 2 < h.positions.size(); v += 3)
		if (h.positions[v] > tip[0]) tip[0] = h.positions[v], tip[1] = h.positions[v + 1], tip[2] = h.positions[v + 2];
	const float lo[3] = {tip[0] + 0.01f, tip[1] - 0.06f, tip[2] - 0.06f};
	const float hi[3] = {tip[0] + 0.13f, tip[1] + 0.06f, tip[2] + 0.06f};
	skelfit_test::append_box(h.positions, h.indices, lo, hi);
	skelfit_test::Fit f = skelfit_test::fit(h.positions, h.indices);
	REQUIRE(f.status == SKELFIT_OK);
	CHECK((f.report.warnings & SKELFIT_WARNING_PARTS_DROPPED) != 0);
	CHECK(f.report.input_triangles == uint32_t(h.indices.size() / 3)); // the caller's mesh, box included
	for (int id = 0; id < SKELFIT_JOINT_COUNT; ++id) {
		CAPTURE(skelfit_joint_name(id));
		CHECK(skelfit_test::distance(f.joints[id].position, plain.joints[id].position) < 0.002);
	}
}

TEST_CASE("limbs: a large hole at the crotch gives the intact body's hips or a refusal, never hips 100 mm off") {
	// 5% of the triangles removed in one round patch on the inside of the right thigh's top (the probe's case
	// that moved the right hip onto the median plane, 101 mm off, with exit 0).
	skelfit_synth::Params p;
	p.arm_abduction_deg = 90;
	skelfit_synth::Human h = skelfit_synth::generate(p);
	const skelfit_synth::Joint* rh = h.find("r_hip");
	REQUIRE(rh != nullptr);
	const double target[3] = {rh->position[0] * 0.4, rh->position[1] - 0.10, rh->position[2]};
	std::vector<uint32_t> kept = skelfit_test::without_patch(h.positions, h.indices, target, 0.05);
	skelfit_test::Fit intact = skelfit_test::fit(h.positions, h.indices), f = skelfit_test::fit(h.positions, kept);
	REQUIRE(intact.status == SKELFIT_OK);
	if (f.status == SKELFIT_OK) {
		for (int id : {SKELFIT_JOINT_L_HIP, SKELFIT_JOINT_R_HIP}) {
			CAPTURE(skelfit_joint_name(id));
			CHECK(skelfit_test::distance(f.joints[id].position, intact.joints[id].position) < 0.045); // the bar's max
		}
	} else {
		CHECK(f.status == SKELFIT_ERROR_NOT_HUMAN);
		CHECK(f.count == 0);
	}
}

static std::vector<uint32_t> without_patch(const skelfit_synth::Human& h, const double target[3], double fraction) {
	return skelfit_test::without_patch(h.positions, h.indices, target, fraction);
}

TEST_CASE("limbs: a hole over the upper arm or the hand gives limb joints near the intact fit's or a refusal") {
	// The probe's cases (MakeHuman bodies with one round patch of 2..5% of the triangles removed): a hole over
	// the whole upper arm left a shoulder 116 mm low, one over the hand an arm traced into the torso (elbow on
	// the median plane, 320 mm off), both with exit 0. Either the fit stays near the intact body's (the bar's
	// 45 mm) or it is refused as not human; a garbage skeleton is never returned.
	int fitted = 0;
	for (double arms : {40.0, 90.0}) {
		skelfit_synth::Human h = synth(arms, 0);
		const skelfit_synth::Joint *sh = h.find("l_shoulder"), *el = h.find("l_elbow"), *wr = h.find("l_radiocarpal");
		REQUIRE(sh != nullptr);
		REQUIRE(el != nullptr);
		REQUIRE(wr != nullptr);
		skelfit_test::Fit intact = skelfit_test::fit(h.positions, h.indices);
		REQUIRE(intact.status == SKELFIT_OK);
		double upper[3], hand[3];
		for (int a = 0; a < 3; ++a) {
			upper[a] = 0.5 * (sh->position[a] + el->position[a]);
			hand[a] = wr->position[a] + 0.5 * (wr->position[a] - el->position[a]);
		}
		for (const double* target : {upper, hand})
			for (double fraction : {0.02, 0.05}) {
				CAPTURE(arms);
				CAPTURE(fraction);
				std::string where = target == upper ? "upper arm" : "hand";
				CAPTURE(where);
				skelfit_test::Fit f = skelfit_test::fit(h.positions, without_patch(h, target, fraction));
				if (f.status == SKELFIT_OK) {
					++fitted;
					for (const char* name : kLimbs) {
						int id = skelfit_joint_from_name(name);
						std::string joint = name;
						CAPTURE(joint);
						CHECK(skelfit_test::distance(f.joints[id].position, intact.joints[id].position) < 0.045);
					}
				} else {
					CHECK(f.status == SKELFIT_ERROR_NOT_HUMAN);
					CHECK(f.count == 0);
				}
			}
	}
	CHECK(fitted >= 4); // the 2% holes are fitted, not refused (the 5% ones may be)
}

TEST_CASE("limbs: a hole under one arm does not move the median plane, the crotch or the hips") {
	// 3% of the triangles removed around a point 8 cm below the left shoulder of MakeHuman bodies, with the up
	// and front hints (the probe's case: the shoulder seeds thrown off, the mean of the four seeds 40 mm off
	// the median plane, the crotch found on the inner thigh, the hips 88..101 mm off with exit 0). The hips and
	// the other side's limbs stay where the intact body has them, or the fit is refused.
	if (skelfit_test::data_dir().empty()) {
		MESSAGE("skipped: ../shared/data is absent");
		return;
	}
	skelfit_options o = {};
	o.up[1] = 1;
	o.front[2] = 1;
	int fitted = 0;
	for (const Mesh& m : load("makehuman/corpus")) {
		if (m.name != "male_average" && m.name != "female_average" && m.name != "male_obese_short") continue;
		CAPTURE(m.name);
		const std::vector<double>& sh = m.truth.at("l_shoulder");
		skelfit_test::Fit intact = skelfit_test::fit(m.mesh.positions, m.mesh.indices, &o);
		REQUIRE(intact.status == SKELFIT_OK);
		for (double fraction : {0.01, 0.03}) {
			CAPTURE(fraction);
			double target[3] = {sh[0] - 0.01, sh[1] - 0.08, sh[2]};
			skelfit_test::Fit f = skelfit_test::fit(
			    m.mesh.positions, skelfit_test::without_patch(m.mesh.positions, m.mesh.indices, target, fraction), &o);
			if (f.status != SKELFIT_OK) {
				CHECK(f.status == SKELFIT_ERROR_NOT_HUMAN);
				continue;
			}
			++fitted;
			for (int id : {SKELFIT_JOINT_L_HIP, SKELFIT_JOINT_R_HIP, SKELFIT_JOINT_L_KNEE, SKELFIT_JOINT_R_KNEE,
			               SKELFIT_JOINT_R_SHOULDER, SKELFIT_JOINT_R_ELBOW, SKELFIT_JOINT_R_RADIOCARPAL}) {
				std::string joint = skelfit_joint_name(id);
				CAPTURE(joint);
				CHECK(skelfit_test::distance(f.joints[id].position, intact.joints[id].position) < 0.03);
			}
		}
	}
	CHECK(fitted >= 4); // most of the six are fitted, not refused
}

TEST_CASE("limbs: a hand cut off past the wrist puts the wrist at the cut; without the fingers, as intact") {
	// Everything of the left hand beyond a plane across the forearm removed (the rim closed by the hole filler or,
	// on finer meshes, left open): 1 cm past the true wrist the wrist is the rim's centre, flagged as a fallback
	// (before: the pre-alignment's seed, 133 mm off on a MakeHuman body); 12 cm past it only the fingers are lost and
	// the palm still gives the wrist its feature.
	for (int tris : {30000, 120000})
		for (double arms : {40.0, 90.0}) {
			if (tris > 30000 && arms > 45) continue;
			skelfit_synth::Human h = synth(arms, 0, tris);
			const skelfit_synth::Joint *el = h.find("l_elbow"), *wr = h.find("l_radiocarpal");
			REQUIRE(el != nullptr);
			REQUIRE(wr != nullptr);
			skelfit_test::Fit intact = skelfit_test::fit(h.positions, h.indices);
			REQUIRE(intact.status == SKELFIT_OK);
			double d[3], len = 0;
			for (int a = 0; a < 3; ++a)
				len += (wr->position[a] - el->position[a]) * (wr->position[a] - el->position[a]);
			len = std::sqrt(len);
			for (int a = 0; a < 3; ++a) d[a] = (wr->position[a] - el->position[a]) / len;
			for (double cut : {0.01, 0.12}) {
				CAPTURE(tris);
				CAPTURE(arms);
				CAPTURE(cut);
				std::vector<uint32_t> kept;
				for (size_t t = 0; t < h.indices.size(); t += 3) {
					bool beyond = false;
					for (int k = 0; k < 3; ++k) {
						const float* p = &h.positions[3 * h.indices[t + size_t(k)]];
						double along = 0, dist = 0;
						for (int a = 0; a < 3; ++a) {
							along += (p[a] - wr->position[a]) * d[a];
							dist += (p[a] - wr->position[a]) * (p[a] - wr->position[a]);
						}
						beyond = beyond || (along > cut && std::sqrt(dist) < 0.3);
					}
					if (!beyond) kept.insert(kept.end(), {h.indices[t], h.indices[t + 1], h.indices[t + 2]});
				}
				skelfit_test::Fit f = skelfit_test::fit(h.positions, kept);
				REQUIRE(f.status == SKELFIT_OK);
				if (tris > 30000) CHECK(f.report.open_edges > 16); // the rim too large to be filled: left open
				const skelfit_joint& w = f.joints[SKELFIT_JOINT_L_RADIOCARPAL];
				if (cut < 0.05) {
					CHECK((w.flags & SKELFIT_JOINT_FLAG_FALLBACK) != 0);
					CHECK(skelfit_test::distance(w.position, wr->position) < 0.025);
				} else {
					CHECK((w.flags & SKELFIT_JOINT_FLAG_FEATURE) != 0);
					CHECK(skelfit_test::distance(w.position, intact.joints[SKELFIT_JOINT_L_RADIOCARPAL].position) <
					      0.01);
				}
				for (const char* name : kLimbs) {
					int id = skelfit_joint_from_name(name);
					std::string joint = name;
					CAPTURE(joint);
					CHECK(skelfit_test::distance(f.joints[id].position, intact.joints[id].position) < 0.045);
				}
			}
		}
}

TEST_CASE("limbs: left and right limbs of a symmetric body match") {
	skelfit_synth::Human h = synth(60, 6);
	skelfit_test::Fit f = skelfit_test::fit(h.positions, h.indices);
	REQUIRE(f.status == SKELFIT_OK);
	for (int l : {SKELFIT_JOINT_L_HIP, SKELFIT_JOINT_L_KNEE, SKELFIT_JOINT_L_TALOCRURAL}) {
		const float* a = f.joints[l].position;
		const float* b = f.joints[l + 4].position;
		CHECK(std::fabs(a[0] + b[0]) < 0.002);
		CHECK(std::fabs(a[1] - b[1]) < 0.002);
		CHECK(std::fabs(a[2] - b[2]) < 0.002);
	}
	for (int l : {SKELFIT_JOINT_L_SHOULDER, SKELFIT_JOINT_L_ELBOW, SKELFIT_JOINT_L_RADIOCARPAL}) {
		const float* a = f.joints[l].position;
		const float* b = f.joints[l + 5].position;
		CHECK(std::fabs(a[0] + b[0]) < 0.003);
		CHECK(std::fabs(a[1] - b[1]) < 0.003);
		CHECK(std::fabs(a[2] - b[2]) < 0.003);
	}
}

TEST_CASE("limbs: a coarse synthetic human (2k triangles) still gets every limb joint within 6% of height") {
	skelfit_synth::Human h = synth(45, 4, 2000);
	skelfit_test::Fit f = skelfit_test::fit(h.positions, h.indices);
	REQUIRE(f.status == SKELFIT_OK);
	for (const char* j : kLimbs) {
		CAPTURE(j);
		CHECK(skelfit_test::distance(f.joints[skelfit_joint_from_name(j)].position, h.find(j)->position) <
		      0.06 * h.height);
	}
}

TEST_CASE("limbs: the report holds each limb's Plumber slices, proximal to distal, along the generator's bones") {
	for (double arms : {30.0, 90.0}) {
		CAPTURE(arms);
		skelfit_synth::Human h = synth(arms, 5);
		skelfit_test::Fit f = skelfit_test::fit(h.positions, h.indices);
		REQUIRE(f.status == SKELFIT_OK);
		const double H = f.report.frame.height;
		static const char* const bones[4][3] = {{"l_hip", "l_knee", "l_talocrural"},
		                                        {"r_hip", "r_knee", "r_talocrural"},
		                                        {"l_shoulder", "l_elbow", "l_radiocarpal"},
		                                        {"r_shoulder", "r_elbow", "r_radiocarpal"}};
		for (int li = 0; li < 4; ++li) {
			CAPTURE(li);
			uint32_t count = f.report.limbs[li].slice_count, stored = f.report.limb_slices_stored[li];
			CHECK(stored == std::min<uint32_t>(count, SKELFIT_MAX_LIMB_SLICES));
			CHECK(stored >= 12);
			const double* a = h.find(bones[li][0])->position;
			const double* b = h.find(bones[li][1])->position;
			const double* c = h.find(bones[li][2])->position;
			auto dist = [](const double* p, const double* q) {
				return std::sqrt((p[0] - q[0]) * (p[0] - q[0]) + (p[1] - q[1]) * (p[1] - q[1]) +
				                 (p[2] - q[2]) * (p[2] - q[2]));
			};
			double first = 0, last = 0;
			for (uint32_t k = 0; k < stored; ++k) {
				const skelfit_slice& s = f.report.limb_slices[li][k];
				// A closed curve's length is at least twice its extent in any direction.
				CHECK(s.diameters[0] > 0);
				CHECK(s.diameters[1] > 0);
				CHECK(s.perimeter >= 1.99f * std::max(s.diameters[0], s.diameters[1]));
				// Between the root and the end joint, each centroid lies near the bones (limb radii are under
				// 0.05 H; a centroid sits well inside its tube).
				double along = skelfit_test::distance(s.centroid, a) / dist(c, a);
				if (k == 0) first = skelfit_test::distance(s.centroid, a);
				if (k + 1 == stored) last = skelfit_test::distance(s.centroid, a);
				if (along > 0.15 && along < 0.95)
					CHECK(std::min(skelfit_test::segment_distance(s.centroid, a, b),
					               skelfit_test::segment_distance(s.centroid, b, c)) < 0.03 * H);
			}
			// Proximal to distal: the last slice lies beyond the end joint's distance, the first near the root.
			CHECK(first < 0.1 * H);
			CHECK(last > 0.9 * dist(c, a));
		}
	}
}

TEST_CASE("limbs: a hole across one shin where the legs' tracking starts still gives both legs") {
	// The probe's case: a round patch of 2% over a shin at 6% of H, where the pre-alignment's leg tracking began,
	// was refused as "no two legs" (female_average, hinted or not). The tracking now starts higher up where
	// that level shows no two shins.
	skelfit_synth::Human h = synth(45, 5);
	skelfit_test::Fit intact = skelfit_test::fit(h.positions, h.indices);
	REQUIRE(intact.status == SKELFIT_OK);
	const double H = intact.report.frame.height;
	const double* an = h.find("l_talocrural")->position;
	const double* kn = h.find("l_knee")->position;
	double t = (0.06 * H - an[1]) / (kn[1] - an[1]);
	for (double fraction : {0.01, 0.02}) {
		CAPTURE(fraction);
		const double target[3] = {an[0] + t * (kn[0] - an[0]), an[1] + t * (kn[1] - an[1]), an[2] + 0.03 * H};
		skelfit_test::Fit f = skelfit_test::fit(h.positions, without_patch(h, target, fraction));
		REQUIRE(f.status == SKELFIT_OK);
		for (const char* name : kLimbs) {
			int id = skelfit_joint_from_name(name);
			std::string joint = name;
			CAPTURE(joint);
			CHECK(skelfit_test::distance(f.joints[id].position, intact.joints[id].position) < 0.045);
		}
	}
}
