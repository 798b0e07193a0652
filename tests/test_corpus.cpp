// Real meshes with ground truth (../shared/data, see its READMEs): the MakeHuman corpus in rest pose, two
// re-posed MakeHuman bodies, and two third-party meshes. Every case skips, saying so, when the data is absent.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <string>
#include <vector>

#include "examples/obj_io.hpp"
#include "skelfit.hpp"
#include "tests/test_data.hpp"
#include "tests/test_util.hpp"

namespace {

using Body = skelfit_test::TruthMesh;

const std::vector<Body>& bodies(const std::string& sub) {
	return skelfit_test::truth_meshes(sub);
}

bool have_data(const char* what) {
	if (!skelfit_test::data_dir().empty()) return true;
	MESSAGE("skipped: ../shared/data is absent (", what, ")");
	return false;
}

skelfit_test::Fit fit_body(const Body& b, bool hints) {
	skelfit_options o = {};
	if (hints) {
		o.up[1] = 1;
		o.front[2] = 1;
	}
	return skelfit_test::fit(b.mesh.positions, b.mesh.indices, &o);
}

double err(const float* p, const std::vector<double>& t) {
	return skelfit_test::distance(p, t.data());
}

const char* const kLimbs[] = {"l_hip",      "r_hip",      "l_knee",  "r_knee",  "l_talocrural",  "r_talocrural",
                              "l_shoulder", "r_shoulder", "l_elbow", "r_elbow", "l_radiocarpal", "r_radiocarpal"};

} // namespace

TEST_CASE("corpus: pre-aligned limb joints within 5% of height on every MakeHuman mesh, hinted or not") {
	if (!have_data("MakeHuman corpus")) return;
	for (const char* sub : {"makehuman/corpus", "makehuman/posed"}) {
		const auto& bs = bodies(sub);
		CHECK(!bs.empty());
		for (const Body& b : bs)
			for (bool hints : {true, false}) {
				CAPTURE(b.name);
				CAPTURE(hints);
				skelfit_test::Fit f = fit_body(b, hints);
				REQUIRE(f.status == SKELFIT_OK);
				for (const char* j : kLimbs) {
					CAPTURE(j);
					int id = skelfit_joint_from_name(j);
					CHECK(err(f.report.prealign[id], b.truth.at(j)) < 0.05 * b.height);
				}
			}
	}
}

TEST_CASE("corpus: skull base and C7/T1 within 15 mm mean and 40 mm max (hints +y/+z)") {
	if (!have_data("MakeHuman corpus")) return;
	for (const char* joint : {"skullbase", "vc7"}) {
		CAPTURE(joint);
		double sum = 0, worst = 0;
		int n = 0;
		for (const char* sub : {"makehuman/corpus", "makehuman/posed"})
			for (const Body& b : bodies(sub)) {
				skelfit_test::Fit f = fit_body(b, true);
				REQUIRE(f.status == SKELFIT_OK);
				int id = skelfit_joint_from_name(joint);
				double e = err(f.joints[id].position, b.truth.at(joint));
				CAPTURE(b.name);
				CHECK(e < 0.040);
				sum += e;
				worst = std::max(worst, e);
				++n;
			}
		REQUIRE(n >= 15);
		MESSAGE(std::string(joint), ": mean ", sum / n * 1000, " mm, max ", worst * 1000, " mm over ", n, " meshes");
		CHECK(sum / n < 0.015);
	}
}

TEST_CASE("corpus: the sternoclavicular joints at MakeHuman's depth in front of C7/T1 (hints +y/+z)") {
	// MakeHuman's sternoclavicular joints lie 0.0094 H in front of its C7/T1 (26 bodies). With 0.006 H before, the
	// fitted ones lay 4.3 mm behind MakeHuman's on average over these meshes; now 1.4 mm in front. (base_raw is
	// another rig: 0.038 H.)
	if (!have_data("MakeHuman corpus")) return;
	double sum = 0;
	int n = 0;
	for (const char* sub : {"makehuman/corpus", "makehuman/posed"})
		for (const Body& b : bodies(sub)) {
			if (b.name == "base_raw") continue;
			skelfit_test::Fit f = fit_body(b, true);
			REQUIRE(f.status == SKELFIT_OK);
			for (const char* joint : {"l_sternoclavicular", "r_sternoclavicular"}) {
				CAPTURE(b.name);
				CAPTURE(joint);
				double e = err(f.joints[skelfit_joint_from_name(joint)].position, b.truth.at(joint));
				CHECK(e < 0.030);
				sum += f.joints[skelfit_joint_from_name(joint)].position[2] - b.truth.at(joint)[2];
				++n;
			}
		}
	REQUIRE(n >= 30);
	MESSAGE("sternoclavicular depth error: mean ", sum / n * 1000, " mm over ", n, " joints");
	CHECK(std::fabs(sum / n) < 0.003);
}

TEST_CASE("corpus: without hints the body frame is right on every MakeHuman mesh") {
	if (!have_data("MakeHuman corpus")) return;
	for (const char* sub : {"makehuman/corpus", "makehuman/posed"})
		for (const Body& b : bodies(sub)) {
			CAPTURE(b.name);
			skelfit_test::Fit f = fit_body(b, false);
			REQUIRE(f.status == SKELFIT_OK);
			// +Y up, faces +Z: within 2 degrees of up, 3 of front.
			CHECK(f.report.frame.up[1] > std::cos(2.0 * 3.14159265 / 180));
			CHECK(f.report.frame.front[2] > std::cos(3.0 * 3.14159265 / 180));
			CHECK(f.report.frame.left[0] > 0.99);
			// Left is the body's own left (+X): the l_ joints lie there.
			CHECK(f.joints[SKELFIT_JOINT_L_HIP].position[0] > 0);
			CHECK(f.joints[SKELFIT_JOINT_L_SHOULDER].position[0] > 0);
		}
}

TEST_CASE("corpus: the two third-party meshes get the right frame without hints") {
	if (!have_data("assimp meshes")) return;
	std::string dir = skelfit_test::data_dir() + "/assimp/";
	struct Expect {
		const char* file;
		float up[3], front[3];
	};
	for (const Expect& e :
	     {Expect{"human_zae.obj", {0, 1, 0}, {0, 0, 1}}, Expect{"human_blend.obj", {0, 0, 1}, {0, -1, 0}}}) {
		CAPTURE(e.file);
		skelfit_io::ObjMesh m;
		std::string error;
		REQUIRE_MESSAGE(skelfit_io::read_obj_file((dir + e.file).c_str(), m, error), error);
		skelfit_test::Fit f = skelfit_test::fit(m.positions, m.indices);
		REQUIRE(f.status == SKELFIT_OK);
		double du = 0, df = 0;
		for (int k = 0; k < 3; ++k) {
			du += f.report.frame.up[k] * e.up[k];
			df += f.report.frame.front[k] * e.front[k];
		}
		CHECK(du > std::cos(3.0 * 3.14159265 / 180));
		CHECK(df > std::cos(5.0 * 3.14159265 / 180));
		// Mirror pairs at similar heights along the found up axis (the README's plausibility checks).
		auto h = [&](int j) {
			double s = 0;
			for (int k = 0; k < 3; ++k) s += f.joints[j].position[k] * e.up[k];
			return s;
		};
		double H = f.report.frame.height;
		for (int j : {SKELFIT_JOINT_L_HIP, SKELFIT_JOINT_L_KNEE, SKELFIT_JOINT_L_TALOCRURAL, SKELFIT_JOINT_L_SHOULDER,
		              SKELFIT_JOINT_L_ELBOW, SKELFIT_JOINT_L_RADIOCARPAL}) {
			int r = j < SKELFIT_JOINT_R_HIP ? j + 4 : j + 5;
			CHECK(std::fabs(h(j) - h(r)) < 0.02 * H);
		}
		CHECK(h(SKELFIT_JOINT_L_HIP) > h(SKELFIT_JOINT_L_KNEE));
		CHECK(h(SKELFIT_JOINT_L_KNEE) > h(SKELFIT_JOINT_L_TALOCRURAL));
	}
}

TEST_CASE("corpus: human_zae (several parts, open) keeps only the body and matches its ground truth") {
	if (!have_data("assimp human_zae")) return;
	const auto& bs = bodies("assimp");
	REQUIRE(bs.size() == 1);
	const Body& b = bs[0];
	skelfit_test::Fit f = fit_body(b, false);
	REQUIRE(f.status == SKELFIT_OK);
	CHECK(f.report.component_count == 5u);
	CHECK(f.report.body_component_count == 1u);
	CHECK(f.report.body_triangles == 26756u);
	// The file's 80 open edges belong to the eye parts; the body surface itself is closed.
	CHECK(f.report.open_edges == 0u);
	CHECK((f.report.warnings & SKELFIT_WARNING_PARTS_DROPPED) != 0);
	CHECK(err(f.joints[SKELFIT_JOINT_SKULLBASE].position, b.truth.at("skullbase")) < 0.015);
	CHECK(err(f.joints[SKELFIT_JOINT_VC7].position, b.truth.at("vc7")) < 0.025);
}

TEST_CASE("corpus: all 24 vertebral joints and the sacrum lie inside the body, descending smoothly") {
	if (!have_data("MakeHuman corpus")) return;
	for (const Body& b : bodies("makehuman/corpus")) {
		CAPTURE(b.name);
		skelfit_test::Fit f = fit_body(b, true);
		REQUIRE(f.status == SKELFIT_OK);
		std::vector<double> seg;
		for (int id = SKELFIT_JOINT_SKULLBASE; id >= SKELFIT_JOINT_SACROILIAC; --id) {
			CAPTURE(skelfit_joint_name(id));
			CHECK((f.joints[id].flags & SKELFIT_JOINT_FLAG_FALLBACK) == 0);
			if (id < SKELFIT_JOINT_SKULLBASE) {
				// Strictly descending from skullbase to sacroiliac.
				CHECK(f.joints[id].position[1] < f.joints[id + 1].position[1]);
				seg.push_back(skelfit_test::distance(f.joints[id].position, f.joints[id + 1].position));
			}
			// Inside: the proxies are open at eyes and mouth, so only the closed base meshes are tested.
			if (b.mesh.indices.size() / 3 >= 20000 && id != SKELFIT_JOINT_SKULLBASE) {
				double q[3] = {f.joints[id].position[0], f.joints[id].position[1], f.joints[id].position[2]};
				CHECK(skelfit_test::winding_number(b.mesh.positions, b.mesh.indices, q) > 0.5);
			}
		}
		// Smooth spacing (Eq. 1 varies the vertebral size gradually): neighbouring segments within a factor 2
		// of each other, none shorter than 0.1% or longer than 6% of the height.
		for (size_t i = 0; i < seg.size(); ++i) {
			CHECK(seg[i] > 0.001 * b.height);
			CHECK(seg[i] < 0.06 * b.height);
			if (i > 0) CHECK(std::max(seg[i], seg[i - 1]) < 2.0 * std::min(seg[i], seg[i - 1]));
		}
	}
}

TEST_CASE("corpus: paper Table 1 — mean difference of all 46 joints against the 27k result at most 5 mm from 3k up") {
	if (!have_data("MakeHuman corpus")) return;
	const auto& bs = bodies("makehuman/corpus");
	auto find = [&](const char* n) -> const Body* {
		for (const Body& b : bs)
			if (b.name == n) return &b;
		return nullptr;
	};
	const Body* base = find("male_average");
	REQUIRE(base != nullptr);
	for (bool hinted : {true, false}) {
		CAPTURE(hinted);
		skelfit_test::Fit ref = fit_body(*base, hinted);
		REQUIRE(ref.status == SKELFIT_OK);
		// The corpus's own tessellations of the body: the 3k proxy (a separately modelled surface) and the 107k
		// subdivision.
		for (const char* other : {"male_average__male1591", "male_average__sub1"}) {
			const Body* b = find(other);
			REQUIRE(b != nullptr);
			CAPTURE(other);
			skelfit_test::Fit f = fit_body(*b, hinted);
			REQUIRE(f.status == SKELFIT_OK);
			double sum = 0;
			for (int id = 0; id < SKELFIT_JOINT_COUNT; ++id)
				sum += skelfit_test::distance(f.joints[id].position, ref.joints[id].position);
			CHECK(sum / SKELFIT_JOINT_COUNT < 0.005);
			// The head's and the neck's joints, on which the spine hangs, each barely move.
			for (int id : {SKELFIT_JOINT_SKULLBASE, SKELFIT_JOINT_VC7})
				CHECK(skelfit_test::distance(f.joints[id].position, ref.joints[id].position) < 0.012);
		}
	}
}
