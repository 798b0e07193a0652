// Small helpers shared by the test files: where the shared data lives, distances, fitting a mesh.
#pragma once
#include <dirent.h>
#include <sys/stat.h>

#include <algorithm>

#include <cmath>
#include <cstdlib>
#include <string>
#include <utility>
#include <vector>

#include "skelfit.hpp"

namespace skelfit_test {

// ../shared/data relative to the repository root (tests run from there), or $SKELFIT_DATA.
// Returns "" when the folder does not exist; callers then skip their case and say so.
inline std::string data_dir() {
	const char* env = std::getenv("SKELFIT_DATA");
	std::string dir = env && *env ? env : "../shared/data";
	struct stat st;
	if (stat(dir.c_str(), &st) != 0 || !S_ISDIR(st.st_mode)) return "";
	return dir;
}

inline bool file_exists(const std::string& path) {
	struct stat st;
	return stat(path.c_str(), &st) == 0 && S_ISREG(st.st_mode);
}

inline double distance(const float* a, const double* b) {
	double dx = a[0] - b[0], dy = a[1] - b[1], dz = a[2] - b[2];
	return std::sqrt(dx * dx + dy * dy + dz * dz);
}

inline double distance(const float* a, const float* b) {
	double dx = double(a[0]) - b[0], dy = double(a[1]) - b[1], dz = double(a[2]) - b[2];
	return std::sqrt(dx * dx + dy * dy + dz * dz);
}

// Distance from p to the segment a-b.
inline double segment_distance(const float* p, const double* a, const double* b) {
	double ab[3], ap[3], t = 0, len2 = 0;
	for (int k = 0; k < 3; ++k) {
		ab[k] = b[k] - a[k];
		ap[k] = p[k] - a[k];
		t += ab[k] * ap[k];
		len2 += ab[k] * ab[k];
	}
	t = len2 > 0 ? std::min(1.0, std::max(0.0, t / len2)) : 0;
	double d2 = 0;
	for (int k = 0; k < 3; ++k) d2 += (ap[k] - t * ab[k]) * (ap[k] - t * ab[k]);
	return std::sqrt(d2);
}

// Names NAME (sorted) of the NAME.obj files in dir that have a NAME.hanim.joints ground truth next to them.
inline std::vector<std::string> meshes_with_truth(const std::string& dir) {
	std::vector<std::string> names;
	if (DIR* d = opendir(dir.c_str())) {
		while (dirent* e = readdir(d)) {
			std::string n = e->d_name;
			if (n.size() > 4 && n.compare(n.size() - 4, 4, ".obj") == 0 &&
			    file_exists(dir + "/" + n.substr(0, n.size() - 4) + ".hanim.joints"))
				names.push_back(n.substr(0, n.size() - 4));
		}
		closedir(d);
	}
	std::sort(names.begin(), names.end());
	return names;
}

// Result of one skelfit_fit call with defaults for everything not given.
struct Fit {
	int32_t status = -1;
	uint32_t count = 0;
	skelfit_joint joints[SKELFIT_JOINT_COUNT] = {};
	skelfit_report report = {};
};

inline Fit fit(const std::vector<float>& positions, const std::vector<uint32_t>& indices,
               const skelfit_options* options = nullptr, const skelfit_input_joint* rough = nullptr,
               size_t rough_count = 0) {
	Fit f;
	f.report.struct_size = sizeof(skelfit_report);
	f.status = skelfit_fit(f.joints, SKELFIT_JOINT_COUNT, &f.count, indices.data(), indices.size(), positions.data(),
	                       positions.size() / 3, 3 * sizeof(float), rough, rough_count, options, &f.report);
	return f;
}

// The triangles nearest to `target` (by centroid), `fraction` of them, removed: one round patch hole.
inline std::vector<uint32_t> without_patch(const std::vector<float>& positions, const std::vector<uint32_t>& indices,
                                           const double target[3], double fraction) {
	const size_t n = indices.size() / 3;
	std::vector<std::pair<double, size_t>> by_distance;
	for (size_t t = 0; t < n; ++t) {
		double c[3] = {0, 0, 0};
		for (int k = 0; k < 3; ++k)
			for (int a = 0; a < 3; ++a) c[a] += positions[3 * indices[3 * t + size_t(k)] + size_t(a)] / 3;
		double d = 0;
		for (int a = 0; a < 3; ++a) d += (c[a] - target[a]) * (c[a] - target[a]);
		by_distance.emplace_back(d, t);
	}
	std::sort(by_distance.begin(), by_distance.end());
	std::vector<char> drop(n, 0);
	for (size_t i = 0; i < size_t(double(n) * fraction); ++i) drop[by_distance[i].second] = 1;
	std::vector<uint32_t> kept;
	for (size_t t = 0; t < n; ++t)
		if (!drop[t]) kept.insert(kept.end(), {indices[3 * t], indices[3 * t + 1], indices[3 * t + 2]});
	return kept;
}

} // namespace skelfit_test

namespace skelfit_test {

// A closed UV sphere (outward triangles) of `rings` x `segments`, centred at c.
inline void append_sphere(std::vector<float>& pos, std::vector<uint32_t>& idx, double cx, double cy, double cz,
                          double r, int rings = 16, int segments = 32) {
	const double pi = 3.14159265358979323846;
	uint32_t base = uint32_t(pos.size() / 3);
	pos.insert(pos.end(), {float(cx), float(cy + r), float(cz)});
	for (int i = 1; i < rings; ++i)
		for (int j = 0; j < segments; ++j) {
			double th = pi * i / rings, ph = 2 * pi * j / segments;
			pos.insert(pos.end(), {float(cx + r * std::sin(th) * std::cos(ph)), float(cy + r * std::cos(th)),
			                       float(cz + r * std::sin(th) * std::sin(ph))});
		}
	pos.insert(pos.end(), {float(cx), float(cy - r), float(cz)});
	uint32_t bottom = uint32_t(pos.size() / 3 - 1);
	auto ring = [&](int i, int j) { return base + 1 + uint32_t((i - 1) * segments + (j % segments)); };
	for (int j = 0; j < segments; ++j) idx.insert(idx.end(), {base, ring(1, j + 1), ring(1, j)});
	for (int i = 1; i + 1 < rings; ++i)
		for (int j = 0; j < segments; ++j) {
			idx.insert(idx.end(), {ring(i, j), ring(i, j + 1), ring(i + 1, j)});
			idx.insert(idx.end(), {ring(i, j + 1), ring(i + 1, j + 1), ring(i + 1, j)});
		}
	for (int j = 0; j < segments; ++j) idx.insert(idx.end(), {ring(rings - 1, j), ring(rings - 1, j + 1), bottom});
}

// Rotation matrix (row-major) about a unit axis by angle (radians).
inline void rotation_matrix(double ax, double ay, double az, double angle, double* R) {
	double n = std::sqrt(ax * ax + ay * ay + az * az);
	ax /= n;
	ay /= n;
	az /= n;
	double c = std::cos(angle), s = std::sin(angle), t = 1 - c;
	double m[9] = {t * ax * ax + c,      t * ax * ay - s * az, t * ax * az + s * ay,
	               t * ax * ay + s * az, t * ay * ay + c,      t * ay * az - s * ax,
	               t * ax * az - s * ay, t * ay * az + s * ax, t * az * az + c};
	for (int i = 0; i < 9; ++i) R[i] = m[i];
}

inline void apply(const double* R, double s, const double* t, const double* p, double* out) {
	for (int i = 0; i < 3; ++i) out[i] = s * (R[i * 3] * p[0] + R[i * 3 + 1] * p[1] + R[i * 3 + 2] * p[2]) + t[i];
}

} // namespace skelfit_test

namespace skelfit_test {

// Generalised winding number of point q with respect to a triangle mesh (sum of signed solid angles / 4 pi,
// Van Oosterom & Strackee): ~1 inside a closed outward mesh, ~0 outside.
inline double winding_number(const std::vector<float>& pos, const std::vector<uint32_t>& idx, const double* q) {
	double total = 0;
	for (size_t t = 0; t + 2 < idx.size(); t += 3) {
		double a[3], b[3], c[3];
		for (int k = 0; k < 3; ++k) {
			a[k] = pos[idx[t] * 3 + size_t(k)] - q[k];
			b[k] = pos[idx[t + 1] * 3 + size_t(k)] - q[k];
			c[k] = pos[idx[t + 2] * 3 + size_t(k)] - q[k];
		}
		double la = std::sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]);
		double lb = std::sqrt(b[0] * b[0] + b[1] * b[1] + b[2] * b[2]);
		double lc = std::sqrt(c[0] * c[0] + c[1] * c[1] + c[2] * c[2]);
		double det = a[0] * (b[1] * c[2] - b[2] * c[1]) - a[1] * (b[0] * c[2] - b[2] * c[0]) +
		             a[2] * (b[0] * c[1] - b[1] * c[0]);
		double ab = a[0] * b[0] + a[1] * b[1] + a[2] * b[2], bc = b[0] * c[0] + b[1] * c[1] + b[2] * c[2],
		       ca = c[0] * a[0] + c[1] * a[1] + c[2] * a[2];
		double den = la * lb * lc + ab * lc + bc * la + ca * lb;
		total += 2 * std::atan2(det, den);
	}
	return total / (4 * 3.14159265358979323846);
}

} // namespace skelfit_test

namespace skelfit_test {

// A closed axis-aligned box (12 outward triangles) from lo to hi.
inline void append_box(std::vector<float>& pos, std::vector<uint32_t>& idx, const float* lo, const float* hi) {
	uint32_t b = uint32_t(pos.size() / 3);
	for (int k = 0; k < 8; ++k)
		pos.insert(pos.end(), {(k & 1) ? hi[0] : lo[0], (k & 2) ? hi[1] : lo[1], (k & 4) ? hi[2] : lo[2]});
	const uint32_t f[12][3] = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
	                           {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
	for (const auto& t : f) idx.insert(idx.end(), {b + t[0], b + t[1], b + t[2]});
}

} // namespace skelfit_test
