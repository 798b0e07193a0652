// Artist-made game characters (../shared/data/characters, see its README): the frame, the sides and the limb
// joints on meshes that are not MakeHuman bodies. The artists' joints are rig conventions, not anatomy, so the
// tolerances here are those of the issue (60 mm), not the corpus's. Every case skips, saying so, when the data
// is absent.
#include <doctest/doctest.h>

#include <cmath>
#include <cstdio>
#include <map>
#include <string>
#include <vector>

#include "examples/obj_io.hpp"
#include "skelfit.hpp"
#include "tests/test_util.hpp"

namespace {

struct Character {
	bool loaded = false;
	skelfit_io::ObjMesh mesh;
	std::map<std::string, std::vector<double>> artist; // H-Anim name -> the mapped rig joint's position
};

// NAME.obj with the joints of NAME.joints that NAME.map names; not loaded (and a message) without the data.
Character load_character(const std::string& name) {
	Character c;
	std::string dir = skelfit_test::data_dir();
	if (dir.empty()) {
		MESSAGE("skipped: ../shared/data is absent (characters/", name, ")");
		return c;
	}
	dir += "/characters/";
	std::string error;
	if (!skelfit_io::read_obj_file((dir + name + ".obj").c_str(), c.mesh, error)) {
		MESSAGE("skipped: ", error);
		return c;
	}
	std::vector<skelfit_io::NamedJoint> rig;
	REQUIRE_MESSAGE(skelfit_io::read_joints_file((dir + name + ".joints").c_str(), rig, error), error);
	FILE* f = fopen((dir + name + ".map").c_str(), "rb");
	REQUIRE(f != nullptr);
	char line[512], hanim[128], bone[256];
	while (fgets(line, sizeof(line), f))
		if (line[0] != '#' && sscanf(line, "%127s %255s", hanim, bone) == 2)
			for (const auto& j : rig)
				if (j.name == bone) c.artist[hanim] = {j.position[0], j.position[1], j.position[2]};
	fclose(f);
	c.loaded = true;
	return c;
}

skelfit_test::Fit fit_character(const Character& c, bool hints) {
	skelfit_options o = {};
	if (hints) {
		o.up[1] = 1;
		o.front[2] = 1;
	}
	return skelfit_test::fit(c.mesh.positions, c.mesh.indices, &o);
}

const float* joint(const skelfit_test::Fit& f, const char* name) {
	return f.joints[skelfit_joint_from_name(name)].position;
}

const char* const kCharacters[] = {"am_male_casual", "aw_female_dress", "boqsc_male_base", "lhp_male_basemesh",
                                   "ts_human",       "ts_knight",       "ual2_mannequin_f", "umm_adventurer",
                                   "umm_spacesuit",  "umm_swat",        "umw_formal",      "umw_medieval",
                                   "umw_witch"};

} // namespace

TEST_CASE("characters: a ponytail does not turn the front around: aw_female_dress without hints keeps its sides") {
	Character c = load_character("aw_female_dress");
	if (!c.loaded) return;
	skelfit_test::Fit f = fit_character(c, false);
	REQUIRE(f.status == SKELFIT_OK);
	// The character faces +Z with its left at +X (the data's convention).
	CHECK(f.report.frame.front[2] > 0.98f);
	for (const char* side : {"hip", "knee", "shoulder", "elbow", "radiocarpal"}) {
		CAPTURE(side);
		CHECK(joint(f, ("l_" + std::string(side)).c_str())[0] > 0.03f);
		CHECK(joint(f, ("r_" + std::string(side)).c_str())[0] < -0.03f);
	}
}

TEST_CASE("characters: a helmet wider than long does not turn the frame: umm_swat without hints faces +Z") {
	Character c = load_character("umm_swat");
	if (!c.loaded) return;
	skelfit_test::Fit f = fit_character(c, false);
	REQUIRE(f.status == SKELFIT_OK);
	CHECK(f.report.frame.front[2] > std::cos(10 * 3.14159265 / 180));
	CHECK(joint(f, "l_shoulder")[0] > 0.05f);
	CHECK(joint(f, "r_shoulder")[0] < -0.05f);
}

TEST_CASE("characters: a sword held in the fist is not the arm: umw_medieval's arms within 60 mm of the artist's") {
	Character c = load_character("umw_medieval");
	if (!c.loaded) return;
	for (bool hints : {true, false}) {
		CAPTURE(hints);
		skelfit_test::Fit f = fit_character(c, hints);
		REQUIRE(f.status == SKELFIT_OK);
		for (const char* name : {"l_shoulder", "r_shoulder", "l_elbow", "r_elbow", "l_radiocarpal", "r_radiocarpal"}) {
			CAPTURE(name);
			REQUIRE(c.artist.count(name));
			CHECK(skelfit_test::distance(joint(f, name), c.artist[name].data()) < 0.060);
		}
	}
}

TEST_CASE("characters: every character that fits without hints has its left joints on its left") {
	for (const char* name : kCharacters) {
		Character c = load_character(name);
		if (!c.loaded) return;
		skelfit_test::Fit f = fit_character(c, false);
		if (f.status != SKELFIT_OK) continue; // refusals are counted by make eval; a wrong side never passes
		CAPTURE(name);
		for (const char* side : {"hip", "knee", "shoulder", "elbow", "radiocarpal"})
			CHECK(joint(f, ("l_" + std::string(side)).c_str())[0] > joint(f, ("r_" + std::string(side)).c_str())[0]);
	}
}
