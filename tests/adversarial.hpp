// Adversarial meshes for the benchmark's adversarial rows, the tests and the fuzzer: shapes whose cost a
// careless algorithm makes quadratic (a fan of triangles around one vertex, closed shells nested inside each
// other, a long thin tube, many separate triangles, a field of pillars), a synthetic human with a spike fan on
// the top of its head, and a synthetic human standing on a floor slab or a round plinth.
// Header-only, plain C++17, independent of the library; deterministic (the same arguments give the same bits).
#pragma once
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "tests/synth.hpp"

namespace skelfit_adversarial {

struct Soup {
	std::vector<float> positions;  // xyz per vertex
	std::vector<uint32_t> indices; // 3 per triangle
	size_t triangles() const {
		return indices.size() / 3;
	}
	size_t vertices() const {
		return positions.size() / 3;
	}
	uint32_t vertex(double x, double y, double z) {
		positions.push_back(float(x));
		positions.push_back(float(y));
		positions.push_back(float(z));
		return uint32_t(positions.size() / 3 - 1);
	}
	void triangle(uint32_t a, uint32_t b, uint32_t c) {
		indices.push_back(a);
		indices.push_back(b);
		indices.push_back(c);
	}
};

// A small deterministic generator (64-bit LCG, top bits): uniform in [0, 1).
struct Random {
	uint64_t state;
	explicit Random(uint64_t seed) : state(seed * 6364136223846793005ull + 1442695040888963407ull) {}
	double next() {
		state = state * 6364136223846793005ull + 1442695040888963407ull;
		return double(state >> 11) * (1.0 / 9007199254740992.0);
	}
};

const double kTau = 6.283185307179586;

// `n` triangles sharing one vertex at `centre` and nothing else: each has its own two outer corners, at
// distance `length` in directions spread over the upper half sphere (+Y). Every outer edge is open, and the
// centre has n open edges in and n out.
inline void add_spike_fan(Soup& s, double cx, double cy, double cz, size_t n, double length, uint32_t centre) {
	for (size_t i = 0; i < n; ++i) {
		double t = (double(i) + 0.5) / double(n);
		double polar = 1.4 * std::sqrt(t), azimuth = 2.399963229728653 * double(i); // golden-angle spiral
		double dx = std::sin(polar) * std::cos(azimuth), dy = std::cos(polar), dz = std::sin(polar) * std::sin(azimuth);
		// The second corner a little further round the same spiral.
		double ex = std::sin(polar + 0.01) * std::cos(azimuth + 0.02), ey = std::cos(polar + 0.01),
		       ez = std::sin(polar + 0.01) * std::sin(azimuth + 0.02);
		uint32_t a = s.vertex(cx + length * dx, cy + length * dy, cz + length * dz);
		uint32_t b = s.vertex(cx + length * 1.01 * ex, cy + length * 1.01 * ey, cz + length * 1.01 * ez);
		s.triangle(centre, a, b);
	}
}

// The same fan of `n` spikes, each a pair of triangles sharing its middle edge (centre to a corner half way
// between the outer two): no triangle stands alone, and the centre still has 2 n open edges.
inline void add_paired_spike_fan(Soup& s, double cx, double cy, double cz, size_t n, double length, uint32_t centre) {
	size_t first = s.vertices(), fan_first = s.indices.size();
	add_spike_fan(s, cx, cy, cz, n, length, centre);
	for (size_t i = 0; i < n; ++i) {
		uint32_t a = uint32_t(first + 2 * i), b = a + 1;
		uint32_t m = s.vertex(0.5 * (s.positions[3 * a] + s.positions[3 * b]),
		                      0.5 * (s.positions[3 * a + 1] + s.positions[3 * b + 1]),
		                      0.5 * (s.positions[3 * a + 2] + s.positions[3 * b + 2]));
		s.indices[fan_first + 3 * i + 2] = m; // (centre, a, m) and (centre, m, b)
		s.triangle(centre, m, b);
	}
}

// The fan alone: `n` triangles sharing one vertex, 1.7 m tall.
inline Soup fan(size_t n) {
	Soup s;
	uint32_t c = s.vertex(0, 0, 0);
	add_spike_fan(s, 0, 0, 0, n, 1.7, c);
	return s;
}

// A closed cylinder (capped by a fan at each end) around the vertical axis: `sides` corners, `rings` rings.
inline void add_cylinder(Soup& s, double x, double z, double radius, double y0, double y1, int sides, int rings,
                         bool outward = true) {
	uint32_t first = uint32_t(s.vertices());
	for (int k = 0; k <= rings; ++k) {
		double y = y0 + (y1 - y0) * double(k) / double(rings);
		for (int j = 0; j < sides; ++j) {
			double phi = kTau * double(j) / double(sides);
			s.vertex(x + radius * std::cos(phi), y, z + radius * std::sin(phi));
		}
	}
	auto at = [&](int k, int j) { return first + uint32_t(k * sides + (j % sides)); };
	auto tri = [&](uint32_t a, uint32_t b, uint32_t c) {
		if (outward) s.triangle(a, b, c);
		else s.triangle(a, c, b);
	};
	for (int k = 0; k < rings; ++k)
		for (int j = 0; j < sides; ++j) {
			tri(at(k, j), at(k + 1, j), at(k + 1, j + 1));
			tri(at(k, j), at(k + 1, j + 1), at(k, j + 1));
		}
	uint32_t bottom = s.vertex(x, y0, z), top = s.vertex(x, y1, z);
	for (int j = 0; j < sides; ++j) {
		tri(bottom, at(0, j), at(0, j + 1));
		tri(top, at(rings, j + 1), at(rings, j));
	}
}

// `count` closed cylinders inside each other (layered clothing taken to the extreme), 1.7 m tall, radii
// 0.10 .. 0.30 m, each of `sides` x `rings` quads: every horizontal section holds `count` nested loops. Their
// caps' centre points coincide, so that the welded shells are one part (none is dropped as a detail).
inline Soup nested_shells(int count, int sides, int rings) {
	Soup s;
	for (int i = 0; i < count; ++i) {
		double r = 0.10 + 0.20 * double(i) / double(std::max(1, count - 1));
		add_cylinder(s, 0, 0, r, 0.0, 1.7, sides, rings);
	}
	return s;
}

// One closed tube 1.7 m long and 5 mm in radius, standing: `rings` rings of 8 corners.
inline Soup thin_tube(int rings) {
	Soup s;
	add_cylinder(s, 0, 0, 0.005, 0, 1.7, 8, rings);
	return s;
}

// `n` separate triangles (no shared vertex) scattered over a 0.5 x 1.7 x 0.3 m box, each about 1 cm across.
inline Soup separate_triangles(size_t n) {
	Soup s;
	Random r(12345);
	for (size_t i = 0; i < n; ++i) {
		double x = 0.5 * r.next(), y = 1.7 * r.next(), z = 0.3 * r.next();
		uint32_t a = s.vertex(x, y, z);
		uint32_t b = s.vertex(x + 0.01 * r.next() + 0.002, y + 0.002 * r.next(), z + 0.003 * r.next());
		uint32_t c = s.vertex(x + 0.002 * r.next(), y + 0.01 * r.next() + 0.002, z + 0.003 * r.next());
		s.triangle(a, b, c);
	}
	return s;
}

// A closed axis-aligned box from (x0, y0, z0) to (x1, y1, z1), outward.
inline void add_box(Soup& s, double x0, double y0, double z0, double x1, double y1, double z1) {
	uint32_t v[8];
	for (int i = 0; i < 8; ++i) v[i] = s.vertex(i & 1 ? x1 : x0, i & 2 ? y1 : y0, i & 4 ? z1 : z0);
	static const int quads[6][4] = {{0, 4, 6, 2}, {1, 3, 7, 5}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 2, 3, 1}, {4, 5, 7, 6}};
	for (const auto& q : quads) {
		s.triangle(v[q[0]], v[q[1]], v[q[2]]);
		s.triangle(v[q[0]], v[q[2]], v[q[3]]);
	}
}

// `n` separate pillars (closed boxes 2 cm square, 0.5..1.7 m tall) on a square grid 5 cm apart.
inline Soup pillars(int n) {
	Soup s;
	int side = int(std::ceil(std::sqrt(double(n))));
	Random r(777);
	for (int i = 0; i < n; ++i) {
		double x = 0.05 * (i % side), z = 0.05 * (i / side);
		add_box(s, x, 0, z, x + 0.02, 0.5 + 1.2 * r.next(), z + 0.02);
	}
	return s;
}

inline Soup from_human(const skelfit_synth::Human& h) {
	Soup s;
	s.positions = h.positions;
	s.indices = h.indices;
	return s;
}

// The synthetic human (A-pose, `triangles` triangles) with a fan of `spikes` triangles 2 cm long sharing its
// topmost vertex (the crown), welded to the head.
inline Soup spike_head_human(int triangles, size_t spikes) {
	skelfit_synth::Params p;
	p.target_triangles = triangles;
	Soup s = from_human(skelfit_synth::generate(p));
	uint32_t top = 0;
	for (uint32_t v = 0; v < s.vertices(); ++v)
		if (s.positions[3 * v + 1] > s.positions[3 * top + 1]) top = v;
	add_spike_fan(s, s.positions[3 * top], s.positions[3 * top + 1], s.positions[3 * top + 2], spikes, 0.02, top);
	return s;
}

// The synthetic human (A-pose, `triangles` triangles) with a fan of `spikes` spikes `length` m long on the
// outermost vertex of its left side (a hand), welded to it; `paired`: each spike two triangles sharing an edge
// (add_paired_spike_fan), else one triangle standing alone.
inline Soup long_spike_human(int triangles, size_t spikes, double length, bool paired) {
	skelfit_synth::Params p;
	p.target_triangles = triangles;
	Soup s = from_human(skelfit_synth::generate(p));
	uint32_t side = 0;
	for (uint32_t v = 0; v < s.vertices(); ++v)
		if (s.positions[3 * v] > s.positions[3 * side]) side = v;
	double x = s.positions[3 * side], y = s.positions[3 * side + 1], z = s.positions[3 * side + 2];
	if (paired) add_paired_spike_fan(s, x, y, z, spikes, length, side);
	else add_spike_fan(s, x, y, z, spikes, length, side);
	return s;
}

// The base a figure stands on, as a separate closed part under the soles of `h` (soles at y = 0 in the
// construction frame of skelfit_synth with the identity transform): a box slab `width` x `depth` m, `thickness`
// m thick, its top `gap` m below the soles (0: touching, not welded), or (round) a cylinder of diameter `width`.
inline void add_base(Soup& s, double width, double depth, double thickness, double gap, bool round) {
	double top = -gap, bottom = -gap - thickness;
	if (round) add_cylinder(s, 0, 0, 0.5 * width, bottom, top, 64, 1);
	else add_box(s, -0.5 * width, bottom, -0.5 * depth, 0.5 * width, top, 0.5 * depth);
}

} // namespace skelfit_adversarial
