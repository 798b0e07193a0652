// Adversarial inputs for mesh preparation and sections: work that must stay a constant per open edge or per
// loop (the hole search around a vertex shared by many triangles, nested and scattered loops in one section),
// and cluster_loops' blobs against the all-pairs rule. Times are the benchmark's (make bench), not tested here.

#include "tests/adversarial.hpp"

namespace skelfit_itest {

using namespace skelfit;

inline Soup soup_of(const skelfit_adversarial::Soup& a) {
	Soup s;
	s.pos = a.positions;
	s.idx = a.indices;
	return s;
}

TEST_CASE("prepare: the hole search does a constant work per open edge around a vertex of 20,000 triangles") {
	// Spikes of two triangles sharing an edge (lone triangles are dropped before the search): 4 open edges each,
	// 2 of them at the centre.
	const size_t n = 10000;
	skelfit_adversarial::Soup fan;
	uint32_t c = fan.vertex(0, 0, 0);
	skelfit_adversarial::add_paired_spike_fan(fan, 0, 0, 0, n, 1.7, c);
	REQUIRE(fan.triangles() == 2 * n);
	Arena arena(nullptr);
	Mesh m;
	PrepareStats st;
	REQUIRE(prepare(arena, soup_of(fan), m, st) == SKELFIT_OK);
	REQUIRE(st.lone_triangles == 0);
	REQUIRE(st.open_edges == 4 * n);
	CHECK(st.filled_holes == 0); // no loop passes through the centre's 20,000 open edges
	// Quadratic before: each search from an edge into the centre scanned the centre's 20,000 edges out.
	CHECK(st.hole_search_work <= 16 * size_t(st.open_edges));
}

TEST_CASE("prepare: lone triangles (no edge shared) are dropped, a fan of them on a sphere leaves the sphere") {
	Soup sphere = uv_sphere(1, 32, 16);
	Arena a0(nullptr);
	Mesh plain;
	PrepareStats s0;
	REQUIRE(prepare(a0, sphere, plain, s0) == SKELFIT_OK);
	CHECK(s0.lone_triangles == 0);
	skelfit_adversarial::Soup fan;
	fan.positions = sphere.pos;
	fan.indices = sphere.idx;
	uint32_t top = 0;
	for (uint32_t v = 0; v < sphere.vertex_count(); ++v)
		if (sphere.vertex(v).z > sphere.vertex(top).z) top = v;
	Vec3 p = sphere.vertex(top);
	skelfit_adversarial::add_spike_fan(fan, p.x, p.y, p.z, 3000, 0.5, top); // lone
	skelfit_adversarial::add_paired_spike_fan(fan, p.x, p.y, p.z, 10, 0.5, top); // kept
	Arena arena(nullptr);
	Mesh m;
	PrepareStats st;
	REQUIRE(prepare(arena, soup_of(fan), m, st) == SKELFIT_OK);
	CHECK(st.lone_triangles == 3000);
	CHECK(st.degenerate_triangles == s0.degenerate_triangles + 3000);
	CHECK(m.triangle_count() == plain.triangle_count() + 20);
	// Only lone triangles: nothing is left.
	Arena a2(nullptr);
	Mesh e;
	PrepareStats s2;
	CHECK(prepare(a2, soup_of(skelfit_adversarial::fan(500)), e, s2) == SKELFIT_ERROR_EMPTY_MESH);
	CHECK(s2.lone_triangles == 500);
}

TEST_CASE("prepare: a spike fan on one vertex of a holed sphere leaves the sphere's small hole filled") {
	Soup holed = without_triangles(uv_sphere(1, 64, 32), uv_band_triangle(32, 12, 20), 1);
	{
		Arena arena(nullptr);
		Mesh m;
		PrepareStats st;
		REQUIRE(prepare(arena, holed, m, st) == SKELFIT_OK);
		REQUIRE(st.filled_holes == 1);
	}
	skelfit_adversarial::Soup fan;
	// 5,000 spikes 2 cm long (pairs of triangles: lone ones are dropped before the search) sharing the north pole (vertex 0 of uv_sphere is a pole: find the top one).
	uint32_t top = 0;
	for (uint32_t v = 0; v < holed.vertex_count(); ++v)
		if (holed.vertex(v).z > holed.vertex(top).z) top = v;
	fan.positions = holed.pos;
	fan.indices = holed.idx;
	Vec3 p = holed.vertex(top);
	skelfit_adversarial::add_paired_spike_fan(fan, p.x, p.y, p.z, 5000, 0.02, top);
	Arena arena(nullptr);
	Mesh m;
	PrepareStats st;
	REQUIRE(prepare(arena, soup_of(fan), m, st) == SKELFIT_OK);
	CHECK(st.filled_holes == 1);
	CHECK(st.hole_search_work <= 16 * size_t(st.open_edges + 3));
}

// A closed regular n-gon of radius r around c in the plane z = 0, appended to the section as one loop.
inline void add_ring(Section& s, Vec2 c, double r, int n, double phase = 0, bool closed = true) {
	Loop l;
	l.first = uint32_t(s.points.size());
	l.count = uint32_t(n);
	l.closed = closed;
	for (int i = 0; i < n; ++i) {
		double a = phase + 2 * kPi * i / n;
		s.points.push_back(Vec3(c.x + r * cos(a), c.y + r * sin(a), 0));
	}
	measure_loop(s.points.data + l.first, l);
	s.loops.push_back(l);
}

TEST_CASE("sections: 2,000 nested rings form one blob at a constant cost per loop") {
	Arena arena(nullptr);
	Section s(arena);
	const int rings = 2000;
	for (int i = 0; i < rings; ++i) add_ring(s, Vec2(0, 0), 0.1 + 0.2 * i / rings, 8);
	cluster_loops(arena, s, Vec3(0, 0, 1));
	REQUIRE_FALSE(arena.failed);
	CHECK(s.blob_count == 1);
	// All pairs before: 2,000,000 pairs, each testing a point against a ring's 8 edges.
	CHECK(s.cluster_work <= size_t(100) * rings);
}

TEST_CASE("sections: 10,000 separate small rings are 10,000 blobs at a constant cost per loop") {
	Arena arena(nullptr);
	Section s(arena);
	const int side = 100;
	for (int i = 0; i < side * side; ++i) add_ring(s, Vec2(0.05 * (i % side), 0.05 * (i / side)), 0.01, 4, 0.3);
	cluster_loops(arena, s, Vec3(0, 0, 1));
	REQUIRE_FALSE(arena.failed);
	CHECK(s.blob_count == uint32_t(side * side));
	CHECK(s.cluster_work <= size_t(100) * side * side);
}

// The rule cluster_loops implements, by all pairs: loops whose boxes overlap are one blob when the first point
// of one lies inside the other (closed) one, or when an edge of one crosses an edge of the other.
inline std::vector<uint32_t> blobs_by_all_pairs(Arena& arena, const Section& s, Vec3 n) {
	size_t nl = s.loops.size();
	Vec3 u = any_orthogonal(n), w = cross(n, u);
	UnionFind uf(arena);
	REQUIRE(uf.init(nl));
	auto edge = [&](const Loop& l, uint32_t p, Vec2& a, Vec2& b) {
		a = plane_coords(s.points[l.first + p], u, w);
		b = plane_coords(s.points[l.first + (p + 1) % l.count], u, w);
	};
	for (size_t i = 0; i < nl; ++i)
		for (size_t j = i + 1; j < nl; ++j) {
			const Loop &a = s.loops[i], &b = s.loops[j];
			Vec2 pa = plane_coords(s.points[a.first], u, w), pb = plane_coords(s.points[b.first], u, w);
			bool join = (b.closed && point_in_loop(s, b, pa, u, w)) || (a.closed && point_in_loop(s, a, pb, u, w));
			uint32_t na = a.closed ? a.count : a.count - 1, nb = b.closed ? b.count : b.count - 1;
			for (uint32_t x = 0; x < na && !join; ++x)
				for (uint32_t y = 0; y < nb && !join; ++y) {
					Vec2 a0, a1, b0, b1;
					edge(a, x, a0, a1);
					edge(b, y, b0, b1);
					join = segments_cross(a0, a1, b0, b1);
				}
			if (join) uf.unite(uint32_t(i), uint32_t(j));
		}
	std::vector<uint32_t> id(nl, UINT32_MAX), out(nl);
	uint32_t next = 0;
	for (size_t i = 0; i < nl; ++i) {
		uint32_t r = uf.find(uint32_t(i));
		if (id[r] == UINT32_MAX) id[r] = next++;
		out[i] = id[r];
	}
	return out;
}

TEST_CASE("sections: cluster_loops' blobs equal the all-pairs rule on random nested, crossing and open loops") {
	Rng rng(20261218);
	int differing = 0, total_blobs = 0, total_loops = 0;
	for (int trial = 0; trial < 300; ++trial) {
		Arena arena(nullptr);
		Section s(arena);
		int loops = rng.integer(1, 60);
		double spread = rng.uniform(0.2, 3);
		for (int i = 0; i < loops; ++i) {
			Vec2 c(rng.uniform(-spread, spread), rng.uniform(-spread, spread));
			// Some rings share a centre with an earlier one (nesting), a few are open chains.
			if (i > 0 && rng.uniform() < 0.4) {
				Vec3 q = s.loops[size_t(rng.integer(0, i - 1))].centroid;
				c = Vec2(q.x, q.y);
			}
			add_ring(s, c, rng.uniform(0.05, 1.0), rng.integer(3, 24), rng.uniform(0, 6.3), rng.uniform() > 0.1);
		}
		std::vector<uint32_t> want = blobs_by_all_pairs(arena, s, Vec3(0, 0, 1));
		cluster_loops(arena, s, Vec3(0, 0, 1));
		REQUIRE_FALSE(arena.failed);
		bool same = true;
		for (size_t i = 0; i < s.loops.size(); ++i) same = same && s.loops[i].blob == want[i];
		differing += same ? 0 : 1;
		total_blobs += int(s.blob_count);
		total_loops += loops;
	}
	CHECK(differing == 0);
	// The trials hold both merged and separate loops.
	CHECK(total_blobs > 300);
	CHECK(total_blobs < total_loops / 2);
}

} // namespace skelfit_itest
