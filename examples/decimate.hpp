// Triangle mesh decimation for the skelfit tools: repeated edge collapses, cheapest first, with the quadric
// error metric of Garland & Heckbert, Surface Simplification Using Quadric Error Metrics, SIGGRAPH 1997.
// Every vertex carries the sum of the squared-distance quadrics of the planes of its triangles (weighted by
// triangle area) plus, on open boundaries, heavily weighted planes through each boundary edge perpendicular to
// its triangle, so that boundaries stay in place. An edge collapse merges both endpoints into one vertex at the
// point that minimises the summed quadric (the endpoints or the midpoint when that 3x3 system is ill-conditioned)
// and costs the quadric's value there. Candidate edges wait in a priority queue; entries made stale by a
// collapse are recognised by per-vertex version counters. A collapse is refused when it would break the link
// condition (the mesh would stop being 2-manifold or would lose a whole component) or flip a triangle; edges
// refused once are tried again after their neighbourhood has changed. Ties are broken by vertex index, so the
// same input always gives the same output. Header-only; throws std::invalid_argument for bad indices.
//
// Copyright (c) 2026 the skelfit authors. MIT License, see README.md.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <iterator>
#include <queue>
#include <stdexcept>
#include <vector>

#include "examples/obj_io.hpp"

namespace skelfit_io {

namespace decimate_detail {

// Weight of a boundary plane relative to the squared length of its edge. That is about 2000 times the area weight
// of the triangle on the edge, so moving a boundary vertex off its boundary costs far more than moving it within
// the surface, while sliding along a straight boundary costs nothing.
const double boundary_weight = 1000.0;

// A collapse is refused when a remaining triangle's unit normal turns so far that its dot product with the old
// one drops below this.
const double min_normal_dot = 0.2;

// The optimal position is used when det(A) exceeds this times |A|^3 (Frobenius norm) and the point lies within
// one edge length of the edge midpoint; otherwise the best of the endpoints and the midpoint is taken.
const double min_relative_determinant = 1e-8;

// The symmetric 4x4 matrix Q of the error p^T Q p for p = (x, y, z, 1), as its upper triangle:
// xx xy xz xw yy yz yw zz zw ww.
struct Quadric {
	double q[10] = {0, 0, 0, 0, 0, 0, 0, 0, 0, 0};

	// Adds w times the squared distance to the plane n.p + d = 0 (n of unit length).
	void add_plane(const double n[3], double d, double w) {
		q[0] += w * n[0] * n[0];
		q[1] += w * n[0] * n[1];
		q[2] += w * n[0] * n[2];
		q[3] += w * n[0] * d;
		q[4] += w * n[1] * n[1];
		q[5] += w * n[1] * n[2];
		q[6] += w * n[1] * d;
		q[7] += w * n[2] * n[2];
		q[8] += w * n[2] * d;
		q[9] += w * d * d;
	}

	void add(const Quadric& other) {
		for (int k = 0; k < 10; k++) q[k] += other.q[k];
	}

	double error(const double p[3]) const {
		double x = p[0], y = p[1], z = p[2];
		return q[0] * x * x + q[4] * y * y + q[7] * z * z + 2 * (q[1] * x * y + q[2] * x * z + q[5] * y * z) +
		       2 * (q[3] * x + q[6] * y + q[8] * z) + q[9];
	}

	// Solves A x = -b for the point of least error, where A is the upper-left 3x3 block and b the last column.
	// Returns false when A is too close to singular for the answer to mean anything.
	bool minimum(double out[3]) const {
		double a00 = q[0], a01 = q[1], a02 = q[2], a11 = q[4], a12 = q[5], a22 = q[7];
		double c00 = a11 * a22 - a12 * a12, c01 = a02 * a12 - a01 * a22, c02 = a01 * a12 - a02 * a11;
		double c11 = a00 * a22 - a02 * a02, c12 = a01 * a02 - a00 * a12, c22 = a00 * a11 - a01 * a01;
		double det = a00 * c00 + a01 * c01 + a02 * c02;
		double norm2 = a00 * a00 + a11 * a11 + a22 * a22 + 2 * (a01 * a01 + a02 * a02 + a12 * a12);
		double norm = std::sqrt(norm2);
		if (!(norm > 0) || !(std::fabs(det) > min_relative_determinant * norm2 * norm)) return false;
		double b0 = -q[3], b1 = -q[6], b2 = -q[8];
		out[0] = (c00 * b0 + c01 * b1 + c02 * b2) / det;
		out[1] = (c01 * b0 + c11 * b1 + c12 * b2) / det;
		out[2] = (c02 * b0 + c12 * b1 + c22 * b2) / det;
		return std::isfinite(out[0]) && std::isfinite(out[1]) && std::isfinite(out[2]);
	}
};

// A candidate collapse of edge (u, v), u < v, into position p, valid while both vertices keep their versions.
struct Candidate {
	double cost;
	uint32_t u, v;
	uint32_t version_u, version_v;
	double p[3];
};

// Orders the priority queue so that the cheapest candidate, then the lowest (u, v), comes out first.
struct CandidateAfter {
	bool operator()(const Candidate& a, const Candidate& b) const {
		if (a.cost != b.cost) return a.cost > b.cost;
		if (a.u != b.u) return a.u > b.u;
		return a.v > b.v;
	}
};

inline void sub3(const double a[3], const double b[3], double out[3]) {
	for (int k = 0; k < 3; k++) out[k] = a[k] - b[k];
}

inline void cross3(const double a[3], const double b[3], double out[3]) {
	out[0] = a[1] * b[2] - a[2] * b[1];
	out[1] = a[2] * b[0] - a[0] * b[2];
	out[2] = a[0] * b[1] - a[1] * b[0];
}

inline double dot3(const double a[3], const double b[3]) {
	return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

// The working mesh: positions, triangles with an alive flag, each vertex's triangles (dead ones are pruned
// lazily), quadrics and version counters.
class Decimator {
public:
	explicit Decimator(const ObjMesh& in) {
		if (in.indices.size() % 3 != 0) throw std::invalid_argument("decimate: index count is not a multiple of 3");
		size_t vertex_count = in.positions.size() / 3;
		// Work relative to the bounding box centre, where plane offsets and quadric terms stay small.
		double lo[3] = {0, 0, 0}, hi[3] = {0, 0, 0};
		for (size_t v = 0; v < vertex_count; v++)
			for (int k = 0; k < 3; k++) {
				double x = in.positions[3 * v + k];
				if (v == 0 || x < lo[k]) lo[k] = x;
				if (v == 0 || x > hi[k]) hi[k] = x;
			}
		for (int k = 0; k < 3; k++) origin_[k] = 0.5 * (lo[k] + hi[k]);
		positions_.resize(3 * vertex_count);
		for (size_t v = 0; v < vertex_count; v++)
			for (int k = 0; k < 3; k++) positions_[3 * v + k] = double(in.positions[3 * v + k]) - origin_[k];
		// Triangles with a repeated corner have no area and no orientation; they are dropped.
		for (size_t i = 0; i < in.indices.size(); i += 3) {
			uint32_t a = in.indices[i], b = in.indices[i + 1], c = in.indices[i + 2];
			if (a >= vertex_count || b >= vertex_count || c >= vertex_count)
				throw std::invalid_argument("decimate: vertex index out of range");
			if (a == b || b == c || c == a) continue;
			triangles_.push_back(a);
			triangles_.push_back(b);
			triangles_.push_back(c);
		}
		size_t triangle_count = triangles_.size() / 3;
		triangle_alive_.assign(triangle_count, 1);
		alive_triangles_ = triangle_count;
		vertex_triangles_.resize(vertex_count);
		for (size_t t = 0; t < triangle_count; t++)
			for (int j = 0; j < 3; j++) vertex_triangles_[triangles_[3 * t + j]].push_back(uint32_t(t));
		vertex_alive_.assign(vertex_count, 1);
		version_.assign(vertex_count, 0);
		retry_.assign(vertex_count, 0);
		build_quadrics();
		queue_initial_edges();
	}

	// Collapses edges until at most `target` triangles remain or no collapse is allowed.
	void run(size_t target) {
		while (alive_triangles_ > target && !queue_.empty()) {
			Candidate c = queue_.top();
			queue_.pop();
			if (!vertex_alive_[c.u] || !vertex_alive_[c.v]) continue;
			if (version_[c.u] != c.version_u || version_[c.v] != c.version_v) continue;
			if (!allowed(c.u, c.v, c.p)) {
				retry_[c.u] = 1;
				retry_[c.v] = 1;
				continue;
			}
			collapse(c.u, c.v, c.p);
		}
	}

	// The surviving triangles in their input order over the referenced vertices in their input order.
	ObjMesh result() const {
		ObjMesh out;
		size_t vertex_count = positions_.size() / 3;
		std::vector<uint32_t> remap(vertex_count, UINT32_MAX);
		for (size_t t = 0; t < triangle_alive_.size(); t++)
			if (triangle_alive_[t])
				for (int j = 0; j < 3; j++) remap[triangles_[3 * t + j]] = 0;
		uint32_t next = 0;
		for (size_t v = 0; v < vertex_count; v++) {
			if (remap[v] == UINT32_MAX) continue;
			remap[v] = next++;
			for (int k = 0; k < 3; k++) out.positions.push_back(float(positions_[3 * v + k] + origin_[k]));
		}
		out.indices.reserve(3 * alive_triangles_);
		for (size_t t = 0; t < triangle_alive_.size(); t++)
			if (triangle_alive_[t])
				for (int j = 0; j < 3; j++) out.indices.push_back(remap[triangles_[3 * t + j]]);
		out.polygons = out.indices.size() / 3;
		return out;
	}

private:
	double origin_[3] = {0, 0, 0};
	std::vector<double> positions_;   // 3 per vertex, relative to origin_
	std::vector<uint32_t> triangles_; // 3 per triangle
	std::vector<char> triangle_alive_;
	size_t alive_triangles_ = 0;
	std::vector<std::vector<uint32_t>> vertex_triangles_; // may still list dead triangles
	std::vector<char> vertex_alive_;
	std::vector<uint32_t> version_;
	std::vector<char> retry_; // 1: a collapse of one of this vertex's edges was refused; 2: being refreshed
	std::vector<Quadric> quadrics_;
	std::priority_queue<Candidate, std::vector<Candidate>, CandidateAfter> queue_;
	// Scratch space of allowed() and queue_edges().
	std::vector<uint32_t> ring_u_, ring_v_, common_, opposite_;

	const double* position(uint32_t v) const {
		return &positions_[3 * size_t(v)];
	}

	// Normal of triangle t (length = twice its area), with vertex `moved` placed at p if it is a corner.
	void normal(size_t t, uint32_t moved, const double* p, double out[3]) const {
		const double* c[3];
		for (int j = 0; j < 3; j++) {
			uint32_t v = triangles_[3 * t + j];
			c[j] = v == moved ? p : position(v);
		}
		double e1[3], e2[3];
		sub3(c[1], c[0], e1);
		sub3(c[2], c[0], e2);
		cross3(e1, e2, out);
	}

	// Area-weighted triangle planes, then the boundary planes: one for each edge used by exactly one triangle,
	// containing the edge and perpendicular to that triangle.
	void build_quadrics() {
		size_t vertex_count = positions_.size() / 3, triangle_count = triangles_.size() / 3;
		quadrics_.assign(vertex_count, Quadric());
		std::vector<std::pair<uint64_t, uint64_t>> keyed; // edge key (min << 32 | max), 3 * triangle + corner
		keyed.reserve(3 * triangle_count);
		for (size_t t = 0; t < triangle_count; t++) {
			double n[3];
			normal(t, UINT32_MAX, nullptr, n);
			double length = std::sqrt(dot3(n, n));
			if (length > 0) {
				for (int k = 0; k < 3; k++) n[k] /= length;
				double d = -dot3(n, position(triangles_[3 * t]));
				for (int j = 0; j < 3; j++) quadrics_[triangles_[3 * t + j]].add_plane(n, d, 0.5 * length);
			}
			for (int j = 0; j < 3; j++) {
				uint64_t a = triangles_[3 * t + j], b = triangles_[3 * t + (j + 1) % 3];
				keyed.emplace_back(std::min(a, b) << 32 | std::max(a, b), 3 * uint64_t(t) + uint64_t(j));
			}
		}
		std::sort(keyed.begin(), keyed.end());
		for (size_t i = 0; i < keyed.size();) {
			size_t j = i + 1;
			while (j < keyed.size() && keyed[j].first == keyed[i].first) j++;
			if (j == i + 1) {
				size_t t = size_t(keyed[i].second / 3);
				int corner = int(keyed[i].second % 3);
				uint32_t a = triangles_[3 * t + corner], b = triangles_[3 * t + (corner + 1) % 3];
				double n[3], e[3], m[3];
				normal(t, UINT32_MAX, nullptr, n);
				sub3(position(b), position(a), e);
				cross3(e, n, m);
				double length = std::sqrt(dot3(m, m));
				if (length > 0) {
					for (int k = 0; k < 3; k++) m[k] /= length;
					double d = -dot3(m, position(a));
					double w = boundary_weight * dot3(e, e);
					quadrics_[a].add_plane(m, d, w);
					quadrics_[b].add_plane(m, d, w);
				}
			}
			i = j;
		}
	}

	// Every edge once, in key order.
	void queue_initial_edges() {
		std::vector<uint64_t> keys;
		keys.reserve(triangles_.size());
		for (size_t i = 0; i < triangles_.size(); i += 3)
			for (int j = 0; j < 3; j++) {
				uint64_t a = triangles_[i + j], b = triangles_[i + (j + 1) % 3];
				keys.push_back(std::min(a, b) << 32 | std::max(a, b));
			}
		std::sort(keys.begin(), keys.end());
		keys.erase(std::unique(keys.begin(), keys.end()), keys.end());
		for (uint64_t key : keys) push(uint32_t(key >> 32), uint32_t(key & 0xffffffffu));
	}

	// Computes the collapse position and cost of edge (u, v) and queues it.
	void push(uint32_t a, uint32_t b) {
		uint32_t u = std::min(a, b), v = std::max(a, b);
		Quadric q = quadrics_[u];
		q.add(quadrics_[v]);
		const double* pu = position(u);
		const double* pv = position(v);
		double mid[3], e[3];
		for (int k = 0; k < 3; k++) mid[k] = 0.5 * (pu[k] + pv[k]);
		sub3(pv, pu, e);
		Candidate c;
		c.u = u;
		c.v = v;
		c.version_u = version_[u];
		c.version_v = version_[v];
		double best[3], offset[3];
		bool optimal = q.minimum(best);
		if (optimal) {
			sub3(best, mid, offset);
			optimal = dot3(offset, offset) <= dot3(e, e);
		}
		if (optimal) {
			for (int k = 0; k < 3; k++) c.p[k] = best[k];
			c.cost = q.error(best);
		} else {
			// Midpoint first, so that it wins ties against the endpoints.
			const double* choices[3] = {mid, pu, pv};
			c.cost = 0;
			for (int i = 0; i < 3; i++) {
				double cost = q.error(choices[i]);
				if (i == 0 || cost < c.cost) {
					c.cost = cost;
					for (int k = 0; k < 3; k++) c.p[k] = choices[i][k];
				}
			}
		}
		queue_.push(c);
	}

	// Drops dead triangles from v's list and writes the other two corners of each live one into `ring`
	// (a sorted list in which each neighbour appears once per shared triangle).
	void gather_ring(uint32_t v, std::vector<uint32_t>& ring) {
		std::vector<uint32_t>& list = vertex_triangles_[v];
		list.erase(std::remove_if(list.begin(), list.end(), [&](uint32_t t) { return !triangle_alive_[t]; }),
		           list.end());
		ring.clear();
		for (uint32_t t : list)
			for (int j = 0; j < 3; j++)
				if (triangles_[3 * size_t(t) + j] != v) ring.push_back(triangles_[3 * size_t(t) + j]);
		std::sort(ring.begin(), ring.end());
	}

	// Whether a neighbour appears only once in a ring from gather_ring, i.e. the vertex is on a boundary.
	static bool on_boundary(const std::vector<uint32_t>& ring) {
		for (size_t i = 0; i < ring.size();) {
			size_t j = i + 1;
			while (j < ring.size() && ring[j] == ring[i]) j++;
			if (j == i + 1) return true;
			i = j;
		}
		return false;
	}

	// Whether vertex `a` has a live triangle with corners x and y but not `other`.
	bool has_triangle(uint32_t a, uint32_t x, uint32_t y, uint32_t other) const {
		for (uint32_t t : vertex_triangles_[a]) {
			if (!triangle_alive_[t]) continue;
			const uint32_t* c = &triangles_[3 * size_t(t)];
			bool hx = c[0] == x || c[1] == x || c[2] == x, hy = c[0] == y || c[1] == y || c[2] == y;
			bool ho = c[0] == other || c[1] == other || c[2] == other;
			if (hx && hy && !ho) return true;
		}
		return false;
	}

	// The checks that keep the surface a manifold without new holes or folds.
	bool allowed(uint32_t u, uint32_t v, const double* p) {
		gather_ring(u, ring_u_);
		gather_ring(v, ring_v_);
		// The triangles on the edge and their third corners: one (boundary edge) or two distinct ones.
		opposite_.clear();
		for (uint32_t t : vertex_triangles_[u]) {
			const uint32_t* c = &triangles_[3 * size_t(t)];
			if (c[0] != v && c[1] != v && c[2] != v) continue;
			for (int j = 0; j < 3; j++)
				if (c[j] != u && c[j] != v) opposite_.push_back(c[j]);
		}
		if (opposite_.empty() || opposite_.size() > 2) return false;
		std::sort(opposite_.begin(), opposite_.end());
		if (opposite_.size() == 2 && opposite_[0] == opposite_[1]) return false;
		// Merging two boundary vertices across the interior would pinch the surface into a non-manifold vertex.
		if (opposite_.size() == 2 && on_boundary(ring_u_) && on_boundary(ring_v_)) return false;
		// Link condition: the common neighbours of u and v are exactly the opposite corners.
		common_.clear();
		std::set_intersection(ring_u_.begin(), ring_u_.end(), ring_v_.begin(), ring_v_.end(),
		                      std::back_inserter(common_));
		common_.erase(std::unique(common_.begin(), common_.end()), common_.end());
		if (common_ != opposite_) return false;
		// The edges of the link: for a tetrahedron, u and v both see the triangle of the two opposite corners.
		if (opposite_.size() == 2 && has_triangle(u, opposite_[0], opposite_[1], v) &&
		    has_triangle(v, opposite_[0], opposite_[1], u))
			return false;
		// A component made only of the edge's triangles would vanish.
		if (vertex_triangles_[u].size() + vertex_triangles_[v].size() == 2 * opposite_.size()) return false;
		// No remaining triangle may fold over or become degenerate.
		for (uint32_t w : {u, v}) {
			uint32_t other = w == u ? v : u;
			for (uint32_t t : vertex_triangles_[w]) {
				const uint32_t* c = &triangles_[3 * size_t(t)];
				if (c[0] == other || c[1] == other || c[2] == other) continue;
				double before[3], after[3];
				normal(t, UINT32_MAX, nullptr, before);
				normal(t, w, p, after);
				double before2 = dot3(before, before), after2 = dot3(after, after);
				if (!(after2 > 0)) return false;
				if (before2 > 0 && dot3(before, after) < min_normal_dot * std::sqrt(before2 * after2)) return false;
			}
		}
		return true;
	}

	// Merges v into u at position p, then queues u's edges again, and all edges of the neighbours that had a
	// refused collapse (their surroundings have just changed).
	void collapse(uint32_t u, uint32_t v, const double* p) {
		for (int k = 0; k < 3; k++) positions_[3 * size_t(u) + k] = p[k];
		quadrics_[u].add(quadrics_[v]);
		vertex_alive_[v] = 0;
		for (uint32_t t : vertex_triangles_[v]) {
			if (!triangle_alive_[t]) continue;
			uint32_t* c = &triangles_[3 * size_t(t)];
			if (c[0] == u || c[1] == u || c[2] == u) {
				triangle_alive_[t] = 0;
				alive_triangles_--;
				continue;
			}
			for (int j = 0; j < 3; j++)
				if (c[j] == v) c[j] = u;
			vertex_triangles_[u].push_back(t);
		}
		std::vector<uint32_t>().swap(vertex_triangles_[v]);
		version_[u]++;
		version_[v]++;
		gather_ring(u, ring_u_);
		ring_u_.erase(std::unique(ring_u_.begin(), ring_u_.end()), ring_u_.end());
		// Neighbours to refresh are marked 2 and get new versions first, so that each edge is queued once.
		for (uint32_t n : ring_u_)
			if (retry_[n]) {
				retry_[n] = 2;
				version_[n]++;
			}
		retry_[u] = 0;
		for (uint32_t n : ring_u_) push(u, n);
		for (uint32_t n : ring_u_) {
			if (retry_[n] != 2) continue;
			retry_[n] = 0;
			gather_ring(n, ring_v_);
			ring_v_.erase(std::unique(ring_v_.begin(), ring_v_.end()), ring_v_.end());
			for (uint32_t m : ring_v_)
				if (m != u && retry_[m] != 2) push(n, m);
		}
	}
};

} // namespace decimate_detail

// Decimates `in` (a closed or open triangle mesh, possibly with several components) to about `target`
// triangles by quadric edge collapses; returns the new mesh (unused vertices removed, polygons = triangle count).
// Interior collapses remove two triangles, so the result can have target - 1 triangles; it has more than
// `target` when every remaining collapse would break the surface. Triangles with a repeated corner are dropped.
inline ObjMesh decimate(const ObjMesh& in, size_t target) {
	decimate_detail::Decimator decimator(in);
	decimator.run(target);
	return decimator.result();
}

} // namespace skelfit_io
