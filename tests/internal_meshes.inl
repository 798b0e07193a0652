// Tiny mesh generators and helpers for the internal tests: spheres, cylinders, boxes, meshes with holes,
// seams and degenerate triangles, a counting (and failing) allocator, a deterministic random generator.
// Included by tests/internal_tests.cpp after skelfit_impl.cpp.

#include <cstdint>
#include <cstdlib>
#include <vector>

namespace skelfit_itest {

using skelfit::Vec2;
using skelfit::Vec3;

// Deterministic random numbers (splitmix64), identical on every platform and standard library.
struct Rng {
	uint64_t state;
	explicit Rng(uint64_t seed) : state(seed) {}
	uint64_t next() {
		uint64_t z = (state += 0x9E3779B97F4A7C15ull);
		z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
		z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
		return z ^ (z >> 31);
	}
	double uniform(double lo = 0, double hi = 1) {
		return lo + (hi - lo) * double(next() >> 11) * (1.0 / 9007199254740992.0);
	}
	int integer(int lo, int hi) {
		return lo + int(next() % uint64_t(hi - lo + 1));
	}
	// Standard normal by Box-Muller.
	double normal() {
		double u = uniform(1e-300, 1), v = uniform();
		return sqrt(-2 * log(u)) * cos(2 * skelfit::kPi * v);
	}
};

// A raw triangle soup as the public API receives it: float xyz per vertex, three indices per triangle.
struct Soup {
	std::vector<float> pos;
	std::vector<uint32_t> idx;
	uint32_t vertex_count() const {
		return uint32_t(pos.size() / 3);
	}
	uint32_t add_vertex(double x, double y, double z) {
		pos.push_back(float(x));
		pos.push_back(float(y));
		pos.push_back(float(z));
		return vertex_count() - 1;
	}
	void add_triangle(uint32_t a, uint32_t b, uint32_t c) {
		idx.push_back(a);
		idx.push_back(b);
		idx.push_back(c);
	}
	void append(const Soup& o) {
		uint32_t base = vertex_count();
		pos.insert(pos.end(), o.pos.begin(), o.pos.end());
		for (uint32_t i : o.idx) idx.push_back(base + i);
	}
	Vec3 vertex(uint32_t i) const {
		return Vec3(pos[i * 3], pos[i * 3 + 1], pos[i * 3 + 2]);
	}
};

// UV sphere around the z axis: `stacks` bands of latitude, `slices` of longitude, poles on the z axis.
// With seams = true the mesh is laid out as a texture-mapped exporter would: the column at longitude 2 pi
// repeats the column at 0 (same bits) and every pole triangle has its own copy of the pole.
inline Soup uv_sphere(double r, int slices, int stacks, Vec3 c = Vec3(), bool seams = false) {
	Soup s;
	int cols = seams ? slices + 1 : slices;
	std::vector<uint32_t> north, south;
	for (int j = 0; j < (seams ? slices : 1); ++j) north.push_back(s.add_vertex(c.x, c.y, c.z + r));
	std::vector<uint32_t> ring;
	for (int i = 1; i < stacks; ++i) {
		double th = skelfit::kPi * i / stacks;
		for (int j = 0; j < cols; ++j) {
			double ph = 2 * skelfit::kPi * (j % slices) / slices;
			ring.push_back(s.add_vertex(c.x + r * sin(th) * cos(ph), c.y + r * sin(th) * sin(ph), c.z + r * cos(th)));
		}
	}
	for (int j = 0; j < (seams ? slices : 1); ++j) south.push_back(s.add_vertex(c.x, c.y, c.z - r));
	auto at = [&](int i, int j) { return ring[size_t((i - 1) * cols + (seams ? j : j % slices))]; };
	for (int j = 0; j < slices; ++j) {
		s.add_triangle(north[seams ? size_t(j) : 0], at(1, j), at(1, j + 1));
		for (int i = 1; i + 1 < stacks; ++i) {
			s.add_triangle(at(i, j), at(i + 1, j), at(i + 1, j + 1));
			s.add_triangle(at(i, j), at(i + 1, j + 1), at(i, j + 1));
		}
		s.add_triangle(south[seams ? size_t(j) : 0], at(stacks - 1, j + 1), at(stacks - 1, j));
	}
	return s;
}

// Height of ring i (1 .. stacks-1) of uv_sphere, as the float the mesh stores.
inline double uv_ring_z(double r, int stacks, int i, double cz = 0) {
	return double(float(cz + r * cos(skelfit::kPi * i / stacks)));
}

// Closed cylinder around the z axis from z0 to z1: `rings` bands along the axis, flat caps with a centre vertex.
inline Soup cylinder(double r, double z0, double z1, int slices, int rings, Vec3 c = Vec3(), bool caps = true) {
	Soup s;
	for (int i = 0; i <= rings; ++i) {
		double z = z0 + (z1 - z0) * i / rings;
		for (int j = 0; j < slices; ++j) {
			double ph = 2 * skelfit::kPi * j / slices;
			s.add_vertex(c.x + r * cos(ph), c.y + r * sin(ph), c.z + z);
		}
	}
	auto at = [&](int i, int j) { return uint32_t(i * slices + (j % slices)); };
	for (int i = 0; i < rings; ++i)
		for (int j = 0; j < slices; ++j) {
			s.add_triangle(at(i, j), at(i, j + 1), at(i + 1, j + 1));
			s.add_triangle(at(i, j), at(i + 1, j + 1), at(i + 1, j));
		}
	if (caps) {
		uint32_t bottom = s.add_vertex(c.x, c.y, c.z + z0), top = s.add_vertex(c.x, c.y, c.z + z1);
		for (int j = 0; j < slices; ++j) {
			s.add_triangle(bottom, at(0, j + 1), at(0, j));
			s.add_triangle(top, at(rings, j), at(rings, j + 1));
		}
	}
	return s;
}

// Axis-aligned box as six separate quads (24 vertices, 12 triangles), as an exporter with flat normals writes it.
inline Soup box_quads(Vec3 lo, Vec3 hi) {
	Soup s;
	for (int axis = 0; axis < 3; ++axis)
		for (int side = 0; side < 2; ++side) {
			int u = (axis + 1) % 3, w = (axis + 2) % 3;
			uint32_t q[4];
			for (int k = 0; k < 4; ++k) {
				Vec3 p;
				p[axis] = side ? hi[axis] : lo[axis];
				p[u] = (k == 1 || k == 2) ? hi[u] : lo[u];
				p[w] = (k >= 2) ? hi[w] : lo[w];
				q[k] = s.add_vertex(p.x, p.y, p.z);
			}
			if (side) {
				s.add_triangle(q[0], q[1], q[2]);
				s.add_triangle(q[0], q[2], q[3]);
			} else {
				s.add_triangle(q[0], q[2], q[1]);
				s.add_triangle(q[0], q[3], q[2]);
			}
		}
	return s;
}

// Removes triangles [first, first + count) of a soup (punches a hole).
inline Soup without_triangles(const Soup& s, size_t first, size_t count) {
	Soup o = s;
	o.idx.erase(o.idx.begin() + long(first * 3), o.idx.begin() + long((first + count) * 3));
	return o;
}

// Index of the first triangle of band i (1 .. stacks-2, between rings i and i+1) in column j of uv_sphere.
inline size_t uv_band_triangle(int stacks, int i, int j) {
	return size_t(j) * size_t(2 * stacks - 2) + 1 + size_t(2 * (i - 1));
}

// An allocator that counts its calls and can refuse every call from the N-th on.
struct CountingAllocator {
	long allocations = 0, deallocations = 0, refused = 0;
	long fail_from = -1; // calls with index >= fail_from return NULL; -1 never
	long calls = 0;
	size_t live_bytes = 0;
	static void* allocate(void* user, size_t size) {
		CountingAllocator* c = static_cast<CountingAllocator*>(user);
		long k = c->calls++;
		if (c->fail_from >= 0 && k >= c->fail_from) {
			++c->refused;
			return nullptr;
		}
		void* p = malloc(size + 16);
		if (!p) return nullptr;
		memcpy(p, &size, sizeof(size));
		++c->allocations;
		c->live_bytes += size;
		return static_cast<char*>(p) + 16;
	}
	static void deallocate(void* user, void* p) {
		if (!p) return;
		CountingAllocator* c = static_cast<CountingAllocator*>(user);
		char* base = static_cast<char*>(p) - 16;
		size_t size;
		memcpy(&size, base, sizeof(size));
		c->live_bytes -= size;
		++c->deallocations;
		free(base);
	}
	skelfit_allocator callbacks() {
		skelfit_allocator a;
		a.allocate = allocate;
		a.deallocate = deallocate;
		a.user_data = this;
		return a;
	}
};

// prepare_mesh on a soup with tightly packed float xyz.
inline int32_t prepare(skelfit::Arena& arena, const Soup& s, skelfit::Mesh& mesh, skelfit::PrepareStats& stats) {
	return skelfit::prepare_mesh(arena, s.idx.data(), s.idx.size(), s.pos.data(), s.vertex_count(), 12, mesh, stats);
}

// Full-pass plane section of a prepared mesh, loops clustered into blobs.
inline bool plane_section(skelfit::Arena& arena, const skelfit::Mesh& m, Vec3 n, double offset, skelfit::Section& out) {
	skelfit::PlaneCut cut{n, offset};
	if (!skelfit::section_mesh(arena, m, nullptr, 0, cut, out)) return false;
	skelfit::cluster_loops(arena, out, n);
	return !arena.failed;
}

// Perimeter of the regular n-gon inscribed in a circle of radius r.
inline double ngon_perimeter(double r, int n) {
	return 2 * n * r * sin(skelfit::kPi / n);
}

inline double max_abs(const std::vector<double>& v) {
	double m = 0;
	for (double x : v) m = std::max(m, fabs(x));
	return m;
}

} // namespace skelfit_itest
