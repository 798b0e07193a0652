// Mesh preparation: welding, degenerate triangles, components, body parts, open edges, out of memory.

#include <array>
#include <map>

namespace skelfit_itest {

using namespace skelfit;

TEST_CASE("prepare: a cube of six separate quads (24 vertices) welds to 8 vertices, closed, one component") {
	Arena arena(nullptr);
	Soup s = box_quads(Vec3(-1, 0, 2), Vec3(3, 0.5, 4));
	REQUIRE(s.vertex_count() == 24);
	Mesh m;
	PrepareStats st;
	REQUIRE(prepare(arena, s, m, st) == SKELFIT_OK);
	CHECK(st.welded_vertices == 8);
	CHECK(m.vertices.size() == 8);
	CHECK(st.degenerate_triangles == 0);
	CHECK(st.component_count == 1);
	CHECK(st.body_component_count == 1);
	CHECK(st.body_triangles == 12);
	CHECK(st.open_edges == 0);
	CHECK_FALSE(st.parts_dropped);
	CHECK(distance(m.bbox_min, Vec3(-1, 0, 2)) == 0);
	CHECK(distance(m.bbox_max, Vec3(3, 0.5, 4)) == 0);
	CHECK(m.diagonal == doctest::Approx(sqrt(16 + 0.25 + 4)).epsilon(1e-15));
	// Every welded index is in range and each triangle has three distinct corners.
	bool ok = true;
	for (size_t t = 0; t < m.triangle_count(); ++t)
		for (int k = 0; k < 3; ++k) {
			uint32_t a = m.triangles[t * 3 + size_t(k)], b = m.triangles[t * 3 + size_t((k + 1) % 3)];
			ok = ok && a < 8 && a != b;
		}
	CHECK(ok);
}

TEST_CASE("prepare: a UV sphere with duplicated seam and pole vertices welds to the seamless sphere") {
	Arena arena(nullptr);
	const int slices = 32, stacks = 16;
	Soup seamed = uv_sphere(1.5, slices, stacks, Vec3(0.5, 1, -2), true);
	Soup plain = uv_sphere(1.5, slices, stacks, Vec3(0.5, 1, -2), false);
	CHECK(seamed.vertex_count() == uint32_t((slices + 1) * (stacks - 1) + 2 * slices));
	Mesh a, b;
	PrepareStats sa, sb;
	REQUIRE(prepare(arena, seamed, a, sa) == SKELFIT_OK);
	REQUIRE(prepare(arena, plain, b, sb) == SKELFIT_OK);
	const uint32_t expected = uint32_t(slices * (stacks - 1) + 2);
	CHECK(sa.welded_vertices == expected);
	CHECK(sb.welded_vertices == expected);
	CHECK(sa.open_edges == 0); // without welding, the seam would be 2 * stacks open edges
	CHECK(sb.open_edges == 0);
	CHECK(sa.body_triangles == uint32_t(slices * (2 * stacks - 2)));
	CHECK(sa.component_count == 1);
	CHECK(sa.degenerate_triangles == 0);
	// Same welded geometry regardless of the layout: identical sorted vertex lists.
	bool same = a.vertices.size() == b.vertices.size();
	for (size_t i = 0; same && i < a.vertices.size(); ++i) same = distance(a.vertices[i], b.vertices[i]) == 0;
	CHECK(same);
	CHECK(a.bbox_min.z == doctest::Approx(-3.5).epsilon(1e-7));
	CHECK(a.bbox_max.x == doctest::Approx(2.0).epsilon(1e-7));
}

TEST_CASE("prepare: degenerate triangles are counted and dropped (repeated, welded-together and collinear corners)") {
	Arena arena(nullptr);
	Soup s;
	// A tetrahedron: 4 good triangles.
	uint32_t v0 = s.add_vertex(0, 0, 0), v1 = s.add_vertex(1, 0, 0), v2 = s.add_vertex(0, 1, 0),
	         v3 = s.add_vertex(0, 0, 1);
	s.add_triangle(v0, v2, v1);
	s.add_triangle(v0, v1, v3);
	s.add_triangle(v1, v2, v3);
	s.add_triangle(v0, v3, v2);
	// Repeated index.
	s.add_triangle(v1, v1, v2);
	// Distinct indices, equal positions: repeated after welding.
	uint32_t v1b = s.add_vertex(1, 0, 0);
	s.add_triangle(v1b, v1, v3);
	// Three distinct collinear corners.
	uint32_t c0 = s.add_vertex(0, 0, 0.25), c1 = s.add_vertex(0, 0, 0.5), c2 = s.add_vertex(0, 0, 0.75);
	s.add_triangle(c0, c1, c2);
	// A sliver far below the area threshold (|n| = 1e-16 < 1e-14 diagonal^2) and one above it (|n| = 1e-6).
	uint32_t s0 = s.add_vertex(0.5, 1e-16, 0), s1 = s.add_vertex(0.5, 1e-6, 0);
	s.add_triangle(v0, v1, s0);
	s.add_triangle(v0, v1, s1);
	Mesh m;
	PrepareStats st;
	REQUIRE(prepare(arena, s, m, st) == SKELFIT_OK);
	CHECK(st.degenerate_triangles == 4);
	CHECK(st.body_triangles == 5);
	CHECK(st.component_count == 1);
	CHECK(st.welded_vertices == 4 + 3 + 2);
	// The kept sliver shares edge v0-v1 with a tetrahedron face: that edge is used three times (not open), the
	// sliver's two other edges are open.
	CHECK(st.open_edges == 2);
}

TEST_CASE("prepare: empty and degenerate-only meshes give SKELFIT_ERROR_EMPTY_MESH") {
	Arena arena(nullptr);
	Mesh m;
	PrepareStats st;
	Soup rep;
	uint32_t a = rep.add_vertex(0, 0, 0), b = rep.add_vertex(1, 2, 3);
	rep.add_triangle(a, a, b);
	rep.add_triangle(b, b, b);
	CHECK(prepare(arena, rep, m, st) == SKELFIT_ERROR_EMPTY_MESH);
	CHECK(st.degenerate_triangles == 2);
	Mesh m2;
	PrepareStats st2;
	Soup point;
	for (int i = 0; i < 3; ++i) point.add_vertex(4, 4, 4);
	point.add_triangle(0, 1, 2);
	CHECK(prepare(arena, point, m2, st2) == SKELFIT_ERROR_EMPTY_MESH);
	Mesh m3;
	PrepareStats st3;
	Soup line;
	for (int i = 0; i < 6; ++i) line.add_vertex(i, 2 * i, 0);
	line.add_triangle(0, 1, 2);
	line.add_triangle(3, 4, 5);
	CHECK(prepare(arena, line, m3, st3) == SKELFIT_ERROR_EMPTY_MESH);
	CHECK(st3.degenerate_triangles == 2);
	CHECK_FALSE(arena.failed);
}

TEST_CASE("prepare: two disjoint equal spheres side by side are two components, both kept") {
	Arena arena(nullptr);
	// 10 cm apart: within reach of each other (5% of the first one's box diagonal, 17 cm).
	Soup s = uv_sphere(1, 24, 12, Vec3(-1.05, 0, 0));
	s.append(uv_sphere(1, 24, 12, Vec3(1.05, 0, 0)));
	Mesh m;
	PrepareStats st;
	REQUIRE(prepare(arena, s, m, st) == SKELFIT_OK);
	CHECK(st.component_count == 2);
	CHECK(st.body_component_count == 2);
	CHECK(st.body_triangles == uint32_t(2 * 24 * 22));
	CHECK_FALSE(st.parts_dropped);
	CHECK(m.bbox_min.x == doctest::Approx(-2.05).epsilon(1e-7));
	CHECK(m.bbox_max.x == doctest::Approx(2.05).epsilon(1e-7));
}

TEST_CASE("prepare: a large part standing apart and a flat part are not body parts") {
	Arena arena(nullptr);
	// A second sphere 4 m from the first (a prop beside the figure), and a 10 x 10 plane under it (a floor):
	// both larger than 2% of the area, neither is kept.
	Soup s = uv_sphere(1, 24, 12, Vec3(-3, 0, 0));
	s.append(uv_sphere(1, 24, 12, Vec3(3, 0, 0)));
	uint32_t a = s.add_vertex(-5, -1.01, -5), b = s.add_vertex(5, -1.01, -5), c = s.add_vertex(5, -1.01, 5),
	         d = s.add_vertex(-5, -1.01, 5);
	s.add_triangle(a, c, b);
	s.add_triangle(a, d, c);
	Mesh m;
	PrepareStats st;
	REQUIRE(prepare(arena, s, m, st) == SKELFIT_OK);
	CHECK(st.component_count == 3);
	CHECK(st.body_component_count == 1);
	CHECK(st.body_triangles == uint32_t(24 * 22));
	CHECK(st.parts_dropped);
	CHECK(m.bbox_min.x == doctest::Approx(-4).epsilon(1e-7));
	CHECK(m.bbox_max.x == doctest::Approx(-2).epsilon(1e-7));
	// The plane alone is all there is: then it is the body (the fit refuses it later), not an empty mesh.
	Soup plane;
	a = plane.add_vertex(-5, 0, -5), b = plane.add_vertex(5, 0, -5), c = plane.add_vertex(5, 0, 5),
	d = plane.add_vertex(-5, 0, 5);
	plane.add_triangle(a, c, b);
	plane.add_triangle(a, d, c);
	Mesh m2;
	PrepareStats st2;
	REQUIRE(prepare(arena, plane, m2, st2) == SKELFIT_OK);
	CHECK(st2.body_triangles == 2u);
}

TEST_CASE("prepare: a small sphere inside a large one is dropped as an enclosed part") {
	Arena arena(nullptr);
	Soup big = uv_sphere(1, 32, 16);
	// Radius 0.12: 1.4% of the total area, below the 2% body-part threshold, above the 0.05% tiny-part one.
	Soup s = big;
	s.append(uv_sphere(0.12, 16, 8, Vec3(0.3, -0.2, 0.1)));
	Mesh m;
	PrepareStats st;
	REQUIRE(prepare(arena, s, m, st) == SKELFIT_OK);
	CHECK(st.component_count == 2);
	CHECK(st.body_component_count == 1);
	CHECK(st.parts_dropped);
	CHECK(st.body_triangles == uint32_t(big.idx.size() / 3));
	CHECK(st.open_edges == 0);
	// The body is the big sphere alone: every body triangle's corners lie on the unit sphere.
	double worst = 0;
	for (size_t t = 0; t < m.triangles.size(); ++t)
		worst = std::max(worst, fabs(length(m.vertices[m.triangles[t]]) - 1));
	CHECK(worst < 1e-6);
}

TEST_CASE("prepare: small debris far from the body is dropped; a small part touching the body from outside is kept") {
	Arena arena(nullptr);
	Soup big = uv_sphere(1, 32, 16);
	Soup far = big;
	far.append(uv_sphere(0.12, 16, 8, Vec3(10, 0, 0)));
	Mesh m;
	PrepareStats st;
	REQUIRE(prepare(arena, far, m, st) == SKELFIT_OK);
	CHECK(st.component_count == 2);
	CHECK(st.body_component_count == 1);
	CHECK(st.parts_dropped);
	CHECK(st.body_triangles == uint32_t(big.idx.size() / 3));
	CHECK(m.bbox_max.x == doctest::Approx(1).epsilon(1e-6));

	// A "hand" modelled apart: outside the big sphere but within its bounding box margin.
	Soup hand = big;
	hand.append(uv_sphere(0.12, 16, 8, Vec3(1.1, 0, 0)));
	Mesh m2;
	PrepareStats st2;
	REQUIRE(prepare(arena, hand, m2, st2) == SKELFIT_OK);
	CHECK(st2.component_count == 2);
	CHECK(st2.body_component_count == 2);
	CHECK_FALSE(st2.parts_dropped);
	CHECK(st2.body_triangles == uint32_t(hand.idx.size() / 3));
	CHECK(m2.bbox_max.x == doctest::Approx(1.22).epsilon(1e-6));

	// A tiny part (< 0.05% of the area) is dropped without the enclosure test, even when it touches the body.
	Soup tiny = big;
	tiny.append(uv_sphere(0.01, 8, 4, Vec3(1.005, 0, 0)));
	Mesh m3;
	PrepareStats st3;
	REQUIRE(prepare(arena, tiny, m3, st3) == SKELFIT_OK);
	CHECK(st3.body_component_count == 1);
	CHECK(st3.parts_dropped);
}

TEST_CASE("prepare: open edges of a sphere with holes and of an open disc") {
	Arena arena(nullptr);
	const int slices = 32, stacks = 16;
	Soup sphere = uv_sphere(1, slices, stacks);
	Mesh m1;
	PrepareStats s1;
	REQUIRE(prepare(arena, without_triangles(sphere, uv_band_triangle(stacks, 5, 7), 1), m1, s1) == SKELFIT_OK);
	CHECK(s1.open_edges == 3);
	Mesh m2;
	PrepareStats s2;
	REQUIRE(prepare(arena, without_triangles(sphere, uv_band_triangle(stacks, 5, 7), 2), m2, s2) == SKELFIT_OK);
	CHECK(s2.open_edges == 4); // one quad missing: its four sides
	CHECK(s2.body_triangles == uint32_t(sphere.idx.size() / 3 - 2));
	// The whole northern cap (the fan around the pole) removed: a hole bounded by the first ring.
	Soup capless = sphere;
	capless.idx.clear();
	for (size_t t = 0; t < sphere.idx.size() / 3; ++t)
		if (t % size_t(2 * stacks - 2) != 0)
			for (int k = 0; k < 3; ++k) capless.idx.push_back(sphere.idx[t * 3 + size_t(k)]);
	Mesh m3;
	PrepareStats s3;
	REQUIRE(prepare(arena, capless, m3, s3) == SKELFIT_OK);
	CHECK(s3.open_edges == uint32_t(slices));
	CHECK(s3.component_count == 1);
	// A cylinder without caps: two boundary rings.
	Mesh m4;
	PrepareStats s4;
	REQUIRE(prepare(arena, cylinder(0.5, 0, 2, 20, 4, Vec3(), false), m4, s4) == SKELFIT_OK);
	CHECK(s4.open_edges == 40);
}

TEST_CASE("prepare: small holes are closed, also two that touch at one vertex") {
	Arena arena(nullptr);
	const int slices = 64, stacks = 32;
	Soup sphere = uv_sphere(1, slices, stacks);
	// Two triangles sharing exactly one corner (no edge): that corner starts two boundary edges, one per hole.
	size_t t0 = uv_band_triangle(stacks, 12, 20), t1 = SIZE_MAX;
	auto corners = [&](size_t t, int k) { return sphere.idx[t * 3 + size_t(k)]; };
	for (size_t t = 0; t < sphere.idx.size() / 3 && t1 == SIZE_MAX; ++t) {
		int shared = 0;
		for (int a = 0; a < 3; ++a)
			for (int b = 0; b < 3; ++b) shared += corners(t, a) == corners(t0, b) ? 1 : 0;
		if (shared == 1) t1 = t;
	}
	REQUIRE(t1 != SIZE_MAX);
	Soup holed = sphere;
	holed.idx.clear();
	for (size_t t = 0; t < sphere.idx.size() / 3; ++t)
		if (t != t0 && t != t1)
			for (int k = 0; k < 3; ++k) holed.idx.push_back(corners(t, k));
	Mesh m;
	PrepareStats st;
	REQUIRE(prepare(arena, holed, m, st) == SKELFIT_OK);
	CHECK(st.filled_holes == 2);
	CHECK(st.open_edges == 0);
	CHECK(m.triangle_count() == sphere.idx.size() / 3); // the two fans of one triangle each
	// One triangle missing alone is closed the same way; a large opening (the cap around a pole) stays open.
	Mesh m1;
	PrepareStats s1;
	REQUIRE(prepare(arena, without_triangles(sphere, t0, 1), m1, s1) == SKELFIT_OK);
	CHECK(s1.filled_holes == 1);
	CHECK(s1.open_edges == 0);
	Soup capless = sphere;
	capless.idx.clear();
	for (size_t t = 0; t < sphere.idx.size() / 3; ++t)
		if (t % size_t(2 * stacks - 2) != 0)
			for (int k = 0; k < 3; ++k) capless.idx.push_back(sphere.idx[t * 3 + size_t(k)]);
	Mesh m2;
	PrepareStats s2;
	REQUIRE(prepare(arena, capless, m2, s2) == SKELFIT_OK);
	CHECK(s2.filled_holes == 0);
	CHECK(s2.open_edges == uint32_t(slices));
}

TEST_CASE("prepare: vertex stride and unused vertices do not change the body") {
	Arena arena(nullptr);
	Soup s = uv_sphere(2, 16, 8, Vec3(1, 2, 3));
	// Interleaved xyz + 2 floats of padding (stride 20 bytes).
	std::vector<float> wide;
	for (uint32_t i = 0; i < s.vertex_count(); ++i) {
		for (int k = 0; k < 3; ++k) wide.push_back(s.pos[i * 3 + uint32_t(k)]);
		wide.push_back(-1e6f);
		wide.push_back(1e6f);
	}
	Mesh a, b;
	PrepareStats sa, sb;
	REQUIRE(prepare(arena, s, a, sa) == SKELFIT_OK);
	REQUIRE(prepare_mesh(arena, s.idx.data(), s.idx.size(), wide.data(), s.vertex_count(), 20, b, sb) == SKELFIT_OK);
	CHECK(sa.welded_vertices == sb.welded_vertices);
	CHECK(sa.body_triangles == sb.body_triangles);
	CHECK(distance(a.bbox_min, b.bbox_min) == 0);
	CHECK(distance(a.bbox_max, b.bbox_max) == 0);
	// A vertex no triangle uses, far away: the bounding box is the body's.
	Soup extra = s;
	extra.add_vertex(500, -500, 500);
	Mesh c;
	PrepareStats sc;
	REQUIRE(prepare(arena, extra, c, sc) == SKELFIT_OK);
	CHECK(distance(c.bbox_min, a.bbox_min) == 0);
	CHECK(distance(c.bbox_max, a.bbox_max) == 0);
	CHECK(c.diagonal == a.diagonal);
	CHECK(sc.body_triangles == sa.body_triangles);
	CHECK(sc.component_count == 1);
}

TEST_CASE("prepare: every allocation failure point gives SKELFIT_ERROR_OUT_OF_MEMORY and frees every block") {
	Soup s = uv_sphere(1, 16, 8);
	s.append(uv_sphere(0.1, 8, 4, Vec3(0.2, 0, 0))); // an enclosed part: exercises the ray test's buffers
	int oom = 0, ok_at = -1;
	bool all_freed = true, known_status = true;
	for (long fail_from = 0; fail_from < 200 && ok_at < 0; ++fail_from) {
		CountingAllocator counter;
		counter.fail_from = fail_from;
		skelfit_allocator cb = counter.callbacks();
		int32_t status;
		{
			Arena arena(&cb);
			Mesh m;
			PrepareStats st;
			status = prepare(arena, s, m, st);
			if (status == SKELFIT_OK) {
				ok_at = int(fail_from);
				CHECK_FALSE(arena.failed);
				CHECK(st.body_component_count == 1);
			}
		}
		if (status == SKELFIT_ERROR_OUT_OF_MEMORY) ++oom;
		else if (status != SKELFIT_OK) known_status = false;
		all_freed = all_freed && counter.allocations == counter.deallocations && counter.live_bytes == 0;
	}
	CHECK(ok_at > 5);
	CHECK(oom == ok_at);
	CHECK(known_status);
	CHECK(all_freed);
}

TEST_CASE("prepare: the welded mesh does not depend on the order of the input vertices") {
	Arena arena(nullptr);
	Soup s = uv_sphere(1, 20, 10, Vec3(0.25, 0, 0), true);
	s.append(box_quads(Vec3(-0.5, -0.5, 0.9), Vec3(0.5, 0.5, 1.4)));
	// The same soup with its vertices in reversed order.
	Soup r;
	uint32_t n = s.vertex_count();
	for (uint32_t i = 0; i < n; ++i) {
		Vec3 v = s.vertex(n - 1 - i);
		r.add_vertex(v.x, v.y, v.z);
	}
	for (uint32_t i : s.idx) r.idx.push_back(n - 1 - i);
	Mesh a, b;
	PrepareStats sa, sb;
	REQUIRE(prepare(arena, s, a, sa) == SKELFIT_OK);
	REQUIRE(prepare(arena, r, b, sb) == SKELFIT_OK);
	CHECK(sa.welded_vertices == sb.welded_vertices);
	CHECK(sa.component_count == sb.component_count);
	CHECK(sa.body_triangles == sb.body_triangles);
	CHECK(sa.open_edges == sb.open_edges);
	CHECK(sa.welded_vertices == uint32_t(20 * 9 + 2 + 8));
	bool same = a.vertices.size() == b.vertices.size();
	for (size_t i = 0; same && i < a.vertices.size(); ++i) same = distance(a.vertices[i], b.vertices[i]) == 0;
	CHECK(same);
	// Triangles map to the same welded corners.
	bool tris = a.triangles.size() == b.triangles.size();
	for (size_t i = 0; tris && i < a.triangles.size(); ++i) tris = a.triangles[i] == b.triangles[i];
	CHECK(tris);
}

TEST_CASE("prepare: welded vertices come in the order of their positions (x, y, z), many sharing an x") {
	// Points on a few planes x = const (a symmetric body's midline, a scan's slices), shuffled, some repeated.
	Soup s = uv_sphere(1, 24, 12);
	Rng rng(5);
	for (int i = 0; i < 600; ++i) {
		double x = 0.25 * rng.integer(-3, 3), y = rng.uniform(-1, 1),
		       z = rng.integer(0, 4) == 0 ? 0.5 : rng.uniform(-1, 1);
		uint32_t a = s.add_vertex(x, y, z), b = s.add_vertex(x, y + 0.01, z), c = s.add_vertex(x + 0.01, y, z);
		if (i % 7 == 0) s.add_vertex(x, y, z); // the same position again, unused
		s.add_triangle(a, b, c);
	}
	Arena arena(nullptr);
	Mesh m;
	PrepareStats st;
	REQUIRE(prepare(arena, s, m, st) == SKELFIT_OK);
	bool ascending = true;
	for (size_t i = 1; i < m.vertices.size() && ascending; ++i) {
		Vec3 p = m.vertices[i - 1], q = m.vertices[i];
		ascending = p.x != q.x ? p.x < q.x : p.y != q.y ? p.y < q.y : p.z < q.z;
	}
	CHECK(ascending); // strictly: equal positions are one vertex
	CHECK(m.vertices.size() == st.welded_vertices);
	// The used list holds exactly the vertices the triangles use, ascending.
	std::vector<uint8_t> flag(m.vertices.size(), 0);
	for (size_t i = 0; i < m.triangles.size(); ++i) flag[m.triangles[i]] = 1;
	std::vector<uint32_t> used;
	for (size_t v = 0; v < flag.size(); ++v)
		if (flag[v]) used.push_back(uint32_t(v));
	CHECK(std::vector<uint32_t>(m.used.begin(), m.used.end()) == used);
}

// The triangles of a prepared mesh as sorted corner triples, with their multiplicity.
inline std::map<std::array<uint32_t, 3>, int> corner_sets(const Mesh& m) {
	std::map<std::array<uint32_t, 3>, int> out;
	for (size_t t = 0; t < m.triangle_count(); ++t) {
		std::array<uint32_t, 3> k = {m.triangles[3 * t], m.triangles[3 * t + 1], m.triangles[3 * t + 2]};
		std::sort(k.begin(), k.end());
		++out[k];
	}
	return out;
}

TEST_CASE("prepare: copies of triangles (same corners, any orientation) are dropped only where they double the mesh") {
	Soup sphere = uv_sphere(1, 24, 12);
	const size_t n = sphere.idx.size() / 3;
	// A few copies, some flipped, one triangle three times more (an edge of five triangles): all kept.
	Soup few = sphere;
	for (size_t t : {size_t(3), size_t(40), size_t(41), size_t(300)}) {
		uint32_t a = sphere.idx[3 * t], b = sphere.idx[3 * t + 1], c = sphere.idx[3 * t + 2];
		if (t % 2) few.add_triangle(a, c, b);
		else few.add_triangle(a, b, c);
	}
	for (int k = 0; k < 3; ++k) few.add_triangle(sphere.idx[30], sphere.idx[31], sphere.idx[32]);
	Arena arena(nullptr);
	Mesh m;
	PrepareStats st;
	REQUIRE(prepare(arena, few, m, st) == SKELFIT_OK);
	CHECK(st.degenerate_triangles == 0);
	CHECK(m.triangle_count() == n + 7);
	CHECK(corner_sets(m).size() == n);
	CHECK(st.open_edges == 0);
	// The whole sphere twice (the second copy flipped: a double-sided export): the copies go, the first of each stays.
	Soup twice = sphere;
	for (size_t t = 0; t < n; ++t) twice.add_triangle(sphere.idx[3 * t], sphere.idx[3 * t + 2], sphere.idx[3 * t + 1]);
	Mesh d;
	PrepareStats sd;
	REQUIRE(prepare(arena, twice, d, sd) == SKELFIT_OK);
	CHECK(sd.degenerate_triangles == n);
	REQUIRE(d.triangle_count() == n);
	Mesh once;
	PrepareStats so;
	REQUIRE(prepare(arena, sphere, once, so) == SKELFIT_OK);
	bool same = true;
	for (size_t i = 0; i < once.triangles.size() && same; ++i) same = once.triangles[i] == d.triangles[i];
	CHECK(same); // the original orientation, in the original order
	CHECK(sd.open_edges == 0);
	CHECK(sd.lone_triangles == 0);
	// An open tube twice: the copies of the rims' triangles share their rim edges with nothing else.
	Soup tube = cylinder(0.3, 0, 2, 24, 10, Vec3(), false);
	const size_t nt = tube.idx.size() / 3;
	for (size_t t = 0; t < nt; ++t) tube.add_triangle(tube.idx[3 * t], tube.idx[3 * t + 1], tube.idx[3 * t + 2]);
	Mesh u;
	PrepareStats su;
	REQUIRE(prepare(arena, tube, u, su) == SKELFIT_OK);
	CHECK(su.degenerate_triangles == nt);
	CHECK(u.triangle_count() == nt);
	CHECK(su.open_edges == 2 * 24);
}

TEST_CASE("prepare: the prepared parts (part roots) are those label_parts finds from the triangles") {
	Soup s = uv_sphere(1, 24, 12);
	s.append(uv_sphere(0.6, 16, 8, Vec3(1.4, 0, 0)));     // a second part touching the first's box: kept
	s.append(uv_sphere(0.05, 8, 4, Vec3(0.2, 0.1, 0.2))); // a detail inside: dropped
	Arena arena(nullptr);
	Mesh m;
	PrepareStats st;
	REQUIRE(prepare(arena, s, m, st) == SKELFIT_OK);
	REQUIRE(st.body_component_count == 2);
	REQUIRE(m.part_root.size() == m.vertices.size());
	UnionFind a(arena), b(arena);
	Buf<uint32_t> size_a(arena), size_b(arena);
	uint32_t largest_a = 0, largest_b = 0;
	REQUIRE(label_parts(m, a, size_a, largest_a));
	Buf<uint32_t> roots = static_cast<Buf<uint32_t>&&>(m.part_root);
	m.part_root = Buf<uint32_t>(arena); // unknown: label_parts unites the triangles' corners
	REQUIRE(label_parts(m, b, size_b, largest_b));
	CHECK(largest_a == largest_b);
	bool same = true;
	for (size_t v = 0; v < m.vertices.size() && same; ++v)
		same = a.find(uint32_t(v)) == b.find(uint32_t(v)) && size_a[v] == size_b[v] && roots[v] == b.find(uint32_t(v));
	CHECK(same);
}

} // namespace skelfit_itest
