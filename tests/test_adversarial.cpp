// Inputs that gave a wrong answer with exit 0: a rough skeleton far from the mesh, a human standing on a floor
// slab or a plinth.
#include <doctest/doctest.h>

#include <cmath>
#include <cstring>
#include <string>
#include <vector>

#include "skelfit.hpp"
#include "tests/adversarial.hpp"
#include "tests/synth.hpp"
#include "tests/test_util.hpp"

namespace {

const skelfit_synth::Human& human() {
	static const skelfit_synth::Human h = [] {
		skelfit_synth::Params p;
		p.target_triangles = 20000;
		return skelfit_synth::generate(p);
	}();
	return h;
}

// The true joints of the rough rig's 13 roles, moved by `offset` metres along +X.
std::vector<skelfit_input_joint> rough_rig(double offset) {
	const char* names[] = {"humanoid_root", "l_hip",        "l_knee",       "l_talocrural", "r_hip",
	                       "r_knee",        "r_talocrural", "l_shoulder",   "l_elbow",      "l_radiocarpal",
	                       "r_shoulder",    "r_elbow",      "r_radiocarpal"};
	const int parents[] = {-1, 0, 1, 2, 0, 4, 5, 0, 7, 8, 0, 10, 11};
	std::vector<skelfit_input_joint> rough;
	for (int k = 0; k < 13; ++k) {
		const skelfit_synth::Joint* j = human().find(names[k]);
		REQUIRE(j != nullptr);
		rough.push_back({skelfit_joint_from_name(names[k]),
		                 parents[k],
		                 {float(j->position[0] + offset), float(j->position[1]), float(j->position[2])}});
	}
	return rough;
}

} // namespace

TEST_CASE("rough skeleton: one 2..100 m away from the mesh is refused as INVALID_SKELETON with a message") {
	for (double offset : {2.0, 5.0, 10.0, 100.0}) {
		CAPTURE(offset);
		std::vector<skelfit_input_joint> rough = rough_rig(offset);
		skelfit_test::Fit f =
		    skelfit_test::fit(human().positions, human().indices, nullptr, rough.data(), rough.size());
		CHECK(f.status == SKELFIT_ERROR_INVALID_SKELETON);
		CHECK(f.count == 0);
		CHECK(std::string(f.report.message).find("rough skeleton does not overlap the mesh") != std::string::npos);
	}
	// The same rig in place is taken.
	for (double offset : {0.0}) {
		CAPTURE(offset);
		std::vector<skelfit_input_joint> rough = rough_rig(offset);
		skelfit_test::Fit f =
		    skelfit_test::fit(human().positions, human().indices, nullptr, rough.data(), rough.size());
		CHECK(f.status == SKELFIT_OK);
	}
}
