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

TEST_CASE("floor: a human on a floor slab 2.5..10 cm thick or a round plinth is fitted as without it") {
	namespace adv = skelfit_adversarial;
	const skelfit_synth::Human& h = human();
	skelfit_test::Fit plain = skelfit_test::fit(h.positions, h.indices);
	REQUIRE(plain.status == SKELFIT_OK);
	const char* ankles[] = {"l_talocrural", "r_talocrural"};
	auto error = [&](const skelfit_test::Fit& f, const char* name) {
		return skelfit_test::distance(f.joints[skelfit_joint_from_name(name)].position, h.find(name)->position);
	};
	struct Base {
		double width, thickness;
		bool round;
	} bases[] = {{1.2, 0.025, false}, {1.2, 0.05, false}, {1.2, 0.10, false}, {1.0, 0.05, true}, {1.0, 0.10, true}};
	for (const Base& b : bases) {
		CAPTURE(b.thickness);
		CAPTURE(b.round);
		adv::Soup s = adv::from_human(h);
		adv::add_base(s, b.width, 0.8, b.thickness, 0, b.round); // touching the soles, not welded
		skelfit_test::Fit f = skelfit_test::fit(s.positions, s.indices);
		REQUIRE(f.status == SKELFIT_OK);
		CHECK(f.report.body_component_count == 1);
		CHECK((f.report.warnings & SKELFIT_WARNING_PARTS_DROPPED) != 0);
		// Stature: the body's, not the body's plus the base's (10 cm too high before).
		CHECK(std::fabs(f.report.frame.height - plain.report.frame.height) < 0.002);
		// Ankles within the error of the fit without the base (23..66 mm off before).
		for (const char* a : ankles) {
			CAPTURE(a);
			CHECK(error(f, a) < error(plain, a) + 0.002);
		}
	}
}

TEST_CASE("spikes: a fan of 20,000 lone triangles 0.3 m long on a hand is dropped; the fit is the plain human's") {
	// The fuzzer's slow unit (make fuzz): a spike fan on a body vertex, spikes a fifth of the height long, cost
	// a pass over the spikes in each of the hundreds of sections (0.6 s for 17k triangles, refused).
	namespace adv = skelfit_adversarial;
	skelfit_synth::Params p;
	p.target_triangles = 20000;
	adv::Soup plain_soup = adv::from_human(skelfit_synth::generate(p));
	adv::Soup spiked = adv::long_spike_human(20000, 20000, 0.3, false);
	REQUIRE(spiked.triangles() == plain_soup.triangles() + 20000);
	skelfit_test::Fit plain = skelfit_test::fit(plain_soup.positions, plain_soup.indices);
	skelfit_test::Fit f = skelfit_test::fit(spiked.positions, spiked.indices);
	REQUIRE(plain.status == SKELFIT_OK);
	REQUIRE(f.status == SKELFIT_OK);
	CHECK(f.report.body_triangles == plain.report.body_triangles);
	CHECK(f.report.degenerate_triangles == plain.report.degenerate_triangles + 20000);
	CHECK(f.report.frame.height == plain.report.frame.height);
	for (int j = 0; j < SKELFIT_JOINT_COUNT; ++j) {
		CAPTURE(j);
		CHECK(memcmp(f.joints[j].position, plain.joints[j].position, sizeof(plain.joints[j].position)) == 0);
	}
	// Only lone triangles: refused as empty, with a message saying why.
	adv::Soup fan = adv::fan(1000);
	skelfit_test::Fit e = skelfit_test::fit(fan.positions, fan.indices);
	CHECK(e.status == SKELFIT_ERROR_EMPTY_MESH);
	CHECK(std::string(e.report.message).find("no two triangles share an edge") != std::string::npos);
}
