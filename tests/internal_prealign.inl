// Pre-alignment helpers on the synthetic human (tests/synth.hpp): up detection, the transverse sweep, the legs,
// and the slicing index on a real-sized body.

#include "synth.hpp"

namespace skelfit_itest {

using namespace skelfit;

// A synthetic human prepared as the library would: the generator's mesh through prepare_mesh.
struct PreparedHuman {
	skelfit_synth::Human human;
	Arena arena;
	Mesh mesh;
	PrepareStats stats;
	int32_t status;
	explicit PreparedHuman(const skelfit_synth::Params& p) : human(skelfit_synth::generate(p)), arena(nullptr) {
		status = prepare_mesh(arena, human.indices.data(), human.indices.size(), human.positions.data(),
		                      human.positions.size() / 3, 12, mesh, stats);
	}
	Vec3 joint(const char* name) const {
		const skelfit_synth::Joint* j = human.find(name);
		return j ? Vec3(j->position[0], j->position[1], j->position[2]) : Vec3();
	}
};

inline skelfit_synth::Params human_params() {
	skelfit_synth::Params p;
	p.target_triangles = 20000;
	return p;
}

// Rotation by `deg` degrees about the unit axis (ax, ay, az), row-major into `out`.
inline void rotation_matrix(double ax, double ay, double az, double deg, double* out) {
	double a = deg * kPi / 180, c = cos(a), s = sin(a), t = 1 - c;
	double m[9] = {t * ax * ax + c,      t * ax * ay - s * az, t * ax * az + s * ay,
	               t * ax * ay + s * az, t * ay * ay + c,      t * ay * az - s * ax,
	               t * ax * az - s * ay, t * ay * az + s * ax, t * az * az + c};
	for (int i = 0; i < 9; ++i) out[i] = m[i];
}

// Frame with a given up axis and the body's extent along it, as prealign sets it before the sweep.
inline Frame frame_along(const Mesh& m, Vec3 up) {
	Frame f;
	f.up = up;
	extent_along(m, up, f.h_min, f.h_max);
	f.height = f.h_max - f.h_min;
	return f;
}

TEST_CASE("prealign: the default synthetic human is one closed body of the stated height") {
	PreparedHuman h(human_params());
	REQUIRE(h.status == SKELFIT_OK);
	CHECK(h.stats.body_component_count == 1);
	CHECK(h.stats.open_edges == 0);
	CHECK(h.stats.degenerate_triangles == 0);
	CHECK(h.stats.body_triangles > 20000 / 2);
	CHECK(h.stats.body_triangles < 20000 * 2);
	// Up is +Y: the extent along it is the height (1.75 m) within one polygonisation cell.
	double lo, hi;
	extent_along(h.mesh, Vec3(0, 1, 0), lo, hi);
	CHECK(hi - lo == doctest::Approx(1.75).epsilon(0.02));
	CHECK(fabs(lo) < 0.02);
	// The longest principal axis of the A-pose body's surface is up.
	Pca3 p = surface_pca(h.arena, h.mesh);
	CHECK(fabs(p.eigen.vectors[0].y) > 0.95);
}

TEST_CASE("prealign: detect_up finds +Y on the default synthetic human") {
	PreparedHuman h(human_params());
	REQUIRE(h.status == SKELFIT_OK);
	Vec3 up;
	uint32_t warnings = 0;
	REQUIRE(detect_up(h.arena, h.mesh, up, warnings));
	CHECK(dot(up, Vec3(0, 1, 0)) > 0.99);
	CHECK(length(up) == doctest::Approx(1).epsilon(1e-12));
	CHECK((warnings & SKELFIT_WARNING_UP_GUESSED) == 0);
}

TEST_CASE("prealign: detect_up follows a rotation of the synthetic human (upside down and arbitrary)") {
	struct Case {
		double axis[3], deg;
	};
	Case cases[3] = {{{1, 0, 0}, 90}, {{0, 0, 1}, 180}, {{0.48, 0.6, 0.64}, 127}};
	for (const Case& c : cases) {
		skelfit_synth::Params p = human_params();
		rotation_matrix(c.axis[0], c.axis[1], c.axis[2], c.deg, p.rotation);
		p.translation[0] = 3;
		p.translation[2] = -2;
		PreparedHuman h(p);
		REQUIRE(h.status == SKELFIT_OK);
		Vec3 expected(p.rotation[1], p.rotation[4], p.rotation[7]); // R (0, 1, 0)
		Vec3 up;
		uint32_t warnings = 0;
		REQUIRE(detect_up(h.arena, h.mesh, up, warnings));
		CHECK(dot(up, expected) > 0.99);
	}
}

TEST_CASE("prealign: resting_plane_up finds the plane the soles stand on, from a start up to 2.5 degrees off") {
	struct Case {
		double axis[3], deg;
		int triangles;
		double legs;
	};
	// Tilts about a horizontal axis (sideways, forwards, oblique), on a fine and on a coarse mesh, and wide
	// stances: a search on a grid refined around its best point stopped 0.09 degrees short or refused there (the
	// face's ridge runs across the grid), and a band of 1.2% of H above the lowest point left the far foot out
	// when tilted sideways.
	const Case cases[] = {{{1, 0, 0}, 2.0, 20000, 4},          {{0, 0, 1}, -2.5, 20000, 4},
	                      {{0.6, 0, 0.8}, 1.2, 3000, 4},         {{0.8, 0, -0.6}, 1.2, 20000, 19},
	                      {{0.7071, 0, 0.7071}, 2.5, 20000, 15}, {{0.7071, 0, 0.7071}, 2.0, 20000, 19},
	                      {{0, 0, 1}, 2.5, 20000, 10},           {{0, 0, 1}, -2.9, 20000, 20}};
	for (const Case& c : cases) {
		CAPTURE(c.deg);
		CAPTURE(c.triangles);
		CAPTURE(c.legs);
		skelfit_synth::Params p = human_params();
		p.target_triangles = c.triangles;
		p.leg_spread_deg = c.legs;
		rotation_matrix(c.axis[0], c.axis[1], c.axis[2], c.deg, p.rotation);
		PreparedHuman h(p);
		REQUIRE(h.status == SKELFIT_OK);
		Vec3 truth(p.rotation[1], p.rotation[4], p.rotation[7]); // R (0, 1, 0): the generator's soles lie on y = 0
		Vec3 up(0, 1, 0);
		REQUIRE(resting_plane_up(h.arena, h.mesh, surface_pca(h.arena, h.mesh).mean, up));
		CHECK(length(up) == doctest::Approx(1).epsilon(1e-12));
		// Within 0.05 degrees of the tilted vertical (the start was 1.2..2.5 degrees off).
		CHECK(acos(std::min(1.0, dot(up, truth))) * 180 / kPi < 0.05);
	}
}

TEST_CASE("prealign: resting_plane_up reaches a resting face 6 degrees from its start, none 15 degrees off") {
	// The body stands on its soles, tilted from the start's vertical. 6 degrees: past one search's 3-degree bound,
	// the search starts again from the box's edge and finds the face (a backpack tilts the principal axes by 5).
	// 15 degrees: beyond the 9 degrees the searches may go, so there is no resting face; up stays as it was.
	for (double tilt : {6.0, 15.0}) {
		CAPTURE(tilt);
		skelfit_synth::Params p = human_params();
		p.leg_spread_deg = 10;
		rotation_matrix(0, 0, 1, tilt, p.rotation);
		PreparedHuman h(p);
		REQUIRE(h.status == SKELFIT_OK);
		Vec3 up(0, 1, 0);
		bool found = resting_plane_up(h.arena, h.mesh, surface_pca(h.arena, h.mesh).mean, up);
		if (tilt < 9) {
			REQUIRE(found);
			// The body's vertical: the rotation's image of +Y (its second column).
			Vec3 vertical(p.rotation[1], p.rotation[4], p.rotation[7]);
			CHECK(acos(std::min(1.0, dot(up, vertical))) * 180 / kPi < 0.05);
		} else {
			CHECK_FALSE(found);
			CHECK(up.y == 1.0);
		}
	}
}

TEST_CASE("prealign: the transverse sweep shows two legs low, one head high, and track_legs finds the crotch") {
	PreparedHuman h(human_params());
	REQUIRE(h.status == SKELFIT_OK);
	Frame f = frame_along(h.mesh, Vec3(0, 1, 0));
	AxisIndex index(h.arena);
	REQUIRE(index.build(h.mesh, f.up));
	Sweep sw(h.arena);
	REQUIRE(run_sweep(h.arena, h.mesh, index, f, sw));
	REQUIRE(sw.levels.size() == size_t(kSweepLevels));
	// Level heights are the centres of kSweepLevels equal bands.
	CHECK(sw.levels[0].h == doctest::Approx(0.5 / kSweepLevels * f.height).epsilon(1e-12));
	CHECK(sw.level_at(0.5 * f.height, f.height) == kSweepLevels / 2);
	CHECK(sw.level_at(-1, f.height) == 0);
	CHECK(sw.level_at(2 * f.height, f.height) == kSweepLevels - 1);
	// Shins at 20% of H: two blobs of similar girth; the head at 95%: one blob.
	const Level& shins = sw.levels[size_t(sw.level_at(0.2 * f.height, f.height))];
	CHECK(shins.count == 2);
	CHECK(shins.blobs[1].perimeter > 0.8 * shins.blobs[0].perimeter);
	CHECK(sw.levels[size_t(sw.level_at(0.95 * f.height, f.height))].count == 1);
	// Blobs of a level are sorted by perimeter, largest first.
	bool sorted = true;
	for (size_t i = 0; i < sw.levels.size(); ++i)
		for (uint32_t k = 1; k < sw.levels[i].count; ++k)
			sorted = sorted && sw.levels[i].blobs[k - 1].perimeter >= sw.levels[i].blobs[k].perimeter;
	CHECK(sorted);

	LegTracks lt;
	REQUIRE(track_legs(sw, f, lt));
	double crotch = sw.levels[size_t(lt.crotch)].h / f.height;
	CHECK(crotch > 0.40);
	CHECK(crotch < 0.55);
	// The crotch lies below the ground-truth hip joints, the first tracked level within the feet (< 6% of H).
	CHECK(sw.levels[size_t(lt.crotch)].h < dot(h.joint("l_hip"), f.up) - f.h_min);
	CHECK(lt.first <= sw.level_at(0.06 * f.height, f.height));
	// The two tracks are the two legs: on opposite sides of the sagittal plane x = 0 at the knees.
	int knee = sw.level_at(dot(h.joint("l_knee"), f.up) - f.h_min, f.height);
	Vec3 c0 = leg_centroid(sw, lt, 0, knee), c1 = leg_centroid(sw, lt, 1, knee);
	CHECK(c0.x * c1.x < 0);
	Vec3 lk = h.joint("l_knee");
	Vec3 left = c0.x > 0 ? c0 : c1;
	CHECK(length(reject(left - lk, f.up)) < 0.05); // the knee's blob centroid within 5 cm of the true knee axis
}

TEST_CASE("prealign: track_legs follows a rotated human along its detected up axis") {
	skelfit_synth::Params p = human_params();
	rotation_matrix(0.48, 0.6, 0.64, 127, p.rotation);
	PreparedHuman h(p);
	REQUIRE(h.status == SKELFIT_OK);
	Vec3 up;
	uint32_t warnings = 0;
	REQUIRE(detect_up(h.arena, h.mesh, up, warnings));
	Frame f = frame_along(h.mesh, up);
	CHECK(f.height == doctest::Approx(1.75).epsilon(0.02));
	AxisIndex index(h.arena);
	REQUIRE(index.build(h.mesh, f.up));
	Sweep sw(h.arena);
	REQUIRE(run_sweep(h.arena, h.mesh, index, f, sw));
	LegTracks lt;
	REQUIRE(track_legs(sw, f, lt));
	double crotch = sw.levels[size_t(lt.crotch)].h / f.height;
	CHECK(crotch > 0.40);
	CHECK(crotch < 0.55);
}

TEST_CASE("prealign: count_blobs on the synthetic human: legs, torso with arms, head") {
	PreparedHuman h(human_params());
	REQUIRE(h.status == SKELFIT_OK);
	Frame f = frame_along(h.mesh, Vec3(0, 1, 0));
	double p0 = 0, p1 = 0;
	CHECK(count_blobs(h.arena, h.mesh, f.up, f.h_min + 0.25 * f.height, &p0, &p1) == 2);
	CHECK(p1 == doctest::Approx(p0).epsilon(0.1)); // mirror-symmetric legs
	CHECK(count_blobs(h.arena, h.mesh, f.up, f.h_min + 0.97 * f.height, &p0, &p1) == 1);
	CHECK(p1 == 0);
	// A head's girth: perimeter between 0.3 and 0.7 m.
	CHECK(p0 > 0.3);
	CHECK(p0 < 0.7);
	CHECK(count_blobs(h.arena, h.mesh, f.up, f.h_max + 1, &p0, &p1) == 0);
}

TEST_CASE("index: sections through the slicing index equal full-pass sections on the synthetic human") {
	PreparedHuman h(human_params());
	REQUIRE(h.status == SKELFIT_OK);
	Frame f = frame_along(h.mesh, Vec3(0, 1, 0));
	std::vector<double> hs;
	for (int i = 0; i < 50; ++i) hs.push_back(f.h_min + f.height * (0.005 + 0.99 * i / 49));
	check_index_matches(h.arena, h.mesh, f.up, hs);
	// And along the (tilted) frontal axis, through arms and legs.
	Frame g = frame_along(h.mesh, normalize(Vec3(0.2, 0.1, 1)));
	std::vector<double> gs;
	for (int i = 0; i < 50; ++i) gs.push_back(g.h_min + g.height * (0.01 + 0.98 * i / 49));
	check_index_matches(h.arena, h.mesh, g.up, gs);
}

TEST_CASE("prealign: detect_front_from_feet finds +Z, the way the synthetic human faces") {
	PreparedHuman h(human_params());
	REQUIRE(h.status == SKELFIT_OK);
	Frame f = frame_along(h.mesh, Vec3(0, 1, 0));
	AxisIndex index(h.arena);
	REQUIRE(index.build(h.mesh, f.up));
	Sweep sw(h.arena);
	REQUIRE(run_sweep(h.arena, h.mesh, index, f, sw));
	LegTracks lt;
	REQUIRE(track_legs(sw, f, lt));
	Vec3 front;
	REQUIRE(detect_front_from_feet(sw, lt, f, front));
	CHECK(dot(front, Vec3(0, 0, 1)) > 0.95);
	CHECK(fabs(dot(front, f.up)) < 1e-12);
	// nearest_blob: the blob under a leg's own centroid is found, nothing within a zero radius.
	const Level& L = sw.levels[size_t(lt.first + 5)];
	int b0 = lt.blob[0][lt.first + 5];
	CHECK(nearest_blob(L, L.blobs[b0].centroid, f.up, 0.1) == b0);
	CHECK(nearest_blob(L, L.blobs[b0].centroid + f.up * 5.0, f.up, 0.1) == b0); // heights do not count
	CHECK(nearest_blob(L, Vec3(10, 0, 10), f.up, 0.1) == -1);
}

TEST_CASE("prealign: spine_fraction runs from 0 at the sacrum to 1 at the skull base; along walks arc length") {
	CHECK(spine_fraction(SKELFIT_JOINT_SACROILIAC) == 0);
	CHECK(spine_fraction(SKELFIT_JOINT_SKULLBASE) == doctest::Approx(1).epsilon(1e-15));
	bool increasing = true;
	for (int id = SKELFIT_JOINT_SACROILIAC + 1; id <= SKELFIT_JOINT_SKULLBASE; ++id)
		increasing = increasing && spine_fraction(id) > spine_fraction(id - 1);
	CHECK(increasing);
	double total = 0;
	for (double cm : kSegmentCm) total += cm;
	CHECK(spine_fraction(SKELFIT_JOINT_VL5) == doctest::Approx(kSegmentCm[0] / total).epsilon(1e-15));
	// The vertebral column of an adult, sacrum centre to skull base: 55-65 cm.
	CHECK(total > 55);
	CHECK(total < 65);
	Vec3 poly[4] = {Vec3(0, 0, 0), Vec3(3, 0, 0), Vec3(3, 4, 0), Vec3(3, 4, 0)};
	CHECK(distance(along(poly, 4, 0), poly[0]) == 0);
	CHECK(distance(along(poly, 4, 1.5), Vec3(1.5, 0, 0)) < 1e-15);
	CHECK(distance(along(poly, 4, 5), Vec3(3, 2, 0)) < 1e-15);
	CHECK(distance(along(poly, 4, 100), poly[3]) == 0);
	CHECK(distance(along(poly, 0, 1), Vec3()) == 0);
}

TEST_CASE("limbs: upper_arm_line takes the half-width from the nearest clean slice when its window holds none") {
	// A coarse mesh's slices, 3..4 cm apart, along an upper arm from the shoulder seed (origin) to the elbow seed
	// (0.3 m along z): none in the half-width's window (20..50% of the way). The one at 14% lies in the armpit's
	// skin folds (wide); the one at 57% is the arm's. The half-width is the clean one's, and the line runs along
	// the arm.
	Limb limb;
	const double t[] = {0.14, 0.57, 0.70, 0.86}, width[] = {0.20, 0.09, 0.085, 0.08};
	limb.count = 4;
	for (int i = 0; i < 4; ++i) {
		limb.s[i].centroid = Vec3(0.002 * i, 0, 0.3 * t[i]);
		limb.s[i].perimeter = 3 * width[i];
		limb.s[i].diameter[0] = width[i];
		limb.s[i].diameter[1] = 0.9 * width[i];
	}
	Arena arena(nullptr);
	Line3 line;
	double half_width = 0;
	REQUIRE(upper_arm_line(arena, limb, Vec3(0, 0, 0), Vec3(0, 0, 0.3), line, half_width));
	CHECK(half_width == doctest::Approx(0.045));
	CHECK(line.direction.z > 0.99);
}

TEST_CASE("limbs: a raised arm's armpit is held near the torso's side, a hanging arm's is left where it was found") {
	skelfit_synth::Params p = human_params();
	p.arm_abduction_deg = 90;
	PreparedHuman h(p);
	REQUIRE(h.status == SKELFIT_OK);
	Frame f = frame_along(h.mesh, Vec3(0, 1, 0));
	f.front = Vec3(0, 0, 1);
	f.left = Vec3(1, 0, 0); // the generator's +X is the body's left
	const double H = f.height;
	Vec3 sh = h.joint("l_shoulder"), elbow_up = h.joint("l_elbow");
	// The torso's side 8% of H below the shoulder: inside the shoulder's lateral position, outside the neck.
	double reach = 0;
	REQUIRE(torso_side(h.arena, h.mesh, f, 0, 1, sh.y - f.h_min - 0.08 * H, reach));
	CHECK(reach > 0.05 * H);
	CHECK(reach < sh.x);
	// Right side: the mirror image (the generator is symmetric).
	double reach_r = 0;
	REQUIRE(torso_side(h.arena, h.mesh, f, 0, -1, sh.y - f.h_min - 0.08 * H, reach_r));
	CHECK(fabs(reach_r - reach) < 0.002 * H);
	// An armpit found far out along the raised arm (a skin web) comes back to 1.5% of H beyond the side; its
	// height and depth stay.
	Vec3 web(reach + 0.06 * H, sh.y - 0.03 * H, 0.01);
	Vec3 a = web;
	bound_armpit(h.arena, h.mesh, f, 0, 1, sh, elbow_up, a);
	CHECK(fabs(a.x - (reach + 0.015 * H)) < 1e-9);
	CHECK(a.y == web.y);
	CHECK(a.z == web.z);
	// One within the bound stays put.
	Vec3 near(reach + 0.01 * H, sh.y - 0.03 * H, 0.01);
	a = near;
	bound_armpit(h.arena, h.mesh, f, 0, 1, sh, elbow_up, a);
	CHECK(distance(a, near) == 0);
	// The same far armpit under an arm hanging at 40 degrees is left alone; at 55 degrees the bound is half-way
	// open (1.5% + 2.5% of H).
	for (double deg : {40.0, 55.0}) {
		CAPTURE(deg);
		double r = deg * kPi / 180;
		Vec3 elbow = sh + Vec3(sin(r), -cos(r), 0) * 0.3;
		a = web;
		bound_armpit(h.arena, h.mesh, f, 0, 1, sh, elbow, a);
		if (deg < 45) CHECK(distance(a, web) == 0);
		else CHECK(fabs(a.x - (reach + 0.04 * H)) < 1e-9);
	}
}

} // namespace skelfit_itest
