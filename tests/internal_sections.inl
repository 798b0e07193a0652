// Sections: mesh-plane and mesh-sphere loops, loop measures, blobs, and the slicing index.

namespace skelfit_itest {

using namespace skelfit;

// A prepared mesh built from a soup, with its arena.
struct Prepared {
	Arena arena;
	Mesh mesh;
	PrepareStats stats;
	int32_t status;
	explicit Prepared(const Soup& s) : arena(nullptr) {
		status = prepare(arena, s, mesh, stats);
	}
};

// Max | |p - c| - R | over the points of a section.
inline double max_sphere_error(const Section& s, Vec3 c, double R) {
	double worst = 0;
	for (size_t i = 0; i < s.points.size(); ++i) worst = std::max(worst, fabs(distance(s.points[i], c) - R));
	return worst;
}

TEST_CASE("sections: a plane through a 64x32 UV sphere gives one closed circle of radius sqrt(r^2 - d^2)") {
	const double r = 2.0;
	Prepared p(uv_sphere(r, 64, 32, Vec3(0.5, -1, 3)));
	REQUIRE(p.status == SKELFIT_OK);
	for (double d : {0.0123, 0.3, -0.77, 1.21, -1.5}) {
		Section s(p.arena);
		REQUIRE(plane_section(p.arena, p.mesh, Vec3(0, 0, 1), 3 + d, s));
		REQUIRE(s.loops.size() == 1);
		const Loop& l = s.loops[0];
		double rr = sqrt(r * r - d * d);
		CHECK(l.closed);
		CHECK(s.blob_count == 1);
		// Tessellation error of a 64x32 UV sphere: the section polygon is inscribed, within 1% of the circle.
		CHECK(l.perimeter == doctest::Approx(2 * kPi * rr).epsilon(0.01));
		CHECK(l.perimeter < 2 * kPi * rr);
		CHECK(l.diameter[0] == doctest::Approx(2 * rr).epsilon(0.01));
		CHECK(l.diameter[1] == doctest::Approx(2 * rr).epsilon(0.01));
		CHECK(l.area == doctest::Approx(kPi * rr * rr).epsilon(0.02));
		CHECK(length(reject(l.centroid - Vec3(0.5, -1, 3), Vec3(0, 0, 1))) < 1e-3 * r);
		CHECK(l.centroid.z == doctest::Approx(3 + d).epsilon(1e-12));
		CHECK(fabs(l.axis[2].z) == doctest::Approx(1).epsilon(1e-9));
		// Every point lies on the plane and inside the ball (on chords of the sphere).
		double off = 0, outside = 0;
		for (size_t i = 0; i < s.points.size(); ++i) {
			off = std::max(off, fabs(s.points[i].z - (3 + d)));
			outside = std::max(outside, distance(s.points[i], Vec3(0.5, -1, 3)) - r);
		}
		CHECK(off < 1e-12);
		CHECK(outside < 1e-6);
	}
}

TEST_CASE("sections: a plane exactly through a ring of sphere vertices still gives one closed loop") {
	const double r = 1.0;
	const int slices = 64, stacks = 32;
	Prepared p(uv_sphere(r, slices, stacks));
	REQUIRE(p.status == SKELFIT_OK);
	for (int ring : {4, 11, 16, 20, 29}) {
		double z = uv_ring_z(r, stacks, ring);
		Section s(p.arena);
		REQUIRE(plane_section(p.arena, p.mesh, Vec3(0, 0, 1), z, s));
		REQUIRE(s.loops.size() == 1);
		CHECK(s.loops[0].closed);
		// The loop is the ring polygon itself: its perimeter is the inscribed 64-gon's (float vertices: 1e-6).
		double rr = r * sin(kPi * ring / stacks);
		CHECK(s.loops[0].perimeter == doctest::Approx(ngon_perimeter(rr, slices)).epsilon(1e-6));
		CHECK(s.loops[0].area == doctest::Approx(0.5 * slices * rr * rr * sin(2 * kPi / slices)).epsilon(1e-6));
		double off = 0;
		for (size_t i = 0; i < s.points.size(); ++i) off = std::max(off, fabs(s.points[i].z - z));
		CHECK(off < 1e-15); // lerp(a, b, 1) rounds to within an ulp of b
	}
}

TEST_CASE("sections: two disjoint spheres give two loops and two blobs") {
	Soup s = uv_sphere(1, 48, 24, Vec3(-1.1, 0, 0)); // 14 cm apart: one body of two parts
	s.append(uv_sphere(0.5, 48, 24, Vec3(0.5, 0.3, 0.2)));
	Prepared p(s);
	REQUIRE(p.status == SKELFIT_OK);
	Section sec(p.arena);
	REQUIRE(plane_section(p.arena, p.mesh, Vec3(0, 0, 1), 0.1, sec));
	REQUIRE(sec.loops.size() == 2);
	CHECK(sec.blob_count == 2);
	CHECK(sec.loops[0].blob != sec.loops[1].blob);
	double total = sec.loops[0].perimeter + sec.loops[1].perimeter;
	CHECK(total == doctest::Approx(2 * kPi * (sqrt(1 - 0.01) + sqrt(0.25 - 0.01))).epsilon(0.01));
	int big = sec.loops[0].perimeter > sec.loops[1].perimeter ? 0 : 1;
	CHECK(sec.loops[size_t(big)].centroid.x == doctest::Approx(-1.1).epsilon(1e-3));
	CHECK(sec.loops[size_t(1 - big)].centroid.y == doctest::Approx(0.3).epsilon(1e-3));
	Blob blobs[2];
	blobs_of(sec, blobs, 2);
	CHECK(blobs[0].loops == 1);
	CHECK(blobs[1].loops == 1);
	CHECK(blobs[0].perimeter + blobs[1].perimeter == doctest::Approx(total).epsilon(1e-15));
}

TEST_CASE("sections: a plane through a hole of the mesh gives one open chain") {
	const int slices = 64, stacks = 32;
	Soup sphere = uv_sphere(1, slices, stacks);
	// Remove one quad of band 12 (between rings 12 and 13) and cut between those rings.
	Prepared p(without_triangles(sphere, uv_band_triangle(stacks, 12, 5), 2));
	REQUIRE(p.status == SKELFIT_OK);
	REQUIRE(p.stats.open_edges == 4);
	double z = 0.5 * (uv_ring_z(1, stacks, 12) + uv_ring_z(1, stacks, 13));
	Section s(p.arena);
	REQUIRE(plane_section(p.arena, p.mesh, Vec3(0, 0, 1), z, s));
	REQUIRE(s.loops.size() == 1);
	const Loop& l = s.loops[0];
	CHECK_FALSE(l.closed);
	// The chain misses one of 64 sides: its length is 63/64 of the (inscribed) loop, within 1%.
	double rr = sqrt(1 - z * z);
	CHECK(l.perimeter == doctest::Approx(2 * kPi * rr * 63 / 64).epsilon(0.01));
	// Its two ends lie on the two meridian edges bounding the hole, one 64th of the circle apart.
	Vec3 a = s.points[l.first], b = s.points[l.first + l.count - 1];
	CHECK(distance(a, b) == doctest::Approx(2 * rr * sin(kPi / slices)).epsilon(0.01));
	// Elsewhere the sphere is closed.
	Section t(p.arena);
	REQUIRE(plane_section(p.arena, p.mesh, Vec3(0, 0, 1), -0.4, t));
	REQUIRE(t.loops.size() == 1);
	CHECK(t.loops[0].closed);
}

TEST_CASE("sections: a cylinder cut perpendicular to its axis gives its inscribed polygon, tilted cuts an ellipse") {
	const double r = 0.5;
	const int slices = 48;
	Prepared p(cylinder(r, 0, 4, slices, 8, Vec3(1, 2, -1)));
	REQUIRE(p.status == SKELFIT_OK);
	for (double z : {0.01, 1.3, 2.0, 3.77}) { // 2.0 is a ring of vertices
		Section s(p.arena);
		REQUIRE(plane_section(p.arena, p.mesh, Vec3(0, 0, 1), -1 + z, s));
		REQUIRE(s.loops.size() == 1);
		const Loop& l = s.loops[0];
		CHECK(l.closed);
		// Crossings on the vertical edges are on the circle, those on diagonals on the chords between them.
		CHECK(l.perimeter == doctest::Approx(ngon_perimeter(r, slices)).epsilon(1e-6));
		CHECK(length(reject(l.centroid - Vec3(1, 2, -1), Vec3(0, 0, 1))) < 1e-6);
		double lo = DBL_MAX, hi = 0;
		for (size_t i = l.first; i < l.first + l.count; ++i) {
			double rho = length(reject(s.points[i] - Vec3(1, 2, -1), Vec3(0, 0, 1)));
			lo = std::min(lo, rho);
			hi = std::max(hi, rho);
		}
		CHECK(hi == doctest::Approx(r).epsilon(1e-6));
		CHECK(lo >= r * cos(kPi / slices) - 1e-6);
	}
	// Tilted by 30 degrees about x: an ellipse with semi-axes r / cos 30 and r.
	double a = 30 * kPi / 180;
	Vec3 n(0, sin(a), cos(a));
	Section e(p.arena);
	REQUIRE(plane_section(p.arena, p.mesh, n, dot(n, Vec3(1, 2, -1 + 2)), e));
	REQUIRE(e.loops.size() == 1);
	CHECK(e.loops[0].closed);
	CHECK(e.loops[0].diameter[0] == doctest::Approx(2 * r / cos(a)).epsilon(0.005));
	CHECK(e.loops[0].diameter[1] == doctest::Approx(2 * r).epsilon(0.005));
	CHECK(fabs(dot(e.loops[0].axis[2], n)) == doctest::Approx(1).epsilon(1e-9));
	CHECK(fabs(e.loops[0].axis[0].x) < 1e-6);
	CHECK(e.loops[0].area == doctest::Approx(kPi * r * r / cos(a)).epsilon(0.005));
}

TEST_CASE("sections: a sphere around a long cylinder's axis cuts two circles of the cylinder's radius") {
	const double r = 0.5, R = 1.2;
	const int slices = 48;
	Prepared p(cylinder(r, -3, 3, slices, 24));
	REQUIRE(p.status == SKELFIT_OK);
	for (double cz : {0.0, 0.1, -0.333}) {
		Vec3 c(0, 0, cz);
		SphereCut cut{c, R};
		Section s(p.arena);
		REQUIRE(section_mesh(p.arena, p.mesh, nullptr, 0, cut, s));
		REQUIRE(s.loops.size() == 2);
		// Exact intersection points: every point is on the sphere.
		CHECK(max_sphere_error(s, c, R) < 1e-9);
		double h = sqrt(R * R - r * r);
		double seen_above = 0, seen_below = 0;
		for (size_t k = 0; k < 2; ++k) {
			const Loop& l = s.loops[k];
			CHECK(l.closed);
			CHECK(l.perimeter == doctest::Approx(2 * kPi * r).epsilon(0.01));
			// Points on chords are nearer the axis (>= r cos(pi / 48)), so a little further along it.
			double axial = l.centroid.z - cz;
			CHECK(fabs(axial) == doctest::Approx(h).epsilon(1e-3));
			(axial > 0 ? seen_above : seen_below) += 1;
			double lo = DBL_MAX, hi = 0;
			for (size_t i = l.first; i < l.first + l.count; ++i) {
				double rho = length(reject(s.points[i], Vec3(0, 0, 1)));
				lo = std::min(lo, rho);
				hi = std::max(hi, rho);
			}
			CHECK(hi == doctest::Approx(r).epsilon(1e-6));
			CHECK(lo >= r * cos(kPi / slices) - 1e-6);
		}
		CHECK(seen_above == 1);
		CHECK(seen_below == 1);
	}
	// A sphere smaller than the cylinder's radius, centred on the axis, meets nothing.
	Section none(p.arena);
	REQUIRE(section_mesh(p.arena, p.mesh, nullptr, 0, SphereCut{Vec3(), 0.3}, none));
	CHECK(none.loops.size() == 0);
}

TEST_CASE("sections: the Plumber march follows a tube to its end, on a coarse tube through its plane fallback") {
	// A tube of radius 3 cm and 60 cm, as limbs are. With 3 rings (20 cm apart) no mesh vertex lies inside a
	// sphere of 1.3..2.9 x the radius centred between them, so sphere cuts find nothing there; the plane across
	// the tube one radius ahead does.
	for (int rings : {3, 60}) {
		CAPTURE(rings);
		Prepared p(cylinder(0.03, 0, 0.6, 12, rings));
		REQUIRE(p.status == SKELFIT_OK);
		Frame f;
		f.up = Vec3(0, 1, 0), f.front = Vec3(0, 0, 1), f.left = Vec3(1, 0, 0);
		f.h_min = -0.03, f.h_max = 1.72, f.height = 1.75;
		GridIndex grid(p.arena);
		REQUIRE(grid.build(p.mesh));
		LimbSlice out[40];
		int count = 0, planes = 0;
		bool end = false;
		REQUIRE(march(p.arena, p.mesh, grid, f, Vec3(0, 0, 0.3), Vec3(0, 0, 1), 0.03, nullptr, 40, out, count, end,
		              planes));
		REQUIRE(count >= 2);
		CHECK(end);
		// Every slice is the tube's: centred on its axis, of its girth (an inscribed 12-gon).
		for (int i = 0; i < count; ++i) {
			CHECK(length(reject(out[i].centroid, Vec3(0, 0, 1))) < 0.003);
			CHECK(out[i].perimeter == doctest::Approx(ngon_perimeter(0.03, 12)).epsilon(0.08));
		}
		// The march gets within two radii of the tube's end, either way.
		CHECK(out[count - 1].centroid.z > 0.6 - 0.06);
		if (rings == 3) CHECK(planes > 0);
		else CHECK(planes == 0);
	}
}

TEST_CASE("sections: gaps in a march are filled by planes at the march's spacing, within one tube only") {
	// A coarse tube (3 rings, 20 cm apart), radius 3 cm: two slices 30 cm apart leave a gap of ~8 sphere steps
	// (step = 1.3 x the radius), filled with plane sections on the axis, of the tube's girth, in order.
	Prepared p(cylinder(0.03, 0, 0.6, 12, 3));
	REQUIRE(p.status == SKELFIT_OK);
	Frame f;
	f.up = Vec3(0, 1, 0), f.front = Vec3(0, 0, 1), f.left = Vec3(1, 0, 0);
	f.h_min = -0.03, f.h_max = 1.72, f.height = 1.75;
	GridIndex grid(p.arena);
	REQUIRE(grid.build(p.mesh));
	const double per = ngon_perimeter(0.03, 12), step = 1.3 * per / (2 * kPi);
	Limb limb;
	limb.count = 2;
	limb.s[0].centroid = Vec3(0, 0, 0.1);
	limb.s[1].centroid = Vec3(0, 0, 0.4);
	limb.s[0].perimeter = limb.s[1].perimeter = per;
	REQUIRE(fill_slice_gaps(p.arena, p.mesh, grid, f, limb));
	CHECK(limb.count == 2 + int(ceil(0.3 / step)) - 1);
	for (int i = 1; i < limb.count; ++i) {
		CHECK(length(reject(limb.s[i].centroid, Vec3(0, 0, 1))) < 0.003);
		CHECK(limb.s[i].perimeter == doctest::Approx(per).epsilon(0.05));
		double gap = limb.s[i].centroid.z - limb.s[i - 1].centroid.z;
		CHECK(gap > 0.5 * step);
		CHECK(gap <= step + 1e-9);
	}
	// The same gap between slices of different girths (a palm and a finger) is left alone.
	Limb hand;
	hand.count = 2;
	hand.s[0] = limb.s[0];
	hand.s[1] = limb.s[limb.count - 1];
	hand.s[1].perimeter = per / 1.6;
	REQUIRE(fill_slice_gaps(p.arena, p.mesh, grid, f, hand));
	CHECK(hand.count == 2);
}

TEST_CASE("sections: a limb whose middle seed sits in a hole still gets its slices, from a plane beside the hole") {
	// A tube along z (radius 3 cm, 60 cm) with the triangles of one side removed around z = 0.30: every plane
	// across it near the middle seed gives an open chain there; 2..8% of H along the limb it is closed again.
	Soup tube = cylinder(0.03, 0, 0.6, 24, 60);
	Soup holed = tube;
	holed.idx.clear();
	for (size_t t = 0; t < tube.idx.size() / 3; ++t) {
		double z = 0, x = 0;
		for (int k = 0; k < 3; ++k) {
			z += tube.pos[3 * tube.idx[3 * t + size_t(k)] + 2] / 3;
			x += tube.pos[3 * tube.idx[3 * t + size_t(k)]] / 3;
		}
		if (fabs(z - 0.30) < 0.025 && x > 0) continue;
		for (int k = 0; k < 3; ++k) holed.idx.push_back(tube.idx[3 * t + size_t(k)]);
	}
	Prepared p(holed);
	REQUIRE(p.status == SKELFIT_OK);
	REQUIRE(p.stats.open_edges > 0);
	Frame f;
	f.up = Vec3(0, 1, 0), f.front = Vec3(0, 0, 1), f.left = Vec3(1, 0, 0);
	f.h_min = -0.03, f.h_max = 1.72, f.height = 1.75;
	GridIndex grid(p.arena);
	REQUIRE(grid.build(p.mesh));
	Limb limb;
	REQUIRE(extract_limb(p.arena, p.mesh, grid, f, Vec3(0, 0, 0.05), Vec3(0, 0, 0.30), Vec3(0, 0, 0.55), limb));
	CHECK(limb.count >= 6);
	// Away from the hole the slices are the tube's (through the hole itself a cut is an open arc, off the axis).
	int on_axis = 0, away = 0;
	for (int i = 0; i < limb.count; ++i) {
		if (fabs(limb.s[i].centroid.z - 0.30) < 0.05) continue;
		++away;
		on_axis += length(reject(limb.s[i].centroid, Vec3(0, 0, 1))) < 0.005 ? 1 : 0;
	}
	CHECK(away >= 4);
	CHECK(on_axis == away);
}

TEST_CASE("sections: a sphere centred on the pole of a sphere mesh cuts a circle at the expected height") {
	const int slices = 64, stacks = 32;
	Prepared p(uv_sphere(1, slices, stacks));
	REQUIRE(p.status == SKELFIT_OK);
	Vec3 pole(0, 0, 1);
	for (double rho : {0.35, 0.8, 1.3}) {
		Section s(p.arena);
		REQUIRE(section_mesh(p.arena, p.mesh, nullptr, 0, SphereCut{pole, rho}, s));
		REQUIRE(s.loops.size() == 1);
		CHECK(s.loops[0].closed);
		CHECK(max_sphere_error(s, pole, rho) < 1e-9);
		// On the unit sphere, |p - pole| = rho means z = 1 - rho^2 / 2; the circle's radius rho sqrt(1 - rho^2/4).
		double z = 1 - rho * rho / 2, rc = rho * sqrt(1 - rho * rho / 4);
		CHECK(s.loops[0].centroid.z == doctest::Approx(z).epsilon(0.005));
		CHECK(s.loops[0].perimeter == doctest::Approx(2 * kPi * rc).epsilon(0.01));
		CHECK(fabs(s.loops[0].axis[2].z) == doctest::Approx(1).epsilon(1e-6));
	}
}

TEST_CASE("sections: overlapping pieces cut through their overlap form one blob of two loops") {
	Soup s = uv_sphere(1, 48, 24, Vec3(-0.4, 0, 0));
	s.append(uv_sphere(1, 48, 24, Vec3(0.4, 0, 0)));
	Prepared p(s);
	REQUIRE(p.status == SKELFIT_OK);
	REQUIRE(p.stats.body_component_count == 2);
	for (double z : {-0.6, 0.0, 0.2, 0.45}) {
		Section sec(p.arena);
		REQUIRE(plane_section(p.arena, p.mesh, Vec3(0, 0, 1), z, sec));
		REQUIRE(sec.loops.size() == 2);
		CHECK(sec.blob_count == 1);
		CHECK(sec.loops[0].blob == 0);
		CHECK(sec.loops[1].blob == 0);
		Blob b[1];
		blobs_of(sec, b, 1);
		double rr = sqrt(1 - z * z);
		CHECK(b[0].loops == 2);
		CHECK(b[0].perimeter == doctest::Approx(2 * 2 * kPi * rr).epsilon(0.01));
		CHECK(b[0].area == doctest::Approx(kPi * rr * rr).epsilon(0.02));
		CHECK(fabs(b[0].centroid.x) < 1e-3);
		CHECK(b[0].lo.x == doctest::Approx(-0.4 - rr).epsilon(0.01));
		CHECK(b[0].hi.x == doctest::Approx(0.4 + rr).epsilon(0.01));
	}
}

TEST_CASE("sections: nested loops form one blob; blob ids are dense in order of the first loop") {
	Soup s = uv_sphere(1, 48, 24);
	s.append(uv_sphere(0.6, 48, 24, Vec3(0.1, 0, 0))); // 36% of the outer area: a body part, not dropped
	s.append(uv_sphere(0.5, 48, 24, Vec3(1.6, 0, 0))); // separate, 10 cm beside
	Prepared p(s);
	REQUIRE(p.status == SKELFIT_OK);
	REQUIRE(p.stats.body_component_count == 3);
	Section sec(p.arena);
	REQUIRE(plane_section(p.arena, p.mesh, Vec3(0, 0, 1), 0.15, sec));
	REQUIRE(sec.loops.size() == 3);
	CHECK(sec.blob_count == 2);
	CHECK(sec.loops[0].blob == 0);
	uint32_t max_id = 0;
	for (size_t i = 0; i < 3; ++i) max_id = std::max(max_id, sec.loops[i].blob);
	CHECK(max_id == 1);
	Blob b[2];
	blobs_of(sec, b, 2);
	CHECK(b[0].loops + b[1].loops == 3);
	int nested = b[0].loops == 2 ? 0 : 1;
	CHECK(b[nested].loops == 2);
	// The blob's area is the outer outline's, not the sum.
	double ro = sqrt(1 - 0.15 * 0.15);
	CHECK(b[nested].area == doctest::Approx(kPi * ro * ro).epsilon(0.02));
	CHECK(b[1 - nested].centroid.x == doctest::Approx(1.6).epsilon(1e-3));
	// A capacity of one keeps the first blob only.
	Blob one[1];
	blobs_of(sec, one, 1);
	CHECK(one[0].loops == b[0].loops);
}

TEST_CASE("sections: loops that cross but lie on the plane up to rounding still form one blob") {
	// Two crossing squares in the plane z = 0.1, the second one's points a rounding error (1 ulp) above it,
	// as crossing points lerp'ed along different edges come out. cluster_loops first rejects pairs whose 3D
	// bounding boxes do not overlap, and along the plane normal the boxes are only one ulp thick.
	Arena arena(nullptr);
	Section s(arena);
	double z0 = 0.1, z1 = nextafter(0.1, 1.0);
	Vec3 a[4] = {Vec3(0, 0, z0), Vec3(2, 0, z0), Vec3(2, 2, z0), Vec3(0, 2, z0)};
	Vec3 b[4] = {Vec3(1, 1, z1), Vec3(3, 1, z1), Vec3(3, 3, z1), Vec3(1, 3, z1)};
	for (int k = 0; k < 2; ++k) {
		Loop l;
		l.first = uint32_t(s.points.size());
		l.count = 4;
		l.closed = true;
		for (int i = 0; i < 4; ++i) s.points.push_back(k == 0 ? a[i] : b[i]);
		measure_loop(s.points.data + l.first, l);
		s.loops.push_back(l);
	}
	cluster_loops(arena, s, Vec3(0, 0, 1));
	CHECK(s.blob_count == 1);
}

TEST_CASE("sections: two crossing boxes (separate pieces) cut through their overlap form one blob at every height") {
	// Box A spans z in [0, 1], box B z in [-0.35, 0.95]: crossing points on A's vertical edges come out at exactly h,
	// B's at h +- 1 ulp (z0 + 1.3 ((h - z0) / 1.3) rounds), so the loops' bounding boxes are disjoint along z.
	Soup s = box_quads(Vec3(0, 0, 0), Vec3(2, 2, 1));
	s.append(box_quads(Vec3(1, 1, -0.35), Vec3(3, 3, 0.95)));
	Prepared p(s);
	REQUIRE(p.status == SKELFIT_OK);
	REQUIRE(p.stats.body_component_count == 2);
	int two_loops = 0, one_blob = 0;
	for (int k = 0; k < 100; ++k) {
		double h = 0.01 + 0.0093 * k;
		Section sec(p.arena);
		REQUIRE(plane_section(p.arena, p.mesh, Vec3(0, 0, 1), h, sec));
		if (sec.loops.size() != 2) continue;
		++two_loops;
		// The squares [0, 2]^2 and [1, 3]^2 cross at (2, 1) and (1, 2).
		if (sec.blob_count == 1) ++one_blob;
	}
	CHECK(two_loops == 100);
	CHECK(one_blob == 100);
}

TEST_CASE("sections: loops that cross only on a closing segment form one blob") {
	// Square A = [0, 2]^2 (its closing segment is the edge x = 0) and rectangle B = [-1, 1] x [0.5, 1.5] cross
	// twice, both times on A's closing segment (0, 2) -> (0, 0); neither first point lies inside the other loop.
	Arena arena(nullptr);
	Section s(arena);
	Vec3 a[4] = {Vec3(0, 0, 0), Vec3(2, 0, 0), Vec3(2, 2, 0), Vec3(0, 2, 0)};
	Vec3 b[4] = {Vec3(-1, 0.5, 0), Vec3(1, 0.5, 0), Vec3(1, 1.5, 0), Vec3(-1, 1.5, 0)};
	for (int k = 0; k < 2; ++k) {
		Loop l;
		l.first = uint32_t(s.points.size());
		l.count = 4;
		l.closed = true;
		for (int i = 0; i < 4; ++i) s.points.push_back(k == 0 ? a[i] : b[i]);
		measure_loop(s.points.data + l.first, l);
		s.loops.push_back(l);
	}
	cluster_loops(arena, s, Vec3(0, 0, 1));
	CHECK(s.blob_count == 1);
}

TEST_CASE("sections: measure_loop of an exact square and of an open chain") {
	Vec3 sq[4] = {Vec3(0, 0, 5), Vec3(2, 0, 5), Vec3(2, 2, 5), Vec3(0, 2, 5)};
	Loop l;
	l.count = 4;
	l.closed = true;
	measure_loop(sq, l);
	CHECK(l.perimeter == 8);
	CHECK(length(l.centroid - Vec3(1, 1, 5)) < 1e-15);
	CHECK(l.area == doctest::Approx(4).epsilon(1e-15));
	CHECK(fabs(l.axis[2].z) == doctest::Approx(1).epsilon(1e-15));
	// A square's wire has equal second moments in the plane: both diameters are the side or the diagonal.
	CHECK(l.diameter[0] >= 2 - 1e-12);
	CHECK(l.diameter[0] <= 2 * sqrt(2.0) + 1e-12);
	CHECK(length(l.lo - Vec3(0, 0, 5)) == 0);
	CHECK(length(l.hi - Vec3(2, 2, 5)) == 0);
	Loop open;
	open.count = 3;
	open.closed = false;
	Vec3 chain[3] = {Vec3(0, 0, 0), Vec3(3, 0, 0), Vec3(3, 4, 0)};
	measure_loop(chain, open);
	CHECK(open.perimeter == 7);
	CHECK(open.area == 0);
	// Length-weighted centroid: (3 * (1.5, 0) + 4 * (3, 2)) / 7.
	CHECK(length(open.centroid - Vec3(16.5 / 7, 8.0 / 7, 0)) < 1e-15);
	CHECK(open.diameter[0] > 0);
	Loop dot1;
	dot1.count = 1;
	Vec3 single(1, 2, 3);
	measure_loop(&single, dot1);
	CHECK(dot1.perimeter == 0);
	CHECK(length(dot1.centroid - single) == 0);
}

// Compares index.section with the full pass at `heights`: same loops (count, closedness, points) and perimeters.
inline void check_index_matches(Arena& arena, const Mesh& m, Vec3 axis, const std::vector<double>& heights) {
	AxisIndex index(arena);
	REQUIRE(index.build(m, axis));
	CHECK(index.buckets >= 1);
	CHECK(index.items.size() + index.large.size() >= m.triangle_count());
	int mismatched = 0, loops = 0;
	double worst = 0;
	for (double h : heights) {
		Section a(arena), b(arena);
		REQUIRE(index.section(arena, m, h, a));
		REQUIRE(plane_section(arena, m, axis, h, b));
		if (a.loops.size() != b.loops.size() || a.blob_count != b.blob_count || a.points.size() != b.points.size()) {
			++mismatched;
			continue;
		}
		for (size_t k = 0; k < a.loops.size(); ++k) {
			++loops;
			if (a.loops[k].closed != b.loops[k].closed || a.loops[k].count != b.loops[k].count) ++mismatched;
			worst = std::max(worst, fabs(a.loops[k].perimeter - b.loops[k].perimeter));
		}
	}
	CHECK(mismatched == 0);
	CHECK(loops >= int(heights.size()) / 2);
	CHECK(worst < 1e-12);
}

TEST_CASE("index: sections through the slicing index equal full-pass sections (sphere, cylinder, two spheres)") {
	Soup sphere = uv_sphere(1, 64, 32);
	Prepared ps(sphere);
	REQUIRE(ps.status == SKELFIT_OK);
	std::vector<double> hs;
	for (int i = 0; i < 50; ++i) hs.push_back(-0.99 + 1.98 * i / 49);
	// Include heights exactly at rings of vertices.
	hs[10] = uv_ring_z(1, 32, 8);
	hs[25] = uv_ring_z(1, 32, 16);
	check_index_matches(ps.arena, ps.mesh, Vec3(0, 0, 1), hs);
	// Along a tilted axis too.
	check_index_matches(ps.arena, ps.mesh, normalize(Vec3(0.3, -0.5, 0.8)), hs);

	Prepared pc(cylinder(0.4, -2, 3, 40, 10));
	REQUIRE(pc.status == SKELFIT_OK);
	std::vector<double> hc;
	for (int i = 0; i < 50; ++i) hc.push_back(-1.999 + 4.998 * i / 49);
	hc[20] = 0.5; // a ring of vertices
	check_index_matches(pc.arena, pc.mesh, Vec3(0, 0, 1), hc);

	Soup two = uv_sphere(1, 32, 16, Vec3(0, 0, -1.5));
	two.append(uv_sphere(0.7, 32, 16, Vec3(0.3, 0, 0.8)));
	Prepared pt(two);
	REQUIRE(pt.status == SKELFIT_OK);
	std::vector<double> ht;
	for (int i = 0; i < 50; ++i) ht.push_back(-2.45 + 3.9 * i / 49);
	check_index_matches(pt.arena, pt.mesh, Vec3(0, 0, 1), ht);
	// Heights outside the mesh give empty sections.
	AxisIndex index(pt.arena);
	REQUIRE(index.build(pt.mesh, Vec3(0, 0, 1)));
	Section below(pt.arena), above(pt.arena);
	REQUIRE(index.section(pt.arena, pt.mesh, -10, below));
	REQUIRE(index.section(pt.arena, pt.mesh, 10, above));
	CHECK(below.loops.size() == 0);
	CHECK(above.loops.size() == 0);
}

TEST_CASE("index: every triangle crossing a height is in that height's bucket") {
	Prepared p(uv_sphere(1, 40, 20, Vec3(0, 0, 2)));
	REQUIRE(p.status == SKELFIT_OK);
	AxisIndex index(p.arena);
	REQUIRE(index.build(p.mesh, Vec3(0, 0, 1)));
	// Buckets matched to the triangles: each in at most a few (in 10 on average with n / 8 buckets).
	CHECK(index.items.size() <= 4 * p.mesh.triangle_count());
	CHECK(index.large.size() == 0);
	CHECK(index.lo == doctest::Approx(1).epsilon(1e-7));
	CHECK(index.hi == doctest::Approx(3).epsilon(1e-7));
	CHECK(index.start[0] == 0);
	CHECK(index.start[index.buckets] == index.items.size());
	int missing = 0;
	Rng rng(31);
	for (int k = 0; k < 200; ++k) {
		double h = rng.uniform(0.9, 3.1);
		uint32_t b = index.bucket_of(h);
		CHECK(b < index.buckets);
		std::vector<uint8_t> in(p.mesh.triangle_count(), 0);
		for (uint32_t i = index.start[b]; i < index.start[b + 1]; ++i) in[index.items[i]] = 1;
		for (size_t t = 0; t < p.mesh.triangle_count(); ++t) {
			double lo = DBL_MAX, hi = -DBL_MAX;
			for (int c = 0; c < 3; ++c) {
				lo = std::min(lo, p.mesh.corner(t, c).z);
				hi = std::max(hi, p.mesh.corner(t, c).z);
			}
			if (lo < h && h <= hi && !in[t]) ++missing;
		}
	}
	CHECK(missing == 0);
}

// Bit-identical sections: same loops, same points in the same order.
inline bool same_section(const Section& a, const Section& b) {
	if (a.loops.size() != b.loops.size() || a.points.size() != b.points.size()) return false;
	for (size_t k = 0; k < a.loops.size(); ++k)
		if (a.loops[k].closed != b.loops[k].closed || a.loops[k].count != b.loops[k].count ||
		    a.loops[k].first != b.loops[k].first || a.loops[k].perimeter != b.loops[k].perimeter)
			return false;
	for (size_t i = 0; i < a.points.size(); ++i)
		if (a.points[i].x != b.points[i].x || a.points[i].y != b.points[i].y || a.points[i].z != b.points[i].z)
			return false;
	return true;
}

// A crossing segment between two mesh edges (keys) at two points, as a cut gives it.
inline CutSegment segment(uint64_t key0, Vec3 p0, uint64_t key1, Vec3 p1) {
	CutSegment s;
	s.key[0] = key0;
	s.key[1] = key1;
	s.p[0] = p0;
	s.p[1] = p1;
	s.t = 0;
	return s;
}

TEST_CASE("sections: segment ends pair up by mesh edge in segment order, also where more than two share an edge") {
	Arena arena(nullptr);
	// Two squares touching at one crossing X (an edge of four triangles): A's segments, then B's. The ends at X
	// pair as the segments come, A's two with each other and B's two: two closed loops, not one figure eight.
	const uint64_t X = 7;
	Buf<CutSegment> segs(arena);
	segs.push_back(segment(1, Vec3(0, 0, 0), 2, Vec3(1, 0, 0)));
	segs.push_back(segment(2, Vec3(1, 0, 0), 3, Vec3(1, 1, 0)));
	segs.push_back(segment(3, Vec3(1, 1, 0), X, Vec3(2, 2, 0)));
	segs.push_back(segment(X, Vec3(2, 2, 0), 1, Vec3(0, 0, 0)));
	segs.push_back(segment(4, Vec3(3, 3, 0), 5, Vec3(4, 3, 0)));
	segs.push_back(segment(5, Vec3(4, 3, 0), X, Vec3(2, 2, 0)));
	segs.push_back(segment(X, Vec3(2, 2, 0), 6, Vec3(3, 4, 0)));
	segs.push_back(segment(6, Vec3(3, 4, 0), 4, Vec3(3, 3, 0)));
	Section out(arena);
	REQUIRE(link_segments(arena, segs, out));
	REQUIRE(out.loops.size() == 2);
	for (const Loop& l : out.loops) {
		CHECK(l.closed);
		CHECK(l.count == 4);
	}
	CHECK(out.points[0].x == 0); // the first loop starts at the first segment's first end
	CHECK(out.points[4].x == 3);
	// A third segment end at X (an odd edge) stays unpaired: the last square is an open chain from it.
	Buf<CutSegment> odd(arena);
	for (size_t i = 0; i < 4; ++i) odd.push_back(segs[i]);
	odd.push_back(segment(X, Vec3(2, 2, 0), 9, Vec3(2, 3, 0)));
	odd.push_back(segment(9, Vec3(2, 3, 0), 10, Vec3(1, 3, 0)));
	Section chain(arena);
	REQUIRE(link_segments(arena, odd, chain));
	REQUIRE(chain.loops.size() == 2);
	CHECK_FALSE(chain.loops[0].closed); // open chains are walked first
	CHECK(chain.loops[0].count == 3);
	CHECK(chain.loops[1].closed);
	CHECK(chain.loops[1].count == 4);
}

TEST_CASE("sections: a loop measured without its shape has the same box, perimeter and centroid") {
	Soup sph = uv_sphere(1, 48, 24);
	Prepared p(sph);
	REQUIRE(p.status == SKELFIT_OK);
	Section full(p.arena), cheap(p.arena);
	cheap.shapes = false;
	Vec3 n = normalize(Vec3(0.2, 0.3, 1));
	REQUIRE(section_mesh(p.arena, p.mesh, nullptr, 0, PlaneCut{n, 0.3}, full));
	REQUIRE(section_mesh(p.arena, p.mesh, nullptr, 0, PlaneCut{n, 0.3}, cheap));
	REQUIRE(full.loops.size() == 1);
	REQUIRE(cheap.loops.size() == 1);
	const Loop &a = full.loops[0], &b = cheap.loops[0];
	CHECK(a.perimeter == b.perimeter);
	CHECK(distance(a.centroid, b.centroid) == 0);
	CHECK(distance(a.lo, b.lo) == 0);
	CHECK(distance(a.hi, b.hi) == 0);
	CHECK(a.area > 0);
	CHECK(b.area == 0); // not measured
}

TEST_CASE("kit: the surface PCA from a function of the triangles equals pca3 over their arrays, bit for bit") {
	Prepared p(cylinder(0.3, -1, 2, 20, 9));
	REQUIRE(p.status == SKELFIT_OK);
	const size_t n = p.mesh.triangle_count();
	std::vector<Vec3> c(n);
	std::vector<double> w(n);
	for (size_t t = 0; t < n; ++t) {
		Vec3 a = p.mesh.corner(t, 0), b = p.mesh.corner(t, 1), d = p.mesh.corner(t, 2);
		c[t] = (a + b + d) * (1.0 / 3);
		w[t] = 0.5 * length(cross(b - a, d - a));
	}
	Pca3 x = pca3(c.data(), w.data(), n), y = surface_pca(p.arena, p.mesh);
	CHECK(x.weight == y.weight);
	CHECK(distance(x.mean, y.mean) == 0);
	for (int k = 0; k < 3; ++k) {
		CHECK(x.eigen.values[k] == y.eigen.values[k]);
		CHECK(distance(x.eigen.vectors[k], y.eigen.vectors[k]) == 0);
	}
	// The extent along an axis over the used vertices is that over the triangles' corners.
	Vec3 axis = normalize(Vec3(0.3, 1, -0.2));
	double lo, hi, clo = DBL_MAX, chi = -DBL_MAX;
	extent_along(p.mesh, axis, lo, hi);
	for (size_t i = 0; i < p.mesh.triangles.size(); ++i) {
		clo = std::min(clo, dot(p.mesh.vertices[p.mesh.triangles[i]], axis));
		chi = std::max(chi, dot(p.mesh.vertices[p.mesh.triangles[i]], axis));
	}
	CHECK(lo == clo);
	CHECK(hi == chi);
}

TEST_CASE("index: rays through the cut index's cells meet the triangles the coarse grid's rays meet") {
	Soup s = uv_sphere(1, 64, 32);
	s.append(cylinder(0.2, -2.5, -0.8, 32, 20));
	Prepared p(s);
	REQUIRE(p.status == SKELFIT_OK);
	CutIndex fine(p.arena);
	GridIndex coarse(p.arena);
	REQUIRE(fine.build(p.arena, p.mesh));
	REQUIRE(coarse.build(p.mesh));
	Rng rng(11);
	int hits = 0, misses = 0, differ = 0;
	for (int k = 0; k < 2000; ++k) {
		// Origins anywhere in the mesh's box (inside the bodies and between them), directions all round.
		Vec3 o;
		for (int a = 0; a < 3; ++a) o[a] = rng.uniform(p.mesh.bbox_min[a], p.mesh.bbox_max[a]);
		Vec3 d = normalize(Vec3(rng.normal(), rng.normal(), rng.normal()));
		bool a = fine.ray_hits(p.mesh, o, d), b = ray_hits(p.mesh, coarse, o, d);
		differ += a != b;
		hits += a;
		misses += !a;
	}
	CHECK(differ == 0);
	CHECK(hits > 500);
	CHECK(misses > 200);
}

TEST_CASE("index: a spike across the height range is in the large list, and the sections still cut it") {
	Soup s = uv_sphere(1, 40, 20);
	// Two long triangles from the north pole (vertex 0) and its ring's first vertex up to z = 6, sharing an edge.
	uint32_t c = s.add_vertex(0.05, 0, 6), d = s.add_vertex(-0.05, 0, 6);
	s.add_triangle(0, 1, c);
	s.add_triangle(1, 0, d);
	Prepared p(s);
	REQUIRE(p.status == SKELFIT_OK);
	AxisIndex index(p.arena);
	REQUIRE(index.build(p.mesh, Vec3(0, 0, 1)));
	CHECK(index.large.size() == 2);
	for (double h : {-0.5, 0.0, 0.7, 2.0, 5.0}) {
		Section x(p.arena), y(p.arena);
		REQUIRE(index.section(p.arena, p.mesh, h, x));
		REQUIRE(plane_section(p.arena, p.mesh, Vec3(0, 0, 1), h, y));
		CHECK(same_section(x, y));
		CHECK(x.loops.size() == (h < 1 ? 1u : 2u)); // the sphere's ring, or the spike's two open chains
	}
}

TEST_CASE("index: plane sections through the grid index equal full-pass sections and visit a few of the triangles") {
	Soup s = uv_sphere(1, 128, 64);
	s.append(uv_sphere(0.5, 64, 32, Vec3(0.3, 0.2, 1.6)));
	// A spike from the north pole (vertex 0) and its ring's first vertex, two long triangles that go into the large
	// list.
	uint32_t c = s.add_vertex(1.5, 1.2, 3.5), d = s.add_vertex(1.52, 1.2, 3.5);
	s.add_triangle(0, 1, c);
	s.add_triangle(1, 0, d);
	Prepared p(s);
	REQUIRE(p.status == SKELFIT_OK);
	CutIndex grid(p.arena);
	REQUIRE(grid.build(p.arena, p.mesh));
	CHECK(grid.large.size() == 2);
	Rng rng(77);
	size_t worst_visited = 0;
	int compared = 0;
	for (int k = 0; k < 60; ++k) {
		Vec3 n = k < 3 ? Vec3(k == 0, k == 1, k == 2) : normalize(Vec3(rng.normal(), rng.normal(), rng.normal()));
		// Planes through vertices (a ring of the sphere, its pole) and at random offsets.
		double offset = k % 4 == 0 ? dot(n, p.mesh.vertices[size_t(rng.integer(0, int(p.mesh.vertices.size()) - 1))])
		                           : rng.uniform(-1.2, 1.2);
		Section full(p.arena), fast(p.arena);
		p.mesh.cut_index = nullptr;
		REQUIRE(section_mesh(p.arena, p.mesh, nullptr, 0, PlaneCut{n, offset}, full));
		p.mesh.cut_index = &grid;
		REQUIRE(section_mesh(p.arena, p.mesh, nullptr, 0, PlaneCut{n, offset}, fast));
		CHECK(same_section(full, fast));
		compared += full.loops.size() > 0;
		worst_visited = std::max(worst_visited, grid.visited);
		// A filter applies to the crossing triangles as to a list of the accepted ones.
		auto upper = [&](size_t t) { return p.mesh.corner(t, 0).z > 0.2; };
		Section kept_full(p.arena), kept_fast(p.arena);
		p.mesh.cut_index = nullptr;
		REQUIRE(section_mesh_where(p.arena, p.mesh, PlaneCut{n, offset}, upper, kept_full));
		p.mesh.cut_index = &grid;
		REQUIRE(section_mesh_where(p.arena, p.mesh, PlaneCut{n, offset}, upper, kept_fast));
		CHECK(same_section(kept_full, kept_fast));
	}
	CHECK(compared > 40);
	// A plane visits the cells it crosses: under 40% of the 20k triangles of these round bodies (a plane through
	// the centre of a sphere crosses the most cells), not all of them.
	CHECK(worst_visited < 2 * p.mesh.triangle_count() / 5);
	// Along a limb-like cylinder of 25.6k triangles, a plane across it visits under 5% of them.
	Prepared q(cylinder(0.1, -2, 2, 64, 200));
	REQUIRE(q.status == SKELFIT_OK);
	CutIndex tube(q.arena);
	REQUIRE(tube.build(q.arena, q.mesh));
	q.mesh.cut_index = &tube;
	for (int k = 0; k < 20; ++k) {
		Vec3 n = normalize(Vec3(rng.uniform(-0.3, 0.3), rng.uniform(-0.3, 0.3), 1));
		Section x(q.arena);
		REQUIRE(section_mesh(q.arena, q.mesh, nullptr, 0, PlaneCut{n, rng.uniform(-1.5, 1.5)}, x));
		CHECK(x.loops.size() == 1);
		CHECK(tube.visited < q.mesh.triangle_count() / 20);
	}
}

TEST_CASE("sections: section_mesh and cluster_loops fail cleanly when the allocator runs out") {
	Soup s = uv_sphere(1, 32, 16);
	s.append(uv_sphere(1, 32, 16, Vec3(0.5, 0, 0)));
	int failures = 0, successes = 0;
	bool all_freed = true;
	for (long extra = 0; extra < 40; ++extra) {
		CountingAllocator counter;
		skelfit_allocator cb = counter.callbacks();
		{
			Arena arena(&cb);
			Mesh m;
			PrepareStats st;
			REQUIRE(prepare(arena, s, m, st) == SKELFIT_OK);
			counter.fail_from = counter.calls + extra;
			Section sec(arena);
			bool ok = plane_section(arena, m, Vec3(0, 0, 1), 0.3, sec);
			if (ok) {
				++successes;
				CHECK(sec.loops.size() == 2);
				CHECK(sec.blob_count == 1);
			} else {
				++failures;
				CHECK(arena.failed);
			}
		}
		all_freed = all_freed && counter.allocations == counter.deallocations;
	}
	CHECK(failures >= 3);
	CHECK(successes >= 1);
	CHECK(all_freed);
}

TEST_CASE("sections: loop measures are invariant under translation and scale of the mesh") {
	const double k = 3.5;
	Vec3 t(100, -40, 7);
	Soup a = cylinder(0.5, 0, 2, 32, 4);
	a.append(uv_sphere(0.4, 32, 16, Vec3(1.2, 0, 1)));
	Soup b = a;
	for (size_t i = 0; i < b.pos.size(); i += 3) {
		// p -> 3.5 p + t, rounded to float again.
		b.pos[i] = float(double(a.pos[i]) * k + t.x);
		b.pos[i + 1] = float(double(a.pos[i + 1]) * k + t.y);
		b.pos[i + 2] = float(double(a.pos[i + 2]) * k + t.z);
	}
	Prepared pa(a), pb(b);
	REQUIRE(pa.status == SKELFIT_OK);
	REQUIRE(pb.status == SKELFIT_OK);
	for (double h : {0.3, 0.95, 1.25}) {
		Section sa(pa.arena), sb(pb.arena);
		REQUIRE(plane_section(pa.arena, pa.mesh, Vec3(0, 0, 1), h, sa));
		REQUIRE(plane_section(pb.arena, pb.mesh, Vec3(0, 0, 1), h * k + t.z, sb));
		REQUIRE(sa.loops.size() == sb.loops.size());
		CHECK(sa.blob_count == sb.blob_count);
		for (size_t i = 0; i < sa.loops.size(); ++i) {
			// Float positions of the scaled mesh are rounded: relative 1e-6.
			CHECK(sb.loops[i].perimeter == doctest::Approx(k * sa.loops[i].perimeter).epsilon(1e-6));
			CHECK(sb.loops[i].area == doctest::Approx(k * k * sa.loops[i].area).epsilon(1e-6));
			CHECK(distance(sb.loops[i].centroid, sa.loops[i].centroid * k + t) < 1e-5);
		}
	}
	// The same section twice gives the same bits.
	Section s1(pa.arena), s2(pa.arena);
	REQUIRE(plane_section(pa.arena, pa.mesh, Vec3(0, 0, 1), 0.95, s1));
	REQUIRE(plane_section(pa.arena, pa.mesh, Vec3(0, 0, 1), 0.95, s2));
	REQUIRE(s1.points.size() == s2.points.size());
	CHECK(memcmp(s1.points.data, s2.points.data, s1.points.size() * sizeof(Vec3)) == 0);
}

} // namespace skelfit_itest
