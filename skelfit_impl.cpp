// skelfit - implementation. Copyright (c) 2026 the skelfit authors. MIT License.
//
// Rau & Brunnett, "Anatomically correct adaption of kinematic skeletons to virtual humans" (GRAPP 2010);
// section numbers (§3.1 ...) refer to that paper. DESIGN.md (in the project docs) maps the stages.
//
// [SECTION] index, in dependency order (lower sections never call higher ones):
//   [SECTION] config            constants, all lengths as fractions of body height H
//   [SECTION] arena             caller's allocator, RAII arena, growable buffers
//   [SECTION] linear algebra    vec2/vec3/mat3, symmetric 2x2/3x3 eigen-decomposition, PCA
//   [SECTION] banded solver     LU with partial pivoting on band matrices, cyclic tridiagonal
//   [SECTION] curves            interpolating cubic B-splines, Catmull-Rom, line and circle fits
//   [SECTION] mesh              validation, welding, degenerate triangles, components, body parts
//   [SECTION] sections          mesh∩plane and mesh∩sphere loops, loop measures, blobs, slicing index
//   [SECTION] prealign          frame detection and the transverse sweep that seeds the joints
//   [SECTION] body frame & head §3.1
//   [SECTION] torso & spine     §3.2
//   [SECTION] hips & limbs      §3.3: Plumber sphere slices, hips, shoulders, ankles, wrists, knees, elbows
//   [SECTION] report            filling the public report
//   [SECTION] public C API      validation and stage calls only
//   [SECTION] adaption          the caller's own skeleton placed in the fitted mesh: roles from names, placement

#include "skelfit.hpp"

// IEEE float semantics are part of the method: the boundary's NaN/infinity checks and the fit's comparisons,
// sorts and thresholds. -ffast-math (and -ffinite-math-only, MSVC /fp:fast) drop the NaN checks and reorder the
// arithmetic: spine joints moved by up to 106 mm and a NaN coordinate came out as COORDINATE_RANGE. An engine
// built with -ffast-math compiles this one file with -fno-fast-math (MSVC: /fp:precise).
#if defined(__FAST_MATH__) || (defined(__FINITE_MATH_ONLY__) && __FINITE_MATH_ONLY__) || defined(_M_FP_FAST)
#error "skelfit needs IEEE float semantics (NaN checks, float ordering): build this file with -fno-fast-math"
#endif

#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <stdio.h>

#include <algorithm>
#include <new>
#include <type_traits>

// [SECTION] config
namespace skelfit {

// Internal invariants: what a stage relies on that an earlier one guarantees. Checked where SKELFIT_CHECKS is
// defined (make config=debug and config=sanitize: every test runs with them), compiled out otherwise.
#ifdef SKELFIT_CHECKS
[[noreturn]] static void assert_failed(const char* condition, int line) {
	fprintf(stderr, "skelfit_impl.cpp:%d: internal invariant failed: %s\n", line, condition);
	abort();
}
#define SKELFIT_ASSERT(condition) ((condition) ? (void)0 : skelfit::assert_failed(#condition, __LINE__))
#else
#define SKELFIT_ASSERT(condition) ((void)0)
#endif

static const double kPi = 3.14159265358979323846;

// Transverse sweep of the pre-alignment: number of levels over the body height.
static const int kSweepLevels = 160;
// Limb tracing step of the pre-alignment, fraction of H.
static const double kTraceStep = 0.015;

// Anthropometric segment lengths as fractions of stature H, from Drillis & Contini (1966) as tabulated in
// D. A. Winter, "Biomechanics and Motor Control of Human Movement", 4th ed., Fig. 4.1.
static const double kUpperArmLength = 0.186; // shoulder -> elbow
static const double kForearmLength = 0.146;  // elbow -> wrist
static const double kHandLength = 0.108;     // wrist -> fingertip
static const double kAnkleHeight = 0.039;    // sole -> ankle centre
static const double kKneeHeight = 0.285;     // sole -> knee centre
static const double kHipHeight = 0.530;      // sole -> hip (greater trochanter level)
// Joint-centre to joint-centre segment lengths of de Leva (1996, J. Biomech. 29:1223), male / female: upper
// arm 281.7 / 275.1 mm, forearm 268.9 / 264.3 mm, thigh 422.2 / 368.5 mm, shank 434.0 / 432.3 mm. As ratios of
// the proximal segment to the whole limb (means of both sexes): arm 0.511, leg 0.476.
static const double kUpperArmRatio = 0.511;
static const double kThighRatio = 0.476;
static const double kHipAboveCrotch = 0.045; // hip joint centre above the crotch, fraction of H (see fit_hips)

} // namespace skelfit

// [SECTION] arena
namespace skelfit {

static void* default_allocate(void*, size_t size) {
	return malloc(size);
}
static void default_deallocate(void*, void* p) {
	free(p);
}

// Every allocation of one fit, freed together when the arena goes out of scope. A failed allocation sets
// `failed`; stages check it and return SKELFIT_ERROR_OUT_OF_MEMORY.
struct Arena {
	struct Header {
		Header* prev;
		Header* next;
		size_t size;
		size_t pad;
	};
	skelfit_allocator alloc;
	Header* head = nullptr;
	bool failed = false;
	size_t bytes = 0, peak = 0;

	explicit Arena(const skelfit_allocator* a) {
		if (a && a->allocate && a->deallocate) {
			alloc = *a;
		} else {
			alloc.allocate = default_allocate;
			alloc.deallocate = default_deallocate;
			alloc.user_data = nullptr;
		}
	}
	~Arena() {
		while (head) {
			Header* h = head;
			head = h->next;
			alloc.deallocate(alloc.user_data, h);
		}
	}
	Arena(const Arena&) = delete;
	Arena& operator=(const Arena&) = delete;

	void* allocate(size_t size) {
		if (failed || size > (SIZE_MAX >> 2)) {
			failed = true;
			return nullptr;
		}
		Header* h = static_cast<Header*>(alloc.allocate(alloc.user_data, size + sizeof(Header)));
		if (!h) {
			failed = true;
			return nullptr;
		}
		h->prev = nullptr;
		h->next = head;
		h->size = size;
		if (head) head->prev = h;
		head = h;
		bytes += size;
		peak = std::max(peak, bytes);
		return h + 1;
	}
	void release(void* p) {
		if (!p) return;
		Header* h = static_cast<Header*>(p) - 1;
		if (h->prev) h->prev->next = h->next;
		else head = h->next;
		if (h->next) h->next->prev = h->prev;
		bytes -= h->size;
		alloc.deallocate(alloc.user_data, h);
	}
};

// A growable array of trivially copyable T in an arena. On allocation failure it stops growing and the
// arena remembers the failure; push_back then drops elements, size() stays consistent.
template <typename T>
struct Buf {
	Arena* arena = nullptr;
	T* data = nullptr;
	size_t count = 0, capacity = 0;

	Buf() = default;
	explicit Buf(Arena& a) : arena(&a) {}
	~Buf() {
		if (arena) arena->release(data);
	}
	Buf(const Buf&) = delete;
	Buf& operator=(const Buf&) = delete;
	Buf(Buf&& o) noexcept : arena(o.arena), data(o.data), count(o.count), capacity(o.capacity) {
		o.data = nullptr;
		o.count = o.capacity = 0;
	}
	Buf& operator=(Buf&& o) noexcept {
		if (this != &o) {
			if (arena) arena->release(data);
			arena = o.arena;
			data = o.data;
			count = o.count;
			capacity = o.capacity;
			o.data = nullptr;
			o.count = o.capacity = 0;
		}
		return *this;
	}
	bool reserve(size_t n) {
		if (n <= capacity) return true;
		if (!arena) return false;
		size_t cap = std::max(n, capacity * 2 + 8);
		if (cap > SIZE_MAX / sizeof(T)) {
			arena->failed = true;
			return false;
		}
		T* p = static_cast<T*>(arena->allocate(cap * sizeof(T)));
		if (!p) return false;
		if (count) memcpy(static_cast<void*>(p), static_cast<const void*>(data), count * sizeof(T));
		arena->release(data);
		data = p;
		capacity = cap;
		return true;
	}
	bool resize(size_t n) {
		if (!reserve(n)) return false;
		if (n > count) memset(static_cast<void*>(data + count), 0, (n - count) * sizeof(T));
		count = n;
		return true;
	}
	// resize without zeroing the new elements, for a buffer written in full next.
	bool grow(size_t n) {
		if (!reserve(n)) return false;
		count = n;
		return true;
	}
	bool push_back(const T& v) {
		if (count == capacity && !reserve(count + 1)) return false;
		data[count++] = v;
		return true;
	}
	void clear() {
		count = 0;
	}
	size_t size() const {
		return count;
	}
	bool empty() const {
		return count == 0;
	}
	T& operator[](size_t i) {
		return data[i];
	}
	const T& operator[](size_t i) const {
		return data[i];
	}
	T* begin() {
		return data;
	}
	T* end() {
		return data + count;
	}
	const T* begin() const {
		return data;
	}
	const T* end() const {
		return data + count;
	}
	T& back() {
		return data[count - 1];
	}
};

// n value-initialised objects of T in the arena, released with the box: what would make a large stack frame (a
// fit's stack stays under 16 KB, see skelfit.hpp) lives here. T needs no destructor. `ok` is false when the
// arena failed.
template <typename T>
struct ArenaBox {
	static_assert(std::is_trivially_destructible<T>::value, "ArenaBox runs no destructor");
	Buf<T> buf;
	bool ok = false;
	explicit ArenaBox(Arena& a, size_t n = 1) : buf(a) {
		if (!buf.reserve(n)) return;
		for (size_t i = 0; i < n; ++i) new (buf.data + i) T();
		buf.count = n;
		ok = true;
	}
	T& operator*() {
		return buf.data[0];
	}
	T& operator[](size_t i) {
		return buf.data[i];
	}
	T* get() {
		return buf.data;
	}
};

} // namespace skelfit

// [SECTION] linear algebra
namespace skelfit {

struct Vec2 {
	double x = 0, y = 0;
	Vec2() = default;
	Vec2(double x_, double y_) : x(x_), y(y_) {}
};
inline Vec2 operator+(Vec2 a, Vec2 b) {
	return Vec2(a.x + b.x, a.y + b.y);
}
inline Vec2 operator-(Vec2 a, Vec2 b) {
	return Vec2(a.x - b.x, a.y - b.y);
}
inline Vec2 operator*(Vec2 a, double s) {
	return Vec2(a.x * s, a.y * s);
}
inline Vec2 lerp2(Vec2 a, Vec2 b, double t) {
	return a + (b - a) * t;
}
inline double dot(Vec2 a, Vec2 b) {
	return a.x * b.x + a.y * b.y;
}
inline double cross(Vec2 a, Vec2 b) {
	return a.x * b.y - a.y * b.x;
}
inline double length(Vec2 a) {
	return sqrt(dot(a, a));
}

struct Vec3 {
	double x = 0, y = 0, z = 0;
	Vec3() = default;
	Vec3(double x_, double y_, double z_) : x(x_), y(y_), z(z_) {}
	double operator[](int i) const {
		return i == 0 ? x : (i == 1 ? y : z);
	}
	double& operator[](int i) {
		return i == 0 ? x : (i == 1 ? y : z);
	}
};
inline Vec3 operator+(Vec3 a, Vec3 b) {
	return Vec3(a.x + b.x, a.y + b.y, a.z + b.z);
}
inline Vec3 operator-(Vec3 a, Vec3 b) {
	return Vec3(a.x - b.x, a.y - b.y, a.z - b.z);
}
inline Vec3 operator-(Vec3 a) {
	return Vec3(-a.x, -a.y, -a.z);
}
inline Vec3 operator*(Vec3 a, double s) {
	return Vec3(a.x * s, a.y * s, a.z * s);
}
inline Vec3 operator*(double s, Vec3 a) {
	return Vec3(a.x * s, a.y * s, a.z * s);
}
inline Vec3& operator+=(Vec3& a, Vec3 b) {
	a = a + b;
	return a;
}
inline double dot(Vec3 a, Vec3 b) {
	return a.x * b.x + a.y * b.y + a.z * b.z;
}
inline Vec3 cross(Vec3 a, Vec3 b) {
	return Vec3(a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x);
}
inline double length(Vec3 a) {
	return sqrt(dot(a, a));
}
inline double distance(Vec3 a, Vec3 b) {
	return length(a - b);
}
inline Vec3 normalize(Vec3 a) {
	double l = length(a);
	return l > 0 ? a * (1.0 / l) : Vec3(0, 0, 0);
}
inline Vec3 lerp(Vec3 a, Vec3 b, double t) {
	return a + (b - a) * t;
}
// Component of v orthogonal to the unit vector n.
inline Vec3 reject(Vec3 v, Vec3 n) {
	return v - n * dot(v, n);
}
// Any unit vector orthogonal to the unit vector n (deterministic).
inline Vec3 any_orthogonal(Vec3 n) {
	Vec3 a = fabs(n.x) < 0.6 ? Vec3(1, 0, 0) : (fabs(n.y) < 0.6 ? Vec3(0, 1, 0) : Vec3(0, 0, 1));
	return normalize(reject(a, n));
}

// Row-major 3x3 matrix.
struct Mat3 {
	double m[3][3] = {{0, 0, 0}, {0, 0, 0}, {0, 0, 0}};
	static Mat3 identity() {
		Mat3 r;
		r.m[0][0] = r.m[1][1] = r.m[2][2] = 1;
		return r;
	}
	Vec3 col(int j) const {
		return Vec3(m[0][j], m[1][j], m[2][j]);
	}
};
inline Vec3 operator*(const Mat3& a, Vec3 v) {
	return Vec3(a.m[0][0] * v.x + a.m[0][1] * v.y + a.m[0][2] * v.z,
	            a.m[1][0] * v.x + a.m[1][1] * v.y + a.m[1][2] * v.z,
	            a.m[2][0] * v.x + a.m[2][1] * v.y + a.m[2][2] * v.z);
}

// Eigen-decomposition of the symmetric 2x2 matrix [[a, b], [b, c]]: values[0] >= values[1], unit vectors.
// Closed form; for a repeated eigenvalue the vectors are the coordinate axes.
struct Eigen2 {
	double values[2];
	Vec2 vectors[2];
};
inline Eigen2 eigen_symmetric2(double a, double b, double c) {
	Eigen2 r;
	double mean = 0.5 * (a + c), diff = 0.5 * (a - c);
	double radius = sqrt(diff * diff + b * b);
	r.values[0] = mean + radius;
	r.values[1] = mean - radius;
	if (radius <= 1e-300 || radius <= 1e-15 * (fabs(mean) + radius)) {
		r.vectors[0] = Vec2(1, 0);
		r.vectors[1] = Vec2(0, 1);
		return r;
	}
	// Angle of the major axis: tan(2θ) = 2b / (a - c).
	double theta = 0.5 * atan2(b, diff);
	r.vectors[0] = Vec2(cos(theta), sin(theta));
	r.vectors[1] = Vec2(-sin(theta), cos(theta));
	return r;
}

// Eigen-decomposition of a symmetric 3x3 matrix by cyclic Jacobi rotations: values sorted descending,
// vectors[i] the unit eigenvector of values[i], right-handed (v0 x v1 = v2).
struct Eigen3 {
	double values[3];
	Vec3 vectors[3];
};
static Eigen3 eigen_symmetric3(const Mat3& input) {
	double a[3][3], v[3][3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
	for (int i = 0; i < 3; ++i)
		for (int j = 0; j < 3; ++j) a[i][j] = 0.5 * (input.m[i][j] + input.m[j][i]);
	for (int sweep = 0; sweep < 64; ++sweep) {
		double off = a[0][1] * a[0][1] + a[0][2] * a[0][2] + a[1][2] * a[1][2];
		double diag = a[0][0] * a[0][0] + a[1][1] * a[1][1] + a[2][2] * a[2][2];
		if (off <= 1e-30 * diag || off == 0) break;
		for (int p = 0; p < 2; ++p)
			for (int q = p + 1; q < 3; ++q) {
				if (a[p][q] == 0) continue;
				// Rotation that zeroes a[p][q] (Golub & Van Loan, Algorithm 8.4.1).
				double tau = (a[q][q] - a[p][p]) / (2 * a[p][q]);
				double t = (tau >= 0 ? 1 : -1) / (fabs(tau) + sqrt(1 + tau * tau));
				double c = 1 / sqrt(1 + t * t), s = t * c;
				for (int k = 0; k < 3; ++k) {
					double akp = a[k][p], akq = a[k][q];
					a[k][p] = c * akp - s * akq;
					a[k][q] = s * akp + c * akq;
				}
				for (int k = 0; k < 3; ++k) {
					double apk = a[p][k], aqk = a[q][k];
					a[p][k] = c * apk - s * aqk;
					a[q][k] = s * apk + c * aqk;
				}
				for (int k = 0; k < 3; ++k) {
					double vkp = v[k][p], vkq = v[k][q];
					v[k][p] = c * vkp - s * vkq;
					v[k][q] = s * vkp + c * vkq;
				}
			}
	}
	int order[3] = {0, 1, 2};
	for (int i = 0; i < 3; ++i)
		for (int j = i + 1; j < 3; ++j)
			if (a[order[j]][order[j]] > a[order[i]][order[i]]) std::swap(order[i], order[j]);
	Eigen3 r;
	for (int i = 0; i < 3; ++i) {
		r.values[i] = a[order[i]][order[i]];
		r.vectors[i] = normalize(Vec3(v[0][order[i]], v[1][order[i]], v[2][order[i]]));
	}
	if (dot(cross(r.vectors[0], r.vectors[1]), r.vectors[2]) < 0) r.vectors[2] = -r.vectors[2];
	return r;
}

// Weighted principal component analysis of 3D points.
struct Pca3 {
	Vec3 mean;
	Eigen3 eigen;
	double weight = 0;
};
// Weighted PCA of n points that point(i, p, w) gives (twice each, the same both times: mean, then covariance).
template <typename Point>
static Pca3 pca3_of(size_t n, Point point) {
	Pca3 r;
	double w = 0;
	Vec3 m, p;
	double wi;
	for (size_t i = 0; i < n; ++i) {
		point(i, p, wi);
		m += p * wi;
		w += wi;
	}
	if (w <= 0) {
		r.eigen = eigen_symmetric3(Mat3());
		return r;
	}
	m = m * (1.0 / w);
	Mat3 c;
	for (size_t i = 0; i < n; ++i) {
		point(i, p, wi);
		wi = wi / w;
		Vec3 d = p - m;
		for (int a = 0; a < 3; ++a)
			for (int b = 0; b < 3; ++b) c.m[a][b] += wi * d[a] * d[b];
	}
	r.mean = m;
	r.eigen = eigen_symmetric3(c);
	r.weight = w;
	return r;
}
static Pca3 pca3(const Vec3* points, const double* weights, size_t n) {
	return pca3_of(n, [&](size_t i, Vec3& p, double& w) {
		p = points[i];
		w = weights ? weights[i] : 1.0;
	});
}

} // namespace skelfit

// [SECTION] banded solver
namespace skelfit {

// Solves the N x N system whose augmented matrix [A | b] is m (m is overwritten) by Gaussian elimination with
// partial pivoting; false for a (numerically) singular A.
template <int N>
static bool solve_small(double (*m)[N + 1], double* x) {
	double scale = 0;
	for (int r = 0; r < N; ++r)
		for (int c = 0; c < N; ++c) scale = std::max(scale, fabs(m[r][c]));
	if (!(scale > 0)) return false;
	for (int c = 0; c < N; ++c) {
		int p = c;
		for (int r = c + 1; r < N; ++r)
			if (fabs(m[r][c]) > fabs(m[p][c])) p = r;
		if (!(fabs(m[p][c]) > 1e-12 * scale)) return false;
		for (int k = 0; k <= N; ++k) std::swap(m[c][k], m[p][k]);
		for (int r = c + 1; r < N; ++r) {
			double f = m[r][c] / m[c][c];
			for (int k = c; k <= N; ++k) m[r][k] -= f * m[c][k];
		}
	}
	for (int r = N - 1; r >= 0; --r) {
		double v = m[r][N];
		for (int k = r + 1; k < N; ++k) v -= m[r][k] * x[k];
		x[r] = v / m[r][r];
	}
	return true;
}

static bool solve3(double m[3][4], double x[3]) {
	return solve_small<3>(m, x);
}

// Solves A x = b in place (b becomes x) for an n x n band matrix with kl sub- and ku super-diagonals,
// by Gaussian elimination with partial pivoting. `band` holds row i at band[i * W + (j - i + kl)] for
// j - i in [-kl, ku], with W = 2 kl + ku + 1 (the extra kl columns take the pivoting fill-in; zero them).
// Returns false for a (numerically) singular matrix.
static bool solve_banded(double* band, int n, int kl, int ku, double* b) {
	const int W = 2 * kl + ku + 1;
	auto at = [&](int i, int j) -> double& { return band[size_t(i) * size_t(W) + size_t(j - i + kl)]; };
	double scale = 0;
	for (int i = 0; i < n * W; ++i) scale = std::max(scale, fabs(band[i]));
	if (!(scale > 0)) return false;
	for (int k = 0; k < n; ++k) {
		int last_row = std::min(n - 1, k + kl), last_col = std::min(n - 1, k + ku + kl);
		int p = k;
		for (int r = k + 1; r <= last_row; ++r)
			if (fabs(at(r, k)) > fabs(at(p, k))) p = r;
		if (fabs(at(p, k)) <= 1e-14 * scale) return false;
		if (p != k) {
			for (int c = k; c <= last_col; ++c) {
				// Entries of row p beyond p + ku + kl are structurally zero.
				double tk = at(k, c);
				double tp = (c - p <= ku + kl) ? at(p, c) : 0.0;
				at(k, c) = tp;
				if (c - p <= ku + kl) at(p, c) = tk;
			}
			std::swap(b[k], b[p]);
		}
		for (int r = k + 1; r <= last_row; ++r) {
			double f = at(r, k) / at(k, k);
			if (f == 0) continue;
			for (int c = k; c <= last_col; ++c) at(r, c) -= f * at(k, c);
			b[r] -= f * b[k];
		}
	}
	for (int k = n - 1; k >= 0; --k) {
		double s = b[k];
		int last_col = std::min(n - 1, k + ku + kl);
		for (int c = k + 1; c <= last_col; ++c) s -= at(k, c) * b[c];
		b[k] = s / at(k, k);
	}
	return true;
}

// Builds band storage for solve_banded: W = 2 kl + ku + 1 doubles per row, zeroed.
static bool band_alloc(Buf<double>& band, int n, int kl, int ku) {
	return band.resize(size_t(n) * size_t(2 * kl + ku + 1)) &&
	       (memset(band.data, 0, band.size() * sizeof(double)), true);
}
inline double& band_at(Buf<double>& band, int kl, int ku, int i, int j) {
	return band[size_t(i) * size_t(2 * kl + ku + 1) + size_t(j - i + kl)];
}

// Solves the cyclic tridiagonal system  sub[i] x[i-1] + diag[i] x[i] + sup[i] x[i+1] = rhs[i]  (indices mod n)
// with the Sherman-Morrison formula on top of solve_banded. rhs becomes x. n >= 3.
static bool solve_cyclic_tridiagonal(Arena& arena, const double* sub, const double* diag, const double* sup,
                                     double* rhs, int n) {
	Buf<double> band(arena), u(arena);
	if (!band_alloc(band, n, 1, 1) || !u.resize(size_t(n))) return false;
	// A = T + u v^T with u = (gamma, 0..0, sup[n-1]) and v = (1, 0..0, sub[0] / gamma).
	double gamma = diag[0] != 0 ? -diag[0] : -1.0; // any nonzero gamma works; -diag[0] keeps T well scaled
	for (int i = 0; i < n; ++i) {
		double d = diag[i];
		if (i == 0) d -= gamma;
		if (i == n - 1) d -= sub[0] * sup[n - 1] / gamma;
		band_at(band, 1, 1, i, i) = d;
		if (i > 0) band_at(band, 1, 1, i, i - 1) = sub[i];
		if (i < n - 1) band_at(band, 1, 1, i, i + 1) = sup[i];
	}
	u[0] = gamma;
	u[size_t(n - 1)] = sup[n - 1];
	Buf<double> band2(arena);
	if (!band2.resize(band.size())) return false;
	memcpy(band2.data, band.data, band.size() * sizeof(double));
	if (!solve_banded(band.data, n, 1, 1, rhs) || !solve_banded(band2.data, n, 1, 1, u.data)) return false;
	double vy = rhs[0] + sub[0] / gamma * rhs[n - 1];
	double vz = u[0] + sub[0] / gamma * u[size_t(n - 1)];
	if (fabs(1 + vz) < 1e-300) return false;
	double f = vy / (1 + vz);
	for (int i = 0; i < n; ++i) rhs[i] -= f * u[size_t(i)];
	return true;
}

} // namespace skelfit

// [SECTION] curves
namespace skelfit {

// Uniform cubic B-spline interpolating its data points: data point i is reached at parameter u = i.
// Open curves use the end conditions C(-1) = 2 C(0) - C(1) and C(n) = 2 C(n-1) - C(n-2), which make the
// end control points equal the end data points; closed curves are periodic. Values are Vec3 so that a
// scalar triple (perimeter, diameters) can share the machinery of positions.
struct BSpline {
	Buf<Vec3> control;
	bool closed = false;

	size_t size() const {
		return control.size();
	}
	double max_parameter() const {
		return closed ? double(control.size()) : double(control.size()) - 1;
	}

	Vec3 ctrl(long i) const {
		long n = long(control.size());
		if (closed) return control[size_t(((i % n) + n) % n)];
		if (i < 0) return control[0] * 2.0 - control[n > 1 ? 1 : 0];
		if (i >= n) return control[size_t(n - 1)] * 2.0 - control[size_t(n > 1 ? n - 2 : 0)];
		return control[size_t(i)];
	}
	// Position (order 0), first (1) or second (2) derivative with respect to u.
	Vec3 evaluate(double u, int order = 0) const {
		if (control.empty()) return Vec3();
		if (control.size() == 1) return order == 0 ? control[0] : Vec3();
		double umax = max_parameter();
		if (closed) u = u - floor(u / umax) * umax;
		else u = std::min(std::max(u, 0.0), umax);
		long seg = long(floor(u));
		if (!closed && seg >= long(control.size()) - 1) seg = long(control.size()) - 2;
		if (closed && seg >= long(control.size())) seg = long(control.size()) - 1;
		double t = u - double(seg);
		Vec3 p0 = ctrl(seg - 1), p1 = ctrl(seg), p2 = ctrl(seg + 1), p3 = ctrl(seg + 2);
		double b0, b1, b2, b3;
		if (order == 0) {
			double s = 1 - t;
			b0 = s * s * s / 6;
			b1 = (3 * t * t * t - 6 * t * t + 4) / 6;
			b2 = (-3 * t * t * t + 3 * t * t + 3 * t + 1) / 6;
			b3 = t * t * t / 6;
		} else if (order == 1) {
			b0 = -(1 - t) * (1 - t) / 2;
			b1 = (3 * t * t - 4 * t) / 2;
			b2 = (-3 * t * t + 2 * t + 1) / 2;
			b3 = t * t / 2;
		} else {
			b0 = 1 - t;
			b1 = 3 * t - 2;
			b2 = -3 * t + 1;
			b3 = t;
		}
		return p0 * b0 + p1 * b1 + p2 * b2 + p3 * b3;
	}
	// Curvature |r' x r''| / |r'|^3 at u.
	double curvature(double u) const {
		Vec3 d1 = evaluate(u, 1), d2 = evaluate(u, 2);
		double l = length(d1);
		return l > 0 ? length(cross(d1, d2)) / (l * l * l) : 0.0;
	}
};

// Interpolating uniform cubic B-spline through n points: (C(i-1) + 4 C(i) + C(i+1)) / 6 = P(i).
// The open system is tridiagonal (solved with solve_banded), the closed one cyclic tridiagonal.
inline bool bspline_interpolate(Arena& arena, const Vec3* points, size_t n, bool closed, BSpline& out) {
	out.control = Buf<Vec3>(arena);
	out.closed = closed && n >= 3;
	if (n == 0 || !out.control.resize(n)) return false;
	if (n <= 2) {
		for (size_t i = 0; i < n; ++i) out.control[i] = points[i];
		return true;
	}
	int m = int(n);
	Buf<double> rhs(arena);
	if (!rhs.resize(n)) return false;
	for (int axis = 0; axis < 3; ++axis) {
		if (out.closed) {
			Buf<double> sub(arena), diag(arena), sup(arena);
			if (!sub.resize(n) || !diag.resize(n) || !sup.resize(n)) return false;
			for (int i = 0; i < m; ++i) {
				sub[size_t(i)] = sup[size_t(i)] = 1.0 / 6;
				diag[size_t(i)] = 4.0 / 6;
				rhs[size_t(i)] = points[i][axis];
			}
			if (!solve_cyclic_tridiagonal(arena, sub.data, diag.data, sup.data, rhs.data, m)) return false;
		} else {
			Buf<double> band(arena);
			if (!band_alloc(band, m, 1, 1)) return false;
			for (int i = 0; i < m; ++i) {
				rhs[size_t(i)] = points[i][axis];
				if (i == 0 || i == m - 1) {
					band_at(band, 1, 1, i, i) = 1; // end conditions: C(0) = P(0), C(n-1) = P(n-1)
					continue;
				}
				band_at(band, 1, 1, i, i - 1) = 1.0 / 6;
				band_at(band, 1, 1, i, i) = 4.0 / 6;
				band_at(band, 1, 1, i, i + 1) = 1.0 / 6;
			}
			if (!solve_banded(band.data, m, 1, 1, rhs.data)) return false;
		}
		for (size_t i = 0; i < n; ++i) out.control[i][axis] = rhs[i];
	}
	return true;
}

// Catmull-Rom spline through points with knot spacing |P(i+1) - P(i)|^alpha: alpha 0 uniform, 0.5 centripetal,
// 1 chordal. Each segment is converted into its exact cubic Hermite form (tangents of the non-uniform
// Catmull-Rom / Barry-Goldman construction), so derivatives are analytic. The ends use mirrored phantom points.
struct CatmullRom {
	Buf<Vec3> points;
	Buf<double> knots; // knots[i] = parameter of points[i]

	double t_begin() const {
		return knots.empty() ? 0 : knots[0];
	}
	double t_end() const {
		return knots.empty() ? 0 : knots[knots.size() - 1];
	}

	// Position, first or second derivative with respect to the knot parameter t.
	Vec3 evaluate(double t, int order = 0) const {
		size_t n = points.size();
		if (n == 0) return Vec3();
		if (n == 1) return order == 0 ? points[0] : Vec3();
		t = std::min(std::max(t, t_begin()), t_end());
		size_t i = 0;
		while (i + 2 < n && t > knots[i + 1]) ++i;
		Vec3 p1 = points[i], p2 = points[i + 1];
		double t1 = knots[i], t2 = knots[i + 1];
		double dt = t2 - t1;
		if (!(dt > 0)) return order == 0 ? p1 : Vec3();
		// Phantom neighbours mirror the end segments; their knot spacing mirrors too.
		Vec3 p0 = i > 0 ? points[i - 1] : p1 * 2.0 - p2;
		double t0 = i > 0 ? knots[i - 1] : t1 - dt;
		Vec3 p3 = i + 2 < n ? points[i + 2] : p2 * 2.0 - p1;
		double t3 = i + 2 < n ? knots[i + 2] : t2 + dt;
		if (!(t1 - t0 > 0)) t0 = t1 - dt;
		if (!(t3 - t2 > 0)) t3 = t2 + dt;
		// Tangents (derivatives w.r.t. t) of the non-uniform Catmull-Rom spline at p1 and p2.
		Vec3 m1 = (p1 - p0) * (1 / (t1 - t0)) - (p2 - p0) * (1 / (t2 - t0)) + (p2 - p1) * (1 / dt);
		Vec3 m2 = (p2 - p1) * (1 / dt) - (p3 - p1) * (1 / (t3 - t1)) + (p3 - p2) * (1 / (t3 - t2));
		m1 = m1 * dt;
		m2 = m2 * dt;
		double s = (t - t1) / dt;
		double h00, h10, h01, h11;
		if (order == 0) {
			h00 = 2 * s * s * s - 3 * s * s + 1;
			h10 = s * s * s - 2 * s * s + s;
			h01 = -2 * s * s * s + 3 * s * s;
			h11 = s * s * s - s * s;
			return p1 * h00 + m1 * h10 + p2 * h01 + m2 * h11;
		}
		if (order == 1) {
			h00 = 6 * s * s - 6 * s;
			h10 = 3 * s * s - 4 * s + 1;
			h01 = -6 * s * s + 6 * s;
			h11 = 3 * s * s - 2 * s;
			return (p1 * h00 + m1 * h10 + p2 * h01 + m2 * h11) * (1 / dt);
		}
		h00 = 12 * s - 6;
		h10 = 6 * s - 4;
		h01 = -12 * s + 6;
		h11 = 6 * s - 2;
		return (p1 * h00 + m1 * h10 + p2 * h01 + m2 * h11) * (1 / (dt * dt));
	}
	double curvature(double t) const {
		Vec3 d1 = evaluate(t, 1), d2 = evaluate(t, 2);
		double l = length(d1);
		return l > 0 ? length(cross(d1, d2)) / (l * l * l) : 0.0;
	}
};

inline bool catmull_rom_build(Arena& arena, const Vec3* pts, size_t n, double alpha, CatmullRom& out) {
	out.points = Buf<Vec3>(arena);
	out.knots = Buf<double>(arena);
	if (!out.points.resize(n) || !out.knots.resize(n)) return false;
	double t = 0;
	for (size_t i = 0; i < n; ++i) {
		if (i > 0) {
			double d = distance(pts[i], pts[i - 1]);
			t += alpha == 0 ? 1.0 : pow(d, alpha);
		}
		out.points[i] = pts[i];
		out.knots[i] = t;
	}
	return true;
}

// Least-squares line through weighted points: a point on it (the weighted mean) and a unit direction.
struct Line3 {
	Vec3 point, direction;
};
inline Line3 fit_line(const Vec3* points, const double* weights, size_t n) {
	Pca3 p = pca3(points, weights, n);
	Line3 l;
	l.point = p.mean;
	l.direction = p.eigen.vectors[0];
	return l;
}

// Least-squares circle through 2D points: algebraic (Kasa) fit, refined by Gauss-Newton on the geometric
// distances. Returns false for fewer than 3 points or collinear input.
struct Circle2 {
	Vec2 center;
	double radius = 0;
};
inline bool fit_circle(const Vec2* p, size_t n, Circle2& out) {
	if (n < 3) return false;
	Vec2 m;
	for (size_t i = 0; i < n; ++i) m = m + p[i];
	m = m * (1.0 / double(n));
	// Kasa: minimise sum (x^2 + y^2 + D x + E y + F)^2 in coordinates centred on the mean.
	double sxx = 0, sxy = 0, syy = 0, sxz = 0, syz = 0, sz = 0;
	for (size_t i = 0; i < n; ++i) {
		Vec2 d = p[i] - m;
		double z = d.x * d.x + d.y * d.y;
		sxx += d.x * d.x;
		sxy += d.x * d.y;
		syy += d.y * d.y;
		sxz += d.x * z;
		syz += d.y * z;
		sz += z;
	}
	double det = sxx * syy - sxy * sxy;
	double scale = sxx + syy;
	if (!(scale > 0) || fabs(det) <= 1e-12 * scale * scale) return false;
	// Normal equations for centre c: [sxx sxy; sxy syy] c = 0.5 [sxz; syz].
	Vec2 c((0.5 * sxz * syy - 0.5 * syz * sxy) / det, (0.5 * syz * sxx - 0.5 * sxz * sxy) / det);
	double r = sqrt(std::max(0.0, dot(c, c) + sz / double(n)));
	// Gauss-Newton on residuals |p - c| - r.
	for (int it = 0; it < 20; ++it) {
		double a[3][3] = {{0, 0, 0}, {0, 0, 0}, {0, 0, 0}}, g[3] = {0, 0, 0};
		for (size_t i = 0; i < n; ++i) {
			Vec2 d = (p[i] - m) - c;
			double l = length(d);
			if (l <= 0) continue;
			double j[3] = {-d.x / l, -d.y / l, -1};
			double res = l - r;
			for (int u = 0; u < 3; ++u) {
				g[u] += j[u] * res;
				for (int v = 0; v < 3; ++v) a[u][v] += j[u] * j[v];
			}
		}
		// Solve the 3x3 system a * delta = -g by Cramer's rule.
		double d0 = a[0][0] * (a[1][1] * a[2][2] - a[1][2] * a[2][1]) -
		            a[0][1] * (a[1][0] * a[2][2] - a[1][2] * a[2][0]) +
		            a[0][2] * (a[1][0] * a[2][1] - a[1][1] * a[2][0]);
		if (fabs(d0) < 1e-300) break;
		double delta[3];
		for (int k = 0; k < 3; ++k) {
			double b[3][3];
			for (int u = 0; u < 3; ++u)
				for (int v = 0; v < 3; ++v) b[u][v] = v == k ? -g[u] : a[u][v];
			delta[k] =
			    (b[0][0] * (b[1][1] * b[2][2] - b[1][2] * b[2][1]) - b[0][1] * (b[1][0] * b[2][2] - b[1][2] * b[2][0]) +
			     b[0][2] * (b[1][0] * b[2][1] - b[1][1] * b[2][0])) /
			    d0;
		}
		c = c + Vec2(delta[0], delta[1]);
		r += delta[2];
		if (fabs(delta[0]) + fabs(delta[1]) + fabs(delta[2]) < 1e-13 * (r + 1e-300)) break;
	}
	out.center = c + m;
	out.radius = fabs(r);
	return true;
}

} // namespace skelfit

// [SECTION] mesh
namespace skelfit {

struct CutIndex;

// Vertex positions kept as floats and read as Vec3. Every vertex is an input position (single precision), so nothing
// is rounded: the fit computes as with doubles, and the whole-mesh passes, bound by these loads, read half the bytes.
struct Positions {
	Buf<float> xyz;
	Positions() = default;
	explicit Positions(Arena& a) : xyz(a) {}
	size_t size() const {
		return xyz.size() / 3;
	}
	Vec3 operator[](size_t i) const {
		const float* p = xyz.data + 3 * i;
		return Vec3(p[0], p[1], p[2]);
	}
	bool push_back(Vec3 p) {
		if (!xyz.reserve(xyz.size() + 3)) return false;
		float* q = xyz.data + xyz.count;
		q[0] = float(p.x), q[1] = float(p.y), q[2] = float(p.z);
		xyz.count += 3;
		return true;
	}
};

// The prepared mesh: welded vertex positions and the triangles of the body parts only.
struct Mesh {
	Positions vertices;
	Buf<uint32_t> triangles; // 3 indices per triangle
	Vec3 bbox_min, bbox_max;
	double diagonal = 0;
	size_t first_fill = SIZE_MAX;        // triangles from here on close small holes (fill_small_holes)
	Buf<uint8_t> on_rim;                 // per vertex: 1 on an open edge left after the hole filling (empty: none)
	Buf<uint32_t> used;                  // the vertices the triangles use, ascending (list_used_vertices)
	Buf<uint32_t> part_root;             // per vertex: the least vertex of its connected part, itself where unused
	                                     // (empty: not known, label_parts finds the parts)
	const CutIndex* cut_index = nullptr; // built for these triangles: plane sections visit only its cells they cross
	size_t triangle_count() const {
		return triangles.size() / 3;
	}
	Vec3 corner(size_t t, int k) const {
		return vertices[triangles[t * 3 + size_t(k)]];
	}
};

struct PrepareStats {
	uint32_t welded_vertices = 0, degenerate_triangles = 0, component_count = 0, body_component_count = 0;
	uint32_t body_triangles = 0, open_edges = 0, filled_holes = 0, lone_triangles = 0;
	size_t hole_search_work = 0; // open edges examined by the hole search (fill_small_holes), a measure of its cost
	bool parts_dropped = false;
};

// Lists in m.used the vertices m's triangles use; false when out of memory.
static bool list_used_vertices(Mesh& m) {
	Arena& arena = *m.triangles.arena;
	Buf<uint8_t> flag(arena);
	if (!flag.resize(m.vertices.size())) return false;
	size_t count = 0;
	for (size_t i = 0; i < m.triangles.size(); ++i) {
		count += flag[m.triangles[i]] ^ 1;
		flag[m.triangles[i]] = 1;
	}
	m.used = Buf<uint32_t>(arena);
	if (!m.used.reserve(count)) return false;
	for (size_t v = 0; v < flag.size(); ++v)
		if (flag[v]) m.used.data[m.used.count++] = uint32_t(v);
	return true;
}

inline Vec3 load_position(const float* base, size_t stride, size_t i) {
	const float* p = reinterpret_cast<const float*>(reinterpret_cast<const char*>(base) + i * stride);
	return Vec3(p[0], p[1], p[2]);
}

struct UnionFind {
	Buf<uint32_t> parent;
	explicit UnionFind(Arena& a) : parent(a) {}
	bool init(size_t n) {
		if (!parent.grow(n)) return false;
		for (size_t i = 0; i < n; ++i) parent[i] = uint32_t(i);
		return true;
	}
	uint32_t find(uint32_t x) {
		while (parent[x] != x) {
			parent[x] = parent[parent[x]];
			x = parent[x];
		}
		return x;
	}
	// The smaller index becomes the root, so results do not depend on the order of unions.
	void unite(uint32_t a, uint32_t b) {
		a = find(a);
		b = find(b);
		if (a == b) return;
		if (a < b) parent[b] = a;
		else parent[a] = b;
	}
};

// The prepared mesh's connected parts: `uf` joins the corners of every triangle (a triangle's part is its first
// corner's root), `size_of[root]` counts each part's triangles; `largest` is the root of the part with the most.
static bool label_parts(const Mesh& m, UnionFind& uf, Buf<uint32_t>& size_of, uint32_t& largest) {
	const size_t n = m.triangle_count(), nv = m.vertices.size();
	if (m.part_root.size() == nv) {
		// The parts prepare_mesh found: each vertex's root directly (the roots unite would give).
		if (!uf.parent.grow(nv) || !size_of.resize(nv)) return false;
		if (nv) memcpy(uf.parent.data, m.part_root.data, nv * sizeof(uint32_t));
	} else {
		if (!uf.init(nv) || !size_of.resize(nv)) return false;
		for (size_t t = 0; t < n; ++t) {
			uf.unite(m.triangles[3 * t], m.triangles[3 * t + 1]);
			uf.unite(m.triangles[3 * t], m.triangles[3 * t + 2]);
		}
	}
	memset(size_of.data, 0, nv * sizeof(uint32_t));
	largest = 0;
	for (size_t t = 0; t < n; ++t) {
		uint32_t r = uf.find(m.triangles[3 * t]);
		if (++size_of[r] > size_of[largest]) largest = r;
	}
	return true;
}

// Parity of crossings of the ray p + s d (s > 0) with the triangles of one component; d is one of
// three fixed skew directions so that the ray avoids hitting vertices and edges of regular grids.
static bool ray_inside(const Mesh& m, const Buf<uint32_t>& tris, Vec3 p, Vec3 d) {
	int hits = 0;
	for (size_t k = 0; k < tris.size(); ++k) {
		size_t t = tris[k];
		Vec3 a = m.corner(t, 0), b = m.corner(t, 1), c = m.corner(t, 2);
		// Moller-Trumbore.
		Vec3 e1 = b - a, e2 = c - a, q = cross(d, e2);
		double det = dot(e1, q);
		if (fabs(det) < 1e-300) continue;
		double inv = 1 / det;
		Vec3 s = p - a;
		double u = dot(s, q) * inv;
		if (u < 0 || u > 1) continue;
		Vec3 r = cross(s, e1);
		double v = dot(d, r) * inv;
		if (v < 0 || u + v > 1) continue;
		if (dot(e2, r) * inv > 0) ++hits;
	}
	return (hits & 1) != 0;
}

// The three corners of a triangle in ascending order (a key that ignores orientation).
inline void sort3(uint32_t& a, uint32_t& b, uint32_t& c) {
	if (a > b) std::swap(a, b);
	if (b > c) std::swap(b, c);
	if (a > b) std::swap(a, b);
}

// Records grouped by vertex: make(i, r) fills record i (of `count`) and returns its vertex (< nv); afterwards the
// records of vertex v are out[start[v] .. start[v + 1]), sorted by `less`, which must order any two of them (no
// ties: the order is then the same whatever sorts it). A counting sort, then a sort of each vertex's records:
// linear on a mesh (a vertex has a few), n log n where one vertex has very many (a fan). (No std::stable_sort: it
// allocates with operator new, which a C program linking the library does not have.)
template <typename T, typename Make, typename Less>
static bool group_by_vertex(size_t nv, size_t count, Make make, Less less, Buf<uint32_t>& start, Buf<T>& out) {
	if (!start.grow(nv + 1) || !out.grow(count)) return false;
	memset(start.data, 0, start.size() * sizeof(uint32_t));
	T r;
	for (size_t i = 0; i < count; ++i) ++start[make(i, r) + 1];
	for (size_t v = 0; v < nv; ++v) start[v + 1] += start[v];
	for (size_t i = 0; i < count; ++i) {
		uint32_t v = make(i, r);
		out[start[v]++] = r;
	}
	for (size_t v = nv; v > 0; --v) start[v] = start[v - 1];
	start[0] = 0;
	for (size_t v = 0; v < nv; ++v) {
		T *first = out.data + start[v], *last = out.data + start[v + 1];
		if (last - first > 16) {
			std::sort(first, last, less);
			continue;
		}
		for (T* i = first + 1; i < last; ++i)
			for (T* j = i; j > first && less(*j, j[-1]); --j) std::swap(*j, j[-1]);
	}
	return true;
}

// The edges of `n` triangles (3 corners each), grouped by their lower vertex and sorted by the upper one: the
// copies of an edge are neighbours, in triangle order. `ref` is triangle * 3 + k for the edge from corner k to
// corner k + 1.
struct EdgeRef {
	uint32_t upper, ref;
};
static bool group_edges(const uint32_t* tris, size_t n, size_t nv, Buf<uint32_t>& start, Buf<EdgeRef>& edges) {
	return group_by_vertex(
	    nv, 3 * n,
	    [&](size_t i, EdgeRef& e) {
		    uint32_t a = tris[i], b = tris[i % 3 == 2 ? i - 2 : i + 1];
		    e = EdgeRef{std::max(a, b), uint32_t(i)};
		    return std::min(a, b);
	    },
	    [](const EdgeRef& x, const EdgeRef& y) { return x.upper != y.upper ? x.upper < y.upper : x.ref < y.ref; },
	    start, edges);
}

// A triangle's edge that no other triangle has, as that triangle's half-edge.
struct OpenEdge {
	uint32_t from, to, triangle;
};

// The open edges of triangles `tris` (each used by one triangle), in the order of their (lower, upper) corners,
// from their grouped edges (group_edges).
static bool open_edges_of(const uint32_t* tris, size_t nv, const Buf<uint32_t>& start, const Buf<EdgeRef>& edges,
                          Buf<OpenEdge>& open) {
	open.clear();
	for (size_t v = 0; v < nv; ++v)
		for (uint32_t i = start[v]; i < start[v + 1];) {
			uint32_t j = i + 1;
			while (j < start[v + 1] && edges[j].upper == edges[i].upper) ++j;
			if (j - i == 1) {
				uint32_t r = edges[i].ref;
				if (!open.push_back(OpenEdge{tris[r], tris[r % 3 == 2 ? r - 2 : r + 1], r / 3})) return false;
			}
			i = j;
		}
	return true;
}

// Welds equal positions, drops degenerate triangles, finds connected components and keeps the body parts.
// Input: validated positions/indices. Output: `mesh` with the body triangles; stats for the report.
// Body parts: every component with at least 2% of the total surface area (game characters come as several
// overlapping pieces: head, torso, limbs), plus components of 0.5%..2% that touch those and are not enclosed
// by them (hands or feet modelled apart). Parts enclosed by larger ones (tested by ray parity from nine
// probes along three directions, majority), details under 0.5% (eyeballs, which in MakeHuman-style heads
// sit outside the skin in their sockets; teeth; tongue) and parts far from the body (debris, props) are left
// out: they would add false loops to every section.
// Small holes closed by a fan of triangles: boundary loops of at most 16 edges and under 10% of the bounding box's
// diagonal around (a missing triangle or a few, a scanner's drop-out), each the shortest loop of boundary edges
// back to its start. Scattered holes open every section through them, and the stages that read closed section
// curves (head slices, envelopes, Plumber loops) then fail or mislead: the probe with 1..5% of a mesh's triangles
// removed gave wrong skeletons in 197 of 480 runs with no filling, 53 while holes touching at a vertex stayed
// open, none since. Eyes, mouth and larger openings stay open. No loop passes through a vertex with more than 8
// open edges out (a junction of many parts, a fan of spikes: no scattered hole), which keeps the search's work
// a constant per open edge.
static bool fill_small_holes(Arena& arena, Mesh& mesh, const Buf<OpenEdge>& open, double diag, PrepareStats& stats) {
	const size_t kMaxEdges = 16;
	const uint32_t kMaxBranches = 8;
	size_t nv = mesh.vertices.size();
	// The open half-edges as lists per start vertex, each in the order of the end vertices, with their triangles.
	struct Out {
		uint32_t to, triangle;
	};
	Buf<Out> out(arena);
	Buf<uint32_t> first(arena), to(arena), owner(arena);
	Buf<uint8_t> used(arena);
	if (!group_by_vertex(
	        nv, open.size(),
	        [&](size_t i, Out& o) {
		        o = Out{open[i].to, open[i].triangle};
		        return open[i].from;
	        },
	        [](const Out& x, const Out& y) { return x.to != y.to ? x.to < y.to : x.triangle < y.triangle; }, first,
	        out) ||
	    !to.grow(out.size()) || !owner.grow(out.size()) || !used.resize(out.size()))
		return false;
	for (size_t k = 0; k < out.size(); ++k) {
		to[k] = out[k].to;
		owner[k] = out[k].triangle;
	}
	memset(used.data, 0, used.size());
	// Each unused boundary half-edge starts a search for the shortest closed loop of unused ones back to its
	// start, at most 16 edges, visiting no vertex twice: where holes touch at a vertex (two or more outgoing
	// boundary edges there), each hole is still found as its own simple loop. Depth-first with a cap on the
	// steps; on a plain boundary there is one way on at each vertex.
	Buf<uint32_t> loop(arena), best(arena), path_edge(arena), added(arena);
	Buf<uint32_t> branch(arena);
	if (!path_edge.resize(kMaxEdges + 1) || !branch.resize(kMaxEdges + 1)) return false;
	for (size_t v0 = 0; v0 < nv; ++v0) {
		for (uint32_t e0 = first[v0]; e0 < first[v0 + 1]; ++e0) {
			if (used[e0]) continue;
			// Iterative DFS: path_edge[d] = the half-edge taken at depth d.
			best.clear();
			size_t depth = 0, steps = 0;
			path_edge[0] = e0;
			branch[0] = first[to[e0]];
			loop.clear();
			if (!loop.push_back(uint32_t(v0))) return false;
			while (steps++ < 512) {
				++stats.hole_search_work;
				uint32_t v = to[path_edge[depth]];
				if (v == v0) {
					if (best.empty() || depth + 1 < best.size()) {
						best.clear();
						for (size_t d = 0; d <= depth; ++d) best.push_back(path_edge[d]);
					}
				} else if (depth + 1 < kMaxEdges && (best.empty() || depth + 2 < best.size()) &&
				           first[v + 1] - first[v] <= kMaxBranches) {
					// Next unused edge out of v to a vertex not on the path.
					bool advanced = false;
					for (uint32_t& k = branch[depth]; k < first[v + 1]; ++k) {
						++stats.hole_search_work;
						if (used[k]) continue;
						uint32_t w = to[k];
						bool on_path = false;
						for (size_t d = 1; d < loop.size() && !on_path; ++d) on_path = loop[d] == w;
						if (on_path) continue;
						path_edge[++depth] = k++;
						branch[depth] = first[to[path_edge[depth]]];
						if (!loop.push_back(v)) return false;
						advanced = true;
						break;
					}
					if (advanced) continue;
				}
				// Back up.
				if (depth == 0) break;
				--depth;
				if (loop.count) --loop.count; // pop: shrinking needs no resize (and gcc -O3 saw a wrapped size there)
			}
			if (best.empty()) {
				used[e0] = 1; // no small loop through it: a large opening
				continue;
			}
			double perimeter = 0;
			loop.clear();
			for (size_t d = 0; d < best.size(); ++d) {
				uint32_t from = d == 0 ? uint32_t(v0) : to[best[d - 1]];
				loop.push_back(from);
				perimeter += distance(mesh.vertices[from], mesh.vertices[to[best[d]]]);
			}
			if (perimeter > 0.1 * diag || loop.size() < 3) {
				used[e0] = 1;
				continue;
			}
			for (size_t d = 0; d < best.size(); ++d) used[best[d]] = 1;
			// A three-edge "hole" whose three edges are one triangle's is that triangle standing alone (a sliver left
			// by decimation or clustering), not a missing one.
			if (loop.size() == 3 && owner[best[0]] == owner[best[1]] && owner[best[1]] == owner[best[2]]) continue;
			for (size_t i = 1; i + 1 < loop.size(); ++i) {
				added.push_back(loop[0]);
				added.push_back(loop[i + 1]);
				added.push_back(loop[i]);
			}
			++stats.filled_holes;
		}
	}
	if (!added.empty()) mesh.first_fill = mesh.triangle_count();
	for (size_t i = 0; i < added.size(); ++i) mesh.triangles.push_back(added[i]);
	return !arena.failed;
}

// Removes from `tris` (3 corners per triangle, corners below nv) the triangles none of whose edges another triangle
// shares, counting them in stats.lone_triangles and degenerate_triangles. Order of the others kept. `start` and
// `edges` are the triangles' grouped edges (group_edges), left as they were.
static bool drop_lone_triangles(Arena& arena, Buf<uint32_t>& tris, size_t nv, PrepareStats& stats,
                                const Buf<uint32_t>& start, const Buf<EdgeRef>& edges) {
	size_t n = tris.size() / 3;
	Buf<uint8_t> shared(arena);
	if (!shared.resize(n)) return false;
	for (size_t v = 0; v < nv; ++v)
		for (uint32_t i = start[v]; i < start[v + 1];) {
			uint32_t j = i + 1;
			while (j < start[v + 1] && edges[j].upper == edges[i].upper) ++j;
			if (j - i > 1)
				for (uint32_t k = i; k < j; ++k) shared[edges[k].ref / 3] = 1;
			i = j;
		}
	size_t w = 0;
	for (size_t t = 0; t < n; ++t) {
		if (!shared[t]) {
			++stats.lone_triangles;
			++stats.degenerate_triangles;
			continue;
		}
		for (size_t k = 0; k < 3; ++k) tris[w * 3 + k] = tris[t * 3 + k];
		++w;
	}
	tris.resize(w * 3);
	return true;
}

static int32_t prepare_mesh(Arena& arena, const uint32_t* indices, size_t index_count, const float* positions,
                            size_t vertex_count, size_t stride, Mesh& mesh, PrepareStats& stats) {
	// Weld: sort vertex ids by position (ties by id: deterministic), map each to its first equal. Sorted as ids
	// grouped by buckets of x (a bucket index that never decreases with x), then each bucket's few ids sorted.
	Buf<uint32_t> order(arena), remap(arena), buckets(arena);
	if (!remap.grow(vertex_count)) return SKELFIT_ERROR_OUT_OF_MEMORY;
	{
		double x0 = DBL_MAX, x1 = -DBL_MAX;
		for (size_t i = 0; i < vertex_count; ++i) {
			double x = load_position(positions, stride, i).x;
			x0 = std::min(x0, x);
			x1 = std::max(x1, x);
		}
		const size_t nb = std::max<size_t>(1, vertex_count / 2);
		double scale = x1 > x0 ? double(nb) / (x1 - x0) : 0;
		if (!(scale < DBL_MAX)) scale = 0;
		if (!group_by_vertex(
		        nb, vertex_count,
		        [&](size_t i, uint32_t& id) {
			        id = uint32_t(i);
			        double f = (load_position(positions, stride, i).x - x0) * scale;
			        return uint32_t(f < double(nb - 1) ? size_t(f) : nb - 1);
		        },
		        [&](uint32_t a, uint32_t b) {
			        Vec3 pa = load_position(positions, stride, a), pb = load_position(positions, stride, b);
			        if (pa.x != pb.x) return pa.x < pb.x;
			        if (pa.y != pb.y) return pa.y < pb.y;
			        if (pa.z != pb.z) return pa.z < pb.z;
			        return a < b;
		        },
		        buckets, order))
			return SKELFIT_ERROR_OUT_OF_MEMORY;
	}
	// Only vertices that triangles use count (an OBJ may carry unused vertices far away).
	Buf<uint8_t> used(arena);
	if (!used.resize(vertex_count)) return SKELFIT_ERROR_OUT_OF_MEMORY;
	for (size_t i = 0; i < index_count; ++i) used[indices[i]] = 1;
	mesh.vertices = Positions(arena);
	if (!mesh.vertices.xyz.reserve(3 * vertex_count)) return SKELFIT_ERROR_OUT_OF_MEMORY;
	Vec3 prev;
	bool have_prev = false;
	for (size_t k = 0; k < vertex_count; ++k) {
		uint32_t id = order[k];
		Vec3 p = load_position(positions, stride, id);
		if (!have_prev || p.x != prev.x || p.y != prev.y || p.z != prev.z) {
			if (!mesh.vertices.push_back(p)) return SKELFIT_ERROR_OUT_OF_MEMORY;
			prev = p;
			have_prev = true;
		}
		remap[id] = uint32_t(mesh.vertices.size() - 1);
	}
	stats.welded_vertices = uint32_t(mesh.vertices.size());

	// Bounding box of the used vertices, for the degeneracy threshold.
	Vec3 lo(DBL_MAX, DBL_MAX, DBL_MAX), hi(-DBL_MAX, -DBL_MAX, -DBL_MAX);
	for (size_t i = 0; i < vertex_count; ++i) {
		if (!used[i]) continue;
		Vec3 p = load_position(positions, stride, i);
		for (int a = 0; a < 3; ++a) {
			lo[a] = std::min(lo[a], p[a]);
			hi[a] = std::max(hi[a], p[a]);
		}
	}
	double diag = length(hi - lo);
	if (!(diag > 0)) return SKELFIT_ERROR_EMPTY_MESH;
	// Single-precision input resolves ~6e-8 of a coordinate's magnitude: a body far from the origin for its size
	// (a 1.75 m body at 1e5 m, a 1.75 mm one at 10 m) comes in steps of 1/1000 of its height or coarser, and the
	// skeleton would be wrong by centimetres without any sign of it.
	double magnitude = 0;
	for (int a = 0; a < 3; ++a) magnitude = std::max({magnitude, fabs(lo[a]), fabs(hi[a])});
	if (magnitude > 2e4 * diag) return SKELFIT_ERROR_COORDINATE_RANGE;

	// Triangles: drop repeated corners and zero area (relative to the bounding box).
	Buf<uint32_t> tris(arena);
	if (!tris.reserve(index_count)) return SKELFIT_ERROR_OUT_OF_MEMORY;
	double area_eps = 1e-14 * diag * diag;
	for (size_t t = 0; t + 2 < index_count; t += 3) {
		uint32_t a = remap[indices[t]], b = remap[indices[t + 1]], c = remap[indices[t + 2]];
		if (a == b || b == c || a == c) {
			++stats.degenerate_triangles;
			continue;
		}
		Vec3 n = cross(mesh.vertices[b] - mesh.vertices[a], mesh.vertices[c] - mesh.vertices[a]);
		if (!(length(n) > area_eps)) {
			++stats.degenerate_triangles;
			continue;
		}
		uint32_t* out = tris.data + tris.count; // reserved above
		out[0] = a, out[1] = b, out[2] = c;
		tris.count += 3;
	}
	// Repeats: triangles with the same three corners as an earlier one, in either orientation. Where they pair
	// up a large part of the mesh (a double-sided export, the whole mesh merged twice) every section through them
	// doubles — a flipped copy cancels inside and outside — and the later copies are dropped. A few repeats are
	// left alone: they are slivers of no thickness where decimation or vertex clustering collapsed a thin part,
	// and the sections read them as closed curves as they are (dropping them moved the clustered corpus meshes'
	// skull base by 17 mm).
	// The edges are grouped once here for the repeats, the lone triangles and the open edges (again only where
	// triangles were dropped in between).
	const size_t nv = mesh.vertices.size();
	Buf<uint32_t> edge_start(arena);
	Buf<EdgeRef> edges(arena);
	if (!group_edges(tris.data, tris.size() / 3, nv, edge_start, edges)) return SKELFIT_ERROR_OUT_OF_MEMORY;
	{
		size_t n = tris.size() / 3;
		// Copies share the edge of their two lowest corners: in that edge's run, the triangles whose third corner
		// lies above it, sorted by that corner (then by triangle): copies are neighbours, the first the earliest.
		Buf<uint8_t> drop(arena);
		Buf<uint64_t> run(arena); // third corner << 32 | triangle
		if (!drop.resize(n)) return SKELFIT_ERROR_OUT_OF_MEMORY;
		size_t repeats = 0;
		for (size_t v = 0; v < nv; ++v)
			for (uint32_t i = edge_start[v]; i < edge_start[v + 1];) {
				uint32_t j = i + 1;
				while (j < edge_start[v + 1] && edges[j].upper == edges[i].upper) ++j;
				if (j - i == 2) {
					// A run of two (an edge of a closed surface): copies when both thirds lie above and are equal.
					uint32_t r0 = edges[i].ref, r1 = edges[i + 1].ref;
					uint32_t c0 = tris[r0 - r0 % 3 + (r0 % 3 + 2) % 3], c1 = tris[r1 - r1 % 3 + (r1 % 3 + 2) % 3];
					if (c0 == c1 && c0 > edges[i].upper) {
						drop[r1 / 3] = 1;
						++repeats;
					}
				} else if (j - i > 2) {
					run.clear();
					for (uint32_t k = i; k < j; ++k) {
						uint32_t r = edges[k].ref, t = r / 3, third = tris[3 * t + (r % 3 + 2) % 3];
						if (third > edges[k].upper && !run.push_back(uint64_t(third) << 32 | t))
							return SKELFIT_ERROR_OUT_OF_MEMORY;
					}
					if (run.size() > 2) std::sort(run.begin(), run.end());
					for (size_t k = 1; k < run.size(); ++k)
						if (run[k] >> 32 == run[k - 1] >> 32) {
							drop[uint32_t(run[k])] = 1;
							++repeats;
						}
				}
				i = j;
			}
		bool doubled = 4 * repeats > n; // at least half the triangles are copies of the other half
		size_t w = 0;
		for (size_t t = 0; t < n; ++t) {
			if (drop[t] && doubled) {
				++stats.degenerate_triangles;
				continue;
			}
			for (int k = 0; k < 3; ++k) tris[w * 3 + size_t(k)] = tris[t * 3 + size_t(k)];
			++w;
		}
		tris.resize(w * 3);
		if (w < n && !group_edges(tris.data, w, nv, edge_start, edges)) return SKELFIT_ERROR_OUT_OF_MEMORY;
	}
	// Lone triangles: a triangle that shares no edge with another bounds no surface, and every plane through it
	// adds an isolated segment to the section. Many long ones (a fan of spikes on a vertex) made each of the
	// hundreds of sections cost a pass over them. Dropped.
	const size_t grouped = tris.size() / 3; // the triangles whose edges are grouped
	if (!drop_lone_triangles(arena, tris, nv, stats, edge_start, edges)) return SKELFIT_ERROR_OUT_OF_MEMORY;
	size_t tri_count = tris.size() / 3;
	if (tri_count == 0) return SKELFIT_ERROR_EMPTY_MESH;

	// Components over shared vertices.
	UnionFind uf(arena);
	if (!uf.init(mesh.vertices.size())) return SKELFIT_ERROR_OUT_OF_MEMORY;
	for (size_t t = 0; t < tri_count; ++t) {
		uf.unite(tris[t * 3], tris[t * 3 + 1]);
		uf.unite(tris[t * 3], tris[t * 3 + 2]);
	}
	// Per component (keyed by root vertex): area, bbox, triangle list.
	Buf<uint32_t> comp_of_root(arena);
	if (!comp_of_root.grow(mesh.vertices.size())) return SKELFIT_ERROR_OUT_OF_MEMORY;
	for (size_t i = 0; i < comp_of_root.size(); ++i) comp_of_root[i] = UINT32_MAX;
	struct Comp {
		double area;
		Vec3 lo, hi;
		uint32_t triangles;
		uint32_t first_vertex;
		uint8_t keep;
		Vec3 m1;   // area-weighted sum of triangle centroids
		Mat3 m2;   // area-weighted sum of their outer products
		bool flat; // no thickness: a ground plane, a card, a backdrop
	};
	Buf<Comp> comps(arena);
	Buf<uint32_t> tri_comp(arena);
	if (!tri_comp.grow(tri_count)) return SKELFIT_ERROR_OUT_OF_MEMORY;
	double total_area = 0;
	// A component's sums build up in a copy while consecutive triangles stay in it (the same sums, in triangle
	// order), written back where the component changes.
	Comp acc;
	uint32_t acc_id = UINT32_MAX;
	for (size_t t = 0; t < tri_count; ++t) {
		uint32_t root = uf.find(tris[t * 3]);
		if (comp_of_root[root] == UINT32_MAX) {
			Comp c;
			c.area = 0;
			c.lo = Vec3(DBL_MAX, DBL_MAX, DBL_MAX);
			c.hi = -c.lo;
			c.triangles = 0;
			c.first_vertex = tris[t * 3];
			c.keep = 0;
			c.m1 = Vec3();
			c.m2 = Mat3();
			c.flat = false;
			comp_of_root[root] = uint32_t(comps.size());
			if (!comps.push_back(c)) return SKELFIT_ERROR_OUT_OF_MEMORY;
		}
		if (comp_of_root[root] != acc_id) {
			if (acc_id != UINT32_MAX) comps[acc_id] = acc;
			acc_id = comp_of_root[root];
			acc = comps[acc_id];
		}
		Comp& c = acc;
		tri_comp[t] = acc_id;
		Vec3 a = mesh.vertices[tris[t * 3]], b = mesh.vertices[tris[t * 3 + 1]], d = mesh.vertices[tris[t * 3 + 2]];
		double area = 0.5 * length(cross(b - a, d - a));
		c.area += area;
		total_area += area;
		c.triangles++;
		// Second moments of the corners (a triangle's own spread counts: a single big quad is flat too).
		for (const Vec3& q : {a, b, d}) {
			c.m1 += q * (area / 3);
			for (int r = 0; r < 3; ++r)
				for (int k = 0; k < 3; ++k) c.m2.m[r][k] += (area / 3) * q[r] * q[k];
		}
		for (int k = 0; k < 3; ++k) {
			Vec3 p = mesh.vertices[tris[t * 3 + size_t(k)]];
			for (int ax = 0; ax < 3; ++ax) {
				c.lo[ax] = std::min(c.lo[ax], p[ax]);
				c.hi[ax] = std::max(c.hi[ax], p[ax]);
			}
		}
	}
	if (acc_id != UINT32_MAX) comps[acc_id] = acc;
	stats.component_count = uint32_t(comps.size());

	// Flat parts are no part of a body, however large: a ground plane under the feet (a scan's floor, 9 m^2 in
	// the probe) would otherwise be the largest part and the sweep find no legs. Flat: the smallest principal
	// spread of the part's surface under 1% of its largest (a limb or a head is 30..100%, a shirt's sheet 5%+).
	size_t round_parts = 0;
	for (size_t i = 0; i < comps.size(); ++i) {
		Comp& c = comps[i];
		if (!(c.area > 0)) continue;
		Vec3 mean = c.m1 * (1 / c.area);
		Mat3 cov;
		for (int r = 0; r < 3; ++r)
			for (int k = 0; k < 3; ++k) cov.m[r][k] = c.m2.m[r][k] / c.area - mean[r] * mean[k];
		Eigen3 e = eigen_symmetric3(cov);
		c.flat = !(e.values[2] > 1e-4 * e.values[0]); // spreads: sqrt of the variances, 1% ratio
		round_parts += c.flat ? 0 : 1;
	}
	// Large parts first. The anchor always counts: the round part of the most triangles (a body is tessellated
	// finely, a prop as big as the body may be a box of twelve triangles), or the largest part if all are flat.
	size_t largest = 0;
	for (size_t i = 0; i < comps.size(); ++i) {
		bool better = round_parts > 0
		                  ? (!comps[i].flat && (comps[largest].flat || comps[i].triangles > comps[largest].triangles))
		                  : comps[i].area > comps[largest].area;
		if (better) largest = i;
	}
	// A base the body stands on (a floor slab, a plinth, a thick ground) is a separate part, thin (its least
	// principal spread under 20% of its largest, its thickness under 10% of the body's length), its thin axis within 30
	// degrees of the body's long axis, lying beyond one end of the body along it (the soles within 2% of the body's
	// length of its top), and wider than the stance: the body's corners in the tenth of its length next to the part all
	// lie over the part (5% margin). Dropped like a flat floor. (At most 8 candidates, one pass over the triangles
	// each.)
	auto principal = [&](const Comp& c) {
		Vec3 mean = c.m1 * (1 / c.area);
		Mat3 cov;
		for (int r = 0; r < 3; ++r)
			for (int k = 0; k < 3; ++k) cov.m[r][k] = c.m2.m[r][k] / c.area - mean[r] * mean[k];
		return eigen_symmetric3(cov);
	};
	if (round_parts > 1 && comps[largest].area > 0) {
		Vec3 body_axis = principal(comps[largest]).vectors[0];
		int candidates = 0;
		for (size_t i = 0; i < comps.size() && candidates < 8; ++i) {
			Comp& c = comps[i];
			if (i == largest || c.flat || !(c.area > 0)) continue;
			Eigen3 e = principal(c);
			if (!(e.values[2] < 0.04 * e.values[0]) || fabs(dot(e.vectors[2], body_axis)) < cos(kPi / 6)) continue;
			++candidates;
			Vec3 n = e.vectors[2], a = e.vectors[0], b = e.vectors[1];
			double plo[3] = {DBL_MAX, DBL_MAX, DBL_MAX}, phi[3] = {-DBL_MAX, -DBL_MAX, -DBL_MAX};
			double blo = DBL_MAX, bhi = -DBL_MAX;
			for (size_t t = 0; t < tri_count; ++t) {
				if (tri_comp[t] != i && tri_comp[t] != largest) continue;
				for (int k = 0; k < 3; ++k) {
					Vec3 q = mesh.vertices[tris[t * 3 + size_t(k)]];
					if (tri_comp[t] == largest) {
						blo = std::min(blo, dot(q, n));
						bhi = std::max(bhi, dot(q, n));
						continue;
					}
					double d[3] = {dot(q, n), dot(q, a), dot(q, b)};
					for (int ax = 0; ax < 3; ++ax) {
						plo[ax] = std::min(plo[ax], d[ax]);
						phi[ax] = std::max(phi[ax], d[ax]);
					}
				}
			}
			double len = bhi - blo;
			// Orient n from the part towards the body; the part must lie beyond the body's end.
			double sign = phi[0] <= blo + 0.02 * len ? 1 : plo[0] >= bhi - 0.02 * len ? -1 : 0;
			if (sign == 0 || !(phi[0] - plo[0] < 0.1 * len)) continue;
			double end = sign > 0 ? blo : bhi;
			double ma = 0.05 * (phi[1] - plo[1]), mb = 0.05 * (phi[2] - plo[2]);
			bool over = true;
			for (size_t t = 0; t < tri_count && over; ++t) {
				if (tri_comp[t] != largest) continue;
				for (int k = 0; k < 3; ++k) {
					Vec3 q = mesh.vertices[tris[t * 3 + size_t(k)]];
					if (sign * (dot(q, n) - end) > 0.1 * len) continue;
					double da = dot(q, a), db = dot(q, b);
					if (da < plo[1] - ma || da > phi[1] + ma || db < plo[2] - mb || db > phi[2] + mb) over = false;
				}
			}
			if (over) c.flat = true;
		}
	}
	Vec3 body_lo = comps[largest].lo, body_hi = comps[largest].hi;
	// A large part counts where it reaches the largest one (a head, clothes, hands modelled apart), not where
	// it stands apart (a prop or a second figure beside the body, refused as "not human" before): one of its
	// corners in the same or a neighbouring cell as a corner of the largest part, cells 5% of the largest part's
	// box diagonal wide (sorted keys; built only when there is a second large part).
	double reach = 0.05 * length(comps[largest].hi - comps[largest].lo);
	Buf<uint64_t> cells(arena);
	bool grid_built = false;
	auto cell_key = [&](Vec3 p, int dx, int dy, int dz) {
		auto q = [&](double v, double o, int d) { return uint64_t(int64_t(floor((v - o) / reach)) + d + (1 << 20)); };
		return (q(p.x, comps[largest].lo.x, dx) << 42) | (q(p.y, comps[largest].lo.y, dy) << 21) |
		       q(p.z, comps[largest].lo.z, dz);
	};
	auto reaches = [&](size_t i) {
		for (int ax = 0; ax < 3; ++ax)
			if (comps[i].lo[ax] > comps[largest].hi[ax] + reach || comps[i].hi[ax] < comps[largest].lo[ax] - reach)
				return false;
		if (!grid_built) {
			for (size_t t = 0; t < tri_count; ++t)
				if (tri_comp[t] == largest)
					for (int k = 0; k < 3; ++k)
						cells.push_back(cell_key(mesh.vertices[tris[t * 3 + size_t(k)]], 0, 0, 0));
			std::sort(cells.begin(), cells.end());
			grid_built = true;
		}
		for (size_t t = 0; t < tri_count; ++t) {
			if (tri_comp[t] != i) continue;
			Vec3 p = mesh.vertices[tris[t * 3]];
			// A corner within reach lies in one of the 27 cells around p's (a cell is `reach` wide).
			for (int dz = -1; dz <= 1; ++dz)
				for (int dy = -1; dy <= 1; ++dy)
					for (int dx = -1; dx <= 1; ++dx)
						if (std::binary_search(cells.begin(), cells.end(), cell_key(p, dx, dy, dz))) return true;
		}
		return false;
	};
	for (size_t i = 0; i < comps.size(); ++i) {
		if (i == largest || (comps[i].area >= 0.02 * total_area && !comps[i].flat && reaches(i))) {
			comps[i].keep = 1;
			for (int ax = 0; ax < 3; ++ax) {
				body_lo[ax] = std::min(body_lo[ax], comps[i].lo[ax]);
				body_hi[ax] = std::max(body_hi[ax], comps[i].hi[ax]);
			}
		}
	}
	// Large parts' triangles, for the enclosure test of the small ones.
	Buf<uint32_t> big_tris(arena);
	if (!big_tris.reserve(tri_count)) return SKELFIT_ERROR_OUT_OF_MEMORY;
	for (size_t t = 0; t < tri_count; ++t)
		if (comps[tri_comp[t]].keep) big_tris.push_back(uint32_t(t));
	// Temporarily expose all triangles through mesh for ray_inside.
	mesh.triangles = static_cast<Buf<uint32_t>&&>(tris);
	double margin = 0.01 * length(body_hi - body_lo);
	// Up to eight sample triangles per component for the enclosure probes, in one pass.
	struct Samples {
		uint32_t t[8];
		uint32_t n, seen;
	};
	Buf<Samples> samples(arena);
	if (!samples.resize(comps.size())) return SKELFIT_ERROR_OUT_OF_MEMORY;
	for (size_t t = 0; t < tri_count; ++t) {
		Samples& sm = samples[tri_comp[t]];
		uint32_t step = std::max<uint32_t>(1, comps[tri_comp[t]].triangles / 8);
		if (sm.seen++ % step == 0 && sm.n < 8) sm.t[sm.n++] = uint32_t(t);
	}
	// Small parts join the body when they touch it or a part already joined (a hand modelled as pieces chains
	// on from the arm), in passes until nothing changes. keep: 0 undecided, 1 body, 2 dropped.
	int tested = 0;
	for (bool changed = true; changed;) {
		changed = false;
		for (size_t i = 0; i < comps.size(); ++i) {
			Comp& c = comps[i];
			if (c.keep) continue;
			// Parts under 0.5% of the area are details, not limbs (a separately modelled hand is ~2.5% of the
			// skin, Lund & Browder's chart): eyeballs in their sockets, teeth, buttons, debris.
			if (c.area < 0.005 * total_area || tested >= 64 || c.flat) {
				c.keep = 2;
				continue;
			}
			bool touches = true;
			for (int ax = 0; ax < 3; ++ax)
				if (c.lo[ax] > body_hi[ax] + margin || c.hi[ax] < body_lo[ax] - margin) touches = false;
			if (!touches) continue;
			++tested;
			// Probes: the box centre and the part's sample vertices, each moved a quarter of the way to the
			// centre (just under its surface); a probe is inside when two of three rays say so.
			Vec3 centre = (c.lo + c.hi) * 0.5;
			static const double dirs[3][3] = {
			    {0.5773, 0.5774, 0.5775}, {-0.6011, 0.4987, -0.6245}, {0.3121, -0.8123, 0.4925}};
			int inside = 0, probes = 0;
			for (uint32_t k = 0; k <= samples[i].n; ++k) {
				Vec3 probe = k == 0
				                 ? centre
				                 : lerp(mesh.vertices[mesh.triangles[size_t(samples[i].t[k - 1]) * 3]], centre, 0.25);
				int votes = 0;
				for (int r = 0; r < 3; ++r)
					votes +=
					    ray_inside(mesh, big_tris, probe, normalize(Vec3(dirs[r][0], dirs[r][1], dirs[r][2]))) ? 1 : 0;
				inside += votes >= 2 ? 1 : 0;
				++probes;
			}
			if (2 * inside > probes) {
				c.keep = 2;
				continue;
			}
			c.keep = 1;
			changed = true;
			for (int ax = 0; ax < 3; ++ax) {
				body_lo[ax] = std::min(body_lo[ax], c.lo[ax]);
				body_hi[ax] = std::max(body_hi[ax], c.hi[ax]);
			}
		}
	}
	for (size_t i = 0; i < comps.size(); ++i) {
		if (comps[i].keep != 1) {
			comps[i].keep = 0;
			stats.parts_dropped = true;
		}
	}
	// Final triangle list: kept components only (in place, order kept).
	size_t kept = 0;
	for (size_t t = 0; t < tri_count; ++t) {
		if (!comps[tri_comp[t]].keep) continue;
		for (size_t k = 0; k < 3; ++k) mesh.triangles[kept * 3 + k] = mesh.triangles[t * 3 + k];
		++kept;
	}
	mesh.triangles.resize(3 * kept);
	for (size_t i = 0; i < comps.size(); ++i) stats.body_component_count += comps[i].keep;
	stats.body_triangles = uint32_t(mesh.triangle_count());

	// Bounding box of the body (over its vertices: the hole fills below add none); open edges (used by one triangle)
	// of the body.
	if (!list_used_vertices(mesh)) return SKELFIT_ERROR_OUT_OF_MEMORY;
	mesh.bbox_min = Vec3(DBL_MAX, DBL_MAX, DBL_MAX);
	mesh.bbox_max = -mesh.bbox_min;
	for (uint32_t v : mesh.used) {
		Vec3 p = mesh.vertices[v];
		for (int ax = 0; ax < 3; ++ax) {
			mesh.bbox_min[ax] = std::min(mesh.bbox_min[ax], p[ax]);
			mesh.bbox_max[ax] = std::max(mesh.bbox_max[ax], p[ax]);
		}
	}
	Buf<OpenEdge> open(arena);
	// The edges grouped before serve while the body has all those triangles (in the same order): nothing dropped.
	bool regroup = mesh.triangle_count() != grouped;
	auto count_open = [&]() {
		const uint32_t* t = mesh.triangles.data;
		if ((regroup && !group_edges(t, mesh.triangle_count(), mesh.vertices.size(), edge_start, edges)) ||
		    !open_edges_of(t, mesh.vertices.size(), edge_start, edges, open))
			return false;
		regroup = true;
		stats.open_edges = uint32_t(open.size());
		mesh.on_rim = Buf<uint8_t>(arena);
		if (open.empty()) return true;
		if (!mesh.on_rim.resize(mesh.vertices.size())) return false;
		memset(mesh.on_rim.data, 0, mesh.on_rim.size());
		for (const OpenEdge& e : open) mesh.on_rim[e.from] = mesh.on_rim[e.to] = 1;
		return true;
	};
	if (!count_open()) return SKELFIT_ERROR_OUT_OF_MEMORY;
	// Holes: the small ones are closed (closed meshes skip this), then the open edges counted again.
	if (stats.open_edges > 0) {
		size_t before = mesh.triangle_count();
		if (!fill_small_holes(arena, mesh, open, diag, stats)) return SKELFIT_ERROR_OUT_OF_MEMORY;
		if (mesh.triangle_count() > before && !count_open()) return SKELFIT_ERROR_OUT_OF_MEMORY;
	}
	mesh.diagonal = length(mesh.bbox_max - mesh.bbox_min);
	if (!(mesh.diagonal > 0)) return SKELFIT_ERROR_EMPTY_MESH;
	// The body's parts are whole components (the hole fills close loops within one): their roots, the least vertex of
	// each as unite makes it, are those of the components.
	mesh.part_root = Buf<uint32_t>(arena);
	if (!mesh.part_root.grow(mesh.vertices.size())) return SKELFIT_ERROR_OUT_OF_MEMORY;
	for (size_t v = 0; v < mesh.vertices.size(); ++v) mesh.part_root[v] = uint32_t(v);
	for (uint32_t v : mesh.used) mesh.part_root[v] = uf.find(v);
	return SKELFIT_OK;
}

} // namespace skelfit

// [SECTION] sections
namespace skelfit {

// One connected curve of a section: points[first .. first + count) of its Section. Measures are
// length-weighted (the curve is treated as a uniform wire), which makes them independent of how densely the
// mesh is tessellated where the curve runs (see PAPER-NOTES: vertex-weighted PCA flips at the ears).
struct Loop {
	uint32_t first = 0, count = 0;
	bool closed = false;
	Vec3 centroid; // length-weighted barycentre of the curve
	double perimeter = 0;
	Vec3 axis[3];                // principal axes of the curve, major first; axis[2] ~ the curve's plane normal
	double diameter[2] = {0, 0}; // extent along axis[0] and axis[1]
	double area = 0;             // enclosed area (closed curves, projected on axis[2] or the section plane)
	Vec3 lo, hi;                 // bounding box
	uint32_t blob = 0;           // cluster id of overlapping loops (plane sections)
};

struct Section {
	Buf<Vec3> points;
	Buf<Loop> loops;
	uint32_t blob_count = 0;
	size_t cluster_work = 0; // candidates, loop edges and edge pairs cluster_loops looked at (its cost)
	bool shapes = true;      // false: the loops' axes, diameters and areas are not measured (a stage that reads none)
	explicit Section(Arena& a) : points(a), loops(a) {}
	void clear() {
		points.clear();
		loops.clear();
		blob_count = 0;
		cluster_work = 0;
	}
};

// Implicit surfaces to cut with: the section is where value() changes sign along a mesh edge.
// A vertex with value exactly 0 counts as positive (symbolic perturbation), so vertices lying on the
// plane or sphere give well-defined, closed curves.
struct PlaneCut {
	Vec3 normal;
	double offset; // plane: dot(normal, p) = offset
	double value(Vec3 p) const {
		return dot(normal, p) - offset;
	}
	Vec3 crossing(Vec3 a, double fa, Vec3 b, double fb) const {
		return lerp(a, b, fa / (fa - fb));
	}
};
struct SphereCut {
	Vec3 center;
	double radius;
	double value(Vec3 p) const {
		Vec3 d = p - center;
		return dot(d, d) - radius * radius;
	}
	// Exact intersection of the edge with the sphere (root of |a + t (b - a) - c|^2 = r^2 in [0, 1]).
	Vec3 crossing(Vec3 a, double fa, Vec3 b, double fb) const {
		Vec3 e = b - a, d = a - center;
		double qa = dot(e, e), qb = 2 * dot(d, e), qc = dot(d, d) - radius * radius;
		double disc = qb * qb - 4 * qa * qc;
		double t = fa / (fa - fb);
		if (qa > 0 && disc >= 0) {
			double s = sqrt(disc);
			double t1 = (-qb - s) / (2 * qa), t2 = (-qb + s) / (2 * qa);
			if (t1 >= 0 && t1 <= 1) t = t1;
			else if (t2 >= 0 && t2 <= 1) t = t2;
		}
		return lerp(a, b, std::min(std::max(t, 0.0), 1.0));
	}
};

struct CutSegment {
	uint64_t key[2];
	Vec3 p[2];
	uint32_t t; // the triangle it crosses
};

// Measures a loop: box, perimeter and centroid; with `shape`, also its principal axes, diameters and area.
static void measure_loop(const Vec3* q, Loop& loop, bool shape = true) {
	size_t m = loop.count;
	size_t segs = loop.closed ? m : (m > 0 ? m - 1 : 0);
	double total = 0;
	Vec3 c;
	loop.lo = Vec3(DBL_MAX, DBL_MAX, DBL_MAX);
	loop.hi = -loop.lo;
	for (size_t i = 0; i < m; ++i)
		for (int a = 0; a < 3; ++a) {
			loop.lo[a] = std::min(loop.lo[a], q[i][a]);
			loop.hi[a] = std::max(loop.hi[a], q[i][a]);
		}
	for (size_t i = 0; i < segs; ++i) {
		Vec3 a = q[i], b = q[(i + 1) % m];
		double l = distance(a, b);
		total += l;
		c += (a + b) * (0.5 * l);
	}
	loop.perimeter = total;
	if (!(total > 0)) {
		loop.centroid = m ? q[0] : Vec3();
		loop.axis[0] = Vec3(1, 0, 0);
		loop.axis[1] = Vec3(0, 1, 0);
		loop.axis[2] = Vec3(0, 0, 1);
		loop.diameter[0] = loop.diameter[1] = 0;
		loop.area = 0;
		return;
	}
	c = c * (1 / total);
	loop.centroid = c;
	if (!shape) return;
	// Second moment of the wire: for a segment a->b, integral of p p^T = L ((aa' + bb') / 3 + (ab' + ba') / 6).
	Mat3 cov;
	for (size_t i = 0; i < segs; ++i) {
		Vec3 a = q[i] - c, b = q[(i + 1) % m] - c;
		double l = distance(a, b) / total;
		for (int u = 0; u < 3; ++u)
			for (int v = u; v < 3; ++v)
				cov.m[u][v] += l * ((a[u] * a[v] + b[u] * b[v]) / 3 + (a[u] * b[v] + b[u] * a[v]) / 6);
	}
	// The lower half equals the upper bit for bit (the same products and sums, commuted).
	for (int u = 1; u < 3; ++u)
		for (int v = 0; v < u; ++v) cov.m[u][v] = cov.m[v][u];
	Eigen3 e = eigen_symmetric3(cov);
	for (int k = 0; k < 3; ++k) loop.axis[k] = e.vectors[k];
	for (int k = 0; k < 2; ++k) {
		double lo = DBL_MAX, hi = -DBL_MAX;
		for (size_t i = 0; i < m; ++i) {
			double s = dot(q[i] - c, loop.axis[k]);
			lo = std::min(lo, s);
			hi = std::max(hi, s);
		}
		loop.diameter[k] = hi - lo;
	}
	double area = 0;
	if (loop.closed)
		for (size_t i = 0; i < m; ++i) area += dot(cross(q[i] - c, q[(i + 1) % m] - c), loop.axis[2]);
	loop.area = 0.5 * fabs(area);
}

// The segment where `cut` crosses triangle t of `mesh`, from its values f at the corners id; false where it does not.
template <typename Cut>
inline bool segment_of(const Mesh& mesh, size_t t, const uint32_t* id, const double* f, const Cut& cut, CutSegment& s) {
	bool pos[3] = {f[0] >= 0, f[1] >= 0, f[2] >= 0};
	if (pos[0] == pos[1] && pos[1] == pos[2]) return false;
	int e = 0;
	for (int j = 0; j < 3 && e < 2; ++j) {
		int a = j, b = (j + 1) % 3;
		if (pos[a] == pos[b]) continue;
		// Canonical edge direction (smaller vertex id first) so both triangles compute the same bits.
		if (id[a] > id[b]) std::swap(a, b);
		s.key[e] = (uint64_t(id[a]) << 32) | id[b];
		s.p[e] = cut.crossing(mesh.vertices[id[a]], f[a], mesh.vertices[id[b]], f[b]);
		++e;
	}
	s.t = uint32_t(t);
	return true;
}

// The segment where `cut` crosses triangle t of `mesh`; false where it does not.
template <typename Cut>
inline bool cut_triangle(const Mesh& mesh, size_t t, const Cut& cut, CutSegment& s) {
	uint32_t id[3] = {mesh.triangles[t * 3], mesh.triangles[t * 3 + 1], mesh.triangles[t * 3 + 2]};
	double f[3] = {cut.value(mesh.vertices[id[0]]), cut.value(mesh.vertices[id[1]]), cut.value(mesh.vertices[id[2]])};
	return segment_of(mesh, t, id, f, cut, s);
}

// The crossings of a plane with the triangles `keep` accepts, in triangle order, through mesh.cut_index (below).
template <typename Keep>
static bool indexed_crossings(const Mesh& mesh, const PlaneCut& cut, Keep keep, Buf<CutSegment>& segs);
// Other surfaces have no index: every triangle is visited.
template <typename Cut, typename Keep>
static bool indexed_crossings(const Mesh&, const Cut&, Keep, Buf<CutSegment>&) {
	return false;
}

// Links crossing segments, in triangle order, by their shared mesh edges into loops (closed) or chains (open, at
// mesh holes). Non-manifold edges (more than two triangles) pair up in a fixed order. Appends to `out`.
static bool link_segments(Arena& arena, const Buf<CutSegment>& segs, Section& out) {
	size_t ns = segs.size();
	if (ns == 0) return true;
	// The segments' ends (ref = segment * 2 + end) pair up by mesh edge in ref order: an edge's first end with its
	// second, its third with its fourth (a non-manifold edge). A table of the edge keys + 1 (open addressing, at least
	// twice as many slots as ends, 0 an empty slot) holds each edge's end still unpaired.
	struct Slot {
		uint64_t key;
		uint32_t open;
	};
	size_t bits = 4;
	while ((size_t(1) << bits) < 4 * ns) ++bits;
	const size_t mask = (size_t(1) << bits) - 1;
	Buf<Slot> table(arena);
	Buf<uint32_t> partner(arena);
	Buf<uint8_t> visited(arena);
	if (!table.resize(mask + 1) || !partner.grow(ns * 2) || !visited.resize(ns)) return false;
	for (size_t r = 0; r < ns * 2; ++r) {
		partner[r] = UINT32_MAX;
		uint64_t key = segs[r / 2].key[r % 2] + 1; // below 2^64 - 1: the lower vertex is less than the upper
		size_t h = size_t((key * 0x9E3779B97F4A7C15ull) >> (64 - bits));
		while (table[h].key != 0 && table[h].key != key) h = (h + 1) & mask;
		Slot& slot = table[h];
		if (slot.key == 0) {
			slot.key = key;
			slot.open = uint32_t(r);
		} else if (slot.open == UINT32_MAX) {
			slot.open = uint32_t(r);
		} else {
			partner[r] = slot.open;
			partner[slot.open] = uint32_t(r);
			slot.open = UINT32_MAX;
		}
	}
	// Walk open chains first (they start at an unpaired end), then the closed loops.
	for (int pass = 0; pass < 2; ++pass) {
		for (size_t s0 = 0; s0 < ns; ++s0) {
			if (visited[s0]) continue;
			int start_end = -1;
			if (pass == 0) {
				if (partner[s0 * 2] == UINT32_MAX) start_end = 0;
				else if (partner[s0 * 2 + 1] == UINT32_MAX) start_end = 1;
				else continue;
			} else {
				start_end = 0;
			}
			Loop loop;
			loop.first = uint32_t(out.points.size());
			size_t s = s0;
			int e = start_end;
			out.points.push_back(segs[s].p[e]);
			bool closed = false;
			for (;;) {
				visited[s] = 1;
				int other = 1 - e;
				uint32_t next = partner[s * 2 + size_t(other)];
				if (next == UINT32_MAX) break;
				size_t ns2 = next / 2;
				if (ns2 == s0 && pass == 1) {
					closed = true;
					break;
				}
				if (visited[ns2]) break;
				out.points.push_back(segs[s].p[other]);
				s = ns2;
				e = int(next % 2);
			}
			if (!closed) out.points.push_back(segs[s].p[1 - e]);
			if (arena.failed) return false;
			loop.count = uint32_t(out.points.size() - loop.first);
			loop.closed = closed;
			measure_loop(out.points.data + loop.first, loop, out.shapes);
			if (!out.loops.push_back(loop)) return false;
		}
	}
	return !arena.failed;
}

// Cuts the triangles `tris` (all triangles when tris == nullptr) of `mesh` with the surface `cut` and links the
// crossing segments into loops and chains (link_segments). A plane cut of all triangles visits only the cells of
// mesh.cut_index it crosses, when there is one; the section is the same.
template <typename Cut>
static bool section_mesh(Arena& arena, const Mesh& mesh, const uint32_t* tris, size_t tri_count, const Cut& cut,
                         Section& out) {
	Buf<CutSegment> segs(arena);
	auto all = [](size_t) { return true; };
	if (tris || !mesh.cut_index || !indexed_crossings(mesh, cut, all, segs)) {
		if (arena.failed) return false;
		segs.clear();
		size_t n = tris ? tri_count : mesh.triangle_count();
		CutSegment s;
		for (size_t k = 0; k < n; ++k)
			if (cut_triangle(mesh, tris ? tris[k] : k, cut, s) && !segs.push_back(s)) return false;
	}
	return link_segments(arena, segs, out);
}

// A plane cut of the triangles `keep` accepts (keep(t) for triangle t), as section_mesh of their list would give.
template <typename Keep>
static bool section_mesh_where(Arena& arena, const Mesh& mesh, const PlaneCut& cut, Keep keep, Section& out) {
	Buf<CutSegment> segs(arena);
	if (!mesh.cut_index || !indexed_crossings(mesh, cut, keep, segs)) {
		if (arena.failed) return false;
		segs.clear();
		CutSegment s;
		for (size_t t = 0; t < mesh.triangle_count(); ++t)
			if (keep(t) && cut_triangle(mesh, t, cut, s) && !segs.push_back(s)) return false;
	}
	return link_segments(arena, segs, out);
}

// Compressed bucket lists (CSR), shared by the slicing indices and cluster_loops: visit(t, emit) calls emit(b) for
// every bucket b that item t belongs to; afterwards the items of bucket b are items[start[b] .. start[b + 1]).
template <typename Visit>
static bool build_buckets(size_t buckets, size_t item_count, Visit visit, Buf<uint32_t>& start, Buf<uint32_t>& items) {
	if (!start.grow(buckets + 1)) return false;
	memset(start.data, 0, start.size() * sizeof(uint32_t));
	for (size_t t = 0; t < item_count; ++t) visit(t, [&](size_t b) { start[b]++; });
	uint32_t sum = 0;
	for (size_t b = 0; b <= buckets; ++b) {
		uint32_t c = start[b];
		start[b] = sum;
		sum += c;
	}
	if (!items.grow(sum)) return false;
	for (size_t t = 0; t < item_count; ++t) visit(t, [&](size_t b) { items[start[b]++] = uint32_t(t); });
	for (size_t b = buckets; b > 0; --b) start[b] = start[b - 1];
	start[0] = 0;
	return true;
}

// 2D coordinates of a point in the plane with orthonormal basis (u, w).
inline Vec2 plane_coords(Vec3 p, Vec3 u, Vec3 w) {
	return Vec2(dot(p, u), dot(p, w));
}

static bool point_in_loop(const Section& s, const Loop& l, Vec2 p, Vec3 u, Vec3 w) {
	bool inside = false;
	for (uint32_t i = 0; i < l.count; ++i) {
		Vec2 a = plane_coords(s.points[l.first + i], u, w);
		Vec2 b = plane_coords(s.points[l.first + (i + 1) % l.count], u, w);
		if ((a.y > p.y) != (b.y > p.y)) {
			double x = a.x + (p.y - a.y) * (b.x - a.x) / (b.y - a.y);
			if (x > p.x) inside = !inside;
		}
	}
	return inside;
}

static bool segments_cross(Vec2 a, Vec2 b, Vec2 c, Vec2 d) {
	double d1 = cross(b - a, c - a), d2 = cross(b - a, d - a), d3 = cross(d - c, a - c), d4 = cross(d - c, b - c);
	return ((d1 > 0) != (d2 > 0)) && ((d3 > 0) != (d4 > 0));
}

// Groups the loops of a plane section (normal n) into blobs: loops that cross or contain one another form one
// region of the body (overlapping pieces of a multi-part character, a hole inside a loop). Sets Loop::blob to a
// dense id ordered by first loop, and blob_count.
static void cluster_loops(Arena& arena, Section& s, Vec3 n) {
	size_t nl = s.loops.size();
	s.blob_count = 0;
	if (nl == 0) return;
	Vec3 u = any_orthogonal(n), w = cross(n, u);
	UnionFind uf(arena);
	Buf<Vec2> lo(arena), hi(arena), pc(arena);
	if (!uf.init(nl) || !lo.resize(nl) || !hi.resize(nl) || !pc.resize(s.points.size())) return;
	// In-plane coordinates and bounding boxes: along the normal every loop is flat, so 3D boxes would compare
	// rounding noise.
	for (size_t i = 0; i < s.points.size(); ++i) pc[i] = plane_coords(s.points[i], u, w);
	Vec2 all_lo(DBL_MAX, DBL_MAX), all_hi(-DBL_MAX, -DBL_MAX);
	for (size_t i = 0; i < nl; ++i) {
		const Loop& l = s.loops[i];
		lo[i] = Vec2(DBL_MAX, DBL_MAX);
		hi[i] = Vec2(-DBL_MAX, -DBL_MAX);
		for (uint32_t q = 0; q < l.count; ++q) {
			Vec2 c = pc[l.first + q];
			lo[i] = Vec2(std::min(lo[i].x, c.x), std::min(lo[i].y, c.y));
			hi[i] = Vec2(std::max(hi[i].x, c.x), std::max(hi[i].y, c.y));
		}
		all_lo = Vec2(std::min(all_lo.x, lo[i].x), std::min(all_lo.y, lo[i].y));
		all_hi = Vec2(std::max(all_hi.x, hi[i].x), std::max(all_hi.y, hi[i].y));
	}
	// Containment: a loop inside a closed one (a hole, a piece within another). Each loop is joined to its
	// smallest container only, the closed loop of least area at least its own whose box overlaps its box and
	// that holds its first point: loops that do not cross nest, so every larger container holds that one and
	// is reached through it; loops that cross are joined below. Candidates come from a grid over the section
	// (loops whose boxes cover at most 16 cells are listed in them, larger ones in one list sorted by area), and
	// at most 64 are looked at per loop, so that nested or scattered loops cost a constant each.
	{
		const int kMaxCovered = 16, kMaxCandidates = 64;
		int g = int(std::min(256.0, std::max(1.0, std::sqrt(double(nl)))));
		double ex = std::max(all_hi.x - all_lo.x, 1e-300), ey = std::max(all_hi.y - all_lo.y, 1e-300);
		auto cell = [&](double v, double o, double e) { return std::min(g - 1, std::max(0, int((v - o) / e * g))); };
		Buf<double> area(arena);
		Buf<uint32_t> large(arena), start(arena), items(arena), cand(arena);
		if (!area.resize(nl)) return;
		for (size_t i = 0; i < nl; ++i) {
			const Loop& l = s.loops[i];
			double a2 = 0;
			if (l.closed)
				for (uint32_t q = 0; q < l.count; ++q) a2 += cross(pc[l.first + q], pc[l.first + (q + 1) % l.count]);
			area[i] = 0.5 * fabs(a2);
		}
		auto covered = [&](size_t i, int& x0, int& x1, int& y0, int& y1) {
			x0 = cell(lo[i].x, all_lo.x, ex);
			x1 = cell(hi[i].x, all_lo.x, ex);
			y0 = cell(lo[i].y, all_lo.y, ey);
			y1 = cell(hi[i].y, all_lo.y, ey);
			return (x1 - x0 + 1) * (y1 - y0 + 1);
		};
		size_t cells = size_t(g) * size_t(g);
		if (!build_buckets(
		        cells, nl,
		        [&](size_t i, auto emit) {
			        int x0, x1, y0, y1;
			        if (!s.loops[i].closed || covered(i, x0, x1, y0, y1) > kMaxCovered) return;
			        for (int y = y0; y <= y1; ++y)
				        for (int x = x0; x <= x1; ++x) emit(size_t(y) * size_t(g) + size_t(x));
		        },
		        start, items))
			return;
		for (size_t i = 0; i < nl; ++i) {
			int x0, x1, y0, y1;
			if (s.loops[i].closed && covered(i, x0, x1, y0, y1) > kMaxCovered) large.push_back(uint32_t(i));
		}
		auto by_area = [&](uint32_t x, uint32_t y) { return area[x] != area[y] ? area[x] < area[y] : x < y; };
		std::sort(large.begin(), large.end(), by_area);
		if (arena.failed) return;
		for (size_t i = 0; i < nl; ++i) {
			const Loop& a = s.loops[i];
			Vec2 p = pc[a.first];
			auto fits = [&](uint32_t j) {
				return j != i && area[j] >= area[i] &&
				       !(lo[i].x > hi[j].x || lo[j].x > hi[i].x || lo[i].y > hi[j].y || lo[j].y > hi[i].y);
			};
			// Small candidates from p's cell, then the large ones from area[i] up, merged by area.
			size_t c = size_t(cell(p.y, all_lo.y, ey)) * size_t(g) + size_t(cell(p.x, all_lo.x, ex));
			cand.clear();
			for (uint32_t k = start[c]; k < start[c + 1]; ++k)
				if (fits(items[k])) cand.push_back(items[k]);
			if (arena.failed) return;
			std::sort(cand.begin(), cand.end(), by_area);
			uint32_t* big = std::lower_bound(large.begin(), large.end(), uint32_t(i),
			                                 [&](uint32_t x, uint32_t ref) { return area[x] < area[ref]; });
			size_t k = 0;
			for (int looked = 0; looked < kMaxCandidates; ++looked) {
				bool from_cell = k < cand.size() && (big == large.end() || by_area(cand[k], *big));
				if (!from_cell && big == large.end()) break;
				uint32_t j = from_cell ? cand[k++] : *big++;
				++s.cluster_work;
				if (!fits(j)) continue;
				s.cluster_work += s.loops[j].count;
				if (point_in_loop(s, s.loops[j], p, u, w)) {
					uf.unite(uint32_t(i), j);
					break;
				}
			}
		}
	}
	// Crossings (none to find when containment left one blob): every edge (the closing one of closed loops
	// included) goes into the cells of a uniform grid
	// over the section that its box touches; only edges sharing a cell are tested. Testing all pairs of edges
	// of overlapping loops was quadratic: on a mesh with holes a section falls into dozens of open chains whose
	// boxes overlap, and that took seconds per section.
	bool one_blob = true;
	for (size_t i = 1; i < nl && one_blob; ++i) one_blob = uf.find(uint32_t(i)) == uf.find(0);
	if (!one_blob) {
		size_t edges = 0;
		for (size_t i = 0; i < nl; ++i) edges += s.loops[i].closed ? s.loops[i].count : s.loops[i].count - 1;
		int g = int(std::min(256.0, std::max(1.0, std::sqrt(double(edges)))));
		double ex = std::max(all_hi.x - all_lo.x, 1e-300), ey = std::max(all_hi.y - all_lo.y, 1e-300);
		auto cell = [&](double v, double o, double e) { return std::min(g - 1, std::max(0, int((v - o) / e * g))); };
		struct Edge {
			uint32_t loop, p;
		};
		Buf<uint32_t> start(arena), count(arena);
		Buf<Edge> items(arena);
		size_t cells = size_t(g) * size_t(g);
		if (!start.resize(cells + 1) || !count.resize(cells)) return;
		for (size_t c = 0; c < cells; ++c) count[c] = 0;
		auto each_cell = [&](uint32_t li, uint32_t p, auto&& fn) {
			const Loop& l = s.loops[li];
			Vec2 e0 = pc[l.first + p], e1 = pc[l.first + (p + 1) % l.count];
			int x0 = cell(std::min(e0.x, e1.x), all_lo.x, ex), x1 = cell(std::max(e0.x, e1.x), all_lo.x, ex);
			int y0 = cell(std::min(e0.y, e1.y), all_lo.y, ey), y1 = cell(std::max(e0.y, e1.y), all_lo.y, ey);
			for (int y = y0; y <= y1; ++y)
				for (int x = x0; x <= x1; ++x) fn(size_t(y) * size_t(g) + size_t(x));
		};
		for (uint32_t li = 0; li < nl; ++li) {
			uint32_t ne = s.loops[li].closed ? s.loops[li].count : s.loops[li].count - 1;
			for (uint32_t p = 0; p < ne; ++p) each_cell(li, p, [&](size_t c) { ++count[c]; });
		}
		start[0] = 0;
		for (size_t c = 0; c < cells; ++c) start[c + 1] = start[c] + count[c];
		if (!items.resize(start[cells])) return;
		for (size_t c = 0; c < cells; ++c) count[c] = 0;
		for (uint32_t li = 0; li < nl; ++li) {
			uint32_t ne = s.loops[li].closed ? s.loops[li].count : s.loops[li].count - 1;
			for (uint32_t p = 0; p < ne; ++p)
				each_cell(li, p, [&](size_t c) { items[start[c] + count[c]++] = Edge{li, p}; });
		}
		// Per cell, the edges' blobs are looked up once (again after a join); a cell within one blob is skipped.
		Buf<uint32_t> root(arena);
		for (size_t c = 0; c < cells; ++c) {
			uint32_t c0 = start[c], n_in = start[c + 1] - c0;
			if (n_in < 2) continue;
			if (!root.resize(n_in)) return;
			auto refresh = [&]() {
				s.cluster_work += n_in;
				bool one = true;
				for (uint32_t x = 0; x < n_in; ++x) {
					root[x] = uf.find(items[c0 + x].loop);
					one = one && root[x] == root[0];
				}
				return one;
			};
			if (refresh()) continue;
			bool one = false;
			for (uint32_t x = 0; x < n_in && !one; ++x)
				for (uint32_t y = x + 1; y < n_in; ++y) {
					Edge ea = items[c0 + x], eb = items[c0 + y];
					++s.cluster_work;
					if (root[x] == root[y]) continue;
					const Loop &a = s.loops[ea.loop], &b = s.loops[eb.loop];
					if (segments_cross(pc[a.first + ea.p], pc[a.first + (ea.p + 1) % a.count], pc[b.first + eb.p],
					                   pc[b.first + (eb.p + 1) % b.count])) {
						uf.unite(ea.loop, eb.loop);
						if ((one = refresh())) break;
					}
				}
		}
	}
	Buf<uint32_t> id(arena);
	if (!id.resize(nl)) return;
	for (size_t i = 0; i < nl; ++i) id[i] = UINT32_MAX;
	for (size_t i = 0; i < nl; ++i) {
		uint32_t r = uf.find(uint32_t(i));
		if (id[r] == UINT32_MAX) id[r] = s.blob_count++;
		s.loops[i].blob = id[r];
	}
}

// A region of a plane section: the loops of one blob merged. The centroid is the perimeter-weighted mean of
// the loop centroids.
struct Blob {
	Vec3 centroid;
	double perimeter = 0, area = 0;
	Vec3 lo, hi;
	uint32_t loops = 0;
};

static void blobs_of(const Section& s, Blob* out, uint32_t capacity) {
	for (uint32_t b = 0; b < capacity; ++b) {
		out[b] = Blob();
		out[b].lo = Vec3(DBL_MAX, DBL_MAX, DBL_MAX);
		out[b].hi = -out[b].lo;
	}
	for (size_t i = 0; i < s.loops.size(); ++i) {
		const Loop& l = s.loops[i];
		if (l.blob >= capacity) continue;
		Blob& b = out[l.blob];
		b.centroid += l.centroid * l.perimeter;
		b.perimeter += l.perimeter;
		// A loop inside another of its blob is a hole: the larger area wins (outer outline).
		b.area = std::max(b.area, l.area);
		b.loops++;
		for (int ax = 0; ax < 3; ++ax) {
			b.lo[ax] = std::min(b.lo[ax], l.lo[ax]);
			b.hi[ax] = std::max(b.hi[ax], l.hi[ax]);
		}
	}
	for (uint32_t b = 0; b < capacity; ++b)
		if (out[b].perimeter > 0) out[b].centroid = out[b].centroid * (1 / out[b].perimeter);
}

// Slicing index for many parallel planes along one axis: triangles bucketed by their extent along the axis,
// so that a plane at height h only visits the triangles of h's bucket (each triangle is in every bucket its
// extent touches; one across more than kMaxBuckets is in `large`, which every plane visits). Build O(n), query
// O(bucket).
struct AxisIndex {
	Vec3 axis;
	double lo = 0, hi = 0, bucket_size = 1;
	uint32_t buckets = 0;
	Buf<uint32_t> start; // CSR: triangles of bucket b are items[start[b] .. start[b + 1])
	Buf<uint32_t> items;
	Buf<uint32_t> large; // triangles across more than kMaxBuckets buckets (spikes), visited by every plane
	Buf<double> height;  // per vertex, dot(vertex, axis): a plane's values at the corners without their positions
	static const uint32_t kMaxBuckets = 64;
	explicit AxisIndex(Arena& a) : start(a), items(a), large(a), height(a) {}

	bool build(const Mesh& m, Vec3 axis_) {
		axis = axis_;
		const size_t n = m.triangle_count();
		Arena& arena = *start.arena;
		Buf<uint64_t> range(arena); // per triangle: its first and last bucket
		if (!height.grow(m.vertices.size()) || !range.grow(n)) return false;
		for (size_t v = 0; v < m.vertices.size(); ++v) height[v] = dot(m.vertices[v], axis);
		lo = DBL_MAX;
		hi = -DBL_MAX;
		// The range of the body's triangles (not of unused vertices or dropped parts).
		for (uint32_t v : m.used) {
			lo = std::min(lo, height[v]);
			hi = std::max(hi, height[v]);
		}
		// Buckets half the triangles' mean extent along the axis (from up to 4096 spread over the list): a triangle
		// lies in about three, and a plane visits about twice the triangles it cuts.
		auto extent = [&](size_t t, double& a, double& b) {
			double h0 = height[m.triangles[3 * t]], h1 = height[m.triangles[3 * t + 1]],
			       h2 = height[m.triangles[3 * t + 2]];
			a = std::min(h0, std::min(h1, h2));
			b = std::max(h0, std::max(h1, h2));
		};
		double mean = 0, a, b;
		size_t samples = std::min<size_t>(n, 4096);
		for (size_t i = 0; i < samples; ++i) {
			extent(i * n / samples, a, b);
			mean += (b - a) / double(samples);
		}
		double span = n ? hi - lo : 0;
		double size = std::max(0.5 * mean, span / 65536);
		buckets = size > 0 ? uint32_t(std::min(65536.0, std::max(1.0, ceil(span / size)))) : 1;
		bucket_size = std::max(span / buckets, 1e-300);
		if (!start.grow(size_t(buckets) + 1)) return false;
		memset(start.data, 0, start.size() * sizeof(uint32_t));
		large.clear();
		uint64_t sum = 0;
		for (size_t t = 0; t < n; ++t) {
			extent(t, a, b);
			uint32_t b0 = bucket_of(a), b1 = bucket_of(b);
			range[t] = uint64_t(b0) | uint64_t(b1) << 32;
			if (b1 - b0 >= kMaxBuckets || sum + (b1 - b0 + 1) > UINT32_MAX) {
				if (!large.push_back(uint32_t(t))) return false;
				range[t] = 1; // first > last: in no bucket
				continue;
			}
			sum += b1 - b0 + 1;
			for (uint32_t k = b0; k <= b1; ++k) ++start[k];
		}
		sum = 0;
		for (size_t k = 0; k <= buckets; ++k) {
			uint32_t c = start[k];
			start[k] = uint32_t(sum);
			sum += c;
		}
		if (!items.grow(size_t(sum))) return false;
		for (size_t t = 0; t < n; ++t)
			for (uint32_t k = uint32_t(range[t]); k <= uint32_t(range[t] >> 32); ++k) items[start[k]++] = uint32_t(t);
		for (size_t k = buckets; k > 0; --k) start[k] = start[k - 1];
		start[0] = 0;
		return true;
	}
	uint32_t bucket_of(double h) const {
		double f = (h - lo) / bucket_size;
		if (!(f > 0)) return 0;
		return uint32_t(std::min<double>(f, buckets - 1));
	}
	// Plane section perpendicular to the axis at height h: the triangles of h's bucket and the large ones, merged in
	// triangle order.
	bool section(Arena& arena, const Mesh& m, double h, Section& out) const {
		uint32_t b = bucket_of(h);
		PlaneCut cut{axis, h};
		Buf<CutSegment> segs(arena);
		CutSegment s;
		const uint32_t *p = items.data + start[b], *p_end = items.data + start[b + 1];
		const uint32_t *q = large.begin(), *q_end = large.end();
		while (p != p_end || q != q_end) {
			uint32_t t = q == q_end || (p != p_end && *p < *q) ? *p++ : *q++;
			// The plane's values dot(axis, p) - h, as cut.value gives them.
			const uint32_t* id = m.triangles.data + 3 * size_t(t);
			double f[3] = {height[id[0]] - h, height[id[1]] - h, height[id[2]] - h};
			if (segment_of(m, t, id, f, cut, s) && !segs.push_back(s)) return false;
		}
		if (!link_segments(arena, segs, out)) return false;
		cluster_loops(arena, out, axis);
		return !arena.failed;
	}
};

// Whether the ray o + s d (s > 0) meets triangle t of `m` (Moller-Trumbore).
inline bool ray_meets(const Mesh& m, size_t t, Vec3 o, Vec3 d) {
	Vec3 a = m.corner(t, 0), e1 = m.corner(t, 1) - a, e2 = m.corner(t, 2) - a, q = cross(d, e2);
	double det = dot(e1, q);
	if (fabs(det) < 1e-300) return false;
	Vec3 sa = o - a, r = cross(sa, e1);
	double u = dot(sa, q) / det, v = dot(d, r) / det;
	return u >= 0 && v >= 0 && u + v <= 1 && dot(e2, r) / det > 0;
}

// Uniform grid of the triangles for plane sections in any direction: a plane visits the triangles of the cells it
// crosses. Cells are four times the triangles' mean extent (a plane's cells hold a few times the triangles it
// cuts), or larger where there would be more cells than triangles. A triangle is listed in every cell its bounding
// box overlaps; one that would be listed in more than kMaxCells (a spike, a long sliver) is in `large`, which every
// plane visits. Build O(n), a plane O(cells it crosses + their triangles).
struct CutIndex {
	static const int kMaxCells = 64;
	Vec3 lo;
	double cell = 1;
	int n[3] = {1, 1, 1};
	Buf<uint32_t> start, items, large; // CSR: triangles of cell c are items[start[c] .. start[c + 1])
	mutable size_t visited = 0;        // the triangles the last plane visited (its cost)
	explicit CutIndex(Arena& a) : start(a), items(a), large(a) {}

	double inv_cell = 1;
	int index(double v, int k) const {
		double f = floor((v - lo[k]) * inv_cell);
		return f < 0 ? 0 : f > n[k] - 1 ? n[k] - 1 : int(f);
	}
	size_t id(int x, int y, int z) const {
		return (size_t(z) * size_t(n[1]) + size_t(y)) * size_t(n[0]) + size_t(x);
	}
	bool build(Arena& arena, const Mesh& m) {
		const size_t nt = m.triangle_count();
		lo = m.bbox_min;
		Vec3 ext = m.bbox_max - m.bbox_min;
		// The mean extent from up to 4096 triangles spread over the list (the cell size steers only the speed).
		double mean = 0;
		size_t samples = std::min<size_t>(nt, 4096);
		for (size_t i = 0; i < samples; ++i) {
			size_t t = i * nt / samples;
			Vec3 a = m.corner(t, 0), b = m.corner(t, 1), c = m.corner(t, 2);
			double e = 0;
			for (int k = 0; k < 3; ++k)
				e = std::max(e, std::max(a[k], std::max(b[k], c[k])) - std::min(a[k], std::min(b[k], c[k])));
			mean += e;
		}
		mean = samples ? mean / double(samples) : 0;
		double volume = std::max(ext.x, 1e-9 * m.diagonal) * std::max(ext.y, 1e-9 * m.diagonal) *
		                std::max(ext.z, 1e-9 * m.diagonal);
		cell = std::max({4 * mean, cbrt(volume / double(std::max<size_t>(nt, 1))), 1e-300});
		// A flat, wide body could need more than 1024 cells along an axis: then the cells grow.
		for (int k = 0; k < 3; ++k) cell = std::max(cell, ext[k] / 1023.5);
		inv_cell = 1 / cell;
		for (int k = 0; k < 3; ++k) n[k] = std::min(1024, int(floor(ext[k] * inv_cell)) + 1);
		// Each vertex's cell, 10 bits per axis (index never decreases, so a triangle's cells run from the least to the
		// greatest of its corners' cells along each axis); each triangle's range, 10 bits per bound; the cells' counts.
		const size_t cells = size_t(n[0]) * size_t(n[1]) * size_t(n[2]);
		Buf<uint32_t> at(arena);
		Buf<uint64_t> range(arena);
		large.clear();
		if (!at.grow(m.vertices.size()) || !range.grow(nt) || !start.grow(cells + 1)) return false;
		for (size_t v = 0; v < m.vertices.size(); ++v) {
			Vec3 p = m.vertices[v];
			at[v] = uint32_t(index(p.x, 0)) | uint32_t(index(p.y, 1)) << 10 | uint32_t(index(p.z, 2)) << 20;
		}
		memset(start.data, 0, start.size() * sizeof(uint32_t));
		uint64_t listed = 0;
		for (size_t t = 0; t < nt; ++t) {
			uint32_t a = at[m.triangles[3 * t]], b = at[m.triangles[3 * t + 1]], c = at[m.triangles[3 * t + 2]];
			int i0[3], i1[3];
			size_t covered = 1;
			uint64_t r = 0;
			for (int k = 0; k < 3; ++k) {
				int ia = int(a >> (10 * k) & 1023), ib = int(b >> (10 * k) & 1023), ic = int(c >> (10 * k) & 1023);
				i0[k] = std::min(ia, std::min(ib, ic));
				i1[k] = std::max(ia, std::max(ib, ic));
				covered *= size_t(i1[k] - i0[k] + 1);
				r |= (uint64_t(i0[k]) | uint64_t(i1[k]) << 10) << (20 * k);
			}
			if (covered > size_t(kMaxCells) || listed + covered > UINT32_MAX) {
				if (!large.push_back(uint32_t(t))) return false;
				r = UINT64_MAX;
			} else {
				listed += covered;
				for (int z = i0[2]; z <= i1[2]; ++z)
					for (int y = i0[1]; y <= i1[1]; ++y)
						for (int x = i0[0]; x <= i1[0]; ++x) ++start[id(x, y, z)];
			}
			range[t] = r;
		}
		uint32_t sum = 0;
		for (size_t c = 0; c <= cells; ++c) {
			uint32_t k = start[c];
			start[c] = sum;
			sum += k;
		}
		if (!items.grow(sum)) return false;
		for (size_t t = 0; t < nt; ++t) {
			uint64_t r = range[t];
			if (r == UINT64_MAX) continue;
			int x0 = int(r & 1023), x1 = int(r >> 10 & 1023), y0 = int(r >> 20 & 1023), y1 = int(r >> 30 & 1023),
			    z0 = int(r >> 40 & 1023), z1 = int(r >> 50 & 1023);
			for (int z = z0; z <= z1; ++z)
				for (int y = y0; y <= y1; ++y)
					for (int x = x0; x <= x1; ++x) items[start[id(x, y, z)]++] = uint32_t(t);
		}
		for (size_t c = cells; c > 0; --c) start[c] = start[c - 1];
		start[0] = 0;
		return true;
	}

	// Whether the ray o + s d (s > 0) meets a triangle: the large ones, then the cells along the ray (3D DDA) until a
	// hit or the ray leaves the grid. `o` must lie in the mesh's box. A triangle the ray meets is listed in the
	// cell where it does, so the answer is that of a test of every triangle.
	bool ray_hits(const Mesh& m, Vec3 o, Vec3 d) const {
		for (uint32_t t : large)
			if (ray_meets(m, t, o, d)) return true;
		int c[3], step[3];
		double next[3], delta[3];
		for (int k = 0; k < 3; ++k) {
			c[k] = index(o[k], k);
			step[k] = d[k] > 0 ? 1 : -1;
			double edge = lo[k] + cell * (c[k] + (d[k] > 0 ? 1 : 0));
			next[k] = d[k] != 0 ? (edge - o[k]) / d[k] : DBL_MAX;
			delta[k] = d[k] != 0 ? cell / fabs(d[k]) : DBL_MAX;
		}
		for (;;) {
			size_t cid = id(c[0], c[1], c[2]);
			for (uint32_t k = start[cid]; k < start[cid + 1]; ++k)
				if (ray_meets(m, items[k], o, d)) return true;
			int k = next[0] < next[1] ? (next[0] < next[2] ? 0 : 2) : (next[1] < next[2] ? 1 : 2);
			c[k] += step[k];
			if (c[k] < 0 || c[k] >= n[k]) return false;
			next[k] += delta[k];
		}
	}

	// The crossings of the plane with the triangles keep(t) accepts, in triangle order. A crossing triangle has a
	// point within rounding of the plane inside its box, so in one of its cells; the cells within a margin of the
	// plane (far above the rounding of the plane's values) are visited.
	template <typename Keep>
	bool crossings(const Mesh& m, const PlaneCut& cut, Keep keep, Buf<CutSegment>& out) const {
		out.clear();
		visited = 0;
		const Vec3 nrm = cut.normal;
		// The columns run along the axis nearest the normal (c); a, b span the grid across it.
		int c = 0;
		for (int k = 1; k < 3; ++k)
			if (fabs(nrm[k]) > fabs(nrm[c])) c = k;
		const int a = (c + 1) % 3, b = (c + 2) % 3;
		if (!(fabs(nrm[c]) > 0)) return false;
		double scale = fabs(cut.offset);
		for (int k = 0; k < 3; ++k) scale += fabs(nrm[k]) * (fabs(lo[k]) + cell * n[k]);
		const double margin = 1e-9 * scale + 1e-6 * cell;
		const double half = 0.5 * cell * (fabs(nrm[a]) + fabs(nrm[b])) + margin;
		CutSegment s;
		int at[3];
		for (at[b] = 0; at[b] < n[b]; ++at[b])
			for (at[a] = 0; at[a] < n[a]; ++at[a]) {
				// Along c, the plane over this column's cross-section lies within [v0, v1].
				double r =
				    cut.offset - nrm[a] * (lo[a] + (at[a] + 0.5) * cell) - nrm[b] * (lo[b] + (at[b] + 0.5) * cell);
				double v0 = (r - half) / nrm[c], v1 = (r + half) / nrm[c];
				if (v0 > v1) std::swap(v0, v1);
				double f0 = floor((v0 - lo[c]) * inv_cell), f1 = floor((v1 - lo[c]) * inv_cell);
				if (f1 < 0 || f0 > n[c] - 1) continue;
				int k0 = f0 < 0 ? 0 : int(f0), k1 = f1 > n[c] - 1 ? n[c] - 1 : int(f1);
				for (at[c] = k0; at[c] <= k1; ++at[c]) {
					size_t cid = id(at[0], at[1], at[2]);
					visited += start[cid + 1] - start[cid];
					for (uint32_t k = start[cid]; k < start[cid + 1]; ++k)
						if (cut_triangle(m, items[k], cut, s) && keep(size_t(items[k])) && !out.push_back(s))
							return false;
				}
			}
		visited += large.size();
		for (uint32_t t : large)
			if (cut_triangle(m, t, cut, s) && keep(size_t(t)) && !out.push_back(s)) return false;
		// Triangle order, each once (a triangle in several of the cells came once from each).
		std::sort(out.begin(), out.end(), [](const CutSegment& x, const CutSegment& y) { return x.t < y.t; });
		size_t w = 0;
		for (size_t i = 0; i < out.size(); ++i)
			if (w == 0 || out[i].t != out[w - 1].t) out[w++] = out[i];
		out.count = w;
		return true;
	}
};

template <typename Keep>
static bool indexed_crossings(const Mesh& mesh, const PlaneCut& cut, Keep keep, Buf<CutSegment>& segs) {
	return mesh.cut_index->crossings(mesh, cut, keep, segs);
}

} // namespace skelfit

// [SECTION] prealign
namespace skelfit {

// Body frame: up = normal of the transverse plane, front = normal of the frontal plane, left = up x front.
// Heights are measured along up from the lowest point of the body (h_min).
struct Frame {
	Vec3 up, front, left;
	double h_min = 0, h_max = 0, height = 0;
	uint32_t up_cue = SKELFIT_CUE_NONE, front_cue = SKELFIT_CUE_NONE;
	Vec3 at(double lateral, double frontal, double h) const {
		return left * lateral + front * frontal + up * (h_min + h);
	}
};

// Joint positions with a validity mask, indexed by skelfit_joint_id.
struct Skeleton {
	Vec3 p[SKELFIT_JOINT_COUNT];
	uint32_t flags[SKELFIT_JOINT_COUNT] = {};
	float confidence[SKELFIT_JOINT_COUNT] = {};
	bool wrist_at_rim[2] = {false, false}; // left, right: the wrist is the rim of a hole that took the hand
	void set(int j, Vec3 v, uint32_t f, float c) {
		p[j] = v;
		flags[j] = f | SKELFIT_JOINT_FLAG_VALID;
		confidence[j] = c;
	}
	bool valid(int j) const {
		return (flags[j] & SKELFIT_JOINT_FLAG_VALID) != 0;
	}
};

// Area-weighted PCA of the surface (triangle centroids weighted by area): tessellation independent.
static Pca3 surface_pca(Arena&, const Mesh& m) {
	return pca3_of(m.triangle_count(), [&](size_t t, Vec3& c, double& w) {
		Vec3 a = m.corner(t, 0), b = m.corner(t, 1), d = m.corner(t, 2);
		c = (a + b + d) * (1.0 / 3);
		w = 0.5 * length(cross(b - a, d - a));
	});
}

// The range of dot(p, axis) over the vertices of the triangles.
static void extent_along(const Mesh& m, Vec3 axis, double& lo, double& hi) {
	lo = DBL_MAX;
	hi = -DBL_MAX;
	for (uint32_t v : m.used) {
		double h = dot(m.vertices[v], axis);
		lo = std::min(lo, h);
		hi = std::max(hi, h);
	}
}

// Number of blobs of a full-pass plane section, and the perimeters of the two largest.
static uint32_t count_blobs(Arena& arena, const Mesh& m, Vec3 axis, double h, double* p0, double* p1) {
	Section s(arena);
	s.shapes = false; // blobs and perimeters only
	PlaneCut cut{axis, h};
	if (!section_mesh(arena, m, nullptr, 0, cut, s)) return 0;
	cluster_loops(arena, s, axis);
	ArenaBox<Blob> blobs(arena, 32);
	if (!blobs.ok) return 0;
	uint32_t nb = std::min<uint32_t>(s.blob_count, 32);
	blobs_of(s, blobs.get(), nb);
	double a = 0, b = 0;
	for (uint32_t i = 0; i < nb; ++i) {
		double p = blobs[i].perimeter;
		if (p > a) {
			b = a;
			a = p;
		} else if (p > b) {
			b = p;
		}
	}
	if (p0) *p0 = a;
	if (p1) *p1 = b;
	return s.blob_count;
}

// Up axis without a hint: of the six signed principal axes, the one along which the body shows a human's
// loop structure — two legs of similar girth low down, one head at the top (works for A- and T-pose, where
// the arm span may equal the height and the PCA alone cannot tell). Returns false if no axis shows it. `centre`, if
// given, receives the surface's area centroid (the principal axes' origin).
static bool detect_up(Arena& arena, const Mesh& m, Vec3& up, uint32_t& warnings, Vec3* centre = nullptr) {
	Pca3 p = surface_pca(arena, m);
	if (centre) *centre = p.mean;
	static const double low[4] = {0.08, 0.15, 0.22, 0.30};
	static const double high[2] = {0.93, 0.965};
	int best_score = -1;
	Vec3 best;
	for (int a = 0; a < 3; ++a) {
		Vec3 axis = p.eigen.vectors[a];
		double lo, hi;
		extent_along(m, axis, lo, hi);
		for (int sign = 1; sign >= -1; sign -= 2) {
			int score = 0;
			for (double f : low) {
				double h = sign > 0 ? lo + f * (hi - lo) : hi - f * (hi - lo);
				double p0 = 0, p1 = 0;
				uint32_t n = count_blobs(arena, m, axis, h, &p0, &p1);
				if (n == 2 && p1 > 0.5 * p0) score += 2;
			}
			for (double f : high) {
				double h = sign > 0 ? lo + f * (hi - lo) : hi - f * (hi - lo);
				if (count_blobs(arena, m, axis, h, nullptr, nullptr) == 1) score += 1;
			}
			// Ties go to the longer principal axis (a = 0 first), then to +axis.
			if (score > best_score) {
				best_score = score;
				best = axis * double(sign);
			}
		}
	}
	if (arena.failed || best_score < 4) return false;
	if (best_score < 8) warnings |= SKELFIT_WARNING_UP_GUESSED;
	up = best;
	return true;
}

// The principal axes tilt the up axis by about a degree within the sagittal plane (the body is not symmetric
// front to back). The resting plane (resting_plane_up) corrects that; where it finds no resting face, this
// fallback assumes flat soles: the normal of a plane fitted to the
// triangles within 0.4% of H of the lowest point (area-weighted) is the vertical. Used when the soles cover
// at least a few cm^2 and their normal is within 8 degrees of the principal-axis estimate (feet on tiptoe
// or in heeled shoes keep that estimate). Two refinements: the second one with the band of the first.
static void refine_up_by_soles(Arena& arena, const Mesh& m, Vec3& up) {
	for (int iter = 0; iter < 2; ++iter) {
		double lo, hi;
		extent_along(m, up, lo, hi);
		double band = 0.004 * (hi - lo);
		Buf<Vec3> c(arena);
		Buf<double> w(arena);
		double area = 0;
		for (size_t t = 0; t < m.triangle_count(); ++t) {
			Vec3 a = m.corner(t, 0), b = m.corner(t, 1), d = m.corner(t, 2);
			if (dot(a, up) > lo + band || dot(b, up) > lo + band || dot(d, up) > lo + band) continue;
			double ar = 0.5 * length(cross(b - a, d - a));
			c.push_back((a + b + d) * (1.0 / 3));
			w.push_back(ar);
			area += ar;
		}
		if (arena.failed || c.size() < 6 || area < 2e-4 * (hi - lo) * (hi - lo)) return;
		Pca3 p = pca3(c.data, w.data, c.size());
		// A plane needs two clear in-plane directions (both feet, heel to toe).
		if (!(p.eigen.values[1] > 25 * std::max(p.eigen.values[2], 0.0))) return;
		Vec3 n = p.eigen.vectors[2];
		if (dot(n, up) < 0) n = -n;
		if (dot(n, up) < cos(8 * kPi / 180)) return;
		up = n;
	}
}

// The plane a standing body rests on: the face of the convex hull of its lowest points (heels, balls of the
// feet) above which the centre of mass lies. Its normal is the vertical whatever the soles' shape: flat, arched,
// in heeled shoes, or made of a few large triangles. A mesh clustered on a 24 mm grid has 14 triangles within the
// soles' 0.4%-of-H band, and their plane (refine_up_by_soles) stood 0.9 degrees off; the hull's face is 0.2
// degrees from the full mesh's, and that mesh's Table 1 row without hints went from 6.1 to 4.2 mm. (On the
// MakeHuman corpus both cues stand 0.0..1.4 degrees from the bodies' +Y, 0.4 on average.)
// The centre of mass `com` is the surface's area centroid (that of a uniform shell), projected along the
// starting `up`. As planes h = a x + b y + c in the (e1, e2) coordinates around that projection: the face
// maximises the plane's height there, f(a, b) = min over the points of (h - a x - b y), a concave function of the
// tilt. The points that take part are the vertices a plane within 3 degrees of `up` through the lowest one can
// reach: within tan(3.6 degrees) x the low region's span of it (both feet of a wide stance: 0.7 m apart, 44 mm;
// no fewer than 1.2% of H). A face more than 3 degrees from `up`, or at the search box's edge (the centre of mass
// not above the feet: one foot lifted, a lean, or a start too far off), is no resting face: false then.
static bool resting_plane_up_once(Arena& arena, const Mesh& m, Vec3 com, Vec3& up, Vec3& tilted);

// The resting plane from a start up to 9 degrees off (a backpack tilts the principal axes by 5): where the face
// lies at the search box's edge, the search starts again from that edge's tilt, at most twice more.
static bool resting_plane_up(Arena& arena, const Mesh& m, Vec3 com, Vec3& up) {
	Vec3 start = up;
	for (int round = 0; round < 3; ++round) {
		Vec3 tilted = up;
		if (resting_plane_up_once(arena, m, com, up, tilted)) {
			if (dot(up, start) > cos(9 * kPi / 180)) return true;
			break;
		}
		if (arena.failed || !(dot(tilted, start) > cos(9 * kPi / 180))) break;
		up = tilted;
	}
	up = start;
	return false;
}

static bool resting_plane_up_once(Arena& arena, const Mesh& m, Vec3 com, Vec3& up, Vec3& tilted) {
	double lo, hi;
	extent_along(m, up, lo, hi);
	const double H = hi - lo;
	if (!(H > 0)) return false;
	Vec3 e1 = normalize(any_orthogonal(up)), e2 = cross(up, e1);
	Buf<Vec3> q(arena); // (x, y, h) of the low points, each vertex once
	// The low region: the vertices within 5% of H of the lowest (feet and ankles); its horizontal span bounds
	// the distance between two points of the resting face.
	for (uint32_t k : m.used) {
		Vec3 v = m.vertices[k];
		double h = dot(v, up);
		if (h < lo + 0.05 * H && !q.push_back(Vec3(dot(v - com, e1), dot(v - com, e2), h))) return false;
	}
	if (q.size() < 3) return false;
	double x0 = DBL_MAX, x1 = -DBL_MAX, y0 = DBL_MAX, y1 = -DBL_MAX;
	for (size_t i = 0; i < q.size(); ++i) {
		x0 = std::min(x0, q[i].x), x1 = std::max(x1, q[i].x);
		y0 = std::min(y0, q[i].y), y1 = std::max(y1, q[i].y);
	}
	const double band = std::max(0.012 * H, tan(3.6 * kPi / 180) * sqrt((x1 - x0) * (x1 - x0) + (y1 - y0) * (y1 - y0)));
	size_t kept = 0;
	for (size_t i = 0; i < q.size(); ++i)
		if (q[i].z < lo + band) q[kept++] = q[i];
	if (kept < 3 || !q.resize(kept)) return false;
	// The searches below take f at tilts |a|, |b| <= 1.2 tan(3 degrees) only. There, a point i lies higher than a
	// point j at every tilt when z_i - z_j > reach (|x_i - x_j| + |y_i - y_j|) (reach a little more than that bound,
	// plus a margin far above rounding): i is never the lowest, and is left out; f stays the same. Each point is
	// compared with the lowest points of its and the eight neighbouring cells of a grid over (x, y).
	{
		const double reach = 1.25 * tan(3 * kPi / 180), s = 0.005 * H;
		double scale = 0;
		for (size_t i = 0; i < q.size(); ++i)
			scale = std::max(scale, fabs(q[i].z) + reach * (fabs(q[i].x) + fabs(q[i].y)));
		const double margin = 1e-9 * scale;
		const int gx = std::max(1, std::min(1024, int((x1 - x0) / s) + 1)),
		          gy = std::max(1, std::min(1024, int((y1 - y0) / s) + 1));
		const double sx = (x1 - x0) / gx, sy = (y1 - y0) / gy;
		auto cell_of = [&](const Vec3& p, int& cx, int& cy) {
			cx = sx > 0 ? std::min(gx - 1, std::max(0, int((p.x - x0) / sx))) : 0;
			cy = sy > 0 ? std::min(gy - 1, std::max(0, int((p.y - y0) / sy))) : 0;
		};
		Buf<uint32_t> lowest(arena); // per cell: its lowest point + 1, 0 for none
		if (!lowest.resize(size_t(gx) * size_t(gy))) return false;
		for (size_t i = 0; i < q.size(); ++i) {
			int cx, cy;
			cell_of(q[i], cx, cy);
			uint32_t& l = lowest[size_t(cy) * size_t(gx) + size_t(cx)];
			if (l == 0 || q[i].z < q[l - 1].z) l = uint32_t(i + 1);
		}
		size_t w = 0;
		for (size_t i = 0; i < q.size(); ++i) {
			int cx, cy;
			cell_of(q[i], cx, cy);
			bool below = false;
			for (int y = std::max(0, cy - 1); y <= std::min(gy - 1, cy + 1) && !below; ++y)
				for (int x = std::max(0, cx - 1); x <= std::min(gx - 1, cx + 1) && !below; ++x) {
					uint32_t l = lowest[size_t(y) * size_t(gx) + size_t(x)];
					if (l == 0 || l - 1 == i) continue;
					const Vec3& j = q[l - 1];
					below = q[i].z - j.z > reach * (fabs(q[i].x - j.x) + fabs(q[i].y - j.y)) + margin;
				}
			if (!below) q[w++] = q[i];
		}
		q.resize(w);
	}
	auto f = [&](double a, double b) {
		double r = DBL_MAX;
		for (size_t i = 0; i < q.size(); ++i) r = std::min(r, q[i].z - a * q[i].x - b * q[i].y);
		return r;
	};
	const double limit = tan(3 * kPi / 180);
	// f is concave, and so is its maximum over b as a function of a: nested golden-section searches over a box a
	// little wider than the bound find its maximum whatever the shape of its ridge (a grid refined around its best
	// point stopped 1.2 degrees short on a body with the feet 0.7 m apart).
	const double box = 1.2 * limit, g = 0.5 * (sqrt(5.0) - 1);
	auto golden = [&](auto value, double& arg) {
		double x_lo = -box, x_hi = box;
		double xa = x_hi - g * (x_hi - x_lo), xb = x_lo + g * (x_hi - x_lo), fa = value(xa), fb = value(xb);
		for (int it = 0; it < 36; ++it) {
			if (fa < fb) {
				x_lo = xa, xa = xb, fa = fb, xb = x_lo + g * (x_hi - x_lo), fb = value(xb);
			} else {
				x_hi = xb, xb = xa, fb = fa, xa = x_hi - g * (x_hi - x_lo), fa = value(xa);
			}
		}
		arg = 0.5 * (x_lo + x_hi);
		return value(arg);
	};
	double ba = 0, bb = 0;
	auto best_over_b = [&](double a) {
		double b;
		return golden([&](double v) { return f(a, v); }, b);
	};
	golden(best_over_b, ba);
	golden([&](double v) { return f(ba, v); }, bb);
	if (ba * ba + bb * bb > limit * limit) {
		tilted = normalize(up - e1 * ba - e2 * bb);
		return false;
	}
	up = normalize(up - e1 * ba - e2 * bb);
	return true;
}

// One level of the transverse sweep: its blobs (at most kMaxBlobs, the largest by perimeter).
static const uint32_t kMaxBlobs = 12;
struct Level {
	double h = 0; // height above h_min
	uint32_t count = 0;
	Blob blobs[kMaxBlobs];
};

struct Sweep {
	Buf<Level> levels;
	explicit Sweep(Arena& a) : levels(a) {}
	int level_at(double h, double H) const {
		int i = int(floor(h / H * kSweepLevels));
		return std::min(std::max(i, 0), int(levels.size()) - 1);
	}
};

static bool run_sweep(Arena& arena, const Mesh& m, const AxisIndex& index, const Frame& f, Sweep& sweep) {
	if (!sweep.levels.resize(kSweepLevels)) return false;
	Section s(arena);
	s.shapes = false; // the levels keep the blobs' centroids and perimeters only
	ArenaBox<Blob> box(arena, 64);
	if (!box.ok) return false;
	Blob* tmp = box.get();
	for (int i = 0; i < kSweepLevels; ++i) {
		Level& L = sweep.levels[size_t(i)];
		L.h = (i + 0.5) / kSweepLevels * f.height;
		s.clear();
		if (!index.section(arena, m, f.h_min + L.h, s)) return false;
		uint32_t nb = std::min<uint32_t>(s.blob_count, 64);
		blobs_of(s, tmp, nb);
		std::sort(tmp, tmp + nb, [](const Blob& a, const Blob& b) { return a.perimeter > b.perimeter; });
		L.count = std::min(nb, kMaxBlobs);
		for (uint32_t k = 0; k < L.count; ++k) L.blobs[k] = tmp[k];
	}
	return true;
}

// Index of the blob of a level nearest to p (in the transverse plane), within max_dist; -1 if none.
static int nearest_blob(const Level& L, Vec3 p, Vec3 up, double max_dist) {
	int best = -1;
	double bd = max_dist;
	for (uint32_t k = 0; k < L.count; ++k) {
		double d = length(reject(L.blobs[k].centroid - p, up));
		if (d < bd) {
			bd = d;
			best = int(k);
		}
	}
	return best;
}

// The two legs read off the sweep: per level, the blob of each leg (or -1), and the crotch level where the
// two merge into the pelvis.
struct LegTracks {
	int blob[2][kSweepLevels];
	int first = 0, crotch = -1; // lowest tracked level; first level of the merged pelvis
};

static bool track_legs_from(const Sweep& sw, const Frame& f, double start_h, LegTracks& lt) {
	for (int s = 0; s < 2; ++s)
		for (int i = 0; i < kSweepLevels; ++i) lt.blob[s][i] = -1;
	lt.first = 0;
	lt.crotch = -1;
	const double H = f.height;
	int start = sw.level_at(start_h, H);
	const Level& L0 = sw.levels[size_t(start)];
	if (L0.count < 2 || L0.blobs[1].perimeter < 0.4 * L0.blobs[0].perimeter) return false;
	lt.blob[0][start] = 0;
	lt.blob[1][start] = 1;
	// Upward until both legs continue in the same blob.
	for (int i = start + 1; i < kSweepLevels; ++i) {
		const Level& L = sw.levels[size_t(i)];
		int b[2];
		for (int s = 0; s < 2; ++s) {
			const Blob& prev = sw.levels[size_t(i - 1)].blobs[lt.blob[s][i - 1]];
			b[s] = nearest_blob(L, prev.centroid, f.up, 0.12 * H);
		}
		if (b[0] < 0 || b[1] < 0) return false;
		lt.blob[0][i] = b[0];
		lt.blob[1][i] = b[1];
		if (b[0] == b[1]) {
			lt.crotch = i;
			break;
		}
	}
	if (lt.crotch < 0) return false;
	// Downward into the feet.
	lt.first = start;
	for (int i = start - 1; i >= 0; --i) {
		const Level& L = sw.levels[size_t(i)];
		int b[2];
		for (int s = 0; s < 2; ++s) {
			const Blob& prev = sw.levels[size_t(i + 1)].blobs[lt.blob[s][i + 1]];
			b[s] = nearest_blob(L, prev.centroid, f.up, 0.08 * H);
		}
		if (b[0] < 0 || b[1] < 0 || b[0] == b[1]) break;
		lt.blob[0][i] = b[0];
		lt.blob[1][i] = b[1];
		lt.first = i;
	}
	return true;
}

// Start above the feet (toes may split into several loops), at 6% of H: two shins. Where a hole opens a shin
// there (a scan's missing patch: "no two legs"), higher up the shins, then just above the ankles.
static bool track_legs(const Sweep& sw, const Frame& f, LegTracks& lt) {
	for (double start : {0.06, 0.10, 0.14, 0.18, 0.03})
		if (track_legs_from(sw, f, start * f.height, lt)) return true;
	return false;
}

static Vec3 leg_centroid(const Sweep& sw, const LegTracks& lt, int side, int level) {
	level = std::min(std::max(level, lt.first), lt.crotch - 1);
	return sw.levels[size_t(level)].blobs[lt.blob[side][level]].centroid;
}

// Front without a hint: the feet point forward from the ankles (cue FEET). The vector from the shin's
// centroid above the ankle to the centroid of the sole, projected to the transverse plane, for both feet.
static bool detect_front_from_feet(const Sweep& sw, const LegTracks& lt, const Frame& f, Vec3& front) {
	const double H = f.height;
	Vec3 sum;
	for (int side = 0; side < 2; ++side) {
		Vec3 shin = leg_centroid(sw, lt, side, sw.level_at(0.08 * H, H));
		Vec3 sole = leg_centroid(sw, lt, side, lt.first);
		Vec3 v = reject(sole - shin, f.up);
		if (length(v) < 0.008 * H) return false;
		sum += normalize(v);
	}
	if (length(sum) < 1.0) return false; // the feet disagree by more than 120 degrees
	front = normalize(sum);
	return true;
}

// Traces an arm from its tip towards the torso with planes perpendicular to the running direction (a
// simple plane version of Plumber's tube following), returning the centroid polyline tip -> shoulder and
// each section's perimeter. Stops where the section merges with the torso (perimeter jumps).
struct ArmTrace {
	Vec3 c[96];
	double perimeter[96];
	int count = 0;
};

static bool trace_arm(Arena& arena, const Mesh& m, const Frame& f, Vec3 tip, Vec3 toward, ArmTrace& out) {
	const double H = f.height, step = kTraceStep * H;
	// Triangles near the arm only: within 0.75 H of the tip.
	auto near_arm = [&](size_t t) { return distance(m.corner(t, 0), tip) < 0.75 * H; };
	Vec3 dir = normalize(toward - tip);
	Vec3 pred = tip + dir * (1.2 * step);
	Section s(arena);
	s.shapes = false; // closed loops, perimeters and centroids only
	out.count = 0;
	double travelled = 0;
	int gaps = 0;
	// The arm's section across `d` at `p`: the loop around p, and all loops whose centroid lies near it (a hand
	// cut across the fingers gives several small loops), perimeter-weighted.
	auto cut_at = [&](Vec3 p, Vec3 d, Vec3& c, double& per, double& largest) {
		s.clear();
		PlaneCut cut{d, dot(d, p)};
		if (!section_mesh_where(arena, m, cut, near_arm, s)) return false;
		double radius = 0.06 * H;
		Vec3 u = any_orthogonal(d), w = cross(d, u);
		Vec2 pp = plane_coords(p, u, w);
		// The loop around p: the shortest closed one that contains it (an object held in the fist, its grip
		// through the hand, gives a longer loop around p that would pull the trace along the object).
		int around = -1;
		for (size_t i = 0; i < s.loops.size(); ++i)
			if (s.loops[i].closed && (around < 0 || s.loops[i].perimeter < s.loops[size_t(around)].perimeter) &&
			    point_in_loop(s, s.loops[i], pp, u, w))
				around = int(i);
		c = Vec3();
		per = 0, largest = 0;
		for (size_t i = 0; i < s.loops.size(); ++i) {
			const Loop& l = s.loops[i];
			if (int(i) == around || distance(l.centroid, p) < radius) {
				c += l.centroid * l.perimeter;
				per += l.perimeter;
				largest = std::max(largest, l.perimeter);
			}
		}
		if (per > 0) c = c * (1 / per);
		return true;
	};
	// A bent elbow: aimed from the last centre at the torso instead, a plane cuts an arm-sized section again if
	// the arm bends there (the upper arm, up to 1.8 x the forearm's girth), the torso if it has really ended. Only
	// where an elbow can be: a hand and forearm from the tip (Winter: 0.108 + 0.146 H; up to 0.30 H), not most of
	// the arm (the armpit of an arm hanging at 30 degrees: 0.35 H), and a turn of more than 30 degrees.
	auto bend = [&](double ref, Vec3& c, double& per) {
		if (out.count < 6 || !(travelled < 0.30 * H)) return false;
		Vec3 last = out.c[out.count - 1], d2 = normalize(toward - last);
		Vec3 c2;
		double per2, largest2;
		if (!(dot(d2, dir) < cos(30.0 * kPi / 180)) || !cut_at(last + d2 * step, d2, c2, per2, largest2) ||
		    !(per2 > 0) || !(largest2 < 1.8 * ref))
			return false;
		dir = d2, c = c2, per = per2;
		return true;
	};
	auto recent_perimeter = [&]() {
		double ref = 0;
		for (int j = std::max(0, out.count - 4); j < out.count; ++j) ref += out.perimeter[j];
		return ref / std::max(1, std::min(4, out.count));
	};
	for (int k = 0; k < 96; ++k) {
		Vec3 c;
		double per, largest;
		if (!cut_at(pred, dir, c, per, largest)) return false;
		// A section under 40% of the arm's recent ones is no arm's: the arm has left the mesh above the shoulder
		// and the cut holds only what lies near (a strand of hair hanging over the shoulder, which the trace then
		// followed up to the head). It counts as cutting nothing.
		if (out.count >= 6 && per > 0 && per < 0.4 * recent_perimeter()) per = 0;
		if (!(per > 0)) {
			// The forearm ends behind a bent elbow (forearm forward at 90 degrees: the plane beyond the elbow
			// cuts nothing), or a gap between separately modelled pieces (a hand in parts): step over it, up to
			// three steps.
			if (!bend(recent_perimeter(), c, per)) {
				if (arena.failed) return false;
				if (++gaps > 3) break;
				pred = pred + dir * step;
				continue;
			}
		}
		gaps = 0;
		// Merged with the torso: the section around the arm's axis suddenly is much longer than the arm's.
		if (out.count >= 6) {
			double ref = recent_perimeter();
			double sorted[96];
			int ns = 0;
			for (int j = 0; j < out.count; ++j) sorted[ns++] = out.perimeter[j];
			std::sort(sorted, sorted + ns);
			// A gradual merge (T-pose: deltoid into chest): much longer than the arm's median section.
			bool merged = (largest > 1.8 * ref && travelled > 0.2 * H) ||
			              (largest > 1.6 * sorted[ns / 2] && travelled > 0.25 * H);
			// Or a bent elbow: the plane across the forearm cuts the upper arm lengthwise (arms at 90 degrees,
			// elbows at 60: the shoulder seed landed on the elbow).
			if (merged && !bend(ref, c, per)) {
				if (arena.failed) return false;
				break;
			}
		}
		out.c[out.count] = c;
		out.perimeter[out.count] = per;
		out.count++;
		if (out.count >= 2) {
			travelled += distance(out.c[out.count - 1], out.c[out.count - 2]);
			int back = std::max(0, out.count - 4);
			Vec3 d = normalize(out.c[out.count - 1] - out.c[back]);
			if (length(d) > 0) dir = normalize(dir * 0.3 + d * 0.7);
		}
		pred = c + dir * step;
		if (travelled > 0.62 * H) break;
	}
	return out.count >= 8;
}

// The vertex farthest from `source` along the surface (Dijkstra over the mesh's edges from the vertex nearest to
// it) among the vertices `keep` accepts; false when none is reachable. The hand of an arm whose forearm is bent
// forward: not the most lateral point (the elbow), but the end of the longest path along the arm.
template <typename Keep>
static bool farthest_on_surface(Arena& arena, const Mesh& m, Vec3 source, Keep keep, Vec3& out) {
	const size_t nv = m.vertices.size(), nt = m.triangle_count();
	Buf<uint32_t> start(arena), items(arena);
	// Each vertex's triangles, whose corners are its neighbours.
	if (!build_buckets(
	        nv, nt,
	        [&](size_t t, auto emit) {
		        for (int k = 0; k < 3; ++k) emit(m.triangles[3 * t + size_t(k)]);
	        },
	        start, items))
		return false;
	Buf<double> dist(arena);
	struct Entry {
		double d;
		uint32_t v;
	};
	Buf<Entry> heap(arena);
	if (!dist.resize(nv)) return false;
	uint32_t src = 0;
	double best = DBL_MAX;
	for (size_t v = 0; v < nv; ++v) {
		dist[v] = DBL_MAX;
		if (start[v + 1] > start[v] && distance(m.vertices[v], source) < best) {
			best = distance(m.vertices[v], source);
			src = uint32_t(v);
		}
	}
	auto sift_up = [&](size_t i) {
		while (i > 0 && heap[(i - 1) / 2].d > heap[i].d) {
			std::swap(heap[(i - 1) / 2], heap[i]);
			i = (i - 1) / 2;
		}
	};
	auto sift_down = [&](size_t i) {
		for (;;) {
			size_t l = 2 * i + 1, r = l + 1, s = i;
			if (l < heap.size() && heap[l].d < heap[s].d) s = l;
			if (r < heap.size() && heap[r].d < heap[s].d) s = r;
			if (s == i) return;
			std::swap(heap[s], heap[i]);
			i = s;
		}
	};
	dist[src] = 0;
	if (!heap.push_back(Entry{0, src})) return false;
	double far = -1;
	while (!heap.empty()) {
		Entry e = heap[0];
		heap[0] = heap[heap.size() - 1];
		heap.resize(heap.size() - 1);
		sift_down(0);
		if (e.d > dist[e.v]) continue;
		if (e.d > far && keep(m.vertices[e.v])) {
			far = e.d;
			out = m.vertices[e.v];
		}
		for (uint32_t k = start[e.v]; k < start[e.v + 1]; ++k)
			for (int c = 0; c < 3; ++c) {
				uint32_t w = m.triangles[3 * size_t(items[k]) + size_t(c)];
				double d = e.d + distance(m.vertices[e.v], m.vertices[w]);
				if (d < dist[w]) {
					dist[w] = d;
					if (!heap.push_back(Entry{d, w})) return false;
					sift_up(heap.size() - 1);
				}
			}
	}
	return far >= 0;
}

// Point at arc length s along a polyline (clamped).
static Vec3 along(const Vec3* c, int n, double s) {
	if (n <= 0) return Vec3();
	for (int i = 1; i < n; ++i) {
		double l = distance(c[i], c[i - 1]);
		if (s <= l && l > 0) return lerp(c[i - 1], c[i], s / l);
		s -= l;
	}
	return c[n - 1];
}

// Typical heights of the spinal segments (vertebral body plus disc), in cm, between consecutive joints from
// sacroiliac (sacrum centre) up to skullbase: [0] sacrum centre -> L5/S1, [1] L5, ..., [5] L1, [6] T12, ...,
// [17] T1, [18] C7, ..., [23] C2, [24] C1 (atlas, up to the occipital condyles). Values after the mean
// vertebral body heights and disc thicknesses of adult spines (e.g. Gray's Anatomy, 41st ed., ch. 43-44).
static const double kSegmentCm[25] = {4.5, 3.5, 3.5, 3.4, 3.3, 3.2, 2.9, 2.8, 2.7, 2.6, 2.5, 2.4, 2.3,
                                      2.2, 2.1, 2.0, 2.0, 2.0, 1.7, 1.6, 1.6, 1.6, 1.6, 2.0, 1.2};

// Fraction of the sacroiliac -> skullbase span at which joint id (SACROILIAC .. SKULLBASE) lies.
static double spine_fraction(int id) {
	double total = 0, below = 0;
	for (int i = 0; i < 25; ++i) {
		total += kSegmentCm[i];
		if (i < id - SKELFIT_JOINT_SACROILIAC) below += kSegmentCm[i];
	}
	return below / total;
}

// Vertebral joints between valid sacroiliac and skullbase: heights by spine_fraction, in-plane position the
// centroid of the torso's blob at that height (followed level to level from the pelvis).
static void fill_spine_by_levels(const Sweep& sw, const Frame& f, Skeleton& sk) {
	const double H = f.height;
	Vec3 lo = sk.p[SKELFIT_JOINT_SACROILIAC], hi = sk.p[SKELFIT_JOINT_SKULLBASE];
	double h0 = dot(lo, f.up) - f.h_min, h1 = dot(hi, f.up) - f.h_min;
	Vec3 prev = lo;
	for (int id = SKELFIT_JOINT_VL5; id <= SKELFIT_JOINT_VC1; ++id) {
		double t = spine_fraction(id);
		double h = h0 + t * (h1 - h0);
		Vec3 guess = lerp(lo, hi, t);
		const Level& L = sw.levels[size_t(sw.level_at(h, H))];
		int b = nearest_blob(L, prev, f.up, 0.15 * H);
		Vec3 c = b >= 0 ? L.blobs[b].centroid : guess;
		// The neck is narrow: where the blob is far from the straight line, keep the line.
		if (length(reject(c - guess, f.up)) > 0.08 * H) c = guess;
		Vec3 p = reject(c, f.up) + f.up * (f.h_min + h);
		sk.set(id, p, SKELFIT_JOINT_FLAG_DERIVED, 0.1f);
		prev = p;
	}
}

struct Prealign {
	Frame frame;
	Skeleton seeds;
	uint32_t sweep_slices = 0;
	uint32_t warnings = 0;
	double crotch = 0; // along up (absolute): the sweep's level where the two legs' sections join
};

// Rough skeleton from the mesh alone (used when the caller gives none). Reads the transverse sweep from the
// feet up: two legs -> crotch -> pelvis -> torso -> head, traces both arms from their tips, and places the
// joints the later stages refine. Needs the up axis (hint or detected) and a front (hint or the feet).
// Input contract: a prepared mesh. Output: frame (up/front/left, extent along up) and seeds; `index` built along up.
static int32_t prealign(Arena& arena, const Mesh& m, const Vec3* up_hint, const Vec3* front_hint, AxisIndex& index,
                        Prealign& out, char* message, size_t message_size) {
	Frame& f = out.frame;
	if (up_hint) {
		f.up = *up_hint;
		f.up_cue = SKELFIT_CUE_HINT;
	} else {
		Vec3 centre;
		if (!detect_up(arena, m, f.up, out.warnings, &centre)) {
			if (arena.failed) return SKELFIT_ERROR_OUT_OF_MEMORY;
			snprintf(message, message_size, "no axis shows two legs below and one head above; give --up");
			return SKELFIT_ERROR_NOT_HUMAN;
		}
		f.up_cue = SKELFIT_CUE_LOOP_STRUCTURE;
		if (!resting_plane_up(arena, m, centre, f.up)) refine_up_by_soles(arena, m, f.up);
	}
	extent_along(m, f.up, f.h_min, f.h_max);
	f.height = f.h_max - f.h_min;
	const double H = f.height;
	if (!index.build(m, f.up)) return SKELFIT_ERROR_OUT_OF_MEMORY;
	Sweep sw(arena);
	if (!run_sweep(arena, m, index, f, sw)) return SKELFIT_ERROR_OUT_OF_MEMORY;
	out.sweep_slices = kSweepLevels;
	LegTracks lt;
	if (!track_legs(sw, f, lt)) {
		snprintf(message, message_size, "no two legs found in the transverse sweep");
		return SKELFIT_ERROR_NOT_HUMAN;
	}
	if (front_hint) {
		f.front = normalize(reject(*front_hint, f.up));
		f.front_cue = SKELFIT_CUE_HINT;
	} else {
		if (!detect_front_from_feet(sw, lt, f, f.front)) {
			// Without feet pointing forward, the weakest cue: the second principal axis of the surface.
			Pca3 p = surface_pca(arena, m);
			f.front = normalize(reject(p.eigen.vectors[2], f.up));
			f.front_cue = SKELFIT_CUE_PCA;
			out.warnings |= SKELFIT_WARNING_FRONT_GUESSED;
		} else {
			f.front_cue = SKELFIT_CUE_FEET;
		}
	}
	f.left = normalize(cross(f.up, f.front));
	f.front = normalize(cross(f.left, f.up));

	Skeleton& sk = out.seeds;
	const uint32_t pre = SKELFIT_JOINT_FLAG_PREALIGNED;
	// Legs: which track is the left one.
	Vec3 pelvis = sw.levels[size_t(lt.crotch)].blobs[lt.blob[0][lt.crotch]].centroid;
	int left_side = dot(leg_centroid(sw, lt, 0, lt.crotch - 1) - pelvis, f.left) > 0 ? 0 : 1;
	double h_crotch = sw.levels[size_t(lt.crotch)].h;
	out.crotch = f.h_min + h_crotch;
	// Hip joints lie ~6% of H above the crotch (Winter: hip 0.530 H; crotch ~0.47 H), above the thigh tops.
	double h_hip = std::max(h_crotch + 0.06 * H, 0.45 * H);
	double leg_scale = h_hip / kHipHeight; // sole-to-hip height in units of the anthropometric 0.530 H
	for (int k = 0; k < 2; ++k) {
		int side = k == 0 ? left_side : 1 - left_side;
		int hip = k == 0 ? SKELFIT_JOINT_L_HIP : SKELFIT_JOINT_R_HIP;
		Vec3 thigh = leg_centroid(sw, lt, side, lt.crotch - 1);
		sk.set(hip, reject(thigh, f.up) + f.up * (f.h_min + h_hip), pre, 0.3f);
		// Knee: at the anthropometric knee : hip height ratio (Winter: 0.285 : 0.530) of this body's hips.
		Vec3 kc = leg_centroid(sw, lt, side, sw.level_at(kKneeHeight * leg_scale, H));
		sk.set(hip + 1, kc, pre, 0.3f);
		// Ankle: in-plane position from the shin just above the foot, height anthropometric.
		Vec3 shin = leg_centroid(sw, lt, side, sw.level_at(0.075 * H, H));
		sk.set(hip + 2, reject(shin, f.up) + f.up * (f.h_min + kAnkleHeight * H), pre, 0.3f);
		// Ball of the foot: 72% of the way from the heel to the toe tip along front (ANSUR II: ball of foot
		// length / foot length 0.72), just above the sole. The heel and the toe tip are the extremes of the mesh's
		// corners below the ankle around this foot: a section at the sole's height misses a coarse mesh's toe tip,
		// which rises off the floor where the vertices are sparse.
		const Level& sole = sw.levels[size_t(lt.first)];
		const Blob& fb = sole.blobs[lt.blob[side][lt.first]];
		double fmin = DBL_MAX, fmax = -DBL_MAX;
		double f_centre = dot(fb.centroid, f.front), l_centre = dot(fb.centroid, f.left);
		Buf<Vec2> low(arena); // (front, left) of the corners below 3% of H around this foot, for both passes
		for (uint32_t v : m.used) {
			Vec3 p = m.vertices[v];
			if (dot(p, f.up) - f.h_min > 0.03 * H || fabs(dot(p, f.left) - l_centre) > 0.06 * H) continue;
			double e = dot(p, f.front);
			if (!low.push_back(Vec2(e, dot(p, f.left)))) return SKELFIT_ERROR_OUT_OF_MEMORY;
			if (fabs(e - f_centre) > 0.15 * H) continue;
			fmin = std::min(fmin, e);
			fmax = std::max(fmax, e);
		}
		if (!(fmax > fmin)) fmin = fmax = f_centre;
		double f_ball = fmin + 0.72 * (fmax - fmin);
		// Across the foot: the middle of the forefoot's width at the ball (the metatarsal heads span it, the third
		// near its middle), from the extremes of the same corners within 2% of H of the ball's line — not the sole
		// section's centroid, which on a coarse mesh covers only the part of the foot that reaches the floor
		// (a 3k proxy: 12 mm off sideways).
		double lmin = DBL_MAX, lmax = -DBL_MAX;
		for (Vec2 p : low) {
			if (fabs(p.x - f_ball) > 0.02 * H) continue;
			lmin = std::min(lmin, p.y);
			lmax = std::max(lmax, p.y);
		}
		Vec3 across =
		    lmax > lmin ? f.left * (0.5 * (lmin + lmax)) + f.up * dot(fb.centroid, f.up) : reject(fb.centroid, f.front);
		Vec3 ball = across + f.front * f_ball;
		sk.set(hip + 3, reject(ball, f.up) + f.up * (f.h_min + 0.02 * H), pre, 0.2f);
	}
	// Pelvis and root: the torso's centroid at hip height.
	int lh = sw.level_at(h_hip, H);
	int pb = nearest_blob(sw.levels[size_t(lh)], pelvis, f.up, 0.2 * H);
	Vec3 pc = pb >= 0 ? sw.levels[size_t(lh)].blobs[pb].centroid : pelvis;
	pc = reject(pc, f.up) + f.up * (f.h_min + h_hip);
	sk.set(SKELFIT_JOINT_HUMANOID_ROOT, pc, pre, 0.3f);
	sk.set(SKELFIT_JOINT_SACROILIAC, pc + f.up * (0.02 * H), pre, 0.3f);

	// Head: the topmost blob; skull base at about nose height, 8.5% of H below the top (Winter: head and
	// neck 0.182 H, chin at 0.870 H). The top must be a head above the pelvis: with the hands raised over the
	// head the top of the body is a hand, and the height, the frame and every proportion would be read off the
	// wrong part — refused rather than fitted (the method covers arms from hanging to horizontal).
	double h_skull = H - 0.085 * H;
	int hl = sw.level_at(h_skull, H);
	const Level& HL = sw.levels[size_t(hl)];
	const Level& TL = sw.levels[size_t(sw.level_at(H - 0.02 * H, H))];
	int top_blob = nearest_blob(TL, pc, f.up, DBL_MAX);
	if (top_blob < 0 || length(reject(TL.blobs[top_blob].centroid - pc, f.up)) > 0.12 * H) {
		snprintf(message, message_size,
		         "the top of the body is not a head above the pelvis (arms raised over the head are not supported)");
		return SKELFIT_ERROR_NOT_HUMAN;
	}
	Vec3 top_centroid = TL.blobs[top_blob].centroid;
	int hb = nearest_blob(HL, top_centroid, f.up, 0.1 * H);
	Vec3 head = hb >= 0 ? HL.blobs[hb].centroid : top_centroid;
	head = reject(head, f.up) + f.up * (f.h_min + h_skull);
	sk.set(SKELFIT_JOINT_SKULLBASE, head, pre, 0.3f);
	sk.set(SKELFIT_JOINT_SKULL_TIP, reject(head, f.up) + f.up * f.h_max, pre, 0.3f);

	// Arms: from the most lateral point on each side, traced towards the shoulder region.
	Vec3 chest = reject(pc, f.up) + f.up * (f.h_min + 0.80 * H);
	ArenaBox<ArmTrace> traces(arena, 2);
	if (!traces.ok) return SKELFIT_ERROR_OUT_OF_MEMORY;
	for (int k = 0; k < 2; ++k) {
		double sgn = k == 0 ? 1.0 : -1.0;
		Vec3 tip;
		double best = -DBL_MAX;
		// The most lateral vertex above the crotch; of several as lateral, the first corner in triangle order.
		int tied = 0;
		for (int pass = 0; pass < 2 && tied != 1; ++pass) {
			const size_t n = pass == 0 ? m.used.size() : m.triangles.size();
			best = -DBL_MAX;
			for (size_t i = 0; i < n; ++i) {
				Vec3 v = m.vertices[pass == 0 ? m.used[i] : m.triangles[i]];
				double h = dot(v, f.up) - f.h_min;
				if (h < h_crotch) continue; // hands hang above the crotch from A- to T-pose
				double lat = sgn * dot(v - pc, f.left);
				if (lat > best) {
					best = lat;
					tip = v;
					tied = 1;
				} else if (lat == best) {
					++tied;
				}
			}
		}
		ArmTrace& tr = traces[0];
		tr.count = 0;
		Vec3 toward = chest + f.left * (sgn * 0.10 * H);
		bool traced = trace_arm(arena, m, f, tip, toward, tr);
		auto trace_length = [](const ArmTrace& t) {
			double l = 0;
			for (int i = 1; i < t.count; ++i) l += distance(t.c[i], t.c[i - 1]);
			return l;
		};
		// A forearm bent forward (elbow at 90 degrees) makes the elbow the most lateral point: a trace from there
		// cuts the forearm lengthwise and fails, or follows the upper arm alone (under 0.3 H, where hand,
		// forearm and upper arm make 0.44 H; Winter). The hand is then the end of the longest path along the
		// surface from the chest, on this side and above the crotch; its trace is kept if it is the longer one.
		if ((!traced || trace_length(tr) < 0.30 * H) && !arena.failed) {
			Vec3 hand;
			auto on_side = [&](Vec3 v) {
				return dot(v, f.up) - f.h_min >= h_crotch && sgn * dot(v - pc, f.left) >= 0.1 * H;
			};
			ArmTrace& tr2 = traces[1];
			tr2.count = 0;
			// The hand's trace must end where an arm meets the torso: at shoulder height (0.65..0.95 H), within
			// 0.18 H of the median plane, and where the lateral point's trace ended if that one succeeded (the
			// same shoulder reached along the whole arm); else it went astray (hands against the thighs, forearms
			// folded back) and the first trace, or the refusal, stands.
			auto ends_at_shoulder = [&](const ArmTrace& t) {
				Vec3 e = t.c[t.count - 1];
				double h = dot(e, f.up) - f.h_min;
				return h > 0.65 * H && h < 0.95 * H && fabs(dot(e - pc, f.left)) < 0.18 * H &&
				       (!traced || distance(e, tr.c[tr.count - 1]) < 0.06 * H);
			};
			if (farthest_on_surface(arena, m, toward, on_side, hand) && distance(hand, tip) > 0.05 * H &&
			    trace_arm(arena, m, f, hand, toward, tr2) && ends_at_shoulder(tr2) &&
			    (!traced || trace_length(tr2) > trace_length(tr))) {
				tr = tr2;
				traced = true;
			}
		}
		if (!traced) {
			if (arena.failed) return SKELFIT_ERROR_OUT_OF_MEMORY;
			snprintf(message, message_size, "the %s arm could not be traced", k == 0 ? "left" : "right");
			return SKELFIT_ERROR_NOT_HUMAN;
		}
		int base = k == 0 ? SKELFIT_JOINT_L_STERNOCLAVICULAR : SKELFIT_JOINT_R_STERNOCLAVICULAR;
		// Shoulder: the last arm section before the torso lies at the armpit. The glenohumeral centre sits about
		// one arm radius r above the armpit's apex, so the plane perpendicular to an arm hanging at angle theta
		// from the vertical meets the arm's axis r cos(theta) distal of the joint: move on by that much.
		Vec3 end = tr.c[tr.count - 1];
		Vec3 adir = normalize(tr.c[tr.count - 1] - tr.c[std::max(0, tr.count - 5)]);
		double r_arm = tr.perimeter[tr.count - 1] / (2 * kPi);
		Vec3 shoulder = end + adir * (r_arm * std::max(0.0, dot(adir, f.up)));
		// A heavy torso meets the arm far out: the planes across the arm cut its chest wall long before the
		// shoulder (girth 1.4, arms at 52 degrees: the trace ended 0.225 H from the median plane, the joint lies
		// at 0.14 H; the armpit was then sought below the armpit and the shoulder fell back to the seed, 110 mm
		// off). Shoulder joints lie 0.089..0.120 H from the median plane (MakeHuman corpus and 16 unseen
		// bodies; synthetic 0.108..0.119): a seed beyond 0.13 H goes on along the arm's direction to 0.13 H, if
		// that direction lies in the frontal plane within 20 degrees (an upper arm; a trace that ended on a
		// forearm bent forward would carry the seed through the elbow and out of the back) and is abducted by 30
		// degrees or more (the lateral excess divided by sin(abduction): an arm hanging at 20 degrees beside broad
		// shoulders, its joint 0.13..0.14 H out, had its seed carried 0.1 H up and the fit refused). In 70 MakeHuman
		// fits (rest, 65 degrees, T-pose) the seeds lie 0.090..0.153 H out, 9 of them beyond 0.13 H: their joints move
		// by 0.4..8 mm, the unseen bodies' mean error 11.9 -> 12.0 mm at rest, 13.4 -> 13.3 posed. With 0.15 H instead,
		// a 5% hole over a synthetic upper arm put the elbow 50 mm from the intact fit's.
		double out_lat = sgn * dot(shoulder - pc, f.left), in_lat = sgn * dot(adir, f.left);
		if (out_lat > 0.13 * H && in_lat < -0.5 && fabs(dot(adir, f.front)) < sin(20 * kPi / 180))
			shoulder = shoulder + adir * ((out_lat - 0.13 * H) / -in_lat);
		// Wrist: the narrowest section between 0.05 H and 0.15 H from the tip (hand length 0.108 H).
		double s = 0, best_p = DBL_MAX, s_wrist = kHandLength * H * 0.8;
		Vec3 wrist = along(tr.c, tr.count, s_wrist);
		for (int i = 1; i < tr.count; ++i) {
			s += distance(tr.c[i], tr.c[i - 1]);
			if (s < 0.05 * H || s > 0.15 * H) continue;
			if (tr.perimeter[i] < best_p) {
				best_p = tr.perimeter[i];
				wrist = tr.c[i];
				s_wrist = s;
			}
		}
		// Elbow: the point of the wrist -> shoulder part with the smallest angle wrist-point-shoulder (§3.3);
		// where the arm is nearly straight (> 160 deg), the forearm : upper arm ratio (Winter 0.146 : 0.186).
		double total = s + distance(end, shoulder);
		double s_elbow = s_wrist + (total - s_wrist) * kForearmLength / (kForearmLength + kUpperArmLength);
		Vec3 elbow = along(tr.c, tr.count, s_elbow);
		double best_angle = 160.0;
		for (double t = s_wrist + 0.25 * (total - s_wrist); t < s_wrist + 0.75 * (total - s_wrist); t += 0.005 * H) {
			Vec3 q = along(tr.c, tr.count, t);
			Vec3 a = normalize(wrist - q), b = normalize(shoulder - q);
			double angle = acos(std::min(1.0, std::max(-1.0, dot(a, b)))) * 180 / kPi;
			if (angle < best_angle) {
				best_angle = angle;
				elbow = q;
			}
		}
		sk.set(base + 2, shoulder, pre, 0.3f);
		sk.set(base + 3, elbow, pre, 0.3f);
		sk.set(base + 4, wrist, pre, 0.3f);
	}
	// Clavicles from the shoulders: sternoclavicular at the top of the sternum (torso centre, 1.7% of H above
	// the shoulder joints), acromioclavicular above the shoulder joint, 45% of the way in from it.
	double h_sh =
	    0.5 * (dot(sk.p[SKELFIT_JOINT_L_SHOULDER], f.up) + dot(sk.p[SKELFIT_JOINT_R_SHOULDER], f.up)) - f.h_min;
	int sl = sw.level_at(h_sh + 0.017 * H, H);
	int tb = nearest_blob(sw.levels[size_t(sl)], pc, f.up, 0.15 * H);
	Vec3 sternum = tb >= 0 ? sw.levels[size_t(sl)].blobs[tb].centroid : pc;
	sternum = reject(sternum, f.up) + f.up * (f.h_min + h_sh + 0.017 * H);
	for (int k = 0; k < 2; ++k) {
		int base = k == 0 ? SKELFIT_JOINT_L_STERNOCLAVICULAR : SKELFIT_JOINT_R_STERNOCLAVICULAR;
		Vec3 sh = sk.p[base + 2];
		Vec3 sc = sternum + f.left * ((k == 0 ? 1 : -1) * 0.013 * H);
		sk.set(base, sc, SKELFIT_JOINT_FLAG_DERIVED, 0.1f);
		Vec3 ac = lerp(sh, reject(sc, f.up) + f.up * dot(sh, f.up), 0.45) + f.up * (0.025 * H);
		sk.set(base + 1, ac, SKELFIT_JOINT_FLAG_DERIVED, 0.1f);
	}
	// Vertebral joints: on the torso's centre line between sacroiliac and skull base, spaced by typical
	// vertebral heights (the spine stage replaces them with the paper's curve).
	fill_spine_by_levels(sw, f, sk);
	if (arena.failed) return SKELFIT_ERROR_OUT_OF_MEMORY;
	return SKELFIT_OK;
}

// A part covering the skull (a hat, a helmet or a hood modelled as a closed solid, a cap of hair) is not the head:
// its top is not the skull's, and the stature, from which every proportion of the body is read, comes out too
// high (a witch's hat: 0.22 m; the head was found in the hat's cone and the fit refused). Vertical lines through
// the head (a 3 x 3 bundle around the neck's axis, 2% of H apart) are cut with every part of the mesh. A part
// that lies wholly above the shoulders (`h_shoulders`) and whose crossings on a line enclose the crossing of
// another part coming from further down (the scalp under the hat's crown, the hat's floor sunk into the head;
// not the eyes or teeth inside a head modelled apart, which lie wholly within it) covers that part; it is an
// accessory if it does so on most of the lines that cross it, and its triangles are marked in `drop`. The body's
// largest part, a part touching the head from outside (hair on the scalp, a bun) and a segmented mannequin's
// head (its crossings enclose no other part's) stay.
// Input: the prepared mesh, the frame (up, left, front), a point on the neck's axis, the shoulders' height along
// up. Output: `drop` (per triangle), the number of triangles marked.
static bool head_covers(Arena& arena, const Mesh& m, const Frame& f, Vec3 neck, double h_shoulders, Buf<uint8_t>& drop,
                        size_t& dropped) {
	dropped = 0;
	const size_t n = m.triangle_count(), nv = m.vertices.size();
	UnionFind uf(arena);
	Buf<uint32_t> size_of(arena), covering(arena), crossed(arena);
	Buf<double> lowest(arena);
	uint32_t body = 0;
	if (!label_parts(m, uf, size_of, body) || !drop.resize(n) || !covering.resize(nv) || !crossed.resize(nv) ||
	    !lowest.resize(nv))
		return false;
	memset(drop.data, 0, n);
	for (size_t v = 0; v < nv; ++v) {
		covering[v] = crossed[v] = 0;
		lowest[v] = DBL_MAX;
	}
	// Each part's lowest point, over its vertices (a triangle's corners are in its part).
	for (uint32_t v : m.used) {
		uint32_t r = uf.find(v);
		lowest[r] = std::min(lowest[r], dot(m.vertices[v], f.up));
	}
	const double reach = 0.02 * f.height, nu = dot(neck, f.left), nw = dot(neck, f.front);
	// The triangles above the shoulders near the bundle (`near`), and those within 0.15 H of the neck's axis
	// (`around`, the head's surroundings, not the arms): how far from the axis a part reaches at height h comes
	// from its triangles there that cross that height.
	Buf<uint32_t> near(arena), around(arena);
	for (size_t t = 0; t < n; ++t) {
		double ulo = DBL_MAX, uhi = -DBL_MAX, wlo = DBL_MAX, whi = -DBL_MAX, hhi = -DBL_MAX, r = DBL_MAX;
		for (int k = 0; k < 3; ++k) {
			Vec3 c = m.corner(t, k);
			hhi = std::max(hhi, dot(c, f.up));
		}
		if (!(hhi > h_shoulders)) continue;
		for (int k = 0; k < 3; ++k) {
			Vec3 c = m.corner(t, k);
			double u = dot(c, f.left) - nu, w = dot(c, f.front) - nw;
			ulo = std::min(ulo, u), uhi = std::max(uhi, u), wlo = std::min(wlo, w), whi = std::max(whi, w);
			r = std::min(r, length(reject(c - neck, f.up)));
		}
		if (uhi >= -1.01 * reach && ulo <= 1.01 * reach && whi >= -1.01 * reach && wlo <= 1.01 * reach &&
		    !near.push_back(uint32_t(t)))
			return false;
		if (r < 0.15 * f.height && !around.push_back(uint32_t(t))) return false;
	}
	auto reach_of = [&](uint32_t part, double h) {
		double reach_max = 0;
		for (uint32_t t : around) {
			if (uf.find(m.triangles[3 * size_t(t)]) != part) continue;
			for (int k = 0; k < 3; ++k) {
				Vec3 a = m.corner(t, k), b = m.corner(t, (k + 1) % 3);
				double ha = dot(a, f.up) - h, hb = dot(b, f.up) - h;
				if ((ha >= 0) == (hb >= 0)) continue;
				Vec3 q = lerp(a, b, ha / (ha - hb));
				double r = length(reject(q - neck, f.up));
				if (r < 0.15 * f.height) reach_max = std::max(reach_max, r);
			}
		}
		return reach_max;
	};
	struct Hit {
		double h;
		uint32_t part;
	};
	struct Span {
		double lo, hi;
		uint32_t part;
	};
	Buf<Hit> hits(arena);
	Buf<Span> spans(arena);
	bool any = false;
	for (int a = -1; a <= 1; ++a)
		for (int b = -1; b <= 1; ++b) {
			double pu = nu + a * reach, pw = nw + b * reach;
			hits.clear();
			for (uint32_t t : near) {
				Vec3 c0 = m.corner(t, 0), c1 = m.corner(t, 1), c2 = m.corner(t, 2);
				// The line's crossing: barycentric coordinates of (pu, pw) in the triangle's transverse projection.
				double x0 = dot(c0, f.left) - pu, y0 = dot(c0, f.front) - pw;
				double x1 = dot(c1, f.left) - pu, y1 = dot(c1, f.front) - pw;
				double x2 = dot(c2, f.left) - pu, y2 = dot(c2, f.front) - pw;
				double w0 = x1 * y2 - x2 * y1, w1 = x2 * y0 - x0 * y2, w2 = x0 * y1 - x1 * y0;
				double sum = w0 + w1 + w2;
				if (fabs(sum) < 1e-300) continue;
				if (!((w0 >= 0 && w1 >= 0 && w2 >= 0) || (w0 <= 0 && w1 <= 0 && w2 <= 0))) continue;
				double h = (w0 * dot(c0, f.up) + w1 * dot(c1, f.up) + w2 * dot(c2, f.up)) / sum;
				if (h > h_shoulders && !hits.push_back(Hit{h, uf.find(m.triangles[3 * size_t(t)])})) return false;
			}
			// Each part's span of crossings on this line.
			spans.clear();
			for (const Hit& hit : hits) {
				size_t i = 0;
				while (i < spans.size() && spans[i].part != hit.part) ++i;
				if (i == spans.size()) {
					if (!spans.push_back(Span{hit.h, hit.h, hit.part})) return false;
				} else {
					spans[i].lo = std::min(spans[i].lo, hit.h);
					spans[i].hi = std::max(spans[i].hi, hit.h);
				}
			}
			for (const Span& s : spans) {
				++crossed[s.part];
				if (s.part == body || !(lowest[s.part] > h_shoulders)) continue;
				for (const Hit& hit : hits)
					if (hit.part != s.part && hit.h > s.lo && hit.h < s.hi && lowest[hit.part] < lowest[s.part] &&
					    reach_of(s.part, hit.h - 0.01 * f.height) > reach_of(hit.part, hit.h - 0.01 * f.height)) {
						++covering[s.part];
						any = true;
						break;
					}
			}
		}
	if (!any) return true;
	for (size_t t = 0; t < n; ++t) {
		uint32_t r = uf.find(m.triangles[3 * t]);
		drop[t] = 2 * covering[r] > crossed[r];
		dropped += drop[t];
	}
	return !arena.failed;
}

// Removes the triangles marked in `drop` from the mesh (order kept) and updates its bounding box and used vertices;
// false when out of memory.
static bool drop_triangles(Mesh& m, const Buf<uint8_t>& drop) {
	size_t kept = 0, fill = m.first_fill;
	m.bbox_min = Vec3(DBL_MAX, DBL_MAX, DBL_MAX);
	m.bbox_max = -m.bbox_min;
	for (size_t t = 0; t < m.triangle_count(); ++t) {
		if (t == m.first_fill) fill = kept;
		if (drop[t]) continue;
		for (int k = 0; k < 3; ++k) {
			uint32_t v = m.triangles[3 * t + size_t(k)];
			m.triangles[3 * kept + size_t(k)] = v;
			for (int ax = 0; ax < 3; ++ax) {
				m.bbox_min[ax] = std::min(m.bbox_min[ax], m.vertices[v][ax]);
				m.bbox_max[ax] = std::max(m.bbox_max[ax], m.vertices[v][ax]);
			}
		}
		++kept;
	}
	if (m.first_fill != SIZE_MAX) m.first_fill = fill;
	m.triangles.count = 3 * kept;
	m.diagonal = length(m.bbox_max - m.bbox_min);
	m.part_root.clear(); // found again by label_parts
	return list_used_vertices(m);
}
} // namespace skelfit

// [SECTION] body frame & head
namespace skelfit {

// One transverse head slice (§3.1): the loops of the head at one height, measured in the transverse plane.
struct HeadSlice {
	double h = 0;  // height above h_min
	Vec3 centroid; // perimeter-weighted centroid of the slice's loops
	double perimeter = 0;
	Vec2 axis;                                 // major axis in the transverse basis (u, w)
	double diameter = 0;                       // extent along the major axis
	double elongation = 1;                     // ratio of the principal second moments (major / minor)
	uint32_t first_point = 0, point_count = 0; // into HeadResult::points (2D, transverse basis)
	uint32_t first_loop = 0, loop_count = 0;   // into HeadResult::loop_start
	bool open = false; // an open chain (a hole in the head) closed by its chord is among the slice's loops
};

struct HeadResult {
	Buf<HeadSlice> slices;
	Buf<Vec2> points;         // slice outlines in the transverse basis, slice after slice
	Buf<uint32_t> loop_start; // per loop: index into points (closed loops), terminated by points.size()
	Vec3 u, w;                // transverse basis used for `points`
	uint32_t max_slice = 0;
	uint32_t stop_reason = 0; // 1 diameter shrink (chin -> throat), 2 axes turned (head -> torso), 3 limit,
	                          // 4 widened again below a thick neck (the head ends at the neck)
	double max_diameter = 0;
	Vec3 neck_centroid; // centroid of the first slice below the head (the throat), for the front cue
	bool has_neck = false;
	explicit HeadResult(Arena& a) : slices(a), points(a), loop_start(a) {}
};

// Length-weighted second moments of closed 2D polylines (the wire measure of measure_loop, in 2D).
struct Moments2 {
	double w = 0;
	Vec2 mean;
	double xx = 0, xy = 0, yy = 0;
};
static Moments2 wire_moments(const Vec2* p, const uint32_t* starts, size_t loops) {
	Moments2 m;
	for (size_t l = 0; l < loops; ++l)
		for (uint32_t i = starts[l]; i < starts[l + 1]; ++i) {
			uint32_t j = i + 1 < starts[l + 1] ? i + 1 : starts[l];
			double len = length(p[j] - p[i]);
			m.w += len;
			m.mean = m.mean + (p[i] + p[j]) * (0.5 * len);
		}
	if (!(m.w > 0)) return m;
	m.mean = m.mean * (1 / m.w);
	for (size_t l = 0; l < loops; ++l)
		for (uint32_t i = starts[l]; i < starts[l + 1]; ++i) {
			uint32_t j = i + 1 < starts[l + 1] ? i + 1 : starts[l];
			Vec2 a = p[i] - m.mean, b = p[j] - m.mean;
			double len = length(p[j] - p[i]) / m.w;
			m.xx += len * ((a.x * a.x + b.x * b.x) / 3 + a.x * b.x / 3);
			m.yy += len * ((a.y * a.y + b.y * b.y) / 3 + a.y * b.y / 3);
			m.xy += len * ((a.x * a.y + b.x * b.y) / 3 + (a.x * b.y + b.x * a.y) / 6);
		}
	return m;
}

// Head extraction (§3.1): transverse slices from the top of the body downward (step 0.4% of H). Per slice a
// length-weighted 2D PCA gives the diameter (extent along the major axis). The slice of maximal diameter is
// kept; the sweep stops at the chin -> throat transfer (diameter below 80% of the maximum, the threshold
// PAPER-NOTES measured to work) or at the head -> torso transfer (major axis turned by more than 60 degrees
// against the maximal slice; only tested where both slices are clearly elongated, since a near-circular slice
// has no stable axis). Departure from the paper: the PCA is weighted by curve length, not by vertices
// (dense ear and face vertices flip the axes, PAPER-NOTES).
// Input: the prepared mesh, an index along f.up, the frame's up and height. Output: the head slices.
static bool extract_head(Arena& arena, const Mesh& m, const AxisIndex& index, const Frame& f, HeadResult& out) {
	const double H = f.height, step = 0.004 * H;
	out.u = any_orthogonal(f.up);
	out.w = cross(f.up, out.u);
	Section s(arena);
	Vec3 prev;
	bool have_prev = false;
	double open_max = 0;      // the widest slice cut open by a hole
	size_t narrow = SIZE_MAX; // the narrowest intact slice below the widest one, once there is one
	for (int k = 0; k * step < 0.3 * H; ++k) {
		double h = H - (k + 0.5) * step;
		s.clear();
		if (!index.section(arena, m, f.h_min + h, s)) return false;
		// The head's loops: at the top, the longest loop; further down those near the previous centroid. Closed
		// loops, and open chains that are most of an outline (their ends closer than half their length, an arc
		// of about 225 degrees or more of a round outline): a hole over
		// the face or the chin cuts the slices through it open (a 5% hole there: no head found). Shorter arcs
		// stay out: a head open at the top (a scan without the crown) gives arcs of its rim there, whose axes
		// would stop the sweep after a few slices (a 0.5% hole at the crown: no head found). An open chain's
		// moments and extent are those of the outline closed by its chord.
		// Below the first slice, a loop under a quarter of the previous slice's outline is a fragment (a piece
		// left between holes), not the head: taken for it, it set the head's width to 17 mm.
		const double min_perimeter = out.slices.empty() ? 0.0 : 0.25 * out.slices[out.slices.size() - 1].perimeter;
		auto usable = [&](const Loop& l) {
			if (l.perimeter < min_perimeter) return false;
			if (l.closed) return true;
			if (l.count < 8) return false;
			return distance(s.points[l.first], s.points[l.first + l.count - 1]) < 0.5 * l.perimeter;
		};
		size_t seed = SIZE_MAX;
		for (size_t i = 0; i < s.loops.size(); ++i) {
			if (!usable(s.loops[i])) continue;
			if (seed == SIZE_MAX ||
			    (have_prev ? distance(s.loops[i].centroid, prev) < distance(s.loops[seed].centroid, prev)
			               : s.loops[i].perimeter > s.loops[seed].perimeter))
				seed = i;
		}
		if (seed == SIZE_MAX) continue;
		HeadSlice hs;
		hs.h = h;
		hs.first_point = uint32_t(out.points.size());
		uint32_t first_loop = uint32_t(out.loop_start.size());
		Vec3 c;
		double per = 0;
		for (size_t i = 0; i < s.loops.size(); ++i) {
			const Loop& l = s.loops[i];
			if (l.blob != s.loops[seed].blob && distance(l.centroid, s.loops[seed].centroid) > 0.05 * H) continue;
			if (l.count < 3 || !usable(l)) continue;
			hs.open = hs.open || !l.closed;
			out.loop_start.push_back(uint32_t(out.points.size()));
			for (uint32_t q = 0; q < l.count; ++q)
				out.points.push_back(plane_coords(s.points[l.first + q], out.u, out.w));
			c += l.centroid * l.perimeter;
			per += l.perimeter;
		}
		if (arena.failed) return false;
		if (!(per > 0)) continue;
		hs.point_count = uint32_t(out.points.size()) - hs.first_point;
		hs.centroid = c * (1 / per);
		hs.perimeter = per;
		size_t nloops = out.loop_start.size() - first_loop;
		hs.first_loop = first_loop;
		hs.loop_count = uint32_t(nloops);
		out.loop_start.push_back(uint32_t(out.points.size())); // sentinel, popped below
		if (arena.failed) return false;
		Moments2 mo = wire_moments(out.points.data, out.loop_start.data + first_loop, nloops);
		out.loop_start.count--;
		Eigen2 e = eigen_symmetric2(mo.xx, mo.xy, mo.yy);
		hs.axis = e.vectors[0];
		hs.elongation = e.values[1] > 0 ? e.values[0] / e.values[1] : 1e9;
		double lo = DBL_MAX, hi = -DBL_MAX;
		for (uint32_t q = hs.first_point; q < hs.first_point + hs.point_count; ++q) {
			double t = dot(out.points[q], hs.axis);
			lo = std::min(lo, t);
			hi = std::max(hi, t);
		}
		hs.diameter = hi - lo;
		// Termination (§3.1), tested against the maximal slice so far.
		// A slice cut open by a hole has lost part of its outline (perhaps the nose, the chin): it neither stops
		// the sweep nor sets the maximum; the next intact slice decides.
		// Where the hole spans the chin and the neck, the next intact slice is the shoulders': a slice a third
		// wider than the head after open ones ends the head there, without a neck.
		bool after_open = !out.slices.empty() && out.slices[out.slices.size() - 1].open;
		if (!hs.open && after_open && hs.diameter > 1.33 * std::max(out.max_diameter, open_max)) {
			out.stop_reason = 2;
			out.points.count = hs.first_point;
			out.loop_start.count = first_loop;
			break;
		}
		if (hs.open) open_max = std::max(open_max, hs.diameter);
		// The chin lies at least 0.8 head lengths below the vertex (vertex-menton height is about 1.17 times the
		// head length, glabella-opisthocranion, in adult anthropometry; 0.8 leaves room for heads drawn big and for
		// hair that widens the slices): a narrowing above it is hair or a hat meeting the head (a bun, a hood's
		// peak), not the neck.
		bool below_chin_level = H - h > 0.8 * out.max_diameter;
		if (!out.slices.empty() && !hs.open && out.max_diameter > 0 && below_chin_level) {
			const HeadSlice& mx = out.slices[out.max_slice];
			bool shrunk = hs.diameter < 0.8 * out.max_diameter;
			bool turned = hs.elongation > 1.15 && mx.elongation > 1.15 && fabs(dot(hs.axis, mx.axis)) < 0.5;
			if (shrunk || turned) {
				out.stop_reason = shrunk ? 1 : 2;
				out.neck_centroid = hs.centroid;
				out.has_neck = true;
				out.points.count = hs.first_point;
				out.loop_start.count = first_loop;
				break;
			}
			// A thick neck (a heavy body: 86% of a round head's width) meets neither test; below it the outline
			// widens again into the shoulders. Once it has narrowed under 95% of the maximum, a slice wider than
			// the maximum ends the head at the narrowest slice between, the neck (a sweep run on into the torso
			// refused a third of the synthetic bodies of girth 1.35..1.5 as "too wide to be a head").
			if (narrow < out.slices.size() && out.slices[narrow].diameter < 0.95 * out.max_diameter &&
			    hs.diameter > out.max_diameter && narrow >= 5) {
				const HeadSlice& nk = out.slices[narrow];
				out.stop_reason = 4;
				out.neck_centroid = nk.centroid;
				out.has_neck = true;
				out.points.count = nk.first_point;
				out.loop_start.count = nk.first_loop;
				out.slices.count = narrow;
				break;
			}
			if (narrow >= out.slices.size() || hs.diameter < out.slices[narrow].diameter) narrow = out.slices.size();
		}
		if (!hs.open && hs.diameter > out.max_diameter) {
			narrow = SIZE_MAX; // the narrowest slice below a new maximum is yet to come
			out.max_diameter = hs.diameter;
			out.max_slice = uint32_t(out.slices.size());
		}
		out.slices.push_back(hs);
		prev = hs.centroid;
		have_prev = true;
	}
	if (arena.failed) return false;
	if (out.stop_reason == 0) out.stop_reason = 3;
	out.loop_start.push_back(uint32_t(out.points.size()));
	// A head needs some intact slices: their maximum is its width.
	return out.slices.size() >= 5 && out.max_diameter > 0;
}

// Width of the 2D outline (loops of one slice) along the line {q : dot(q, a) = t}: max - min of the crossings'
// coordinate along b. Returns 0 when the line misses the outline.
static double chord_width(const HeadResult& hr, const HeadSlice& hs, Vec2 a, Vec2 b, double t) {
	double lo = DBL_MAX, hi = -DBL_MAX;
	for (size_t l = 0; l + 1 < hr.loop_start.size(); ++l) {
		uint32_t s0 = hr.loop_start[l], s1 = hr.loop_start[l + 1];
		if (s0 < hs.first_point || s0 >= hs.first_point + hs.point_count) continue;
		for (uint32_t i = s0; i < s1; ++i) {
			Vec2 p = hr.points[i], q = hr.points[i + 1 < s1 ? i + 1 : s0];
			double fp = dot(p, a) - t, fq = dot(q, a) - t;
			if ((fp >= 0) == (fq >= 0)) continue;
			double y = dot(lerp2(p, q, fp / (fp - fq)), b);
			lo = std::min(lo, y);
			hi = std::max(hi, y);
		}
	}
	return hi > lo ? hi - lo : 0.0;
}

// The body frame from the head (§3.1) and the cue that fixed the front's sign.
struct FrameResult {
	Frame frame;
	double face_vote = 0; // > 0: the sharp protrusion (nose) lies on +major axis
	double neck_vote = 0; // > 0: the neck lies behind the head centroid along -major axis
	double feet_vote = 0; // dot of the prealign's feet direction with +major axis
	Vec3 major;           // the head's major axis (unsigned front axis)
};

// Sagittal and frontal normals (§3.1): principal axes of all head-slice outline points projected into one
// transverse plane (length-weighted); the head is longer front-to-back than side-to-side, so the major axis is
// the front axis. A head that is not (a helmet, a stylised head, hair wider than long) has its major axis across
// the body: where it lies far from the body's own axis (the normals of the hip and shoulder lines, unsigned, zero
// when unknown; see below), that axis is the front axis. Its sign, in order of strength: the caller's
// hint; the face, i.e. the side of the sharpest protrusion (the nose: at 1% of H behind the extreme point its
// chord is narrow, while the occiput's is wide), where the feet agree or do not point clearly; the feet, where
// they point clearly along the axis (within 25 degrees) against the face (toes forward is the standing body's
// most constant cue; a ponytail or a bun is a sharp protrusion at the back of a head, and voted the face
// backwards on game characters); the neck (behind the head's centroid).
// left = up x front. Where face and feet disagree the caller warns (SKELFIT_WARNING_FRONT_GUESSED).
static void frame_from_head(Arena& arena, const HeadResult& hr, const Frame& pre, const Vec3* front_hint,
                            Vec3 hips_axis, Vec3 shoulders_axis, FrameResult& out) {
	Frame f = pre;
	const double H = f.height;
	// Slices cut open by a hole (closed by their chords) have lost part of their outline, perhaps the nose:
	// where the head has intact slices, the axes and the face come from those alone (a hole over the face
	// turned the axis 30 degrees and the face's sign around: a mirrored skeleton, 778 mm off).
	bool any_closed = false, any_open = false;
	for (size_t k = 0; k < hr.slices.size(); ++k) {
		any_closed = any_closed || !hr.slices[k].open;
		any_open = any_open || hr.slices[k].open;
	}
	Moments2 mo = wire_moments(hr.points.data, hr.loop_start.data, hr.loop_start.size() - 1);
	if (any_open && any_closed) { // the intact slices' outlines alone
		Buf<Vec2> pts(arena);
		Buf<uint32_t> starts(arena);
		for (size_t k = 0; k < hr.slices.size(); ++k) {
			const HeadSlice& hs = hr.slices[k];
			if (hs.open) continue;
			for (uint32_t l = hs.first_loop; l < hs.first_loop + hs.loop_count; ++l) {
				starts.push_back(uint32_t(pts.size()));
				for (uint32_t q = hr.loop_start[l]; q < hr.loop_start[l + 1]; ++q) pts.push_back(hr.points[q]);
			}
		}
		starts.push_back(uint32_t(pts.size()));
		if (!arena.failed && pts.size() > 0) mo = wire_moments(pts.data, starts.data, starts.size() - 1);
	}
	Eigen2 e = eigen_symmetric2(mo.xx, mo.xy, mo.yy);
	Vec2 a = e.vectors[0], b = e.vectors[1];
	Vec3 major = normalize(hr.u * a.x + hr.w * a.y);
	// The body's axis: the normals of the hip line and of the shoulder line where they agree within 10 degrees
	// (their mean), else the hips'. The head's axis stands unless it lies more than 30 degrees from it, or more
	// than 10 degrees from it while hips and shoulders agree (a hat or hair asymmetric over the head turned the
	// head's axis 13 degrees).
	Vec3 body = hips_axis;
	bool agreed = false;
	if (length(shoulders_axis) > 0.5 && length(hips_axis) > 0.5 &&
	    fabs(dot(hips_axis, shoulders_axis)) > cos(10 * kPi / 180)) {
		body = normalize(hips_axis + shoulders_axis * (dot(hips_axis, shoulders_axis) >= 0 ? 1.0 : -1.0));
		agreed = true;
	}
	if (length(body) > 0.5 && fabs(dot(major, body)) < cos((agreed ? 10 : 30) * kPi / 180)) {
		major = normalize(reject(body, f.up)) * (dot(major, body) >= 0 ? 1.0 : -1.0);
		a = Vec2(dot(major, hr.u), dot(major, hr.w));
		a = a * (1 / length(a));
		b = Vec2(-a.y, a.x);
	}
	out.major = major;
	// Face: the narrowest chord 1% of H inside the extreme point, per side, over the main head slices.
	double narrow[2] = {DBL_MAX, DBL_MAX};
	for (size_t k = 0; k < hr.slices.size(); ++k) {
		const HeadSlice& hs = hr.slices[k];
		if (hs.diameter < 0.85 * hr.max_diameter || hs.open) continue;
		for (int side = 0; side < 2; ++side) {
			Vec2 dir = side == 0 ? a : a * -1.0;
			double ext = -DBL_MAX;
			for (uint32_t q = hs.first_point; q < hs.first_point + hs.point_count; ++q)
				ext = std::max(ext, dot(hr.points[q], dir));
			double wdt = chord_width(hr, hs, dir, b, ext - 0.01 * H);
			if (wdt > 0) narrow[side] = std::min(narrow[side], wdt / hs.diameter);
		}
	}
	if (narrow[0] < DBL_MAX && narrow[1] < DBL_MAX)
		out.face_vote = (narrow[1] - narrow[0]) / std::max(narrow[0], narrow[1]);
	// Neck: the slice below the head lies behind the head centroid.
	Vec3 head_c;
	double wsum = 0;
	for (size_t k = 0; k < hr.slices.size(); ++k) {
		head_c += hr.slices[k].centroid * hr.slices[k].perimeter;
		wsum += hr.slices[k].perimeter;
	}
	head_c = head_c * (1 / wsum);
	if (hr.has_neck) out.neck_vote = -dot(reject(hr.neck_centroid - head_c, f.up), major) / (0.01 * H);
	out.feet_vote = pre.front_cue == SKELFIT_CUE_FEET ? dot(pre.front, major) : 0.0;
	double sign;
	if (front_hint) {
		sign = dot(*front_hint, major) >= 0 ? 1 : -1;
		f.front_cue = SKELFIT_CUE_HINT;
	} else if (fabs(out.feet_vote) >= 0.9 && !(fabs(out.face_vote) > 0.15 && out.face_vote * out.feet_vote > 0)) {
		// Clear feet against a face that disagrees (or is too weak to tell): the feet decide.
		sign = out.feet_vote > 0 ? 1 : -1;
		f.front_cue = SKELFIT_CUE_FEET;
	} else if (fabs(out.face_vote) > 0.15) {
		// Intact heads give 0.52..0.69 (corpus, posed, assimp), a head cut short by holes in the mesh 0.37 with the
		// wrong sign (probe: 2% of the triangles removed).
		sign = out.face_vote > 0 ? 1 : -1;
		f.front_cue = SKELFIT_CUE_FACE;
	} else if (out.feet_vote != 0) {
		sign = out.feet_vote > 0 ? 1 : -1;
		f.front_cue = SKELFIT_CUE_FEET;
	} else {
		sign = out.neck_vote >= 0 ? 1 : -1;
		f.front_cue = SKELFIT_CUE_PCA;
	}
	f.front = major * sign;
	if (front_hint) f.front = normalize(reject(*front_hint, f.up)); // the hint wins (DESIGN §4)
	f.left = normalize(cross(f.up, f.front));
	f.front = normalize(cross(f.left, f.up));
	out.frame = f;
}

// Least-squares sphere through n points (the algebraic fit |p|^2 = 2 c.p + k, on the points centred on their
// mean); false for fewer than 4 points or a degenerate (planar, collinear) set.
static bool fit_sphere(const Vec3* p, size_t n, Vec3& center, double& radius) {
	if (n < 4) return false;
	Vec3 mean;
	for (size_t i = 0; i < n; ++i) mean += p[i];
	mean = mean * (1.0 / double(n));
	double m[4][5] = {};
	for (size_t i = 0; i < n; ++i) {
		Vec3 q = p[i] - mean;
		double row[5] = {2 * q.x, 2 * q.y, 2 * q.z, 1, dot(q, q)};
		for (int r = 0; r < 4; ++r)
			for (int c = 0; c < 5; ++c) m[r][c] += row[r] * row[c];
	}
	double x[4];
	if (!solve_small<4>(m, x)) return false;
	Vec3 c(x[0], x[1], x[2]);
	double r2 = x[3] + dot(c, c);
	if (!(r2 > 0)) return false;
	center = mean + c;
	radius = sqrt(r2);
	return true;
}

// A head open at the crown (a scan without the top of the head, a hole there): the body's top is then the
// hole's rim, lower than the vertex by up to the hole's depth, and every proportion of the height moves with it
// (C7/T1 at 0.856 H: 30 mm low for a crown cut 2% of H deep). The cranial vault is close to a sphere: fitted to
// the head slices' points within 6% of H below the rim, its top is the vertex (MakeHuman corpus and held-out
// bodies with the top 1% and 2% of H cut away: within 8 and 9 mm, against 17 and 35 mm unextrapolated; the fit
// lies 2..8 mm above an intact crown, so it is used only where the rim reaches the top). Returns the height of
// the vertex above h_min: the mesh's own top where the crown is closed or the fit is implausible.
static double crown_height(Arena& arena, const Mesh& m, const HeadResult& hr, const Frame& f) {
	const double H = f.height;
	if (m.on_rim.empty()) return H;
	double rim_top = -DBL_MAX;
	for (size_t v = 0; v < m.on_rim.size(); ++v)
		if (m.on_rim[v]) rim_top = std::max(rim_top, dot(m.vertices[v], f.up) - f.h_min);
	if (rim_top < H - 0.01 * H) return H; // the crown is closed (a hole elsewhere, perhaps on the face)
	Buf<Vec3> pts(arena);
	for (size_t k = 0; k < hr.slices.size(); ++k) {
		const HeadSlice& hs = hr.slices[k];
		if (hs.h < H - 0.06 * H) continue;
		for (uint32_t q = hs.first_point; q < hs.first_point + hs.point_count; ++q)
			pts.push_back(hr.u * hr.points[q].x + hr.w * hr.points[q].y + f.up * (f.h_min + hs.h));
	}
	Vec3 c;
	double r = 0;
	if (arena.failed || !fit_sphere(pts.data, pts.size(), c, r)) return H;
	double top = dot(c, f.up) - f.h_min + r;
	// A skull's radius is 0.04..0.06 H; a vertex above the rim by more than 5% of H is no extrapolation.
	if (r < 0.03 * H || r > 0.12 * H || top <= H || top > H + 0.05 * H) return H;
	return top;
}

// Skull base (§3.1): the head centroid (perimeter-weighted mean of the slice centroids) projected onto the
// slice of largest forward extent (the nose), averaged with the centre of a least-squares circle fitted to the
// back of that slice (the occiput, whose centre lies near the joint; the paper's Fig. 2). skull_tip is
// that joint moved along up to the cranial roof.
struct SkullResult {
	Vec3 centroid, projected, occipital_center, joint, tip;
	uint32_t nose_slice = 0;
	bool circle_ok = false;
	bool nose_by_feature = true; // false: the skull base's height from the head's proportions (face open)
};

static bool fit_skull(Arena& arena, const HeadResult& hr, const Frame& f, SkullResult& out) {
	Vec3 c;
	double wsum = 0;
	for (size_t k = 0; k < hr.slices.size(); ++k) {
		c += hr.slices[k].centroid * hr.slices[k].perimeter;
		wsum += hr.slices[k].perimeter;
	}
	if (!(wsum > 0)) return false;
	out.centroid = c * (1 / wsum);
	Vec2 front2(dot(f.front, hr.u), dot(f.front, hr.w));
	// Each slice's largest forward extent; the nose is the slice of the largest among those that can be the nose:
	// a sharp protrusion (1% of H behind the extreme point, a chord under 0.3 of the slice's diameter: the noses
	// of the MakeHuman corpus 0.13..0.19, of three characters 0.09..0.13; foreheads 0.46..0.52, a hair fringe or a
	// hood's rim 0.4..0.6) at least 0.4 head lengths below the vertex (the nose tip lies about 0.7 head lengths
	// below it; a fringe's tip or a hat's brim lies higher). The max diameter is the head's length here.
	Buf<double> ext(arena);
	if (!ext.resize(hr.slices.size())) return false;
	const double top = f.h_max - f.h_min;
	const Vec2 side2(-front2.y, front2.x);
	double best = -DBL_MAX, nose_h = -1;
	bool nose_found = false;
	for (size_t k = 0; k < hr.slices.size(); ++k) {
		const HeadSlice& hs = hr.slices[k];
		ext[k] = -DBL_MAX;
		for (uint32_t q = hs.first_point; q < hs.first_point + hs.point_count; ++q)
			ext[k] = std::max(ext[k], dot(hr.points[q], front2));
		if (top - hs.h < 0.4 * hr.max_diameter || !(hs.diameter > 0)) continue;
		if (chord_width(hr, hs, front2, side2, ext[k] - 0.01 * f.height) >= 0.3 * hs.diameter) continue;
		if (ext[k] > best) {
			best = ext[k];
			out.nose_slice = uint32_t(k);
			nose_found = true;
		}
	}
	for (size_t k = 0; k < hr.slices.size() && !nose_found; ++k)
		if (ext[k] > best) best = ext[k], out.nose_slice = uint32_t(k);
	// The nose is blunt on coarse meshes: several slices come within 0.4% of H of the largest forward extent.
	// Take the middle one of that run (stable under tessellation) rather than the single extreme, for the
	// occiput's circle; the joint's height is the run's heights weighted by how far each slice's extent exceeds
	// the run's threshold, which moves continuously as slices enter or leave the run (a tilt of the up axis by
	// 0.13 degrees moved the middle slice, and the skull base, by 6.4 mm on two MakeHuman bodies; corpus skull
	// base 7.6 -> 7.4 mm mean with hints, 8.7 -> 6.7 without).
	if (nose_found) {
		const double threshold = best - 0.004 * f.height;
		size_t lo = out.nose_slice, hi = out.nose_slice;
		while (lo > 0 && ext[lo - 1] >= threshold) --lo;
		while (hi + 1 < hr.slices.size() && ext[hi + 1] >= threshold) ++hi;
		out.nose_slice = uint32_t((lo + hi) / 2);
		double sw = 0, sh = 0;
		for (size_t k = lo; k <= hi; ++k) {
			sw += ext[k] - threshold;
			sh += (ext[k] - threshold) * hr.slices[k].h;
		}
		if (sw > 0) nose_h = sh / sw;
	}
	// A hole over the face (open slices below the crown's top 30%) may have taken the nose: its forward extent
	// is then unknown, and the largest one left may be the forehead's (71 mm high). The skull base then lies
	// 0.090 H below the top of the head (sd 0.006 H over 27 MakeHuman bodies; ANSUR's tragion 13 cm below the
	// vertex at 1.75 m, the atlanto-occipital joint 1.5..2 cm lower): the slice nearest that height.
	bool face_open = false;
	for (size_t k = 0; k < hr.slices.size(); ++k)
		face_open = face_open || (hr.slices[k].open &&
		                          hr.slices[k].h < f.height - 0.3 * (f.height - hr.slices[hr.slices.size() - 1].h));
	out.nose_by_feature = !face_open && nose_found;
	// No nose (a stylised head, a helmet's visor, hair over the face): the skull base lies 0.74 head lengths below
	// the vertex (the MakeHuman corpus: 0.72..0.81 of its max slice diameter), the slice nearest that height.
	if (!face_open && !nose_found) {
		double want = top - 0.74 * hr.max_diameter, bd = DBL_MAX;
		for (size_t k = 0; k < hr.slices.size(); ++k)
			if (fabs(hr.slices[k].h - want) < bd) {
				bd = fabs(hr.slices[k].h - want);
				out.nose_slice = uint32_t(k);
			}
		nose_h = want;
	}
	if (face_open) {
		double want = f.height - 0.090 * f.height, bd = DBL_MAX;
		for (size_t k = 0; k < hr.slices.size(); ++k)
			if (fabs(hr.slices[k].h - want) < bd) {
				bd = fabs(hr.slices[k].h - want);
				out.nose_slice = uint32_t(k);
			}
	}
	const HeadSlice& ns = hr.slices[out.nose_slice];
	const double h_joint = face_open || nose_h < 0 ? ns.h : nose_h;
	out.projected = reject(out.centroid, f.up) + f.up * (f.h_min + h_joint);
	Vec2 pc = plane_coords(out.projected, hr.u, hr.w);
	Buf<Vec2> back(arena);
	// The back of the slice: points within 60 degrees of straight backwards as seen from the projected centroid
	// (wider windows reach the ears, whose bulge pulls the circle's centre forward).
	for (uint32_t q = ns.first_point; q < ns.first_point + ns.point_count; ++q) {
		Vec2 d = hr.points[q] - pc;
		if (dot(d, front2) < -0.5 * length(d)) back.push_back(hr.points[q]);
	}
	if (arena.failed) return false;
	Circle2 circle;
	out.circle_ok = fit_circle(back.data, back.size(), circle);
	Vec2 joint2 = out.circle_ok ? (pc + circle.center) * 0.5 : pc;
	Vec3 in_plane = hr.u * joint2.x + hr.w * joint2.y;
	out.occipital_center = hr.u * circle.center.x + hr.w * circle.center.y + f.up * (f.h_min + h_joint);
	out.joint = in_plane + f.up * (f.h_min + h_joint);
	out.tip = in_plane + f.up * f.h_max;
	return true;
}

} // namespace skelfit

// [SECTION] torso & spine
namespace skelfit {

// Depth of the intervertebral joints behind the skin of the back, fraction of H, for the paper's "heuristic
// value depending on the body's overall height" (§3.2). From typical adult sagittal anatomy (1.75 m): at
// T6/T7 the skin over the spinous process lies ~5.5 cm behind the centre of the disc (spinous process and
// lamina ~3 cm, half the vertebral body ~1.5 cm, soft tissue ~1 cm); at L3/L4 ~7.5 cm (longer spinous
// processes, deeper bodies, more soft tissue); the sacrum's centre lies ~6 cm in front of its dorsal skin.
static const double kThoracicDepth = 0.032;
static const double kLumbarDepth = 0.043;
static const double kSacrumDepth = 0.036;
static const double kCervicaleHeight = 0.856; // C7/T1 above the sole, fraction of stature (ANSUR II)

// Front and back envelope of the median silhouette as functions of height (§3.2): F(h) the most forward,
// B(h) the most backward point of the front and back segments at height h (signed distance to the frontal
// plane, normal forward). Departure from the paper: the characteristic points are taken on the outer envelope,
// because the closed median section runs into the mouth and nose cavities (PAPER-NOTES: the literal throat
// lands inside the mouth).
struct Silhouette {
	double h0 = 0, dh = 0; // sample k is at height h0 + k dh (above h_min)
	int count = 0;
	Buf<double> front, back;    // NaN where the segment has no point at that height
	Buf<Vec2> back_points;      // the section's own points on the back segment, (d, h), ascending in h
	double lateral = 0;         // offset of the median plane along left
	Vec3 crotch;                // lowest point of the silhouette
	bool crotch_in_gap = false; // ... where the section is open (a hole there): the spline bridges it, no crotch
	double crotch_bound = 0;    // ... then the height of the hole's lower rim on the silhouette
	explicit Silhouette(Arena& a) : front(a), back(a), back_points(a) {}
};

struct TorsoPoints {
	double h[6] = {0, 0, 0, 0, 0, 0}, d[6] = {0, 0, 0, 0, 0, 0}; // neck, back, lumbar, sacroiliac, throat, crotch
	bool found[6] = {false, false, false, false, false, false};  // a true local extremum (not a window end)
	enum { NECK = 0, BACK = 1, LUMBAR = 2, SACROILIAC = 3, THROAT = 4, CROTCH = 5 };
};

// Median section (§3.2): the mesh cut by the sagittal plane through the torso's centre; the longest closed loop
// is the silhouette of head, neck and torso. Interpolated by a closed cubic B-spline, split at its lowest and
// highest points into the front and back segments, resampled as envelopes over height.
static bool torso_silhouette(Arena& arena, const Mesh& m, const Frame& f, double lateral, Silhouette& out) {
	const double H = f.height;
	Section s(arena);
	PlaneCut cut{f.left, lateral};
	if (!section_mesh(arena, m, nullptr, 0, cut, s)) return false;
	// The silhouette is the curve of largest extent along up. A mesh open at the mouth (low-poly proxies) gives
	// an open chain there; the B-spline closes the gap.
	int best = -1;
	double best_extent = 0;
	for (size_t i = 0; i < s.loops.size(); ++i) {
		const Loop& l = s.loops[i];
		double extent = dot(l.hi - l.lo, Vec3(fabs(f.up.x), fabs(f.up.y), fabs(f.up.z)));
		if (l.count >= 8 && extent > best_extent) {
			best_extent = extent;
			best = int(i);
		}
	}
	if (best < 0 || best_extent < 0.3 * H) return false;
	const Loop& loop = s.loops[size_t(best)];
	BSpline spline;
	if (!bspline_interpolate(arena, s.points.data + loop.first, loop.count, true, spline)) return false;
	// Dense samples of the spline in (d, h): 4 per span.
	size_t ns = size_t(loop.count) * 4;
	Buf<Vec2> q(arena);
	if (!q.resize(ns)) return false;
	size_t lo = 0, hi = 0;
	for (size_t i = 0; i < ns; ++i) {
		Vec3 p = spline.evaluate(double(i) / 4);
		q[i] = Vec2(dot(p, f.front), dot(p, f.up) - f.h_min);
		if (q[i].y < q[lo].y) lo = i;
		if (q[i].y > q[hi].y) hi = i;
	}
	out.lateral = lateral;
	Vec3 low = spline.evaluate(double(lo) / 4);
	out.crotch = low;
	// An open section's ends are the rims of the hole it crosses; the spline bridges the gap between them. A
	// lowest point on the bridge or beside it is where the mesh is missing, not the crotch (a hole over the
	// crotch moved it 106 mm up, and the hips with it).
	if (!loop.closed) {
		const Vec3 a = s.points[loop.first], b = s.points[loop.first + loop.count - 1];
		double span = lo >= size_t(loop.count - 1) * 4 ? 0 : DBL_MAX; // on the bridge (last span)
		span = std::min(span, std::min(distance(low, a), distance(low, b)));
		out.crotch_in_gap = span < 0.03 * H;
		// The crotch lies in the hole, no higher than the lower of its rims.
		out.crotch_bound = std::min(dot(a, f.up), dot(b, f.up)) - f.h_min;
	}
	// The two arcs between lowest and highest point; the one further forward on average is the front.
	double mean[2] = {0, 0};
	size_t len[2] = {0, 0};
	for (size_t k = 0; k < ns; ++k) {
		size_t i = (lo + k) % ns;
		int arc = ((i + ns - lo) % ns) <= ((hi + ns - lo) % ns) ? 0 : 1;
		mean[arc] += q[i].x;
		len[arc]++;
	}
	int front_arc = (len[0] && len[1] && mean[0] / double(len[0]) > mean[1] / double(len[1])) ? 0 : 1;
	out.dh = 0.002 * H;
	out.h0 = q[lo].y;
	out.count = int((q[hi].y - q[lo].y) / out.dh) + 1;
	if (out.count < 50 || !out.front.resize(size_t(out.count)) || !out.back.resize(size_t(out.count))) return false;
	for (int k = 0; k < out.count; ++k) out.front[size_t(k)] = out.back[size_t(k)] = NAN;
	// Envelopes: every spline edge of an arc contributes its crossings with the sample heights it spans.
	for (size_t i = 0; i < ns; ++i) {
		size_t j = (i + 1) % ns;
		int arc = ((i + ns - lo) % ns) < ((hi + ns - lo) % ns) ? 0 : 1;
		Buf<double>& env = arc == front_arc ? out.front : out.back;
		bool is_front = arc == front_arc;
		Vec2 a = q[i], b = q[j];
		double y0 = std::min(a.y, b.y), y1 = std::max(a.y, b.y);
		int k0 = int(ceil((y0 - out.h0) / out.dh)), k1 = int(floor((y1 - out.h0) / out.dh));
		for (int k = std::max(k0, 0); k <= std::min(k1, out.count - 1); ++k) {
			double y = out.h0 + k * out.dh;
			double t = b.y != a.y ? (y - a.y) / (b.y - a.y) : 0.5;
			double d = a.x + t * (b.x - a.x);
			double& e = env[size_t(k)];
			if (isnan(e) || (is_front ? d > e : d < e)) e = d;
		}
	}
	// The section's own points on the back (the spline passes through them at integer parameters): where the
	// mesh is coarse, an extremum between them is estimated from them (hollow), not from the spline's shape.
	for (uint32_t j = 0; j < loop.count; ++j) {
		size_t i = size_t(j) * 4;
		int arc = ((i + ns - lo) % ns) <= ((hi + ns - lo) % ns) ? 0 : 1;
		if (arc != front_arc && !out.back_points.push_back(Vec2(q[i].x, q[i].y))) return false;
	}
	std::sort(out.back_points.begin(), out.back_points.end(), [](Vec2 a, Vec2 b) { return a.y < b.y; });
	// A vertex on the plane is crossed twice (by the edges on either side); keep one.
	size_t kept = 0;
	for (size_t i = 0; i < out.back_points.size(); ++i) {
		Vec2 p = out.back_points[i];
		if (kept && fabs(p.y - out.back_points[kept - 1].y) < 1e-4 * H &&
		    fabs(p.x - out.back_points[kept - 1].x) < 1e-4 * H)
			continue;
		out.back_points[kept++] = p;
	}
	if (!out.back_points.resize(kept)) return false;
	// Fill gaps (heights an arc does not reach) from the neighbours.
	for (int pass = 0; pass < 2; ++pass) {
		Buf<double>& env = pass == 0 ? out.front : out.back;
		double last = NAN;
		for (int k = 0; k < out.count; ++k) {
			if (isnan(env[size_t(k)])) env[size_t(k)] = last;
			else last = env[size_t(k)];
		}
		last = NAN;
		for (int k = out.count - 1; k >= 0; --k) {
			if (isnan(env[size_t(k)])) env[size_t(k)] = last;
			else last = env[size_t(k)];
		}
	}
	return !isnan(out.front[0]) && !isnan(out.back[0]);
}

// Body contours are flat at their extrema (the buttocks, the upper back), so the sample of the extreme value itself
// moves by centimetres with the tessellation. The middle of the run of samples within 0.6% of H of the extreme
// value (inside [k0, k1]) is stable.
static int plateau_centre(const Silhouette& s, const Buf<double>& env, int best, int k0, int k1, int sign) {
	double tol = 0.006 * s.dh / 0.002; // 0.6% of H (dh is 0.2% of H)
	double ref = sign * env[size_t(best)];
	int a = best, b = best;
	while (a > k0 && sign * env[size_t(a - 1)] >= ref - tol) --a;
	while (b < k1 && sign * env[size_t(b + 1)] >= ref - tol) ++b;
	return (a + b) / 2;
}

// Departure, for coarse meshes. Between two vertices a facet cuts straight across a curved contour — inside a
// bulge, outside a hollow — so the section's most extreme point is whichever vertex lies nearest the true
// extremum (male1591, a 3k proxy of male_average: its lumbar hollow 14 mm above the 27k mesh's, with vertices 4
// and 9 cm away on either side). The vertices lie on the surface, so the extremum is estimated from the
// section's own points: the vertex of the least-squares parabola of value(p) over height through those within
// 3% of H of the most extreme one on the plateau [pa, pb] (and at least the nearest one on each side beyond
// that), if it opens downwards and lies among them. Only points strictly inside (ha, hb) and on the envelope (not
// a fold in front of it) take part. On a fine mesh this is a local quadratic fit at a fixed scale. Used for the
// hollows only: on the broad, flat bulges (buttocks, upper back) the parabola's vertex moved with the
// tessellation instead (Table 1 on male1591 4.2 -> 7.2 mm, on a 6k decimation 2.7 -> 6.4 mm), so they keep the
// plateau's middle.
template <class Value>
static bool refine_on_points(const Silhouette& s, double ha, double hb, double pa, double pb, Value value, double& h) {
	const double H = s.dh / 0.002, W = 0.03 * H;
	const size_t np = s.back_points.size();
	auto usable = [&](size_t i) {
		Vec2 p = s.back_points[i];
		int k = int(lround((p.y - s.h0) / s.dh));
		return p.y > ha && p.y < hb && k >= 0 && k < s.count && p.x <= s.back[size_t(k)] + 0.002 * H;
	};
	double hc = 0, best = -DBL_MAX;
	for (size_t i = 0; i < np; ++i) {
		Vec2 p = s.back_points[i];
		if (usable(i) && p.y >= pa && p.y <= pb && value(p) > best) {
			best = value(p);
			hc = p.y;
		}
	}
	if (best == -DBL_MAX) return false;
	double m[3][4] = {};
	int below = 0, above = 0;
	double lo = DBL_MAX, hi = -DBL_MAX;
	auto add = [&](Vec2 p) {
		double x = (p.y - hc) / W, y = value(p) / W;
		double row[3] = {x * x, x, 1};
		for (int r = 0; r < 3; ++r) {
			for (int c = 0; c < 3; ++c) m[r][c] += row[r] * row[c];
			m[r][3] += row[r] * y;
		}
		lo = std::min(lo, p.y);
		hi = std::max(hi, p.y);
	};
	size_t first = np; // first usable point above hc
	for (size_t i = 0; i < np; ++i) {
		if (!usable(i)) continue;
		Vec2 p = s.back_points[i];
		if (p.y > hc && first == np) first = i;
		if (fabs(p.y - hc) > W) continue;
		add(p);
		if (p.y != hc) (p.y < hc ? below : above)++;
	}
	for (size_t i = first; i-- > 0 && below < 1;)
		if (usable(i) && hc - s.back_points[i].y > W) {
			add(s.back_points[i]);
			++below;
		}
	for (size_t i = first; i < np && above < 1; ++i)
		if (usable(i) && s.back_points[i].y - hc > W) {
			add(s.back_points[i]);
			++above;
		}
	if (below < 1 || above < 1) return false;
	double coef[3];
	if (!solve3(m, coef) || !(coef[0] < 0)) return false;
	double v = hc - 0.5 * coef[1] / coef[0] * W;
	if (!(v > lo && v < hi)) return false;
	h = v;
	return true;
}

static double envelope_at(const Silhouette& s, const Buf<double>& env, double h) {
	return env[size_t(std::min(std::max(int(lround((h - s.h0) / s.dh)), 0), s.count - 1))];
}

// Extremum of an envelope over heights [ha, hb]: sign +1 maximum, -1 minimum. Sets `interior` when it is a
// true local extremum (not at a window end).
static int envelope_extremum(const Silhouette& s, const Buf<double>& env, double ha, double hb, int sign,
                             bool& interior) {
	int k0 = std::max(0, int(ceil((ha - s.h0) / s.dh))), k1 = std::min(s.count - 1, int(floor((hb - s.h0) / s.dh)));
	if (k1 < k0) {
		interior = false;
		return std::min(std::max(k0, 0), s.count - 1);
	}
	int best = k0;
	for (int k = k0; k <= k1; ++k)
		if (sign * env[size_t(k)] > sign * env[size_t(best)]) best = k;
	interior = best > k0 && best < k1;
	return plateau_centre(s, env, best, k0, k1, sign);
}

// Deepest point of the back envelope (largest d) below the chord from height ha to hb, as height h and depth d;
// false if the back never rises above the chord (no hollow).
static bool hollow(const Silhouette& s, double ha, double hb, double& h_out, double& d_out) {
	int k0 = std::max(0, int(lround((ha - s.h0) / s.dh))), k1 = std::min(s.count - 1, int(lround((hb - s.h0) / s.dh)));
	int best = k0;
	auto done = [&](int k) {
		h_out = s.h0 + k * s.dh;
		d_out = s.back[size_t(k)];
	};
	if (k1 <= k0 + 1) {
		done(best);
		return false;
	}
	double d0 = s.back[size_t(k0)], d1 = s.back[size_t(k1)], depth = 0;
	double hk0 = s.h0 + k0 * s.dh, hk1 = s.h0 + k1 * s.dh;
	auto chord = [&](double h) { return d0 + (d1 - d0) * (h - hk0) / (hk1 - hk0); };
	for (int k = k0 + 1; k < k1; ++k) {
		if (s.back[size_t(k)] - chord(s.h0 + k * s.dh) > depth) {
			depth = s.back[size_t(k)] - chord(s.h0 + k * s.dh);
			best = k;
		}
	}
	if (depth == 0) {
		done((k0 + k1) / 2);
		return false;
	}
	// As for the bulges (plateau_centre): the middle of the run within 0.6% of H of the deepest point.
	double tol = 0.006 * s.dh / 0.002;
	auto depth_at = [&](int k) { return s.back[size_t(k)] - chord(s.h0 + k * s.dh); };
	int a = best, b = best;
	while (a > k0 + 1 && depth_at(a - 1) >= depth - tol) --a;
	while (b < k1 - 1 && depth_at(b + 1) >= depth - tol) ++b;
	best = (a + b) / 2;
	done(best);
	// On a coarse mesh, between the section's own points (refine_on_points).
	double h = 0;
	if (refine_on_points(
	        s, hk0, hk1, s.h0 + a * s.dh, s.h0 + b * s.dh, [&](Vec2 p) { return p.x - chord(p.y); }, h)) {
		h_out = h;
		d_out = envelope_at(s, s.back, h);
	}
	return true;
}

// Characteristic points (§3.2) on the envelopes. On the back (signed distance d, forward positive): neck and
// lumbar point are local maxima (the hollows of the cervical and lumbar lordosis), back and sacroiliac point
// local minima (the thoracic kyphosis and the buttocks); the throat is the minimum of the front between the
// heights of the back and neck points; the crotch is the lowest point. The paper does not say where to look for
// which extremum: the windows are fractions of the crotch -> skull base span S, ordered as the anatomy orders
// them (sacroiliac point in the lowest 40%, back point in 50..85%, the hollows between their neighbours).
static void torso_points(const Silhouette& s, double h_skull, TorsoPoints& tp) {
	double hc = s.h0, S = h_skull - hc;
	int k;
	k = envelope_extremum(s, s.back, hc + 0.02 * S, hc + 0.40 * S, -1, tp.found[TorsoPoints::SACROILIAC]);
	tp.h[TorsoPoints::SACROILIAC] = s.h0 + k * s.dh;
	tp.d[TorsoPoints::SACROILIAC] = s.back[size_t(k)];
	k = envelope_extremum(s, s.back, hc + 0.50 * S, hc + 0.85 * S, -1, tp.found[TorsoPoints::BACK]);
	tp.h[TorsoPoints::BACK] = s.h0 + k * s.dh;
	tp.d[TorsoPoints::BACK] = s.back[size_t(k)];
	// The occiput: the back of the head bulges behind the neck above the skull base.
	bool occ_found;
	int ko = envelope_extremum(s, s.back, h_skull - 0.05 * S, h_skull + 0.25 * S, -1, occ_found);
	// The hollows are the maxima of the back's depth below the chord between the neighbouring bulges: a weak
	// lordosis (a straight neck) still has a well-defined deepest point that way.
	tp.found[TorsoPoints::LUMBAR] = hollow(s, tp.h[TorsoPoints::SACROILIAC], tp.h[TorsoPoints::BACK],
	                                       tp.h[TorsoPoints::LUMBAR], tp.d[TorsoPoints::LUMBAR]);
	tp.found[TorsoPoints::NECK] =
	    hollow(s, tp.h[TorsoPoints::BACK], s.h0 + ko * s.dh, tp.h[TorsoPoints::NECK], tp.d[TorsoPoints::NECK]);
	bool dummy;
	k = envelope_extremum(s, s.front, tp.h[TorsoPoints::BACK], tp.h[TorsoPoints::NECK], -1, dummy);
	tp.h[TorsoPoints::THROAT] = s.h0 + k * s.dh;
	tp.d[TorsoPoints::THROAT] = s.front[size_t(k)];
	tp.found[TorsoPoints::THROAT] = dummy;
	tp.h[TorsoPoints::CROTCH] = s.crotch_in_gap ? std::max(s.h0, s.crotch_bound) : s.h0;
	tp.d[TorsoPoints::CROTCH] = s.front[0];
	tp.found[TorsoPoints::CROTCH] = !s.crotch_in_gap;
}

// Eq. (1) of §3.2: the parameters t[0..n) of the intervertebral joints minimise
// sum_{i=1}^{n-2} (t_i - (t_{i-1} + t_{i+1}) / 2)^2 with t fixed where fixed[i]. The normal equations in the
// free unknowns are pentadiagonal (D^T D for the second-difference operator D), solved exactly by
// solve_banded with two sub- and super-diagonals.
static bool place_by_equal_spacing(Arena& arena, double* t, const bool* fixed, int n) {
	Buf<int> index(arena);
	if (!index.resize(size_t(n))) return false;
	int nf = 0;
	for (int i = 0; i < n; ++i) index[size_t(i)] = fixed[i] ? -1 : nf++;
	if (nf == 0) return true;
	Buf<double> band(arena), rhs(arena);
	if (!band_alloc(band, nf, 2, 2) || !rhs.resize(size_t(nf))) return false;
	// Row r of D: coefficients -1/2, 1, -1/2 on t_{r-1}, t_r, t_{r+1}.
	for (int r = 1; r + 1 < n; ++r) {
		int cols[3] = {r - 1, r, r + 1};
		double coef[3] = {-0.5, 1.0, -0.5};
		double fixed_part = 0;
		for (int a = 0; a < 3; ++a)
			if (fixed[cols[a]]) fixed_part += coef[a] * t[cols[a]];
		for (int a = 0; a < 3; ++a) {
			int ia = index[size_t(cols[a])];
			if (ia < 0) continue;
			rhs[size_t(ia)] -= coef[a] * fixed_part;
			for (int b = 0; b < 3; ++b) {
				int ib = index[size_t(cols[b])];
				if (ib >= 0) band_at(band, 2, 2, ia, ib) += coef[a] * coef[b];
			}
		}
	}
	if (!solve_banded(band.data, nf, 2, 2, rhs.data)) return false;
	for (int i = 0; i < n; ++i)
		if (!fixed[i]) t[i] = rhs[size_t(index[size_t(i)])];
	return true;
}

struct SpineResult {
	Vec3 control[SKELFIT_MAX_SPINE_CONTROL_POINTS];
	int control_count = 0;
	Vec3 joints[26]; // sacroiliac (index 0) .. skullbase (index 25), i.e. joint id - 1
	TorsoPoints points;
	Vec3 point3[6]; // the characteristic points in 3D (on the median plane)
};

// The spine (§3.2). Control points: the lower end (between the heights of the sacroiliac point and the crotch),
// sacrum centre at the sacroiliac point's height, L3/L4 and T6/T7 = lumbar and back points moved into the body,
// C7/T1 = mean of throat and neck points, skull base. Catmull-Rom with chordal parameterisation through them;
// chordal parameters approximate arc length, so Eq. (1) spaces the vertebrae evenly between fixed joints.
static bool fit_spine(Arena& arena, const Mesh& m, const Frame& f, double lateral, Vec3 skullbase, SpineResult& out) {
	const double H = f.height;
	Silhouette sil(arena);
	if (!torso_silhouette(arena, m, f, lateral, sil)) return false;
	double h_skull = dot(skullbase, f.up) - f.h_min;
	TorsoPoints& tp = out.points;
	torso_points(sil, h_skull, tp);
	auto at = [&](double d, double h) { return f.left * lateral + f.front * d + f.up * (f.h_min + h); };
	for (int i = 0; i < 6; ++i) out.point3[i] = at(tp.d[i], tp.h[i]);
	auto back_at = [&](double h) {
		int k = std::min(std::max(int(lround((h - sil.h0) / sil.dh)), 0), sil.count - 1);
		return sil.back[size_t(k)];
	};
	auto front_at = [&](double h) {
		int k = std::min(std::max(int(lround((h - sil.h0) / sil.dh)), 0), sil.count - 1);
		return sil.front[size_t(k)];
	};
	double h_sacro = tp.h[TorsoPoints::SACROILIAC];
	double h_low = 0.5 * (h_sacro + tp.h[TorsoPoints::CROTCH]);
	Vec3 c[6];
	c[0] = at(back_at(h_low) + kSacrumDepth * H, h_low);
	c[1] = at(tp.d[TorsoPoints::SACROILIAC] + kSacrumDepth * H, h_sacro);
	c[2] = at(tp.d[TorsoPoints::LUMBAR] + kLumbarDepth * H, tp.h[TorsoPoints::LUMBAR]);
	c[3] = at(tp.d[TorsoPoints::BACK] + kThoracicDepth * H, tp.h[TorsoPoints::BACK]);
	// C7/T1. The paper takes the mean of the throat and neck points. Departures, both measured on the MakeHuman
	// corpus: (1) height — the mean of the two heights scatters by +-25 mm (mean error 16.7 mm, max 33 mm: the
	// throat and the neck hollow are shallow, ill-defined extrema), while the anthropometric cervicale height
	// (C7 spinous process tip, level with the C7/T1 disc) is 0.856 of stature with a spread of under 1% (ANSUR
	// II, Gordon et al. 2014: 0.859 men, 0.853 women): 12.3 mm mean, 25 mm max; (2) depth — a third of the neck's
	// depth from the back at that height, not half: the cervical vertebral bodies lie behind the airway and the
	// oesophagus (PAPER-NOTES: the midpoint is ~21 mm too far forward on every body).
	double h_c7 = kCervicaleHeight * H;
	c[4] = at(back_at(h_c7) + (front_at(h_c7) - back_at(h_c7)) / 3, h_c7);
	c[5] = skullbase;
	// Strictly ascending control points, or the curve folds.
	for (int i = 1; i < 6; ++i)
		if (!(dot(c[i] - c[i - 1], f.up) > 0.005 * H)) return false;
	out.control_count = 6;
	for (int i = 0; i < 6; ++i) out.control[i] = c[i];
	CatmullRom cr;
	if (!catmull_rom_build(arena, c, 6, 1.0, cr)) return false;
	double t[26];
	bool fixed[26] = {};
	static const int fixed_ids[5] = {SKELFIT_JOINT_SACROILIAC, SKELFIT_JOINT_VL3, SKELFIT_JOINT_VT6, SKELFIT_JOINT_VC7,
	                                 SKELFIT_JOINT_SKULLBASE};
	for (int k = 0; k < 5; ++k) {
		int i = fixed_ids[k] - SKELFIT_JOINT_SACROILIAC;
		fixed[i] = true;
		t[i] = cr.knots[size_t(k + 1)];
	}
	if (!place_by_equal_spacing(arena, t, fixed, 26)) return false;
	for (int i = 0; i < 26; ++i) {
		if (i > 0 && !(t[i] > t[i - 1])) return false;
		out.joints[i] = cr.evaluate(t[i]);
	}
	return true;
}

} // namespace skelfit

// [SECTION] hips & limbs
namespace skelfit {

// Uniform grid of triangles for sphere sections: a sphere visits the cells its bounding box overlaps; a
// per-triangle stamp removes duplicates. Cell size 2.5% of the body's bounding-box diagonal.
struct GridIndex {
	Vec3 lo;
	double cell = 1;
	int n[3] = {1, 1, 1};
	Buf<uint32_t> start, items, stamp;
	uint32_t epoch = 0;
	explicit GridIndex(Arena& a) : start(a), items(a), stamp(a) {}

	int clampi(double v, int k) const {
		return std::min(std::max(int(floor((v - lo[k]) / cell)), 0), n[k] - 1);
	}
	bool build(const Mesh& m) {
		lo = m.bbox_min;
		cell = std::max(0.025 * m.diagonal, 1e-300);
		for (int k = 0; k < 3; ++k)
			n[k] = std::min(256, std::max(1, int(ceil((m.bbox_max[k] - m.bbox_min[k]) / cell)) + 1));
		size_t cells = size_t(n[0]) * size_t(n[1]) * size_t(n[2]);
		if (!stamp.resize(m.triangle_count())) return false;
		// Each vertex's cell, 8 bits per axis: clampi never decreases, so a triangle's cells run from the least to
		// the greatest of its corners' cells along each axis.
		Buf<uint32_t> at(*start.arena);
		if (!at.grow(m.vertices.size())) return false;
		for (size_t v = 0; v < m.vertices.size(); ++v) {
			Vec3 p = m.vertices[v];
			at[v] = uint32_t(clampi(p.x, 0)) | uint32_t(clampi(p.y, 1)) << 8 | uint32_t(clampi(p.z, 2)) << 16;
		}
		return build_buckets(
		    cells, m.triangle_count(),
		    [&](size_t t, auto emit) {
			    uint32_t a = at[m.triangles[3 * t]], b = at[m.triangles[3 * t + 1]], c = at[m.triangles[3 * t + 2]];
			    int i0[3], i1[3];
			    for (int k = 0; k < 3; ++k) {
				    int ia = int(a >> (8 * k) & 255), ib = int(b >> (8 * k) & 255), ic = int(c >> (8 * k) & 255);
				    i0[k] = std::min(ia, std::min(ib, ic));
				    i1[k] = std::max(ia, std::max(ib, ic));
			    }
			    for (int z = i0[2]; z <= i1[2]; ++z)
				    for (int y = i0[1]; y <= i1[1]; ++y)
					    for (int x = i0[0]; x <= i1[0]; ++x)
						    emit((size_t(z) * size_t(n[1]) + size_t(y)) * size_t(n[0]) + size_t(x));
		    },
		    start, items);
	}
	// Triangles whose cells overlap the box [c - r, c + r], each once.
	bool query(Vec3 c, double r, Buf<uint32_t>& out) {
		out.clear();
		if (++epoch == 0) {
			memset(stamp.data, 0, stamp.size() * sizeof(uint32_t));
			epoch = 1;
		}
		int i0[3], i1[3];
		for (int k = 0; k < 3; ++k) {
			i0[k] = clampi(c[k] - r, k);
			i1[k] = clampi(c[k] + r, k);
		}
		for (int z = i0[2]; z <= i1[2]; ++z)
			for (int y = i0[1]; y <= i1[1]; ++y)
				for (int x = i0[0]; x <= i1[0]; ++x) {
					size_t id = (size_t(z) * size_t(n[1]) + size_t(y)) * size_t(n[0]) + size_t(x);
					for (uint32_t k = start[id]; k < start[id + 1]; ++k) {
						uint32_t t = items[k];
						if (stamp[t] == epoch) continue;
						stamp[t] = epoch;
						if (!out.push_back(t)) return false;
					}
				}
		return true;
	}
};

// Whether the ray o + s d (s > 0) meets a triangle of `m` listed in `g`: the cells along the ray (3D DDA),
// nearest first, until a hit or the ray leaves the grid. `o` must lie in the grid's box. (outside_joint walks the
// cells of mesh.cut_index where they are finer: CutIndex::ray_hits.)
static bool ray_hits(const Mesh& m, GridIndex& g, Vec3 o, Vec3 d) {
	if (++g.epoch == 0) {
		memset(g.stamp.data, 0, g.stamp.size() * sizeof(uint32_t));
		g.epoch = 1;
	}
	int c[3], step[3];
	double next[3], delta[3];
	for (int k = 0; k < 3; ++k) {
		c[k] = g.clampi(o[k], k);
		step[k] = d[k] > 0 ? 1 : -1;
		double edge = g.lo[k] + g.cell * (c[k] + (d[k] > 0 ? 1 : 0));
		next[k] = d[k] != 0 ? (edge - o[k]) / d[k] : DBL_MAX;
		delta[k] = d[k] != 0 ? g.cell / fabs(d[k]) : DBL_MAX;
	}
	for (;;) {
		size_t id = (size_t(c[2]) * size_t(g.n[1]) + size_t(c[1])) * size_t(g.n[0]) + size_t(c[0]);
		for (uint32_t k = g.start[id]; k < g.start[id + 1]; ++k) {
			uint32_t t = g.items[k];
			if (g.stamp[t] == g.epoch) continue;
			g.stamp[t] = g.epoch;
			if (ray_meets(m, t, o, d)) return true;
		}
		int k = next[0] < next[1] ? (next[0] < next[2] ? 0 : 2) : (next[1] < next[2] ? 1 : 2);
		c[k] += step[k];
		if (c[k] < 0 || c[k] >= g.n[k]) return false;
		next[k] += delta[k];
	}
}

// Distance from p to the nearest point of triangle (a, b, c): the plane's foot if it lies inside, else the
// nearest point of the three edges.
static double point_triangle_distance(Vec3 p, Vec3 a, Vec3 b, Vec3 c) {
	Vec3 n = cross(b - a, c - a);
	double nn = dot(n, n);
	if (nn > 0) {
		Vec3 f = p - n * (dot(p - a, n) / nn);
		if (dot(cross(b - a, f - a), n) >= 0 && dot(cross(c - b, f - b), n) >= 0 && dot(cross(a - c, f - c), n) >= 0)
			return distance(p, f);
	}
	auto seg = [&](Vec3 u, Vec3 v) {
		Vec3 e = v - u;
		double ee = dot(e, e), s = ee > 0 ? std::min(1.0, std::max(0.0, dot(p - u, e) / ee)) : 0;
		return distance(p, u + e * s);
	};
	return std::min(seg(a, b), std::min(seg(b, c), seg(c, a)));
}

// One Plumber slice: a loop where a sphere around the limb's axis cuts the limb's surface.
struct LimbSlice {
	Vec3 centroid;
	double perimeter = 0;
	double diameter[2] = {0, 0}; // extents of the section curve along its principal axes: [0] width >= [1] thickness
	Vec3 axis[2];                // their directions
};

static const int kMaxSlices = 160;

static LimbSlice slice_of(const Loop& l) {
	LimbSlice s;
	s.centroid = l.centroid;
	s.perimeter = l.perimeter;
	for (int k = 0; k < 2; ++k) {
		s.diameter[k] = l.diameter[k];
		s.axis[k] = l.axis[k];
	}
	// The principal axes come ordered by the curve's second moment, its extents need not be: a nearly round
	// section (a coarse wrist) can be wider across its second axis. Width is the larger extent, thickness the
	// smaller (a 3k synthetic arm: the swapped pair put the wrist 47 mm up the forearm).
	if (s.diameter[1] > s.diameter[0]) {
		std::swap(s.diameter[0], s.diameter[1]);
		std::swap(s.axis[0], s.axis[1]);
	}
	return s;
}

struct Limb {
	LimbSlice s[kMaxSlices];
	int count = 0; // slices ordered proximal -> distal
	bool reached_end = false;
	bool end_open = false;       // the distal march ended at the rim of a hole (a hand or foot missing) ...
	Vec3 rim;                    // ... whose centre is here
	int distal_plane_slices = 0; // slices past the middle joint cut by the march's plane fallback (coarse mesh)
	BSpline centroid, measures;  // over the shared parameter u = slice index; measures = (perimeter, d0, d1)
};

// The limb's loop in a plane across it: the plane through p normal to dir cuts the triangles within `reach` of
// p; of its closed loops with a perimeter in [lo, hi], the one whose centroid is nearest p, within max_dist.
// Index into s.loops, or -1.
static bool limb_loop_in_plane(Arena& arena, const Mesh& m, GridIndex& grid, Vec3 p, Vec3 dir, double reach, double lo,
                               double hi, double max_dist, Buf<uint32_t>& cand, Section& s, int& best) {
	best = -1;
	if (!grid.query(p, reach, cand)) return false;
	s.clear();
	PlaneCut pc{dir, dot(dir, p)};
	if (!section_mesh(arena, m, cand.data, cand.size(), pc, s)) return false;
	double bd = max_dist;
	for (size_t i = 0; i < s.loops.size(); ++i) {
		const Loop& q = s.loops[i];
		if (!q.closed || q.perimeter < lo || q.perimeter > hi) continue;
		double d = distance(q.centroid, p);
		if (d < bd) {
			bd = d;
			best = int(i);
		}
	}
	return true;
}

// Plumber (Mortara et al. 2004) along one limb, as §3.3 uses it: spheres centred on the limb's axis cut its
// surface in two loops, one on each side; the next sphere is centred at the barycentre of the loop ahead.
// Sphere radius 1.3 x the tube radius estimated from the last loop (perimeter / 2 pi), so that the sphere is
// always larger than the tube it cuts; at least 0.8% of H. Departure from the original: the march starts at
// the rough skeleton's seed (the paper's choice), runs in both directions from the middle joint, and picks the
// loop that continues the limb — ahead, of a girth like the last one — where a sphere also cuts the torso or
// the other leg. It stops at the end of the limb (no loop ahead), at a merge (the loop ahead is much longer:
// torso) or at `stop` (a point past which the limb does not continue, e.g. the other side of the hip).
static bool march(Arena& arena, const Mesh& m, GridIndex& grid, const Frame& f, Vec3 start, Vec3 dir, double radius,
                  const Vec3* stop, int max_slices, LimbSlice* out, int& count, bool& reached_end, int& plane_slices,
                  bool* end_open = nullptr, Vec3* rim_centre = nullptr) {
	const Vec3 dir0 = dir;
	const double H = f.height;
	Buf<uint32_t> cand(arena);
	Section s(arena);
	Vec3 c = start;
	double rho = radius;
	count = 0;
	reached_end = false;
	plane_slices = 0;
	double ref_perimeter = 2 * kPi * radius;
	for (int k = 0; k < max_slices; ++k) {
		double R = std::max(1.3 * rho, 0.008 * H), R_cut = R;
		int best = -1;
		// On coarse meshes a sphere can fall between two rings of vertices and cut no edge ahead: then retry with
		// a larger sphere (1.5x, twice) before calling it the end of the limb.
		for (int attempt = 0; attempt < 3 && best < 0; ++attempt, R *= 1.5) {
			R_cut = R;
			if (!grid.query(c, R, cand)) return false;
			s.clear();
			SphereCut cut{c, R};
			if (!section_mesh(arena, m, cand.data, cand.size(), cut, s)) return false;
			// The loop ahead: centroid in front of the centre (within 70 degrees of the direction, so that the march
			// can turn from the shank into the foot), the best aligned.
			double best_score = 0.34;
			for (size_t i = 0; i < s.loops.size(); ++i) {
				const Loop& l = s.loops[i];
				Vec3 d = l.centroid - c;
				double len = length(d);
				if (!(len > 0.2 * R) || l.perimeter < 0.05 * ref_perimeter) continue;
				// A retry's larger sphere may reach other parts: only a loop of the limb's own girth continues it.
				if (attempt > 0 && (l.perimeter < 0.5 * ref_perimeter || l.perimeter > 1.6 * ref_perimeter)) continue;
				double score = dot(d, dir) / len;
				if (score > best_score) {
					best_score = score;
					best = int(i);
				}
			}
		}
		// Where the march ends, the limb's surface ends in a rim, not a cap, if the last sphere holds the edge of a
		// hole: vertices on open edges inside it (a sphere that holds the whole rim cuts nothing ahead), an open
		// curve (from rim to rim around the tube behind the centre), or triangles that closed a hole
		// (fill_small_holes) as wide as the limb. The rim's centre: those vertices' mean, the fill's centroid,
		// or the centre moved along the limb to the open curve's ends. Measured here, on the sphere's section,
		// and kept only if the plane below finds no loop to go on with.
		bool rim_here = false;
		Vec3 rim_at;
		// The loop ahead an open curve short of the limb's girth: the sphere reaches the rim of a hole across the
		// limb, whose surface ends there. (An open curve of nearly the full girth is a hole in the limb's side:
		// the march goes on through it.)
		bool open_ahead =
		    best >= 0 && !s.loops[size_t(best)].closed && s.loops[size_t(best)].perimeter < 0.75 * ref_perimeter;
		if ((best < 0 || open_ahead) && end_open) {
			Vec3 sum;
			double w = 0, along = 0;
			int ends = 0, fills = 0;
			for (size_t i = 0; i < cand.size(); ++i) {
				size_t t = cand[i];
				if (t < m.first_fill) continue;
				Vec3 a = m.corner(t, 0), b = m.corner(t, 1), e = m.corner(t, 2), g = (a + b + e) * (1.0 / 3);
				double area = 0.5 * length(cross(b - a, e - a));
				if (distance(g, c) > R_cut || !(area > 0)) continue;
				sum += g * area;
				w += area;
				++fills;
			}
			Vec3 rim_sum;
			int rim_n = 0;
			if (!m.on_rim.empty())
				for (size_t i = 0; i < cand.size(); ++i)
					for (size_t corner = 0; corner < 3; ++corner) {
						uint32_t v = m.triangles[size_t(cand[i]) * 3 + corner];
						Vec3 q = m.vertices[v];
						if (m.on_rim[v] && distance(q, c) <= R_cut && dot(q - c, dir) > -0.5 * R_cut) {
							rim_sum += q;
							++rim_n;
						}
					}
			for (size_t i = 0; i < s.loops.size() && rim_n == 0; ++i) {
				const Loop& l = s.loops[i];
				if (l.closed || l.count < 2) continue;
				along += dot(s.points[l.first] - c, dir) + dot(s.points[l.first + l.count - 1] - c, dir);
				ends += 2;
			}
			// A filled hole counts only if it is about as large as the tube's section (a third of pi r^2) and the
			// hole had more than a few edges (4 fill triangles): not a missing triangle of a coarse finger tip,
			// closed by the filler (a wrist 170 mm off on a 2k-triangle body).
			if (w < 0.33 * kPi * rho * rho || fills < 4) w = 0;
			if (w > 0 || rim_n > 0 || ends > 0) {
				rim_here = true;
				rim_at = w > 0       ? sum * (1 / w)
				         : rim_n > 0 ? rim_sum * (1.0 / rim_n)
				                     : c + dir * std::max(0.0, along / ends);
			}
		}
		auto finish = [&]() {
			reached_end = true;
			if (rim_here) {
				*end_open = true;
				if (rim_centre) *rim_centre = rim_at;
			}
		};
		if (open_ahead) {
			finish();
			break;
		}
		if (best < 0) {
			// A sphere finds a crossing only where a mesh edge has one end inside it: on a coarse mesh (a 3k
			// proxy's forearm is a few long rings) a sphere can sit between the rings and cut nothing even at 2.25x.
			// A plane across the limb, one sphere radius ahead, cuts every edge that spans it: the loop of the
			// limb's girth nearest the axis there continues the march (else the limb has ended).
			double R0 = std::max(1.3 * rho, 0.008 * H);
			if (!limb_loop_in_plane(arena, m, grid, c + dir * R0, dir, 3 * R0, 0.4 * ref_perimeter, 1.6 * ref_perimeter,
			                        2 * R0, cand, s, best))
				return false;
			if (best >= 0) ++plane_slices;
		}
		if (best < 0) {
			finish();
			break;
		}
		const Loop& l = s.loops[size_t(best)];
		// A loop far longer than the limb's: the sphere reached the torso (or both legs).
		if (count >= 2 && l.perimeter > 2.0 * ref_perimeter) break;
		if (stop) {
			// A clean tube gives two loops (behind and ahead); a third means the sphere reaches another part.
			int big = 0;
			for (size_t i = 0; i < s.loops.size(); ++i) big += s.loops[i].perimeter > 0.3 * ref_perimeter ? 1 : 0;
			if (count >= 2 && big > 2) break;
			double median[kMaxSlices];
			for (int i = 0; i < count; ++i) median[i] = out[i].perimeter;
			std::sort(median, median + count);
			if (count >= 3 && l.perimeter > 1.6 * median[count / 2]) break;
			// Past the root seed along the march: the limb ends there.
			if (dot(l.centroid - *stop, dir0) > 0.02 * H) break;
		}
		out[count++] = slice_of(l);
		Vec3 nd = normalize(l.centroid - c);
		dir = normalize(dir * 0.4 + nd * 0.6);
		c = l.centroid;
		rho = std::max(l.perimeter / (2 * kPi), 0.005 * H);
		ref_perimeter = count == 1 ? l.perimeter : 0.7 * ref_perimeter + 0.3 * l.perimeter;
	}
	return !arena.failed;
}

// Where the march stepped further than a sphere radius (the retries' larger spheres on a coarse mesh: a 3k
// proxy's forearm took 64 mm steps where the wrist lies), planes across the limb fill the gap at the march's
// spacing, so that the wrist's and the elbow's measures are sampled, not interpolated over 6 cm. A plane cuts
// every edge that spans it; the loop kept is the limb's (closed, of the neighbours' girth) nearest the axis.
static bool fill_slice_gaps(Arena& arena, const Mesh& m, GridIndex& grid, const Frame& f, Limb& limb) {
	const double H = f.height;
	ArenaBox<LimbSlice> box(arena, kMaxSlices);
	if (!box.ok) return false;
	LimbSlice* out = box.get();
	int n = 0;
	Section s(arena);
	Buf<uint32_t> cand(arena);
	for (int i = 0; i < limb.count; ++i) {
		if (n == kMaxSlices) return true; // no room: keep the march's slices
		out[n++] = limb.s[i];
		if (i + 1 == limb.count) break;
		const LimbSlice &a = limb.s[i], &b = limb.s[i + 1];
		double step = std::max(1.3 * std::min(a.perimeter, b.perimeter) / (2 * kPi), 0.008 * H);
		Vec3 ab = b.centroid - a.centroid;
		double gap = length(ab);
		int parts = int(ceil(gap / step));
		// Only within one tube: not across the step from the palm into a finger.
		if (parts < 2 || gap < 1.5 * step ||
		    std::max(a.perimeter, b.perimeter) > 1.5 * std::min(a.perimeter, b.perimeter))
			continue;
		Vec3 dir = ab * (1 / gap);
		double ref = 0.5 * (a.perimeter + b.perimeter);
		for (int j = 1; j < parts && n < kMaxSlices - (limb.count - i - 1); ++j) {
			Vec3 p = a.centroid + ab * (double(j) / parts);
			int best;
			if (!limb_loop_in_plane(arena, m, grid, p, dir, 1.5 * step + 0.5 * ref / kPi, 0.6 * ref, 1.6 * ref, step,
			                        cand, s, best))
				return false;
			if (best >= 0) out[n++] = slice_of(s.loops[size_t(best)]);
		}
	}
	limb.count = n;
	for (int i = 0; i < n; ++i) limb.s[i] = out[i];
	return true;
}

// The limb between `root` (hip, shoulder) and `end` (ankle, wrist) seeds through `mid` (knee, elbow): march from
// the middle joint towards the end, then towards the root, and join both into one proximal -> distal sequence.
static bool extract_limb(Arena& arena, const Mesh& m, GridIndex& grid, const Frame& f, Vec3 root, Vec3 mid, Vec3 end,
                         Limb& limb) {
	const double H = f.height;
	ArenaBox<LimbSlice> slices(arena, 2 * size_t(kMaxSlices));
	if (!slices.ok) return false;
	LimbSlice *down = slices.get(), *up = slices.get() + kMaxSlices;
	int nd = 0, nu = 0;
	bool end_d = false, end_u = false;
	// The first slice: a plane across the limb at the middle seed; its loop gives the start and the tube radius.
	// Where a hole opens the loop there, planes 2 and 4% of H to either side along the limb are tried (farther
	// out, through a damaged limb, the march started from a forearm loop and put the shoulder 150 mm off).
	Section s(arena);
	Vec3 axis = normalize(end - root);
	Buf<uint32_t> cand(arena);
	int best = -1;
	for (double offset : {0.0, 0.02, -0.02, 0.04, -0.04}) {
		if (!limb_loop_in_plane(arena, m, grid, mid + axis * (offset * H), axis, 0.15 * H, 0, DBL_MAX, 0.08 * H, cand,
		                        s, best))
			return false;
		if (best >= 0) break;
	}
	if (best < 0) return false;
	const Loop& l0 = s.loops[size_t(best)];
	LimbSlice first = slice_of(l0);
	double r0 = l0.perimeter / (2 * kPi);
	Vec3 start = l0.centroid;
	int planes_up = 0;
	if (!march(arena, m, grid, f, start, normalize(end - mid), r0, nullptr, kMaxSlices / 2 - 1, down, nd, end_d,
	           limb.distal_plane_slices, &limb.end_open, &limb.rim))
		return false;
	if (!march(arena, m, grid, f, start, normalize(root - mid), r0, &root, kMaxSlices / 2 - 1, up, nu, end_u,
	           planes_up))
		return false;
	limb.count = 0;
	for (int i = nu - 1; i >= 0; --i) limb.s[limb.count++] = up[i];
	limb.s[limb.count++] = first;
	for (int i = 0; i < nd; ++i) limb.s[limb.count++] = down[i];
	limb.reached_end = end_d;
	if (limb.count < 6) return false;
	if (!fill_slice_gaps(arena, m, grid, f, limb)) return false;
	// Cubic B-splines over the shared parameter (slice index): centroids, and (perimeter, d0, d1) as a triple.
	Buf<Vec3> pts(arena), mea(arena);
	if (!pts.resize(size_t(limb.count)) || !mea.resize(size_t(limb.count))) return false;
	for (int i = 0; i < limb.count; ++i) {
		pts[size_t(i)] = limb.s[i].centroid;
		mea[size_t(i)] = Vec3(limb.s[i].perimeter, limb.s[i].diameter[0], limb.s[i].diameter[1]);
	}
	return bspline_interpolate(arena, pts.data, pts.size(), false, limb.centroid) &&
	       bspline_interpolate(arena, mea.data, mea.size(), false, limb.measures);
}

// Hips (§3.3): a transverse section at the hip height; the centroids of its left and right halves (split by the
// median plane) are the hip joints. Only the loops of the pelvis (centroid within 0.2 H of the median plane)
// count, so hands hanging beside the hips stay out.
// The paper's height is the mean of the crotch and sacroiliac-point heights. Departure, measured: the sacroiliac
// point (the buttocks' most posterior point) lies on a flat contour whose height varies with body shape and
// tessellation — above the hip joint on MakeHuman bodies, below it in anthropometric data and our synthetic
// humans, 45 mm apart between two tessellations of one body — which put the hips 19 mm low on average and up to
// 49 mm off (two thirds of the span: 20 / 43 mm). The crotch is a sharp, stable point; the hip joint centre lies
// kHipAboveCrotch above it (ANSUR II means: trochanterion 0.52 H, crotch 0.47..0.48 H; the femoral head centre
// is about level with the trochanter's tip): hips 20 mm mean, 30 mm max on the corpus.
static bool fit_hips(Arena& arena, const Mesh& m, const AxisIndex& index, const Frame& f, double lateral,
                     double h_crotch, Vec3& left_hip, Vec3& right_hip, double& h_used, double& gap) {
	const double H = f.height;
	double h = h_crotch + kHipAboveCrotch * H;
	h_used = h;
	Section s(arena);
	if (!index.section(arena, m, f.h_min + h, s)) return false;
	Vec3 sum[2];
	double w[2] = {0, 0};
	// The pelvis is the loop the median plane crosses; hands hanging beside the hips (arms at 10..20 degrees)
	// are loops of their own within reach and must not pull the halves' centroids outwards (probe: hips 80..90
	// mm off). Only where no loop crosses the median plane do all loops near it count.
	auto crosses = [&](const Loop& l) {
		size_t segs = l.closed ? l.count : l.count - 1;
		for (size_t k = 0; k < segs; ++k) {
			double da = dot(s.points[l.first + k], f.left) - lateral;
			double db = dot(s.points[l.first + (k + 1) % l.count], f.left) - lateral;
			if ((da >= 0) != (db >= 0)) return true;
		}
		return false;
	};
	bool any_crossing = false;
	for (size_t i = 0; i < s.loops.size() && !any_crossing; ++i) any_crossing = crosses(s.loops[i]);
	for (size_t i = 0; i < s.loops.size(); ++i) {
		const Loop& l = s.loops[i];
		if (fabs(dot(l.centroid, f.left) - lateral) > 0.2 * H) continue;
		if (any_crossing && !crosses(l)) continue;
		size_t segs = l.closed ? l.count : l.count - 1;
		for (size_t k = 0; k < segs; ++k) {
			Vec3 a = s.points[l.first + k], b = s.points[l.first + (k + 1) % l.count];
			double da = dot(a, f.left) - lateral, db = dot(b, f.left) - lateral;
			// Split a segment that crosses the median plane.
			if ((da >= 0) != (db >= 0)) {
				Vec3 mid = lerp(a, b, da / (da - db));
				int sa = da >= 0 ? 0 : 1;
				double l1 = distance(a, mid), l2 = distance(mid, b);
				sum[sa] += (a + mid) * (0.5 * l1);
				w[sa] += l1;
				sum[1 - sa] += (mid + b) * (0.5 * l2);
				w[1 - sa] += l2;
				continue;
			}
			int side = da >= 0 ? 0 : 1;
			double len = distance(a, b);
			sum[side] += (a + b) * (0.5 * len);
			w[side] += len;
		}
	}
	// The widest opening of the pelvis's outline: the largest distance from an open curve's end to the nearest
	// other end.
	gap = 0;
	for (size_t i = 0; i < s.loops.size(); ++i) {
		const Loop& l = s.loops[i];
		if (l.closed || fabs(dot(l.centroid, f.left) - lateral) > 0.2 * H) continue;
		for (int e = 0; e < 2; ++e) {
			Vec3 p = s.points[l.first + (e ? l.count - 1 : 0)];
			double best = DBL_MAX;
			for (size_t j = 0; j < s.loops.size(); ++j) {
				const Loop& o = s.loops[j];
				if (o.closed) continue;
				for (int g = 0; g < 2; ++g)
					if (j != i || g != e) best = std::min(best, distance(p, s.points[o.first + (g ? o.count - 1 : 0)]));
			}
			if (best < DBL_MAX) gap = std::max(gap, best);
		}
	}
	if (!(w[0] > 0.05 * H) || !(w[1] > 0.05 * H)) return false;
	left_hip = sum[0] * (1 / w[0]);
	right_hip = sum[1] * (1 / w[1]);
	return true;
}

// The crotch where the thighs touch (heavy bodies, legs together): the median section then runs down between the
// thighs and its lowest point is no crotch. Below the crotch the transverse section is the two thighs' figure 8,
// and the median plane crosses only their contact strip; above it, the pelvis, crossed over most of its depth.
// The crotch is the lowest height from which the median crossing spans at least half the depth of the section
// near the median plane (the two lobes' front-to-back extent), interpolated between samples 0.2% of H apart; past
// a plateau of the contact itself, where the crossing passes 0.6 of the depth (below).
// On synthetic heavy bodies it lands within a few millimetres of the crotch of the same body with the legs apart.
// The search runs up from `from` (heights above the sole); `strip_length`: from the strip's lowest height to the
// crotch.
static bool hidden_crotch(Arena& arena, const Mesh& m, const AxisIndex& index, const Frame& f, double lateral,
                          double from, double& h_crotch, double& strip_length) {
	const double H = f.height, dh = 0.002 * H;
	Section s(arena);
	double prev_ratio = -1, prev_h = 0, strip_lo = 0, half = -1;
	bool strip = false; // seen the contact strip (a median crossing much shorter than the depth)
	for (double h = from; h <= 0.56 * H; h += dh) {
		s.clear();
		if (!index.section(arena, m, f.h_min + h, s)) return false;
		double lo = DBL_MAX, hi = -DBL_MAX, mlo = DBL_MAX, mhi = -DBL_MAX;
		for (size_t i = 0; i < s.loops.size(); ++i) {
			const Loop& l = s.loops[i];
			if (fabs(dot(l.centroid, f.left) - lateral) > 0.2 * H) continue;
			size_t segs = l.closed ? l.count : l.count - 1;
			for (size_t k = 0; k < segs; ++k) {
				Vec3 a = s.points[l.first + k], b = s.points[l.first + (k + 1) % l.count];
				double da = dot(a, f.left) - lateral, db = dot(b, f.left) - lateral;
				if (fabs(da) < 0.1 * H) {
					lo = std::min(lo, dot(a, f.front));
					hi = std::max(hi, dot(a, f.front));
				}
				if ((da >= 0) != (db >= 0)) {
					double z = dot(lerp(a, b, da / (da - db)), f.front);
					mlo = std::min(mlo, z);
					mhi = std::max(mhi, z);
				}
			}
		}
		double ratio = (hi > lo && mhi > mlo) ? (mhi - mlo) / (hi - lo) : 0;
		if (ratio > 0 && ratio < 0.3 && !strip) {
			strip = true;
			strip_lo = h;
		}
		if (half < 0 && strip && ratio >= 0.5 && prev_ratio >= 0 && prev_ratio < 0.5) {
			half = prev_h + dh * (0.5 - prev_ratio) / (ratio - prev_ratio);
			h_crotch = half;
		}
		// Past half the depth: done, unless the thighs' contact itself spans half the depth (girth 1.45, legs 5% long,
		// together: the ratio rises slowly from 0.26 at 0.36 H, stays at 0.50..0.52 from 0.448 to 0.48 H, then
		// climbs onto the pelvis, 0.57 -> 0.80 at 0.488..0.504 H; the crotch of the generator lies at 0.49 H).
		// Where the ratio stays under 0.6 for more than 1% of H above that crossing, that stretch is still the
		// contact strip, and the crotch is where the ratio leaves it, at 0.6 (girth 1.5, legs together: the knees
		// touch too, and the ratio stays at 0.5..0.6 for 0.06 H and more above its first crossing). A strip that
		// never leaves it below 0.56 H is no crotch found.
		if (half >= 0 && ratio >= 0.6 && prev_ratio < 0.6) {
			if (h - half > 0.01 * H) h_crotch = prev_h + dh * (0.6 - prev_ratio) / (ratio - prev_ratio);
			strip_length = h_crotch - strip_lo;
			return true;
		}
		prev_ratio = ratio;
		prev_h = h;
	}
	if (half < 0 || prev_h - half > 0.01 * H) return false;
	strip_length = h_crotch - strip_lo;
	return true;
}

// Resampled outline of a plane section in 2D (lateral, height) at uniform arc length ds. A closed outline is
// walked counter-clockwise in (ax, ay) whichever way the section ran (the triangles' winding decides that), so
// that the samples, and what is measured on them, do not depend on the winding.
static bool resample_loop(Arena& arena, const Section& s, const Loop& l, Vec3 ax, Vec3 ay, double ds, Buf<Vec2>& out) {
	out.clear();
	size_t segs = l.closed ? l.count : l.count - 1;
	double area = 0;
	for (size_t k = 0; l.closed && k < l.count; ++k)
		area += cross(plane_coords(s.points[l.first + k], ax, ay),
		              plane_coords(s.points[l.first + (k + 1) % l.count], ax, ay));
	const bool reverse = area < 0;
	// ... and from its lowest point along ay (ties: along ax), not from where the section happened to start.
	size_t start = 0;
	for (size_t k = 1; l.closed && k < l.count; ++k) {
		Vec2 p = plane_coords(s.points[l.first + k], ax, ay), q = plane_coords(s.points[l.first + start], ax, ay);
		if (p.y < q.y || (p.y == q.y && p.x < q.x)) start = k;
	}
	auto at = [&](size_t k) { // k-th point of the walk
		size_t i = reverse ? (start + l.count - k % l.count) % l.count : (start + k) % l.count;
		return plane_coords(s.points[l.first + i], ax, ay);
	};
	double carry = 0;
	for (size_t k = 0; k < segs; ++k) {
		Vec2 a = at(k), b = at(k + 1);
		double len = length(b - a);
		double t = carry;
		while (t < len) {
			if (!out.push_back(lerp2(a, b, t / len))) return false;
			t += ds;
		}
		carry = t - len;
	}
	(void)arena;
	return out.size() >= 16;
}

// Armpit (§3.3): the point of highest concave curvature on the outline of the frontal section through the
// shoulders, on the side of the body below the shoulder and between the torso's centre line and the arm.
// Curvature = turning angle over +-1.6% of H of arc length, on the outline resampled every 0.4% of H.
static bool find_armpit(Arena& arena, const Mesh& m, const Frame& f, double lateral, Vec3 shoulder, double side,
                        Vec3& armpit) {
	const double H = f.height, ds = 0.004 * H;
	Section s(arena);
	PlaneCut cut{f.front, dot(shoulder, f.front)};
	if (!section_mesh(arena, m, nullptr, 0, cut, s)) return false;
	double l_sh = side * (dot(shoulder, f.left) - lateral), h_sh = dot(shoulder, f.up) - f.h_min;
	double best = 0.35; // radians of turning: a clear corner, not the gentle waist
	bool found = false;
	Buf<Vec2> q(arena);
	for (size_t li = 0; li < s.loops.size(); ++li) {
		const Loop& l = s.loops[li];
		// An open outline (the plane crosses a hole) still serves away from its ends: a hole over one upper arm
		// must not cost the other side its armpit.
		if (l.perimeter < 0.5 * H) continue;
		if (!resample_loop(arena, s, l, f.left, f.up, ds, q)) continue;
		// Orientation of the outline: sign of its area in (left, up) (an open one closed by its chord).
		double area = 0;
		for (size_t i = 0; i < q.size(); ++i) area += cross(q[i], q[(i + 1) % q.size()]);
		double orient = area >= 0 ? 1 : -1;
		const size_t k = 4, n = q.size();
		auto turn_at = [&](size_t i) { // > 0 convex, < 0 concave
			Vec2 a = q[i] - q[(i + n - k) % n], b = q[(i + k) % n] - q[i];
			return atan2(cross(a, b), dot(a, b)) * orient;
		};
		for (size_t i = 0; i < n; ++i) {
			if (!l.closed && (i < k + 1 || i + k + 1 >= n)) continue;
			Vec2 p = q[i];
			double lat = side * (p.x - lateral), h = p.y - f.h_min;
			// Within the shoulder's reach: the armpit lies at the chest wall under the arm, not in the middle half
			// between the shoulder and the median plane (a segmented mannequin's waist gap is a sharp corner there).
			if (lat < std::max(0.03 * H, 0.5 * l_sh) || lat > l_sh + 0.02 * H || h < h_sh - 0.2 * H ||
			    h > h_sh + 0.01 * H)
				continue;
			double turn = turn_at(i);
			if (-turn > best) {
				best = -turn;
				// Between the samples: the vertex of the parabola through the turning at i-1, i, i+1, so that the
				// corner does not move with where the resampling happened to fall (up to half a sample, 0.2% of H).
				double t0 = -turn_at((i + n - 1) % n), t1 = -turn, t2 = -turn_at((i + 1) % n);
				double den = t0 - 2 * t1 + t2, off = den < 0 ? 0.5 * (t0 - t2) / den : 0;
				off = std::min(0.5, std::max(-0.5, off));
				Vec2 r = off >= 0 ? lerp2(p, q[(i + 1) % n], off) : lerp2(p, q[(i + n - 1) % n], -off);
				armpit = f.left * r.x + f.front * dot(shoulder, f.front) + f.up * r.y;
				found = true;
			}
		}
	}
	return found;
}

// The torso's side: how far out from the median plane (towards `side`) the torso's outline reaches in the
// transverse section at height h above the lowest point; false if that section has no outline straddling the
// median plane.
static bool torso_side(Arena& arena, const Mesh& m, const Frame& f, double lateral, double side, double h,
                       double& reach) {
	Section s(arena);
	if (!section_mesh(arena, m, nullptr, 0, PlaneCut{f.up, f.h_min + h}, s)) return false;
	double per = 0;
	for (size_t li = 0; li < s.loops.size(); ++li) {
		const Loop& l = s.loops[li];
		if (!l.closed || l.perimeter <= per) continue;
		double lo = DBL_MAX, hi = -DBL_MAX;
		for (uint32_t i = l.first; i < l.first + l.count; ++i) {
			double x = side * (dot(s.points[i], f.left) - lateral);
			lo = std::min(lo, x);
			hi = std::max(hi, x);
		}
		if (lo < 0 && hi > 0) { // the largest outline across the median plane: the torso
			per = l.perimeter;
			reach = hi;
		}
	}
	return per > 0;
}

// A raised arm stretches the skin under it into a web between the arm's underside and the chest wall, and the
// frontal outline's sharpest turn then lies at the web's outer end, out along the arm. Measured on MakeHuman
// bodies (23 at rest, 17 posed): with the arms hanging at 40..44 degrees the armpit lies 0.000..0.022 H
// (mean 0.014 H) lateral of the torso's side 8% of H below the shoulder, and within 20 mm of the joint's lateral
// position; raised to 65 degrees and T-pose, 0.009..0.054 H (the shoulder then up to 84 mm out along the arm).
// The torso's side there does not move with the arm, so from 45 degrees of abduction on the armpit is held within
// a bound that narrows to the rest pose's mean, 1.5% of H beyond it, at 65 degrees and above (posed bodies'
// shoulders, lateral error: 12.6 mm mean with 2%, 8.3 with 1.5%, 9.5 with 1%). The synthetic bodies' armpits lie
// within 0.004..0.010 H of their sides in every pose. (Where the arm touches the torso at that height the
// section's torso outline takes the arm in, and the bound is loose.)
static void bound_armpit(Arena& arena, const Mesh& m, const Frame& f, double lateral, double side, Vec3 shoulder,
                         Vec3 elbow, Vec3& armpit) {
	const double H = f.height;
	Vec3 arm = normalize(elbow - shoulder);
	double abduction = acos(std::min(1.0, std::max(-1.0, -dot(arm, f.up)))) * 180 / kPi;
	if (abduction <= 45) return;
	double reach = 0, h = dot(shoulder, f.up) - f.h_min - 0.08 * H;
	if (!torso_side(arena, m, f, lateral, side, h, reach)) return;
	double allowed = reach + 0.015 * H + 0.05 * H * std::min(1.0, (65 - std::min(65.0, abduction)) / 20);
	double lat = side * (dot(armpit, f.left) - lateral);
	if (lat > allowed) armpit += f.left * (side * (allowed - lat));
}

// Parameter u (slice index scale) of the point of a limb's centroid spline nearest to p.
static double nearest_u(const Limb& limb, Vec3 p) {
	double best = 0, bd = DBL_MAX;
	for (double u = 0; u <= limb.count - 1; u += 0.05) {
		double d = distance(limb.centroid.evaluate(u), p);
		if (d < bd) {
			bd = d;
			best = u;
		}
	}
	return best;
}

// Between 140 and 160 degrees the joint moves smoothly from the bend's point to the ratio point, by this weight
// of the ratio point (smoothstep). A hard switch at 150 made a synthetic elbow jump by 55 mm between 28 and 30
// degrees of flexion (MakeHuman's elbows hang at 141..147 degrees, their 3k proxies' at 141..146); corpus elbows
// 9.7 -> 9.1 mm mean. The corpus knees (162..174 degrees) are unchanged.
static double ratio_weight(double angle) {
	double t = std::min(1.0, std::max(0.0, (angle - 140) / 20));
	return t * t * (3 - 2 * t);
}

// Knee or elbow (§3.3): the point of the middle part (25%..75% of the way from the root to the end joint along the
// curve's parameter) with the smallest angle root-point-end. Where that angle is very obtuse (> 150 degrees: bends
// of the centre curve up to ~30 degrees come from muscle contours alone — 146..172 degrees measured on the
// straight legs of the MakeHuman corpus, PAPER-NOTES), the point at the anthropometric ratio of the two segments
// (de Leva's joint-centre lengths, kThighRatio / kUpperArmRatio) of the root -> end distance, on the curve.
// Departure: the paper then moves to the nearby slice of minimal perimeter. On the corpus that slice lies 2..4 cm
// below the knee (the popliteal hollow, PAPER-NOTES), and for straight elbows it moved the elbow from 2.8 to
// 15 mm (arms at 65 degrees) and from 25 to 31 mm (T-pose) off; so the ratio point stays. The two are blended
// over 140..160 degrees (ratio_weight, above); `by_angle` (the joint's flag: feature or fallback) says which side of
// 150 it is. Returns the smallest angle in degrees.
static double fit_middle_joint(const Limb& limb, Vec3 root, Vec3 end, double ratio, Vec3& joint, bool& by_angle) {
	double u0 = nearest_u(limb, root), u1 = nearest_u(limb, end);
	double best_angle = 180, best_u = -1;
	for (double u = u0 + 0.25 * (u1 - u0); u <= u0 + 0.75 * (u1 - u0); u += 0.05) {
		Vec3 p = limb.centroid.evaluate(u);
		Vec3 a = normalize(root - p), b = normalize(end - p);
		double angle = acos(std::min(1.0, std::max(-1.0, dot(a, b)))) * 180 / kPi;
		if (angle < best_angle) {
			best_angle = angle;
			best_u = u;
		}
	}
	by_angle = best_u >= 0 && best_angle < 150;
	// The curve point whose distance from the root is `ratio` of the root -> end distance.
	auto at_ratio = [&]() {
		double target = ratio * distance(root, end), bu = u0, bd = DBL_MAX;
		for (double u = u0; u <= u1; u += 0.02) {
			double d = fabs(distance(limb.centroid.evaluate(u), root) - target);
			if (d < bd) {
				bd = d;
				bu = u;
			}
		}
		return limb.centroid.evaluate(bu);
	};
	const double w = best_u < 0 ? 1.0 : ratio_weight(best_angle);
	if (w >= 1) {
		joint = at_ratio();
		return best_angle;
	}
	joint = limb.centroid.evaluate(best_u);
	{
		// Refinement: the centroid curve cuts the corner of the bend, and on sparse slices the smallest angle
		// falls on a slice beside it. The bone axes — lines fitted to the curve's proximal and distal parts,
		// away from the bend — meet at the joint: the midpoint of their closest approach (corpus elbows 13.5 ->
		// 10.5 mm mean).
		Vec3 pa[48], pb[48];
		int na = 0, nb = 0;
		double du = (u1 - u0) / 40, margin = 0.125 * (u1 - u0);
		for (double u = u0; u <= best_u - margin && na < 48; u += du) pa[na++] = limb.centroid.evaluate(u);
		for (double u = best_u + margin; u <= u1 && nb < 48; u += du) pb[nb++] = limb.centroid.evaluate(u);
		if (na >= 3 && nb >= 3) {
			Line3 l1 = fit_line(pa, nullptr, size_t(na)), l2 = fit_line(pb, nullptr, size_t(nb));
			Vec3 gap = l1.point - l2.point;
			double b = dot(l1.direction, l2.direction), d = dot(l1.direction, gap), e = dot(l2.direction, gap);
			double den = 1 - b * b; // unit directions
			if (den > 1e-6) {
				double sc = (b * e - d) / den, tc = (e - b * d) / den;
				Vec3 q = (l1.point + l1.direction * sc + l2.point + l2.direction * tc) * 0.5;
				if (distance(q, joint) < 0.1 * distance(root, end)) joint = q;
			}
		}
	}
	if (w > 0) joint = lerp(joint, at_ratio(), w);
	return best_angle;
}

// The middle joint's confidence follows the same blend: 0.8 for the bend's point, 0.6 for the ratio point.
static float middle_joint_confidence(double angle) {
	return float(0.8 - 0.2 * ratio_weight(angle));
}

// Wrist (§3.3): among the local minima of the arm's thickness (the smaller principal diameter) the one nearest to
// the global minimum of its width (the larger), on the centroid curve; searched between the elbow and the palm (the
// widest slice before the hand splits into fingers, i.e. a slice under 40% of the previous one's perimeter).
static bool fit_wrist(Arena& arena, const Limb& limb, double u_elbow, Vec3& wrist) {
	int last = limb.count - 1;
	for (int i = int(ceil(u_elbow)) + 1; i < limb.count; ++i)
		if (limb.s[i].perimeter < 0.4 * limb.s[i - 1].perimeter) {
			last = i - 1;
			break;
		}
	// The palm: the widest slice distal to the arm's narrowest (the wrist's narrowing), within the distal half.
	// Beyond it the hand narrows again to the finger tips (or a mitten's end), which must not count as the width
	// minimum. Proximal to the narrowest slice lies the forearm — with a flared cuff around it, wider than the
	// palm (a witch's sleeves: taken for the palm, they put the wrist 120 mm up the forearm).
	// The parameter of the width's minimum (sign +1) or maximum (sign -1) over [u0, u1], sampled every 0.05.
	auto width_extremum = [&](double u0, double u1, double sign, double fallback) {
		double best_u = fallback, best_w = DBL_MAX;
		for (double u = u0; u <= u1; u += 0.05) {
			double w = sign * limb.measures.evaluate(u).y;
			if (w < best_w) {
				best_w = w;
				best_u = u;
			}
		}
		return best_u;
	};
	double ua = u_elbow + 0.2 * (last - u_elbow);
	double u_narrow = width_extremum(ua, last, 1, ua);
	double ub = width_extremum(std::max(u_narrow, u_elbow + 0.5 * (last - u_elbow)), last, -1, last);
	if (ub - ua < 1) return false;
	double u_width = width_extremum(ua, ub, 1, ua);
	// Thickness sampled along the window; a local minimum counts only with a prominence of at least 5% of its
	// value on both sides (~2 mm at a wrist). The spline through sparse slices wiggles by a fraction of a
	// millimetre on a flat run, and such a wiggle must not win by lying nearer the width minimum: on synthetic
	// arms it moved the wrist by two slices (45 mm) between near-identical meshes; corpus wrists 4.4 -> 3.9 mm.
	const double du = 0.05;
	const int kMax = 2048;
	ArenaBox<double> box(arena, kMax);
	if (!box.ok) return false;
	double* tk = box.get();
	int nt = 0;
	for (double u = ua; u <= ub && nt < kMax; u += du) tk[nt++] = limb.measures.evaluate(u).z;
	double best_u = -1, best_d = DBL_MAX;
	for (int i = 1; i + 1 < nt; ++i) {
		if (!(tk[i] <= tk[i - 1] && tk[i] < tk[i + 1])) continue;
		double lmax = tk[i], rmax = tk[i];
		for (int j = i - 1; j >= 0 && tk[j] >= tk[i]; --j) lmax = std::max(lmax, tk[j]);
		for (int j = i + 1; j < nt && tk[j] >= tk[i]; ++j) rmax = std::max(rmax, tk[j]);
		double prom = std::min(lmax, rmax) - tk[i];
		double u = ua + i * du;
		{
			// ... and on the slices themselves: next to a sharp drop (the hand splitting into fingers) the spline
			// rings and dips between slices of equal thickness (a heavy body whose palm is as thick as its wrist:
			// a dip 1.8 slices into the hand, the wrist 27 mm off). A minimum counts only where the slices around
			// it rise by the same 5%.
			int k0 = int(ceil(ua)), k1 = int(floor(ub)), kl = int(floor(u)), kr = kl + 1;
			kl = std::max(kl, k0), kr = std::min(kr, k1);
			double v = std::min(limb.s[kl].diameter[1], limb.s[kr].diameter[1]), lm = v, rm = v;
			for (int k = kl; k >= k0 && limb.s[k].diameter[1] >= v; --k) lm = std::max(lm, limb.s[k].diameter[1]);
			for (int k = kr; k <= k1 && limb.s[k].diameter[1] >= v; ++k) rm = std::max(rm, limb.s[k].diameter[1]);
			prom = std::min(prom, std::min(lm, rm) - v);
		}
		if (prom >= 0.05 * tk[i] && fabs(u - u_width) < best_d) {
			best_d = fabs(u - u_width);
			best_u = u;
		}
	}
	if (best_u < 0) best_u = u_width;
	wrist = limb.centroid.evaluate(best_u);
	return true;
}

// Ankle. The paper: the point of maximal curvature in the lower part of the leg's centroid curve. On real
// meshes that point is where the curve bends into the foot, ~40 mm below and ~50 mm in front of the
// talocrural joint (PAPER-NOTES; the skin shows no malleoli to measure instead). Departure: the centroid curve's
// point at the talocrural joint's anthropometric height above the sole (Winter: 0.039 H), which the standing
// pose makes independent of the leg's spread.
static bool fit_ankle(const Limb& limb, const Frame& f, Vec3& ankle) {
	const double H = f.height;
	double h_target = f.h_min + kAnkleHeight * H;
	double u_best = -1, bd = DBL_MAX;
	int n = limb.count;
	for (double u = 0.5 * (n - 1); u <= n - 1; u += 0.05) {
		double d = fabs(dot(limb.centroid.evaluate(u), f.up) - h_target);
		// the sample of the lower half of the curve nearest to that height
		if (d < bd) {
			bd = d;
			u_best = u;
		}
	}
	if (u_best < 0 || bd > 0.02 * H) return false;
	ankle = limb.centroid.evaluate(u_best);
	return true;
}

// Highest point of a sagittal section's closed curves (heights above the sole) within the band [h_lo, h_hi]: the
// top of the frontal outline over that section's lateral position. An open curve has lost part of itself to a
// hole, perhaps the top (a hole over the shoulder put the joint 57 mm low): it does not count.
static bool outline_top(const Section& s, const Frame& f, double h_lo, double h_hi, double& top) {
	bool found = false;
	for (size_t li = 0; li < s.loops.size(); ++li) {
		const Loop& l = s.loops[li];
		if (!l.closed) continue;
		for (uint32_t i = l.first; i < l.first + l.count; ++i) {
			double h = dot(s.points[i], f.up) - f.h_min;
			if (h >= h_lo && h <= h_hi && (!found || h > top)) {
				top = h;
				found = true;
			}
		}
	}
	return found;
}

// The upper arm's axis: a line fitted to the middle of the upper arm (35..90% of the way from the shoulder seed to
// the elbow seed, weighted by girth), where the slices are clean tubes (nearer the armpit they take in skin folds of
// the axilla and tilt it), pointing towards the elbow; and the arm's half-width (20..50%).
static bool upper_arm_line(Arena& arena, const Limb& limb, Vec3 seed, Vec3 elbow, Line3& line, double& half_width) {
	Buf<Vec3> pts(arena);
	Buf<double> wts(arena);
	double L = distance(seed, elbow), n_width = 0;
	half_width = 0;
	if (L <= 0) return false;
	Vec3 axis = (elbow - seed) * (1 / L);
	for (int i = 0; i < limb.count; ++i) {
		double t = dot(limb.s[i].centroid - seed, axis);
		if (t > 0.35 * L && t < 0.9 * L) {
			pts.push_back(limb.s[i].centroid);
			wts.push_back(limb.s[i].perimeter);
		}
		if (t > 0.2 * L && t < 0.5 * L) {
			half_width += 0.5 * limb.s[i].diameter[0];
			n_width += 1;
		}
	}
	// A coarse mesh's slices lie 3..4 cm apart, and the window may fall between two of them (a 6k decimation
	// tilted by 0.4 degrees moved its one slice from 0.201 to 0.200 of the way: no shoulder, 18 mm off): then
	// the slice nearest to the window's middle, if within 0.15..0.6 of the way (nearer the armpit the slices take
	// in its skin folds, and a wider half-width puts the shoulder lower).
	if (n_width == 0) {
		double bd = DBL_MAX;
		for (int i = 0; i < limb.count; ++i) {
			double t = dot(limb.s[i].centroid - seed, axis), d = fabs(t - 0.35 * L);
			if (t >= 0.15 * L && t <= 0.6 * L && d < bd) {
				bd = d;
				half_width = 0.5 * limb.s[i].diameter[0];
				n_width = 1;
			}
		}
	}
	if (arena.failed || pts.size() < 2 || n_width == 0) return false;
	half_width /= n_width;
	line = fit_line(pts.data, wts.data, pts.size());
	if (dot(line.direction, axis) < 0) line.direction = -line.direction;
	return true;
}

// Where no armpit is found (an arm lying against the torso up to the shoulder, or a hole there), the pre-alignment's
// seed is where the arm's trace left the torso, which for an arm hanging close to the body is far below the
// joint (synthetic bodies with the arms at 10..29 degrees: shoulders 115..191 mm off, all of them narrow-
// shouldered). The glenohumeral centre lies at 0.80 H (MakeHuman corpus 0.797 +- 0.010 H; the generator's
// 0.812 H; Winter's acromion 0.818 H, the joint centre 3..4 cm below it): the point of the upper arm's axis at
// that height. False where the axis is too flat to cross it near the seed.
static bool shoulder_at_stature(Arena& arena, const Limb& limb, const Frame& f, Vec3 seed, Vec3 elbow, Vec3& shoulder) {
	Line3 line;
	double half_width;
	if (!upper_arm_line(arena, limb, seed, elbow, line, half_width)) return false;
	double rise = dot(line.direction, f.up);
	if (fabs(rise) < 0.5) return false; // an arm raised past 60 degrees has its armpit in the open
	double t = (f.h_min + 0.80 * f.height - dot(line.point, f.up)) / rise;
	shoulder = line.point + line.direction * t;
	return distance(shoulder, seed) < 0.12 * f.height;
}

// Shoulder (§3.3). The paper: the armpit on the frontal outline; the upper-arm direction from a line fitted to the
// arm's centroid curve; a sagittal plane through the armpit, turned "half-way" into the arm's direction, cuts that
// line at the joint. Measured departures:
// - Any plane through the armpit moves the joint along the arm by the armpit's lateral offset from the joint
//   divided by sin(abduction), and that offset itself changes with the pose (MakeHuman: +4 mm at 42 degrees,
//   -19 mm in the T-pose): the turned plane gave 32 mm mean error on the corpus, the unturned one 20 mm, and
//   the upper-arm length changed by 24 mm between the rest and T-pose of one body.
// - The armpit's height changes with the abduction too (the arm's underside meets the chest wall lower the more
//   the arm hangs), so "armpit + one arm radius up" (22 mm mean) let the upper arm of one synthetic body vary by
//   30..43 mm over arms at 30..90 degrees.
// What stays put on the torso is the top of the shoulder: the skin over the humeral head. Its height above the
// glenohumeral centre measured 1.1..1.27 x the upper arm's half-width on the MakeHuman corpus in rest, 65-degree
// and T-pose alike (the deltoid cap is a little thicker than the arm below it). So the shoulder is the point of
// the upper-arm line nearest to (lateral: the armpit's, height: the outline's top there - 1.2 x the half-width).
static bool fit_shoulder(Arena& arena, const Mesh& m, const Limb& limb, const Frame& f, Vec3 armpit, Vec3 seed,
                         Vec3 elbow, Vec3& shoulder, Vec3& on_line) {
	const double H = f.height;
	Line3 line;
	double half_width;
	if (!upper_arm_line(arena, limb, seed, elbow, line, half_width)) return false;
	Vec3 a = line.direction;
	double lat = dot(armpit, f.left), h_armpit = dot(armpit, f.up) - f.h_min, top = 0;
	// One sagittal section at the armpit's lateral position serves the shoulder's top and its depth.
	Section sag(arena);
	if (!section_mesh(arena, m, nullptr, 0, PlaneCut{f.left, lat}, sag)) return false;
	if (!outline_top(sag, f, h_armpit, h_armpit + 0.25 * H, top)) return false;
	Vec3 target = f.left * lat + f.front * dot(armpit, f.front) + f.up * (f.h_min + top - 1.2 * half_width);
	shoulder = line.point + a * dot(target - line.point, a);
	on_line = shoulder; // the upper arm's axis ends here: the elbow's angle is measured from it
	// Front to back, the line extrapolated from the arm's middle misses the joint wherever the arm hangs a little
	// forwards or back (corpus: 10..32 mm behind it). The glenohumeral centre lies in the middle of the shoulder's
	// depth: the midpoint of the body's front-back extent in the sagittal section at the armpit's lateral
	// position, within 1% of H of the joint's height (corpus shoulders 16.8 -> 12.9 mm mean, 34.8 -> 24.3 max).
	{
		double hs = dot(shoulder, f.up), lo = DBL_MAX, hi = -DBL_MAX;
		for (size_t i = 0; i < sag.points.size(); ++i)
			if (fabs(dot(sag.points[i], f.up) - hs) < 0.01 * H) {
				lo = std::min(lo, dot(sag.points[i], f.front));
				hi = std::max(hi, dot(sag.points[i], f.front));
			}
		// A depth under the arm's own width is a section that missed the shoulder (a coarse mesh's few points in
		// the band): the line's depth stays.
		if (hi - lo > 1.5 * half_width) shoulder = reject(shoulder, f.front) + f.front * (0.5 * (lo + hi));
	}
	return true;
}

} // namespace skelfit

// [SECTION] report
namespace skelfit {

static void store(float* out, Vec3 v) {
	out[0] = float(v.x);
	out[1] = float(v.y);
	out[2] = float(v.z);
}

static void report_frame(const Frame& f, skelfit_frame& out) {
	store(out.origin, f.up * f.h_min);
	store(out.up, f.up);
	store(out.front, f.front);
	store(out.left, f.left);
	out.height = float(f.height);
	out.up_cue = f.up_cue;
	out.front_cue = f.front_cue;
}

} // namespace skelfit

// [SECTION] public C API
namespace skelfit {

struct JointInfo {
	const char* name;
	int32_t parent;
};

static const JointInfo kJoints[SKELFIT_JOINT_COUNT] = {
    {"humanoid_root", SKELFIT_JOINT_UNKNOWN},
    {"sacroiliac", SKELFIT_JOINT_HUMANOID_ROOT},
    {"vl5", SKELFIT_JOINT_HUMANOID_ROOT},
    {"vl4", SKELFIT_JOINT_VL5},
    {"vl3", SKELFIT_JOINT_VL4},
    {"vl2", SKELFIT_JOINT_VL3},
    {"vl1", SKELFIT_JOINT_VL2},
    {"vt12", SKELFIT_JOINT_VL1},
    {"vt11", SKELFIT_JOINT_VT12},
    {"vt10", SKELFIT_JOINT_VT11},
    {"vt9", SKELFIT_JOINT_VT10},
    {"vt8", SKELFIT_JOINT_VT9},
    {"vt7", SKELFIT_JOINT_VT8},
    {"vt6", SKELFIT_JOINT_VT7},
    {"vt5", SKELFIT_JOINT_VT6},
    {"vt4", SKELFIT_JOINT_VT5},
    {"vt3", SKELFIT_JOINT_VT4},
    {"vt2", SKELFIT_JOINT_VT3},
    {"vt1", SKELFIT_JOINT_VT2},
    {"vc7", SKELFIT_JOINT_VT1},
    {"vc6", SKELFIT_JOINT_VC7},
    {"vc5", SKELFIT_JOINT_VC6},
    {"vc4", SKELFIT_JOINT_VC5},
    {"vc3", SKELFIT_JOINT_VC4},
    {"vc2", SKELFIT_JOINT_VC3},
    {"vc1", SKELFIT_JOINT_VC2},
    {"skullbase", SKELFIT_JOINT_VC1},
    {"skull_tip", SKELFIT_JOINT_SKULLBASE},
    {"l_hip", SKELFIT_JOINT_SACROILIAC},
    {"l_knee", SKELFIT_JOINT_L_HIP},
    {"l_talocrural", SKELFIT_JOINT_L_KNEE},
    {"l_metatarsophalangeal", SKELFIT_JOINT_L_TALOCRURAL},
    {"r_hip", SKELFIT_JOINT_SACROILIAC},
    {"r_knee", SKELFIT_JOINT_R_HIP},
    {"r_talocrural", SKELFIT_JOINT_R_KNEE},
    {"r_metatarsophalangeal", SKELFIT_JOINT_R_TALOCRURAL},
    {"l_sternoclavicular", SKELFIT_JOINT_VT1},
    {"l_acromioclavicular", SKELFIT_JOINT_L_STERNOCLAVICULAR},
    {"l_shoulder", SKELFIT_JOINT_L_ACROMIOCLAVICULAR},
    {"l_elbow", SKELFIT_JOINT_L_SHOULDER},
    {"l_radiocarpal", SKELFIT_JOINT_L_ELBOW},
    {"r_sternoclavicular", SKELFIT_JOINT_VT1},
    {"r_acromioclavicular", SKELFIT_JOINT_R_STERNOCLAVICULAR},
    {"r_shoulder", SKELFIT_JOINT_R_ACROMIOCLAVICULAR},
    {"r_elbow", SKELFIT_JOINT_R_SHOULDER},
    {"r_radiocarpal", SKELFIT_JOINT_R_ELBOW},
};

static bool finite3(const float* p) {
	return isfinite(p[0]) && isfinite(p[1]) && isfinite(p[2]);
}
static bool in_range3(const float* p) {
	return fabsf(p[0]) <= SKELFIT_MAX_COORDINATE && fabsf(p[1]) <= SKELFIT_MAX_COORDINATE &&
	       fabsf(p[2]) <= SKELFIT_MAX_COORDINATE;
}

// A hint vector: zero = absent; otherwise finite and of usable length.
static bool aligned(const void* p, size_t alignment) {
	return reinterpret_cast<uintptr_t>(p) % alignment == 0;
}

static int32_t read_hint(const float* h, Vec3& out, bool& present) {
	present = false;
	if (!finite3(h)) return SKELFIT_ERROR_NON_FINITE;
	Vec3 v(h[0], h[1], h[2]);
	if (v.x == 0 && v.y == 0 && v.z == 0) return SKELFIT_OK;
	if (!(length(v) > 1e-20)) return SKELFIT_ERROR_INVALID_OPTIONS;
	out = normalize(v);
	present = true;
	return SKELFIT_OK;
}

static int32_t validate_rough(const skelfit_input_joint* rough, size_t count) {
	if (count == 0) return SKELFIT_OK;
	if (!rough) return SKELFIT_ERROR_NULL_ARGUMENT;
	if (count > SKELFIT_MAX_ROUGH_JOINTS) return SKELFIT_ERROR_INVALID_SKELETON;
	bool seen[SKELFIT_JOINT_COUNT] = {};
	for (size_t i = 0; i < count; ++i) {
		const skelfit_input_joint& j = rough[i];
		if (j.id < SKELFIT_JOINT_UNKNOWN || j.id >= SKELFIT_JOINT_COUNT) return SKELFIT_ERROR_INVALID_SKELETON;
		// Parents come first: this also rules out cycles.
		if (j.parent < -1 || j.parent >= int64_t(i)) return SKELFIT_ERROR_INVALID_SKELETON;
		if (j.id >= 0) {
			if (seen[j.id]) return SKELFIT_ERROR_INVALID_SKELETON;
			seen[j.id] = true;
		}
		if (!finite3(j.position)) return SKELFIT_ERROR_NON_FINITE;
		if (!in_range3(j.position)) return SKELFIT_ERROR_COORDINATE_RANGE;
	}
	return SKELFIT_OK;
}

static int32_t fail(int32_t status, int32_t stage, skelfit_report* report, const char* message) {
	if (report) {
		report->status = status;
		report->failed_stage = stage;
		const char* m = message && *message ? message : skelfit_status_string(status);
		snprintf(report->message, sizeof(report->message), "%s", m);
	}
	return status;
}

// Up from a rough skeleton (§3.1): the mean of the ankle -> hip vectors of both legs.
static bool up_from_rough(const skelfit_input_joint* rough, size_t count, Vec3& up) {
	const float* p[4] = {nullptr, nullptr, nullptr, nullptr};
	for (size_t i = 0; i < count; ++i) {
		int id = rough[i].id;
		if (id == SKELFIT_JOINT_L_HIP) p[0] = rough[i].position;
		if (id == SKELFIT_JOINT_L_TALOCRURAL) p[1] = rough[i].position;
		if (id == SKELFIT_JOINT_R_HIP) p[2] = rough[i].position;
		if (id == SKELFIT_JOINT_R_TALOCRURAL) p[3] = rough[i].position;
	}
	if (!p[0] || !p[1] || !p[2] || !p[3]) return false;
	Vec3 v = (Vec3(p[0][0], p[0][1], p[0][2]) - Vec3(p[1][0], p[1][1], p[1][2])) +
	         (Vec3(p[2][0], p[2][1], p[2][2]) - Vec3(p[3][0], p[3][1], p[3][2]));
	if (!(length(v) > 0)) return false;
	up = normalize(v);
	return true;
}

// The rough skeleton's left: from its right hip to its left hip, else between its shoulders.
static bool left_from_rough(const skelfit_input_joint* rough, size_t count, Vec3& left) {
	const float* p[4] = {nullptr, nullptr, nullptr, nullptr};
	for (size_t i = 0; i < count; ++i) {
		int id = rough[i].id;
		if (id == SKELFIT_JOINT_L_HIP) p[0] = rough[i].position;
		if (id == SKELFIT_JOINT_R_HIP) p[1] = rough[i].position;
		if (id == SKELFIT_JOINT_L_SHOULDER) p[2] = rough[i].position;
		if (id == SKELFIT_JOINT_R_SHOULDER) p[3] = rough[i].position;
	}
	for (int k = 0; k < 4; k += 2) {
		if (!p[k] || !p[k + 1]) continue;
		Vec3 v = Vec3(p[k][0], p[k][1], p[k][2]) - Vec3(p[k + 1][0], p[k + 1][1], p[k + 1][2]);
		if (!(length(v) > 0)) continue;
		left = normalize(v);
		return true;
	}
	return false;
}

// The §3.3 stage: hips from the torso's characteristic points, then per limb the Plumber slices from the seeds
// and the joints on them. Each joint keeps its seed (flag FALLBACK) where its feature is not found.
static void fit_limbs(Arena& arena, const Mesh& mesh, const AxisIndex& index, GridIndex& grid, const Frame& frame,
                      double lateral, const SpineResult& spine, double legs_join, Skeleton& sk, skelfit_report* report,
                      uint32_t& warnings, const char*& refusal) {
	const uint32_t feat = SKELFIT_JOINT_FLAG_FEATURE, fb = SKELFIT_JOINT_FLAG_FALLBACK;
	auto fallback = [&](int id) {
		sk.flags[id] |= fb;
		sk.confidence[id] = std::min(sk.confidence[id], 0.3f);
		warnings |= SKELFIT_WARNING_FALLBACK_USED;
	};
	// Hips.
	if (spine.control_count > 0) {
		Vec3 lh, rh;
		double h_used;
		// Thighs that touch (heavy bodies, legs together) hide the crotch: the median section then runs down
		// between them and its lowest point lands near the knees. A crotch under 0.40 H is not one (ANSUR II:
		// crotch height 0.47 H, sd ~0.015 H): the top of the thighs' contact strip is (hidden_crotch); failing
		// that, the anthropometric height stands in, flagged as a fallback. A contact strip only a few
		// centimetres long leaves the lowest point just under 0.45 H: where the top of a strip (or of the narrow
		// perineal arch above a crotch with the legs apart, 0.005..0.012 H higher) lies above it, up to 0.50 H
		// (0.47 H + 2 sd), that is the crotch (synthetic girth 1.45: 85 mm low, the hips 128 mm off; MakeHuman's
		// crotches lie at 0.428..0.47 H, a short body's legs spread in the T-pose lower still, so no tighter
		// bound serves). Long legs put the crotch higher and the contact's lower end above 0.45 H (synthetic
		// girth 1.3..1.45, legs 5..10% longer: crotch at 0.49..0.52 H, the lowest point at 0.42..0.45 H, the
		// hips 117..181 mm off): a strip longer than 2% of H, more than any perineal arch, gives its top up to
		// 0.53 H (3.5 sd) whatever the lowest point's height.
		double h_crotch = spine.points.h[TorsoPoints::CROTCH];
		bool crotch_ok = h_crotch > 0.40 * frame.height && spine.points.found[TorsoPoints::CROTCH];
		// The silhouette's lowest point above the sweep's level where the two legs join (by more than the sweep's
		// two levels of spacing: MakeHuman's lie 0.1..0.7% of H below it) is not the crotch: the median plane's
		// outline is that of a part that ends there (a suit's torso over its legs, 0.07 H above them). The legs'
		// join is then the crotch.
		const double join = legs_join - frame.h_min, levels2 = 2.0 * frame.height / kSweepLevels;
		if (crotch_ok && h_crotch > join + levels2 && join > 0.40 * frame.height) h_crotch = join;
		// The report shows the crotch the hips were built on, or none.
		auto report_crotch = [&](bool valid) {
			if (!report) return;
			skelfit_point& cp = report->points[SKELFIT_POINT_CROTCH];
			store(cp.position,
			      reject(spine.point3[TorsoPoints::CROTCH], frame.up) + frame.up * (frame.h_min + h_crotch));
			cp.valid = valid ? 1 : 0;
		};
		if (crotch_ok && h_crotch < 0.53 * frame.height) {
			double h_strip = 0, strip = 0;
			// Under 0.45 H from 0.36 H up, as the strip may lie below a gap; above, only the strip of long legs.
			double from = h_crotch < 0.45 * frame.height ? 0.36 * frame.height : h_crotch - 0.01 * frame.height;
			if (hidden_crotch(arena, mesh, index, frame, lateral, from, h_strip, strip) && h_strip > h_crotch &&
			    ((h_crotch < 0.45 * frame.height && h_strip <= 0.50 * frame.height) ||
			     (strip > 0.02 * frame.height && h_strip <= 0.53 * frame.height))) {
				h_crotch = h_strip;
				report_crotch(true);
			}
		}
		// A crotch inside a hole (the median section open there): the hole's lower rim bounds it from above;
		// a bound above the anthropometric range (ANSUR II 0.47 H + 1 sd) gives way to that range's top (a
		// hole of 3% of the triangles over the crotch: the rim 105 mm above it).
		bool in_hole = !spine.points.found[TorsoPoints::CROTCH] && h_crotch > 0.40 * frame.height;
		if (in_hole) h_crotch = std::min(h_crotch, 0.485 * frame.height);
		if (!crotch_ok && !in_hole) {
			double strip = 0;
			crotch_ok = hidden_crotch(arena, mesh, index, frame, lateral, 0.30 * frame.height, h_crotch, strip);
			report_crotch(crotch_ok);
		}
		if (!crotch_ok && !in_hole) h_crotch = 0.47 * frame.height;
		double gap = 0;
		bool hips_ok = fit_hips(arena, mesh, index, frame, lateral, h_crotch, lh, rh, h_used, gap);
		if (hips_ok) {
			sk.set(SKELFIT_JOINT_L_HIP, lh, crotch_ok ? feat : fb, crotch_ok ? 0.8f : 0.4f);
			sk.set(SKELFIT_JOINT_R_HIP, rh, crotch_ok ? feat : fb, crotch_ok ? 0.8f : 0.4f);
			if (!crotch_ok) warnings |= SKELFIT_WARNING_FALLBACK_USED;
			// The section's halves lost a wide piece of their outline to a hole: their centroids are not the
			// hips' (3% of the triangles over the crotch: 88 mm off), nor is any seed near them.
			if (gap > 0.04 * frame.height) refusal = "a hole across the hips (their section is open)";
		} else {
			// No pelvis at the hips' height on one side or both (a hole there: the pre-alignment's seeds, the
			// only other estimate, were 130 mm off when 2% of the triangles over the crotch were missing).
			refusal = gap > 0.04 * frame.height ? "a hole across the hips (their section is open)"
			                                    : "no pelvis section at the hips' height (a hole there?)";
		}
	} else {
		fallback(SKELFIT_JOINT_L_HIP);
		fallback(SKELFIT_JOINT_R_HIP);
	}
	// The pre-alignment follows each leg's blob from level to level; through a large hole at the crotch the two
	// tracks can cross, and then both knee and ankle seeds sit on the other leg's side. The hips (split by the
	// median plane) have their sides; the lower seeds follow them.
	{
		auto lat = [&](int j) { return dot(sk.p[j], frame.left) - lateral; };
		const double tol = 0.02 * frame.height;
		if (lat(SKELFIT_JOINT_L_KNEE) < -tol && lat(SKELFIT_JOINT_R_KNEE) > tol)
			for (int d = 1; d <= 3; ++d) {
				int l = SKELFIT_JOINT_L_HIP + d, r = SKELFIT_JOINT_R_HIP + d;
				std::swap(sk.p[l], sk.p[r]);
				std::swap(sk.flags[l], sk.flags[r]);
				std::swap(sk.confidence[l], sk.confidence[r]);
			}
	}
	// Phase 1, every limb: its slices; the ankle on the legs, the shoulder on the arms.
	// The limbs are large (160 slices each): in the arena, not on the caller's stack.
	Limb* limbs = static_cast<Limb*>(arena.allocate(4 * sizeof(Limb)));
	if (!limbs) return; // the arena remembers the failure: the fit reports out of memory
	for (int li = 0; li < 4; ++li) new (&limbs[li]) Limb();
	bool have[4] = {false, false, false, false};
	Vec3 arm_root[4]; // per arm: the shoulder on the upper arm's axis, once fitted
	Vec3 seed_root[4], armpit_at[4];
	bool shoulder_feat[4] = {false, false, false, false};
	for (int li = 0; li < 4; ++li) {
		bool leg = li < 2;
		double side = (li % 2 == 0) ? 1.0 : -1.0;
		int root = leg ? (li == 0 ? SKELFIT_JOINT_L_HIP : SKELFIT_JOINT_R_HIP)
		               : (li == 2 ? SKELFIT_JOINT_L_SHOULDER : SKELFIT_JOINT_R_SHOULDER);
		int mid = root + 1, end = root + 2;
		Limb& limb = limbs[li];
		arm_root[li] = seed_root[li] = sk.p[root];
		if (!extract_limb(arena, mesh, grid, frame, sk.p[root], sk.p[mid], sk.p[end], limb)) {
			if (!leg) fallback(root);
			fallback(mid);
			fallback(end);
			continue;
		}
		have[li] = true;
		if (report) {
			report->limbs[li].slice_count = uint32_t(limb.count);
			double len = 0;
			for (int i = 1; i < limb.count; ++i) len += distance(limb.s[i].centroid, limb.s[i - 1].centroid);
			report->limbs[li].length = float(len);
			int stored = std::min(limb.count, SKELFIT_MAX_LIMB_SLICES);
			report->limb_slices_stored[li] = uint32_t(stored);
			for (int k = 0; k < stored; ++k) {
				int i = stored > 1 ? int(lround(double(k) * (limb.count - 1) / (stored - 1))) : 0;
				skelfit_slice& out = report->limb_slices[li][k];
				store(out.centroid, limb.s[i].centroid);
				out.perimeter = float(limb.s[i].perimeter);
				out.diameters[0] = float(limb.s[i].diameter[0]);
				out.diameters[1] = float(limb.s[i].diameter[1]);
			}
		}
		if (leg) {
			Vec3 ankle;
			if (fit_ankle(limb, frame, ankle) && distance(ankle, sk.p[end]) < 0.08 * frame.height)
				sk.set(end, ankle, feat, 0.7f);
			else fallback(end);
			Vec3 joint;
			bool by_angle;
			double angle = fit_middle_joint(limb, sk.p[root], sk.p[end], kThighRatio, joint, by_angle);
			sk.set(mid, joint, by_angle ? feat : fb, middle_joint_confidence(angle));
			if (report) report->limbs[li].knee_or_elbow_angle_degrees = float(angle);
		} else {
			Vec3 armpit, shoulder, on_line;
			bool armpit_found = find_armpit(arena, mesh, frame, lateral, sk.p[root], side, armpit);
			if (armpit_found) bound_armpit(arena, mesh, frame, lateral, side, sk.p[root], sk.p[mid], armpit);
			if (armpit_found &&
			    fit_shoulder(arena, mesh, limb, frame, armpit, sk.p[root], sk.p[mid], shoulder, on_line) &&
			    distance(shoulder, sk.p[root]) < 0.08 * frame.height) {
				sk.set(root, shoulder, feat, 0.8f);
				arm_root[li] = on_line;
				armpit_at[li] = armpit;
				shoulder_feat[li] = true;
				if (report) {
					int pid = li == 2 ? SKELFIT_POINT_L_ARMPIT : SKELFIT_POINT_R_ARMPIT;
					store(report->points[pid].position, armpit);
					report->points[pid].valid = 1;
				}
			} else {
				Vec3 at;
				if (shoulder_at_stature(arena, limb, frame, sk.p[root], sk.p[mid], at))
					arm_root[li] = seed_root[li] = sk.p[root] = at;
				fallback(root);
			}
		}
	}
	// Phase 2, the arms: elbow between the final shoulder and the wrist seed, the wrist beyond it, the elbow
	// again between the final shoulder and wrist. The arms whose shoulder was found go first (their shoulder
	// may still be refitted), then a shoulder not found is mirrored from the other one, then its arm.
	auto mirror_shoulders = [&]() {
		// A shoulder not found on its arm (a hole over the upper arm: no armpit, no clean slices for the arm's line)
		// while the other one was: the shoulder joints are mirror images about the median plane (one shoulder
		// girdle on a symmetric torso), so the fitted one mirrored stands in, a better fallback than the seed (a
		// synthetic upper arm with a 2% hole: the seed 60 mm off).
		for (int k = 0; k < 2; ++k) {
			int j = k == 0 ? SKELFIT_JOINT_L_SHOULDER : SKELFIT_JOINT_R_SHOULDER;
			int o = k == 0 ? SKELFIT_JOINT_R_SHOULDER : SKELFIT_JOINT_L_SHOULDER;
			if (!(sk.flags[j] & fb) || !(sk.flags[o] & feat)) continue;
			auto mirror = [&](Vec3 q) { return q - frame.left * (2 * (dot(q, frame.left) - lateral)); };
			sk.set(j, mirror(sk.p[o]), fb, 0.4f);
			arm_root[2 + k] = mirror(arm_root[3 - k]);
		}
	};
	for (int pass = 0; pass < 2; ++pass)
		for (int li = 2; li < 4; ++li) {
			if (pass == 1 && li == 2) mirror_shoulders();
			if (!have[li] || shoulder_feat[li] != (pass == 0)) continue;
			const Limb& limb = limbs[li];
			int root = li == 2 ? SKELFIT_JOINT_L_SHOULDER : SKELFIT_JOINT_R_SHOULDER;
			int mid = root + 1, end = root + 2;
			const Vec3 elbow_seed = sk.p[mid];
			Vec3 joint;
			bool by_angle;
			const double ratio = kUpperArmRatio;
			double angle = fit_middle_joint(limb, arm_root[li], sk.p[end], ratio, joint, by_angle);
			sk.set(mid, joint, by_angle ? feat : fb, middle_joint_confidence(angle));
			if (report) report->limbs[li].knee_or_elbow_angle_degrees = float(angle);
			Vec3 wrist;
			// The march must have reached the hand; a wrist far from its seed is a failed search, not a feature.
			double reach_end = DBL_MAX;
			for (int i = 0; i < limb.count; ++i)
				reach_end = std::min(reach_end, distance(limb.s[i].centroid, sk.p[end]));
			// ... and gone on into the hand: its last slice lies beyond the wrist seed.
			Vec3 arm_dir = normalize(sk.p[end] - sk.p[root]);
			double beyond = dot(limb.s[limb.count - 1].centroid - sk.p[end], arm_dir);
			// ... and resolved the hand with its spheres: where a coarse forearm or hand needed the march's plane
			// fallback, the slices there are too sparse for the wrist's thickness minimum (3k corpus proxies:
			// 14..27 mm off, against 5..9 mm for the pre-alignment's narrowest plane section, which then stays).
			// A wrist far from its seed is still taken where the seed cannot be a wrist: more than a hand and a
			// half of arm beyond it (de Leva: hand 0.108 H), while beyond the feature lies a hand's length. With
			// the hands against the thighs the pre-alignment's trace ends where they meet, mid-forearm (arms at 8
			// degrees: 0.17 H of arm beyond the seed; the feature 10 mm from the true wrist).
			auto seed_or_hand = [&](Vec3 w) {
				if (distance(w, sk.p[end]) < 0.08 * frame.height) return true;
				double hand = dot(limb.s[limb.count - 1].centroid - w, arm_dir);
				return beyond > 0.15 * frame.height && hand > 0.03 * frame.height && hand < 0.15 * frame.height;
			};
			// A hand lost in a hole (the march ended at its rim, the seed not a hand's length beyond it): the rim's
			// centre, at the forearm's end, is the wrist's best estimate (a synthetic hand removed from 2 cm past
			// the wrist on: 165..175 mm off by the thickness minima of the forearm alone). Unless the palm is
			// still there (only the fingers lost: the rim 77 mm past the wrist): slices within 4% of H before the
			// rim 1.3 x wider than the forearm's narrowest (palm ~85 mm, wrist ~55 mm across); then the wrist
			// is found as on an intact arm.
			bool palm_left = false;
			if (limb.end_open) {
				double w_end = 0, w_min = DBL_MAX;
				int i_elbow = int(lround(nearest_u(limb, joint)));
				for (int i = std::max(i_elbow, 0); i < limb.count; ++i) {
					double w = limb.s[i].diameter[0];
					if (distance(limb.s[i].centroid, limb.rim) < 0.04 * frame.height) w_end = std::max(w_end, w);
					else w_min = std::min(w_min, w);
				}
				palm_left = w_min < DBL_MAX && w_end > 1.3 * w_min;
			}
			// (The pre-alignment puts its wrist seed a hand's length short of the arm's end: a rim at the wrist
			// lies 0.05..0.07 H beyond the seed; one more than a hand beyond it is no wrist.)
			double rim_past_seed = dot(limb.rim - sk.p[end], arm_dir);
			if (limb.end_open && !palm_left && rim_past_seed > -0.05 * frame.height &&
			    rim_past_seed < 0.10 * frame.height) {
				sk.set(end, limb.rim, fb, 0.3f);
				sk.wrist_at_rim[li - 2] = true;
			} else if (reach_end < 0.03 * frame.height && beyond > 0.02 * frame.height &&
			           limb.distal_plane_slices == 0 && fit_wrist(arena, limb, nearest_u(limb, joint), wrist) &&
			           seed_or_hand(wrist))
				sk.set(end, wrist, feat, 0.8f);
			else fallback(end);
			// The elbow again, now between the final shoulder and wrist.
			angle = fit_middle_joint(limb, arm_root[li], sk.p[end], ratio, joint, by_angle);
			sk.set(mid, joint, by_angle ? feat : fb, middle_joint_confidence(angle));
			// The shoulder took its upper arm's slices up to the elbow seed. Where the arm ends in a hole, a seed
			// far from the fitted elbow (a hand lost in a hole moved the pre-alignment's elbow down to the wrist:
			// the "upper arm" line ran along the forearm, the shoulder 75 mm off) is replaced by the fitted elbow,
			// once, and the elbow fitted again from the new shoulder. (On intact arms the seed stays: on a
			// stylised mannequin the refit pulled both shoulders inside the armpits.)
			Vec3 shoulder, on_line;
			if (shoulder_feat[li] && limb.end_open && distance(joint, elbow_seed) > 0.05 * frame.height &&
			    fit_shoulder(arena, mesh, limb, frame, armpit_at[li], seed_root[li], joint, shoulder, on_line) &&
			    distance(shoulder, seed_root[li]) < 0.08 * frame.height) {
				sk.set(root, shoulder, feat, 0.8f);
				arm_root[li] = on_line;
				angle = fit_middle_joint(limb, arm_root[li], sk.p[end], ratio, joint, by_angle);
				sk.set(mid, joint, by_angle ? feat : fb, middle_joint_confidence(angle));
			}
			if (report) report->limbs[li].knee_or_elbow_angle_degrees = float(angle);
		}
	for (int li = 0; li < 4; ++li) limbs[li].~Limb();
	arena.release(limbs);
	// The joints derived from the fitted ones: humanoid_root at the pelvis centre between the hips (where
	// MakeHuman and most game rigs put it), and the acromioclavicular joints above and medial of the final
	// shoulders (same rule as the pre-alignment's, now from the fitted shoulder).
	Vec3 root = (sk.p[SKELFIT_JOINT_L_HIP] + sk.p[SKELFIT_JOINT_R_HIP]) * 0.5;
	sk.set(SKELFIT_JOINT_HUMANOID_ROOT, root, SKELFIT_JOINT_FLAG_DERIVED, 0.6f);
	// Sternoclavicular joints: at the top of the sternum, 1.7% of H above the shoulders, 1.3% of H either side of
	// the median plane, just in front of C7/T1 — from the fitted spine rather than a torso section. MakeHuman's
	// joints lie 0.0094 +- 0.003 H in front of its C7/T1 (26 bodies; the raw base mesh, another rig, 0.038 H); with
	// 0.6% of H before, the corpus's were 13.4 mm off on average, 16 other MakeHuman bodies' 16.7 mm.
	double h_sh = 0.5 * (dot(sk.p[SKELFIT_JOINT_L_SHOULDER], frame.up) + dot(sk.p[SKELFIT_JOINT_R_SHOULDER], frame.up));
	for (int k = 0; k < 2; ++k) {
		int base = k == 0 ? SKELFIT_JOINT_L_STERNOCLAVICULAR : SKELFIT_JOINT_R_STERNOCLAVICULAR;
		Vec3 c7 = sk.p[SKELFIT_JOINT_VC7];
		Vec3 sc = frame.left * (lateral + (k == 0 ? 1 : -1) * 0.013 * frame.height) +
		          frame.front * (dot(c7, frame.front) + 0.0094 * frame.height) +
		          frame.up * (h_sh + 0.017 * frame.height);
		sk.set(base, sc, SKELFIT_JOINT_FLAG_DERIVED, 0.3f);
	}
	for (int base : {SKELFIT_JOINT_L_STERNOCLAVICULAR, SKELFIT_JOINT_R_STERNOCLAVICULAR}) {
		Vec3 sh = sk.p[base + 2], sc = sk.p[base];
		Vec3 ac =
		    lerp(sh, reject(sc, frame.up) + frame.up * dot(sh, frame.up), 0.45) + frame.up * (0.025 * frame.height);
		sk.set(base + 1, ac, SKELFIT_JOINT_FLAG_DERIVED, 0.3f);
	}
	if (report) report->stages_done |= (1u << SKELFIT_STAGE_HIPS) | (1u << SKELFIT_STAGE_LIMBS);
}

// Swaps every l_ joint with its r_ counterpart.
static void mirror_sides(Skeleton& sk) {
	static const int pairs[][2] = {{SKELFIT_JOINT_L_HIP, SKELFIT_JOINT_R_HIP},
	                               {SKELFIT_JOINT_L_STERNOCLAVICULAR, SKELFIT_JOINT_R_STERNOCLAVICULAR}};
	for (const auto& p : pairs)
		for (int k = 0; k < (p[0] == SKELFIT_JOINT_L_HIP ? 4 : 5); ++k) {
			std::swap(sk.p[p[0] + k], sk.p[p[1] + k]);
			std::swap(sk.flags[p[0] + k], sk.flags[p[1] + k]);
			std::swap(sk.confidence[p[0] + k], sk.confidence[p[1] + k]);
		}
}

// Does the skeleton explain the mesh? Each surface sample goes to its nearest bone (segment between a joint and
// its parent).
// - The body's own connected part (the one with the most triangles): a sample whose nearest bone is a limb's
//   (upper arm, forearm, thigh, shank, foot) but lies more than 0.15 H from it is not covered by that limb: a hand
//   is at most ~0.11 H beyond the wrist (de Leva: 0.108 H), a limb's surface within ~0.05 H of its axis. Where the
//   arm trace took a forearm folded forward past 90 degrees for part of the upper arm, the real forearm and hand
//   (2..3% of the surface) are left 0.2..0.3 H from every bone. Returns true when over 1% of the part is left so.
// - A separate part (under 10% of the body's area) mostly nearest to a forearm at or beyond its wrist is held in
//   the hand: a box at the fingertips, which the arm trace takes for the hand. Its triangles are flagged in
//   `held` (one flag per triangle), counted in `held_count`. (A hand modelled as a separate part is flagged too;
//   the fit without it still finds the wrist at the forearm's end.)
// The body's part is sampled at most ~8k triangles (a fixed stride), the other parts in full.
static bool limbs_leave_mesh_unexplained(Arena& arena, const Mesh& m, const Skeleton& sk, double H, Buf<uint8_t>& held,
                                         size_t& held_count) {
	held_count = 0;
	struct Bone {
		Vec3 a, ab;
		double len2;
		bool limb, forearm;
	};
	ArenaBox<Bone> bone_box(arena, SKELFIT_JOINT_COUNT);
	if (!bone_box.ok) return false;
	Bone* bones = bone_box.get();
	int nb = 0;
	for (int j = 0; j < SKELFIT_JOINT_COUNT; ++j) {
		int p = kJoints[j].parent;
		if (p < 0) continue;
		Bone& b = bones[nb++];
		b.a = sk.p[p];
		b.ab = sk.p[j] - sk.p[p];
		b.len2 = dot(b.ab, b.ab);
		b.limb = b.forearm = false;
		for (int side = 0; side < 2; ++side) {
			int hip = side ? SKELFIT_JOINT_R_HIP : SKELFIT_JOINT_L_HIP,
			    sh = side ? SKELFIT_JOINT_R_SHOULDER : SKELFIT_JOINT_L_SHOULDER;
			if (j == sh + 1 || j == sh + 2 || j == hip + 1 || j == hip + 2 || j == hip + 3) b.limb = true;
			if (j == sh + 2) b.forearm = true;
		}
	}
	const size_t n = m.triangle_count(), nv = m.vertices.size(), stride = (n + 8191) / 8192;
	UnionFind uf(arena);
	Buf<uint32_t> id(arena); // per root vertex: triangle count, then the part's index
	uint32_t body = 0;
	if (!label_parts(m, uf, id, body) || !held.resize(n)) return false;
	uint32_t parts = 1; // the body is part 0
	for (size_t v = 0; v < nv; ++v)
		if (uf.parent[v] == v && id[v]) id[v] = v == body ? 0 : parts++;
	Buf<double> area_of(arena), far_of(arena), hand_of(arena);
	if (!area_of.resize(parts) || !far_of.resize(parts) || !hand_of.resize(parts)) return false;
	const double far2 = (0.15 * H) * (0.15 * H);
	for (size_t t = 0; t < n; ++t) {
		uint32_t part = id[uf.find(m.triangles[3 * t])];
		if (part == 0 && t % stride != 0) continue;
		Vec3 a = m.corner(t, 0), b = m.corner(t, 1), c = m.corner(t, 2);
		double area = 0.5 * length(cross(b - a, c - a));
		Vec3 q = (a + b + c) * (1.0 / 3);
		double best = DBL_MAX, best_u = 0;
		int bi = 0;
		for (int i = 0; i < nb; ++i) {
			Vec3 d = q - bones[i].a;
			double u = bones[i].len2 > 0 ? dot(d, bones[i].ab) / bones[i].len2 : 0;
			Vec3 e = d - bones[i].ab * std::min(std::max(u, 0.0), 1.0);
			double d2 = dot(e, e);
			if (d2 < best) {
				best = d2;
				best_u = u;
				bi = i;
			}
		}
		area_of[part] += area;
		if (bones[bi].limb && best > far2) far_of[part] += area;
		if (bones[bi].forearm && best_u >= 0.95) hand_of[part] += area;
	}
	for (size_t t = 0; t < n && parts > 1; ++t) {
		uint32_t part = id[uf.find(m.triangles[3 * t])];
		held[t] = part != 0 && area_of[part] < 0.1 * area_of[0] * double(stride) && hand_of[part] > 0.5 * area_of[part];
		held_count += held[t];
	}
	return area_of[0] > 0 && far_of[0] > 0.01 * area_of[0];
}

static const size_t kMaxOptionsSize = 4096;
// A caller's versioned struct (its first field struct_size) copied into `out`, zeroed first: struct_size 0 or
// own_size is this version's; a smaller one an older caller's prefix (it must end at a known field boundary; the
// fields past it are defaults); a larger one, at most kMaxOptionsSize and a multiple of the alignment, a newer
// caller's, accepted when every byte this version does not know is zero.
static int32_t read_versioned(const void* in, uint32_t struct_size, size_t own_size, size_t alignment,
                              const size_t* known, size_t known_count, void* out) {
	memset(out, 0, own_size);
	if (!in) return SKELFIT_OK;
	size_t size = struct_size ? struct_size : own_size;
	if (size > own_size) {
		if (size > kMaxOptionsSize || size % alignment != 0) return SKELFIT_ERROR_STRUCT_SIZE;
		const unsigned char* extra = static_cast<const unsigned char*>(in) + own_size;
		for (size_t i = 0; i < size - own_size; ++i)
			if (extra[i]) return SKELFIT_ERROR_STRUCT_SIZE;
		size = own_size;
	} else if (std::find(known, known + known_count, size) == known + known_count) {
		return SKELFIT_ERROR_STRUCT_SIZE;
	}
	memcpy(out, in, size);
	return SKELFIT_OK;
}

// The caller's options as this version reads them.
static int32_t read_options(const skelfit_options* in, skelfit_options& out) {
	const size_t known[] = {offsetof(skelfit_options, up), offsetof(skelfit_options, front),
	                        offsetof(skelfit_options, allocator), sizeof(skelfit_options)};
	int32_t st = read_versioned(in, in ? in->struct_size : 0, sizeof(out), alignof(skelfit_options), known, 4, &out);
	if (st != SKELFIT_OK || !in) return st;
	if (out.flags != 0) return SKELFIT_ERROR_INVALID_OPTIONS;
	if ((out.allocator.allocate == nullptr) != (out.allocator.deallocate == nullptr))
		return SKELFIT_ERROR_INVALID_OPTIONS;
	return SKELFIT_OK;
}

// What a fit of one validated mesh needs besides the mesh.
struct FitInput {
	const skelfit_input_joint* rough;
	size_t rough_count;
	bool has_up, has_front;
	Vec3 up_hint, front_hint;
};

// The report as the validation leaves it: zeroed, its size, the caller's mesh counts.
static void reset_report(skelfit_report* report, size_t vertex_count, size_t index_count) {
	if (!report) return;
	memset(report, 0, sizeof(*report));
	report->struct_size = sizeof(skelfit_report);
	report->input_vertices = uint32_t(vertex_count);
	report->input_triangles = uint32_t(index_count / 3);
}

static const int32_t kRetryWithoutHeld = -1; // fit_mesh: run again on retry_positions/retry_indices

static int32_t fit_mesh(Arena& arena, const uint32_t* indices, size_t index_count, const float* positions,
                        size_t vertex_count, size_t stride, FitInput in, skelfit_joint* joints, uint32_t* joint_count,
                        skelfit_report* report, Buf<float>* retry_positions, Buf<uint32_t>* retry_indices);

static int32_t fit(skelfit_joint* joints, uint32_t joint_capacity, uint32_t* joint_count, const uint32_t* indices,
                   size_t index_count, const float* positions, size_t vertex_count, size_t stride,
                   const skelfit_input_joint* rough, size_t rough_count, const skelfit_options* options_in,
                   skelfit_report* report) {
	// Boundary validation: every input, each class of error its own status. Outputs are written first, whatever
	// they held: the report is an output only.
	if (joints && joint_capacity)
		memset(joints, 0, std::min<size_t>(joint_capacity, SKELFIT_JOINT_COUNT) * sizeof(skelfit_joint));
	if (joint_count) *joint_count = 0;
	reset_report(report, 0, 0);
	const int32_t V = SKELFIT_STAGE_VALIDATE;
	if (!joints || !joint_count || !indices || !positions) return fail(SKELFIT_ERROR_NULL_ARGUMENT, V, report, nullptr);
	if (joint_capacity < SKELFIT_JOINT_COUNT) return fail(SKELFIT_ERROR_CAPACITY, V, report, nullptr);
	skelfit_options options;
	int32_t st = read_options(options_in, options);
	if (st == SKELFIT_ERROR_STRUCT_SIZE)
		return fail(st, V, report, "options.struct_size is not a size this version knows");
	if (st != SKELFIT_OK)
		return fail(st, V, report,
		            options.flags ? "options.flags must be 0" : "options.allocator: set both callbacks or neither");
	if (stride < 12 || stride % 4 != 0) return fail(SKELFIT_ERROR_INVALID_STRIDE, V, report, nullptr);
	if (!aligned(positions, alignof(float)) || !aligned(indices, alignof(uint32_t)) ||
	    (rough && !aligned(rough, alignof(skelfit_input_joint))))
		return fail(SKELFIT_ERROR_INVALID_ARGUMENT, V, report,
		            "vertex_positions, indices and rough_joints must be 4-byte aligned");
	if (index_count == 0 || index_count % 3 != 0) return fail(SKELFIT_ERROR_INVALID_INDEX_COUNT, V, report, nullptr);
	if (vertex_count > SKELFIT_MAX_VERTICES || index_count / 3 > SKELFIT_MAX_TRIANGLES)
		return fail(SKELFIT_ERROR_MESH_TOO_LARGE, V, report, nullptr);
	if (vertex_count == 0) return fail(SKELFIT_ERROR_INDEX_OUT_OF_RANGE, V, report, nullptr);
	// The vertex array spans (vertex_count - 1) x stride + 12 bytes: that must not overflow the address space.
	if (vertex_count - 1 > (SIZE_MAX - 12) / stride ||
	    reinterpret_cast<uintptr_t>(positions) > UINTPTR_MAX - ((vertex_count - 1) * stride + 12))
		return fail(SKELFIT_ERROR_INVALID_STRIDE, V, report, "vertex_count x stride overflows the address space");
	for (size_t i = 0; i < index_count; ++i)
		if (indices[i] >= vertex_count) return fail(SKELFIT_ERROR_INDEX_OUT_OF_RANGE, V, report, nullptr);
	for (size_t i = 0; i < vertex_count; ++i) {
		const float* p = reinterpret_cast<const float*>(reinterpret_cast<const char*>(positions) + i * stride);
		if (!finite3(p)) return fail(SKELFIT_ERROR_NON_FINITE, V, report, nullptr);
		if (!in_range3(p)) return fail(SKELFIT_ERROR_COORDINATE_RANGE, V, report, nullptr);
	}
	FitInput in = {rough, rough_count, false, false, Vec3(), Vec3()};
	st = read_hint(options.up, in.up_hint, in.has_up);
	if (st == SKELFIT_OK) st = read_hint(options.front, in.front_hint, in.has_front);
	if (st != SKELFIT_OK) return fail(st, V, report, "invalid up/front hint");
	if (in.has_up && in.has_front && length(cross(in.up_hint, in.front_hint)) < 1e-3)
		return fail(SKELFIT_ERROR_INVALID_OPTIONS, V, report, "up and front hints are parallel");
	st = validate_rough(rough, rough_count);
	if (st != SKELFIT_OK) return fail(st, V, report, nullptr);
	reset_report(report, vertex_count, index_count);
	if (report) report->stages_done |= 1u << SKELFIT_STAGE_VALIDATE;

	// The fit; an object held in a hand makes it run once more on the mesh without that object (not recursively:
	// the stack of a fit stays one fit's).
	Arena arena(&options.allocator);
	Buf<float> retry_positions(arena);
	Buf<uint32_t> retry_indices(arena);
	st = fit_mesh(arena, indices, index_count, positions, vertex_count, stride, in, joints, joint_count, report,
	              &retry_positions, &retry_indices);
	if (st == kRetryWithoutHeld) {
		reset_report(report, vertex_count, index_count);
		if (report) report->stages_done |= 1u << SKELFIT_STAGE_VALIDATE;
		st = fit_mesh(arena, retry_indices.data, retry_indices.size(), retry_positions.data, retry_positions.size() / 3,
		              3 * sizeof(float), in, joints, joint_count, report, nullptr, nullptr);
		// The report describes the caller's mesh; the parts that were dropped show as a warning.
		if (st == SKELFIT_OK && report) report->warnings |= SKELFIT_WARNING_PARTS_DROPPED;
	}
	// A stage that ran out of memory may have reported its truncated data as a failure of its own: whatever the
	// status, a failed allocation makes it SKELFIT_ERROR_OUT_OF_MEMORY (in the stage that said so).
	if (st != SKELFIT_OK && st != SKELFIT_ERROR_OUT_OF_MEMORY && arena.failed)
		st = fail(SKELFIT_ERROR_OUT_OF_MEMORY, report ? report->failed_stage : SKELFIT_STAGE_NONE, report, nullptr);
	return st;
}

// One fit of a validated mesh. With retry buffers, an object held in a hand is written there as the mesh without
// it and kRetryWithoutHeld returned; without them (the second run) it stays.
// The first joint (id in `out`, its ray count in `hits`; -1 if none) that lies clearly outside the body. Every
// joint but the skull tip and the balls of the feet (on the surface by definition) must lie in it: rays in the
// 26 directions of a cube's faces, edges and corners (body frame) meet the surface in at least 13, or the joint
// lies within 0.1 H of the surface. The fits of the MakeHuman corpus, the poses and the characters (hinted and
// not) meet it in 19..26 (19, 22, 24: hips and sacroiliac in an open skirt, whose opening the downward rays
// leave by); rays leave by a hole too (a shoulder over a hole of 3% of the triangles: 8..11 of 26, inside at
// 0.028..0.057 H from the surface). Cost: the cells of the grid along 26 rays per joint.
static bool outside_joint(Arena& arena, const Mesh& mesh, GridIndex& grid, const Frame& frame, const Skeleton& sk,
                          int& out, int& hits) {
	Buf<uint32_t> near(arena);
	out = -1;
	for (int j = 0; j < SKELFIT_JOINT_COUNT; ++j) {
		if (j == SKELFIT_JOINT_SKULL_TIP || j == SKELFIT_JOINT_L_METATARSOPHALANGEAL ||
		    j == SKELFIT_JOINT_R_METATARSOPHALANGEAL || !sk.valid(j))
			continue;
		Vec3 p = sk.p[j];
		bool in_box = true;
		for (int k = 0; k < 3; ++k) in_box = in_box && p[k] >= mesh.bbox_min[k] && p[k] <= mesh.bbox_max[k];
		hits = 0;
		for (int d = 0; d < 27 && in_box; ++d) {
			int dx = d % 3 - 1, dy = d / 3 % 3 - 1, dz = d / 9 - 1;
			if (dx || dy || dz) {
				Vec3 dir = normalize(frame.left * dx + frame.up * dy + frame.front * dz);
				// Either grid gives the same answer: the one of smaller cells.
				bool fine = mesh.cut_index && mesh.cut_index->cell < grid.cell;
				hits += (fine ? mesh.cut_index->ray_hits(mesh, p, dir) : ray_hits(mesh, grid, p, dir)) ? 1 : 0;
			}
		}
		if (hits >= 13) continue;
		double tol = 0.1 * frame.height, nearest = DBL_MAX;
		if (!grid.query(p, tol, near)) return false;
		for (uint32_t t : near)
			nearest =
			    std::min(nearest, point_triangle_distance(p, mesh.corner(t, 0), mesh.corner(t, 1), mesh.corner(t, 2)));
		if (nearest > tol) {
			out = j;
			return true;
		}
	}
	return true;
}

static int32_t fit_mesh(Arena& arena, const uint32_t* indices, size_t index_count, const float* positions,
                        size_t vertex_count, size_t stride, FitInput in, skelfit_joint* joints, uint32_t* joint_count,
                        skelfit_report* report, Buf<float>* retry_positions, Buf<uint32_t>* retry_indices) {
	const skelfit_input_joint* rough = in.rough;
	const size_t rough_count = in.rough_count;
	bool has_up = in.has_up, has_front = in.has_front;
	Vec3 up_hint = in.up_hint, front_hint = in.front_hint;
	int32_t st;
	// Prepare: weld, clean, pick the body parts.
	Mesh mesh;
	PrepareStats ps;
	st = prepare_mesh(arena, indices, index_count, positions, vertex_count, stride, mesh, ps);
	if (st == SKELFIT_ERROR_COORDINATE_RANGE)
		return fail(st, SKELFIT_STAGE_PREPARE, report,
		            "the body is too far from the origin for its size (float precision): move it near the origin");
	if (st == SKELFIT_ERROR_EMPTY_MESH && ps.lone_triangles)
		return fail(st, SKELFIT_STAGE_PREPARE, report,
		            "no two triangles share an edge (a triangle soup: weld the vertices, or export with shared ones)");
	if (st != SKELFIT_OK) return fail(st, SKELFIT_STAGE_PREPARE, report, nullptr);
	CutIndex cuts(arena);
	if (!cuts.build(arena, mesh)) return fail(SKELFIT_ERROR_OUT_OF_MEMORY, SKELFIT_STAGE_PREPARE, report, nullptr);
	mesh.cut_index = &cuts;
	uint32_t warnings = 0;
	if (ps.parts_dropped) warnings |= SKELFIT_WARNING_PARTS_DROPPED;
	if (ps.open_edges) warnings |= SKELFIT_WARNING_OPEN_SECTIONS;
	if (ps.body_triangles < 2000) warnings |= SKELFIT_WARNING_LOW_RESOLUTION;
	if (report) {
		report->welded_vertices = ps.welded_vertices;
		report->degenerate_triangles = ps.degenerate_triangles;
		report->component_count = ps.component_count;
		report->body_component_count = ps.body_component_count;
		report->body_triangles = ps.body_triangles;
		report->open_edges = ps.open_edges;
		store(report->bbox_min, mesh.bbox_min);
		store(report->bbox_max, mesh.bbox_max);
		report->stages_done |= 1u << SKELFIT_STAGE_PREPARE;
	}

	// The rough skeleton must lie on the mesh: at least half of its joints within the body's bounding box grown by
	// 10% of its diagonal. A rig of another mesh, or one in other units or far away, would seed every limb off the
	// body.
	if (rough_count) {
		double margin = 0.1 * length(mesh.bbox_max - mesh.bbox_min);
		size_t inside = 0;
		for (size_t i = 0; i < rough_count; ++i) {
			bool within = true;
			for (int ax = 0; ax < 3; ++ax)
				within = within && rough[i].position[ax] >= mesh.bbox_min[ax] - margin &&
				         rough[i].position[ax] <= mesh.bbox_max[ax] + margin;
			inside += within ? 1 : 0;
		}
		if (2 * inside < rough_count)
			return fail(SKELFIT_ERROR_INVALID_SKELETON, SKELFIT_STAGE_PREPARE, report,
			            "the rough skeleton does not overlap the mesh (most joints outside its bounding box)");
	}

	// Rough skeleton: the transverse normal from its legs (§3.1) unless the caller gave up.
	bool up_from_skeleton = false;
	if (!has_up && rough_count && up_from_rough(rough, rough_count, up_hint)) {
		has_up = true;
		up_from_skeleton = true;
	}
	ArenaBox<Prealign> pa_box(arena);
	ArenaBox<Skeleton> sk_box(arena);
	ArenaBox<SpineResult> spine_box(arena);
	if (!pa_box.ok || !sk_box.ok || !spine_box.ok)
		return fail(SKELFIT_ERROR_OUT_OF_MEMORY, SKELFIT_STAGE_PREALIGN, report, nullptr);
	Prealign& pa = *pa_box;
	char message[124] = {0};
	AxisIndex index(arena); // along the prealign's up, which the later stages keep
	st = prealign(arena, mesh, has_up ? &up_hint : nullptr, has_front ? &front_hint : nullptr, index, pa, message,
	              sizeof(message));
	if (st != SKELFIT_OK) return fail(st, SKELFIT_STAGE_PREALIGN, report, message);
	// Parts covering the skull (hats, helmets, hoods) are dropped and the pre-alignment run again without them:
	// the stature is the skull's.
	{
		Buf<uint8_t> drop(arena);
		size_t dropped = 0;
		const Skeleton& s0 = pa.seeds;
		double h_sh =
		    0.5 * (dot(s0.p[SKELFIT_JOINT_L_SHOULDER], pa.frame.up) + dot(s0.p[SKELFIT_JOINT_R_SHOULDER], pa.frame.up));
		// Below the shoulders even where a hat adds a fifth to the stature and the seeds went up with it.
		h_sh = std::min(h_sh, pa.frame.h_min + 0.75 * pa.frame.height);
		if (!head_covers(arena, mesh, pa.frame, s0.p[SKELFIT_JOINT_VC7], h_sh, drop, dropped))
			return fail(SKELFIT_ERROR_OUT_OF_MEMORY, SKELFIT_STAGE_PREALIGN, report, nullptr);
		if (dropped && dropped < mesh.triangle_count()) {
			if (!drop_triangles(mesh, drop) || !cuts.build(arena, mesh))
				return fail(SKELFIT_ERROR_OUT_OF_MEMORY, SKELFIT_STAGE_PREALIGN, report, nullptr);
			ps.body_triangles = uint32_t(mesh.triangle_count());
			warnings |= SKELFIT_WARNING_PARTS_DROPPED;
			if (report) report->body_triangles = ps.body_triangles;
			Prealign again;
			Vec3 up = pa.frame.up;
			st = prealign(arena, mesh, &up, has_front ? &front_hint : nullptr, index, again, message, sizeof(message));
			if (st != SKELFIT_OK) return fail(st, SKELFIT_STAGE_PREALIGN, report, message);
			again.frame.up_cue = pa.frame.up_cue;
			again.warnings |= pa.warnings;
			pa = again;
		}
	}
	if (up_from_skeleton) pa.frame.up_cue = SKELFIT_CUE_ROUGH_SKELETON;
	warnings |= pa.warnings;
	// The pre-alignment's frame is orthonormal and spans the body; every seed is finite.
	SKELFIT_ASSERT(fabs(length(pa.frame.up) - 1) < 1e-9 && fabs(length(pa.frame.front) - 1) < 1e-9);
	SKELFIT_ASSERT(fabs(dot(pa.frame.up, pa.frame.front)) < 1e-9 && pa.frame.height > 0);
	for (int j = 0; j < SKELFIT_JOINT_COUNT; ++j)
		SKELFIT_ASSERT(!pa.seeds.valid(j) || std::isfinite(pa.seeds.p[j].x + pa.seeds.p[j].y + pa.seeds.p[j].z));
	Skeleton& sk = *sk_box;
	sk = pa.seeds;
	// Joints with a role in the rough skeleton replace the pre-aligned seeds.
	auto apply_rough = [&]() {
		uint32_t known = 0;
		for (size_t i = 0; i < rough_count; ++i) {
			int id = rough[i].id;
			if (id < 0) continue;
			sk.set(id, Vec3(rough[i].position[0], rough[i].position[1], rough[i].position[2]),
			       SKELFIT_JOINT_FLAG_FROM_ROUGH, 0.5f);
			++known;
		}
		return known;
	};
	if (rough_count && apply_rough() < 13) warnings |= SKELFIT_WARNING_ROUGH_INCOMPLETE;
	if (report) {
		for (int j = 0; j < SKELFIT_JOINT_COUNT; ++j)
			if (pa.seeds.valid(j)) {
				store(report->prealign[j], pa.seeds.p[j]);
				report->prealign_mask |= uint64_t(1) << j;
			}
		report->sweep_slices = pa.sweep_slices;
		report_frame(pa.frame, report->frame);
		report->stages_done |= 1u << SKELFIT_STAGE_PREALIGN;
	}

	// Body frame and head (§3.1). Up stays the prealign's (hint, rough skeleton's legs, or the loop structure).
	HeadResult head(arena);
	if (!extract_head(arena, mesh, index, pa.frame, head)) {
		if (arena.failed) return fail(SKELFIT_ERROR_OUT_OF_MEMORY, SKELFIT_STAGE_FRAME, report, nullptr);
		return fail(SKELFIT_ERROR_FRAME, SKELFIT_STAGE_FRAME, report, "no head found at the top of the body");
	}
	// A human head is about 0.11 H long (Winter: head and neck 0.182 H); a top wider than 0.2 H is no head
	// (a table, a box): refuse rather than fit a garbage skeleton.
	if (head.max_diameter > 0.2 * pa.frame.height) {
		// Where the slices above were cut open by a hole, the wide ones are the shoulders under a head the hole
		// has mostly taken.
		bool open_above = false;
		for (size_t k = 0; k < head.slices.size() && k <= head.max_slice; ++k) open_above |= head.slices[k].open;
		return fail(open_above ? SKELFIT_ERROR_FRAME : SKELFIT_ERROR_NOT_HUMAN, SKELFIT_STAGE_FRAME, report,
		            open_above ? "no head found at the top of the body (a hole takes most of it)"
		                       : "the top of the body is too wide to be a head");
	}
	FrameResult fr;
	// The normals of the hip and shoulder lines (unsigned): the body's own front axis, against the head's.
	Vec3 hips_axis =
	    cross(pa.frame.up, reject(pa.seeds.p[SKELFIT_JOINT_L_HIP] - pa.seeds.p[SKELFIT_JOINT_R_HIP], pa.frame.up));
	Vec3 shoulders_axis = cross(
	    pa.frame.up, reject(pa.seeds.p[SKELFIT_JOINT_L_SHOULDER] - pa.seeds.p[SKELFIT_JOINT_R_SHOULDER], pa.frame.up));
	if (length(hips_axis) > 0) hips_axis = normalize(hips_axis);
	if (length(shoulders_axis) > 0) shoulders_axis = normalize(shoulders_axis);
	frame_from_head(arena, head, pa.frame, has_front ? &front_hint : nullptr, hips_axis, shoulders_axis, fr);
	{
		double crown = crown_height(arena, mesh, head, fr.frame);
		if (crown > fr.frame.height) {
			fr.frame.h_max = fr.frame.h_min + crown;
			fr.frame.height = crown;
		}
	}
	// The rough skeleton names its sides: its left (its hips', else its shoulders') gives the front's sign where the
	// caller gave no front. The feet and the face are weaker here: on lhp_male_basemesh, seeded with its Mixamo rig,
	// the rig's toe joints voted the front backwards and every joint came out on the wrong side.
	Vec3 rough_left;
	if (!has_front && rough_count && left_from_rough(rough, rough_count, rough_left) &&
	    dot(fr.frame.left, rough_left) < 0) {
		fr.frame.front = -fr.frame.front;
		fr.frame.left = -fr.frame.left;
		fr.frame.front_cue = SKELFIT_CUE_ROUGH_SKELETON;
	}
	const Frame& frame = fr.frame;
	// The body frame: left = up x front, all unit; the head stage keeps the pre-alignment's up.
	SKELFIT_ASSERT(length(frame.left - cross(frame.up, frame.front)) < 1e-9);
	SKELFIT_ASSERT(fabs(length(frame.front) - 1) < 1e-9 && fabs(dot(frame.up, pa.frame.up) - 1) < 1e-9);
	// The head (or the rough skeleton) may overrule the feet on the front's sign: then the pre-aligned left and right
	// swap; the rough skeleton's own joints stay where it put them.
	if (dot(frame.front, pa.frame.front) < 0) {
		mirror_sides(sk);
		if (rough_count) apply_rough();
	}
	if (fr.frame.front_cue != SKELFIT_CUE_HINT && fr.face_vote * fr.feet_vote < 0)
		warnings |= SKELFIT_WARNING_FRONT_GUESSED;
	if (report) {
		report_frame(frame, report->frame);
		report->head_slice_count = uint32_t(head.slices.size());
		report->head_stop_reason = head.stop_reason;
		report->head_max_diameter = float(head.max_diameter);
		Vec3 major = fr.major;
		double s = dot(major, frame.front) >= 0 ? 1.0 : -1.0;
		report->front_votes[0] = float(s * fr.face_vote);
		report->front_votes[1] = float(s * fr.feet_vote);
		report->front_votes[2] = float(s * fr.neck_vote);
		report->stages_done |= 1u << SKELFIT_STAGE_FRAME;
	}
	SkullResult skull;
	if (!fit_skull(arena, head, frame, skull)) {
		if (arena.failed) return fail(SKELFIT_ERROR_OUT_OF_MEMORY, SKELFIT_STAGE_HEAD, report, nullptr);
		return fail(SKELFIT_ERROR_STAGE_FAILED, SKELFIT_STAGE_HEAD, report, "skull base");
	}
	if (skull.nose_by_feature)
		sk.set(SKELFIT_JOINT_SKULLBASE, skull.joint, SKELFIT_JOINT_FLAG_FEATURE, skull.circle_ok ? 0.9f : 0.5f);
	else sk.set(SKELFIT_JOINT_SKULLBASE, skull.joint, SKELFIT_JOINT_FLAG_FALLBACK, 0.5f);
	sk.set(SKELFIT_JOINT_SKULL_TIP, skull.tip, SKELFIT_JOINT_FLAG_FEATURE, 0.8f);
	if (report) {
		store(report->points[SKELFIT_POINT_HEAD_CENTROID].position, skull.centroid);
		report->points[SKELFIT_POINT_HEAD_CENTROID].valid = 1;
		store(report->points[SKELFIT_POINT_HEAD_TOP].position, skull.tip);
		report->points[SKELFIT_POINT_HEAD_TOP].valid = 1;
		if (skull.circle_ok) {
			store(report->points[SKELFIT_POINT_OCCIPITAL_CENTER].position, skull.occipital_center);
			report->points[SKELFIT_POINT_OCCIPITAL_CENTER].valid = 1;
		}
		report->stages_done |= 1u << SKELFIT_STAGE_HEAD;
	}

	// Torso silhouette and spine (§3.2), in the median plane through the torso's centre.
	// Its lateral position: midway between the hip and the shoulder seeds; where those two disagree by more than
	// 2% of H, the median of them and the head's centroid (on the median plane of an upright head), so that one
	// pair of seeds thrown off by a hole does not move it (a hole under one arm: the mean of the four seeds 40 mm
	// off, the crotch found on the inner thigh 75 mm low, the hips with it).
	double lateral;
	{
		double a = 0.5 * dot(sk.p[SKELFIT_JOINT_L_HIP] + sk.p[SKELFIT_JOINT_R_HIP], frame.left),
		       b = 0.5 * dot(sk.p[SKELFIT_JOINT_L_SHOULDER] + sk.p[SKELFIT_JOINT_R_SHOULDER], frame.left),
		       c = dot(skull.centroid, frame.left);
		lateral =
		    fabs(a - b) <= 0.02 * frame.height ? 0.5 * (a + b) : std::max(std::min(a, b), std::min(std::max(a, b), c));
	}
	SpineResult& spine = *spine_box;
	if (fit_spine(arena, mesh, frame, lateral, sk.p[SKELFIT_JOINT_SKULLBASE], spine)) {
		for (int i = 0; i < 25; ++i) {
			int id = SKELFIT_JOINT_SACROILIAC + i;
			bool control = id == SKELFIT_JOINT_SACROILIAC || id == SKELFIT_JOINT_VL3 || id == SKELFIT_JOINT_VT6 ||
			               id == SKELFIT_JOINT_VC7;
			sk.set(id, spine.joints[i], control ? SKELFIT_JOINT_FLAG_FEATURE : SKELFIT_JOINT_FLAG_DERIVED,
			       control ? 0.8f : 0.7f);
		}
		if (report) {
			static const int map[6] = {SKELFIT_POINT_NECK,       SKELFIT_POINT_BACK,   SKELFIT_POINT_LUMBAR,
			                           SKELFIT_POINT_SACROILIAC, SKELFIT_POINT_THROAT, SKELFIT_POINT_CROTCH};
			for (int i = 0; i < 6; ++i) {
				store(report->points[map[i]].position, spine.point3[i]);
				report->points[map[i]].valid = 1;
			}
			for (int i = 0; i < spine.control_count; ++i) store(report->spine_control[i], spine.control[i]);
			report->spine_control_count = uint32_t(spine.control_count);
			report->stages_done |= (1u << SKELFIT_STAGE_TORSO) | (1u << SKELFIT_STAGE_SPINE);
		}
	} else {
		if (arena.failed) return fail(SKELFIT_ERROR_OUT_OF_MEMORY, SKELFIT_STAGE_SPINE, report, nullptr);
		// The pre-aligned centre line stays, marked as a fallback; what the failed stage found on its way (its
		// silhouette points: a dress's hem for the crotch) is not handed on to the hips.
		for (int id = SKELFIT_JOINT_SACROILIAC; id <= SKELFIT_JOINT_VC1; ++id) {
			sk.flags[id] |= SKELFIT_JOINT_FLAG_FALLBACK;
			sk.confidence[id] = 0.1f;
		}
		spine.control_count = 0;
	}

	// Hips and limbs (§3.3).
	GridIndex grid(arena);
	if (!grid.build(mesh)) return fail(SKELFIT_ERROR_OUT_OF_MEMORY, SKELFIT_STAGE_LIMBS, report, nullptr);
	const char* refusal = nullptr;
	// The limbs start from a seed for every limb joint (pre-aligned, from the rough skeleton or fitted).
	for (int j = SKELFIT_JOINT_L_HIP; j <= SKELFIT_JOINT_R_RADIOCARPAL; ++j) SKELFIT_ASSERT(sk.valid(j));
	fit_limbs(arena, mesh, index, grid, frame, lateral, spine, pa.crotch, sk, report, warnings, refusal);
	if (arena.failed) return fail(SKELFIT_ERROR_OUT_OF_MEMORY, SKELFIT_STAGE_LIMBS, report, nullptr);
	if (refusal) return fail(SKELFIT_ERROR_NOT_HUMAN, SKELFIT_STAGE_HIPS, report, refusal);

	// Coverage: an object held in a hand, which the arm trace took for the hand, is dropped and the fit run again
	// without it (once); a limb that leaves its own mesh far from every bone is refused.
	{
		Buf<uint8_t> held(arena);
		size_t held_count = 0;
		bool far = limbs_leave_mesh_unexplained(arena, mesh, sk, frame.height, held, held_count);
		if (arena.failed) return fail(SKELFIT_ERROR_OUT_OF_MEMORY, SKELFIT_STAGE_JOINTS, report, nullptr);
		if (held_count && retry_positions && retry_indices) {
			Buf<float>& pos = *retry_positions;
			Buf<uint32_t>& tri = *retry_indices;
			if (!pos.resize(mesh.vertices.size() * 3) || !tri.reserve(mesh.triangles.size()))
				return fail(SKELFIT_ERROR_OUT_OF_MEMORY, SKELFIT_STAGE_JOINTS, report, nullptr);
			for (size_t v = 0; v < mesh.vertices.size(); ++v)
				for (int k = 0; k < 3; ++k) pos[3 * v + size_t(k)] = float(mesh.vertices[v][k]);
			for (size_t t = 0; t < mesh.triangle_count(); ++t)
				if (!held[t])
					for (size_t k = 0; k < 3; ++k) tri.push_back(mesh.triangles[3 * t + k]);
			if (arena.failed) return fail(SKELFIT_ERROR_OUT_OF_MEMORY, SKELFIT_STAGE_JOINTS, report, nullptr);
			return kRetryWithoutHeld;
		}
		if (far)
			return fail(SKELFIT_ERROR_NOT_HUMAN, SKELFIT_STAGE_JOINTS, report,
			            "part of the mesh lies far from every limb (a forearm folded forward past 90 degrees?)");
	}

	// Plausibility (a standing human): along up skull base > C7/T1 > shoulders > hips > knees > ankles on both
	// sides; the l_ hip and shoulder on the left of the median plane; left and right limbs of similar length.
	{
		auto h = [&](int j) { return dot(sk.p[j], frame.up); };
		auto lat = [&](int j) { return dot(sk.p[j], frame.left) - lateral; };
		const char* bad = nullptr;
		for (int side = 0; side < 2 && !bad; ++side) {
			int hip = side ? SKELFIT_JOINT_R_HIP : SKELFIT_JOINT_L_HIP,
			    sh = side ? SKELFIT_JOINT_R_SHOULDER : SKELFIT_JOINT_L_SHOULDER;
			if (!(h(SKELFIT_JOINT_SKULLBASE) > h(SKELFIT_JOINT_VC7) && h(SKELFIT_JOINT_VC7) > h(sh) && h(sh) > h(hip) &&
			      h(hip) > h(hip + 1) && h(hip + 1) > h(hip + 2)))
				bad = "joints out of their head-to-foot order";
			else if ((side == 0) != (lat(hip) > 0) || (side == 0) != (lat(sh) > 0))
				bad = "left and right limbs on the wrong sides";
			// A knee or an ankle clearly across the median plane from its hip: the legs' sides were swapped (a
			// standing human's legs do not cross by more than 3% of H).
			else if ((side == 0 ? -1 : 1) * lat(hip + 1) > 0.03 * frame.height ||
			         (side == 0 ? -1 : 1) * lat(hip + 2) > 0.03 * frame.height)
				bad = "a knee or an ankle on the other leg's side";
			// Shoulder joints lie 0.10..0.12 H from the median plane (MakeHuman corpus; biacromial breadth
			// 0.23 H, ANSUR II): one beyond 0.18 H is an elbow or a hand taken for it.
			else if (fabs(lat(sh)) > 0.18 * frame.height) bad = "a shoulder joint far out from the torso";
			// ... and one within 0.05 H lies inside the neck: the arm's trace ended at the elbow and the shoulder
			// went on along it (a forearm folded up against the upper arm: the shoulder 25 mm from the median
			// plane, 170 mm off).
			else if (fabs(lat(sh)) < 0.05 * frame.height) bad = "a shoulder joint inside the neck";
			// Shoulder joints lie 0.77..0.82 H above the soles (MakeHuman corpus and 16 unseen bodies, at rest
			// and posed; the generator's 0.81 H), and are fitted at 0.754 H and higher there (134 fits): one under
			// 0.73 H is where an arm's trace stopped short of the shoulder, on the upper arm (heavy bodies, arms
			// at 16..22 degrees, elbows bent 25..45: a thick upper arm past the elbow taken for the torso, the
			// shoulders 155..270 mm off). Long legs raise the shoulders, so also one under 0.21 H above its hip:
			// MakeHuman fits 0.253..0.296 H (134 fits), synthetic legs 10% long 0.27 H, and such a trace
			// 0.18..0.20 H (138..173 mm off).
			else if (h(sh) - frame.h_min < 0.73 * frame.height || h(sh) - h(hip) < 0.21 * frame.height)
				bad = "a shoulder joint far below the shoulders";
			// The arm's trace follows elbows bent up to about 90 degrees. Folded further, the slices round the
			// bend take in upper arm and forearm together and the elbow's corner is cut (bent 130 degrees: the
			// elbow 64 mm off, the shoulder and wrist by fallbacks): refused, as the limits in the README say.
			else if (acos(std::max(-1.0, std::min(1.0, dot(normalize(sk.p[sh] - sk.p[sh + 1]),
			                                               normalize(sk.p[sh + 2] - sk.p[sh + 1]))))) < 75 * kPi / 180)
				bad = "an elbow bent past 105 degrees";
			// An elbow hangs beside the torso (waist half-width 0.08..0.1 H, Winter) or further out; one within
			// 0.05 H of the median plane is inside the torso: an arm traced into the body (a hand cut off by a
			// hole gave an elbow on the median plane, 320 mm off).
			else if ((side == 0 ? 1 : -1) * lat(sh + 1) < 0.05 * frame.height)
				bad = "an elbow inside the torso (the arm was traced into the body)";
			// Hip joints lie 0.05..0.07 H from it (corpus and synthetic bodies; hip breadth 0.191 H, Winter): one
			// within 0.025 H or beyond 0.12 H comes from a broken section (a large hole at the crotch).
			else if (fabs(lat(hip)) < 0.025 * frame.height || fabs(lat(hip)) > 0.12 * frame.height)
				bad = "a hip joint too near to or too far from the median plane";
		}
		double legs[2], arms[2];
		for (int side = 0; side < 2; ++side) {
			int hip = side ? SKELFIT_JOINT_R_HIP : SKELFIT_JOINT_L_HIP,
			    sh = side ? SKELFIT_JOINT_R_SHOULDER : SKELFIT_JOINT_L_SHOULDER;
			legs[side] = distance(sk.p[hip], sk.p[hip + 1]) + distance(sk.p[hip + 1], sk.p[hip + 2]);
			arms[side] = distance(sk.p[sh], sk.p[sh + 1]) + distance(sk.p[sh + 1], sk.p[sh + 2]);
		}
		// The hip joints sit on one pelvis, mirrored about the median plane: lateral offsets within 1.5 x of each
		// other (corpus and synthetic bodies: equal to 1 mm), else a section through a large hole moved one.
		double hl = fabs(lat(SKELFIT_JOINT_L_HIP)), hr = fabs(lat(SKELFIT_JOINT_R_HIP));
		if (!bad && std::max(hl, hr) > 1.5 * std::min(hl, hr)) bad = "hip joints far from mirror images";
		// The shoulder joints hang from one shoulder girdle: a raised arm lifts its glenohumeral centre by the
		// scapula's elevation, a few cm at most (MakeHuman rest, 65-degree and T-pose: equal heights). One 4% of H
		// below the other came from a shoulder whose upper arm was lost in a hole (116 mm off).
		if (!bad && fabs(h(SKELFIT_JOINT_L_SHOULDER) - h(SKELFIT_JOINT_R_SHOULDER)) > 0.04 * frame.height)
			bad = "shoulder joints at very different heights";
		// A wrist at the rim of a hole is the forearm's end only if the hole took just the hand: that arm as long
		// as the other within 15% (an arm whose hole reached up the forearm ended 250 mm short of its wrist).
		for (int side = 0; side < 2 && !bad; ++side)
			if (sk.wrist_at_rim[side] && !sk.wrist_at_rim[1 - side] && arms[side] < 0.85 * arms[1 - side])
				bad = "an arm ends in a hole short of its wrist";
		if (!bad && (std::max(legs[0], legs[1]) > 1.5 * std::min(legs[0], legs[1]) ||
		             std::max(arms[0], arms[1]) > 1.5 * std::min(arms[0], arms[1])))
			bad = "left and right limbs of very different lengths";
		// Each long bone between 0.07 and 0.30 of the height (joint-centre lengths 0.15..0.25 H, de Leva; the
		// corpus fits 0.127..0.26 H, the stylised assimp mannequin's arms 0.097..0.10 H), the forearm between
		// half and twice the upper arm: arms traced the wrong way (forearms folded back past 90 degrees) gave
		// 0.057 H or 2.2..2.3 x.
		for (int side = 0; side < 2 && !bad; ++side) {
			int hip = side ? SKELFIT_JOINT_R_HIP : SKELFIT_JOINT_L_HIP,
			    sh = side ? SKELFIT_JOINT_R_SHOULDER : SKELFIT_JOINT_L_SHOULDER;
			double bones[4] = {distance(sk.p[hip], sk.p[hip + 1]), distance(sk.p[hip + 1], sk.p[hip + 2]),
			                   distance(sk.p[sh], sk.p[sh + 1]), distance(sk.p[sh + 1], sk.p[sh + 2])};
			for (double b : bones)
				if (!(b > 0.07 * frame.height && b < 0.30 * frame.height)) bad = "a limb segment of implausible length";
			if (!bad && !(bones[3] > 0.5 * bones[2] && bones[3] < 2.0 * bones[2]))
				bad = "forearm and upper arm of implausible proportions";
		}
		if (bad) return fail(SKELFIT_ERROR_NOT_HUMAN, SKELFIT_STAGE_JOINTS, report, bad);
		if (std::max(arms[0], arms[1]) > 1.1 * std::min(arms[0], arms[1]) ||
		    std::max(legs[0], legs[1]) > 1.1 * std::min(legs[0], legs[1]))
			warnings |= SKELFIT_WARNING_ASYMMETRIC;
	}

	// Output: every joint, id order.
	for (int j = 0; j < SKELFIT_JOINT_COUNT; ++j) {
		if (!sk.valid(j))
			return fail(SKELFIT_ERROR_STAGE_FAILED, SKELFIT_STAGE_JOINTS, report, "a joint was not placed");
		Vec3 p = sk.p[j];
		if (!(isfinite(p.x) && isfinite(p.y) && isfinite(p.z)))
			return fail(SKELFIT_ERROR_STAGE_FAILED, SKELFIT_STAGE_JOINTS, report, "a joint position is not finite");
	}
	// Every joint lies in the body (outside_joint).
	{
		int ray_count = 0, outside = -1;
		if (!outside_joint(arena, mesh, grid, frame, sk, outside, ray_count))
			return fail(SKELFIT_ERROR_OUT_OF_MEMORY, SKELFIT_STAGE_JOINTS, report, nullptr);
		if (outside >= 0) {
			char outside_message[112];
			snprintf(outside_message, sizeof(outside_message),
			         "a joint outside the body (%s: %d of 26 directions meet the surface, over 0.1 H from it)",
			         kJoints[outside].name, ray_count);
			return fail(SKELFIT_ERROR_NOT_HUMAN, SKELFIT_STAGE_JOINTS, report, outside_message);
		}
	}
	for (int j = 0; j < SKELFIT_JOINT_COUNT; ++j) {
		skelfit_joint& o = joints[j];
		o.id = j;
		o.parent = kJoints[j].parent;
		store(o.position, sk.p[j]);
		o.confidence = sk.confidence[j];
		o.flags = sk.flags[j];
		if (o.flags & SKELFIT_JOINT_FLAG_FALLBACK) warnings |= SKELFIT_WARNING_FALLBACK_USED;
	}
	*joint_count = SKELFIT_JOINT_COUNT;
	if (report) {
		report->status = SKELFIT_OK;
		report->warnings = warnings;
		report->stages_done |= 1u << SKELFIT_STAGE_JOINTS;
	}
	return SKELFIT_OK;
}

} // namespace skelfit

// [SECTION] adaption
// The caller's own skeleton placed in the fitted mesh (skelfit.hpp, "Adaption"). Three steps, each on plain data:
// roles from names and hierarchy (classify_name, assign_chain_roles), the two skeletons' frames and the similarity
// between them (skeleton_frame), and the placement of every joint (place_spine_joint, place_rigid_joint).
namespace skelfit {

// ---- names -> roles ----

// Roles inside this section: the skelfit_joint_id values, SKELFIT_ROLE_SPINE, SKELFIT_ROLE_NONE. A name gives
// candidates with preferences; the hierarchy picks among them (assign_chain_roles).
struct RoleCandidate {
	int32_t role;
	float preference;
};
struct NameClass {
	RoleCandidate cand[3];
	int count = 0;
	int side = 0; // 0 none, 1 the person's left, 2 right
	void add(int32_t role, float preference) {
		if (count < 3) cand[count++] = RoleCandidate{role, preference};
	}
};

static bool ascii_alpha(char c) {
	return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z');
}
static bool ascii_digit(char c) {
	return c >= '0' && c <= '9';
}
static bool ascii_upper(char c) {
	return c >= 'A' && c <= 'Z';
}
static char ascii_lower(char c) {
	return ascii_upper(c) ? char(c - 'A' + 'a') : c;
}

// A name's words: runs of letters (lower-cased) and of digits, split at separators, at a lower->upper case change
// ("UpLeg"), before the last capital of a capital run followed by lower case ("LHip" -> L, Hip) and between letters
// and digits. Everything up to the last ':' or '|' is a namespace (mixamorig:, Armature|) and dropped.
struct NameWords {
	static const int kMax = 12, kLen = 24;
	char word[kMax][kLen];
	bool number[kMax];
	int count = 0;
};

static void split_name(const char* name, NameWords& w) {
	w.count = 0;
	const char* start = name;
	for (const char* p = name; *p; ++p)
		if (*p == ':' || *p == '|') start = p + 1;
	int len = 0, kind = 0; // kind: 0 none, 1 letters, 2 digits
	auto flush = [&]() {
		if (len > 0 && w.count < NameWords::kMax) {
			w.word[w.count][len] = 0;
			w.number[w.count] = kind == 2;
			++w.count;
		}
		len = 0;
	};
	for (const char* p = start;; ++p) {
		char c = *p;
		int k = ascii_alpha(c) ? 1 : (ascii_digit(c) ? 2 : 0);
		bool boundary = k != kind;
		if (k == 1 && kind == 1 && ascii_upper(c) && p > start) {
			char prev = p[-1], next = p[1];
			if (!ascii_upper(prev) || (next && ascii_alpha(next) && !ascii_upper(next))) boundary = true;
		}
		if (boundary) flush();
		kind = k;
		if (!c) break;
		if (k != 0 && w.count < NameWords::kMax && len < NameWords::kLen - 1) w.word[w.count][len++] = ascii_lower(c);
	}
}

static bool word_in(const char* word, const char* const* list) {
	for (; *list; ++list)
		if (strcmp(word, *list) == 0) return true;
	return false;
}

// Words that make a joint roleless wherever they appear: controls, helpers, props, face, fingers, end bones.
static const char* const kNoRoleWords[] = {
    "ik",         "fk",     "pole",   "polevector", "pt",         "target",  "ctrl",       "ctl",    "control",
    "controller", "twist",  "roll",   "helper",     "mch",        "prop",    "weapon",     "sword",  "shield",
    "casing",     "gun",    "eye",    "eyes",       "eyeball",    "jaw",     "tongue",     "teeth",  "tooth",
    "breast",     "nose",   "ear",    "lip",        "lips",       "brow",    "eyebrow",    "lid",    "eyelid",
    "cheek",      "heel",   "global", "master",     "locator",    "aim",     "corrective", "attach", "socket",
    "hair",       "cape",   "skirt",  "cloth",      "thumb",      "index",   "middle",     "ring",   "pinky",
    "pinkie",     "little", "finger", "fingers",    "metacarpal", "knuckle", "phalanx",    "end",    "nub",
    "leaf",       "tip",    "site",   "bigtoe",     "smalltoe",   nullptr};
// Words that carry no meaning for the role: rig and exporter prefixes.
static const char* const kFillerWords[] = {"bip", "def",      "org",       "bone", "jnt", "character", "armature",
                                           "rig", "skeleton", "mixamorig", "b",    "v",   "vertebra",  nullptr};

struct WordRoles {
	const char* word; // the name's meaning words, concatenated ("upleg", "forearm")
	int32_t role[3];
	float preference[3];
};
// Sided roles are written as the left joint; classify_name mirrors them for the right side. -3 ends a list.
static const WordRoles kWordRoles[] = {
    {"hips", {SKELFIT_JOINT_HUMANOID_ROOT, -3, -3}, {2, 0, 0}},
    {"humanoidroot", {SKELFIT_JOINT_HUMANOID_ROOT, -3, -3}, {3, 0, 0}},
    {"sacroiliac", {SKELFIT_JOINT_SACROILIAC, -3, -3}, {3, 0, 0}},
    {"sacrum", {SKELFIT_JOINT_SACROILIAC, -3, -3}, {2, 0, 0}},
    {"upleg", {SKELFIT_JOINT_L_HIP, -3, -3}, {2, 0, 0}},
    {"upperleg", {SKELFIT_JOINT_L_HIP, -3, -3}, {2, 0, 0}},
    {"thigh", {SKELFIT_JOINT_L_HIP, -3, -3}, {2, 0, 0}},
    {"femur", {SKELFIT_JOINT_L_HIP, -3, -3}, {2, 0, 0}},
    {"leg", {SKELFIT_JOINT_L_KNEE, SKELFIT_JOINT_L_HIP, -3}, {2, 1, 0}},
    {"lowerleg", {SKELFIT_JOINT_L_KNEE, -3, -3}, {2, 0, 0}},
    {"loleg", {SKELFIT_JOINT_L_KNEE, -3, -3}, {2, 0, 0}},
    {"calf", {SKELFIT_JOINT_L_KNEE, -3, -3}, {2, 0, 0}},
    {"shin", {SKELFIT_JOINT_L_KNEE, -3, -3}, {2, 0, 0}},
    {"knee", {SKELFIT_JOINT_L_KNEE, -3, -3}, {2, 0, 0}},
    {"tibia", {SKELFIT_JOINT_L_KNEE, -3, -3}, {2, 0, 0}},
    {"foot", {SKELFIT_JOINT_L_TALOCRURAL, -3, -3}, {2, 0, 0}},
    {"ankle", {SKELFIT_JOINT_L_TALOCRURAL, -3, -3}, {2, 0, 0}},
    {"talocrural", {SKELFIT_JOINT_L_TALOCRURAL, -3, -3}, {3, 0, 0}},
    {"toe", {SKELFIT_JOINT_L_METATARSOPHALANGEAL, -3, -3}, {2, 0, 0}},
    {"toes", {SKELFIT_JOINT_L_METATARSOPHALANGEAL, -3, -3}, {2, 0, 0}},
    {"toebase", {SKELFIT_JOINT_L_METATARSOPHALANGEAL, -3, -3}, {2, 0, 0}},
    {"ball", {SKELFIT_JOINT_L_METATARSOPHALANGEAL, -3, -3}, {2, 0, 0}},
    {"metatarsal", {SKELFIT_JOINT_L_METATARSOPHALANGEAL, -3, -3}, {2, 0, 0}},
    {"metatarsophalangeal", {SKELFIT_JOINT_L_METATARSOPHALANGEAL, -3, -3}, {3, 0, 0}},
    {"clavicle", {SKELFIT_JOINT_L_STERNOCLAVICULAR, -3, -3}, {2, 0, 0}},
    {"collar", {SKELFIT_JOINT_L_STERNOCLAVICULAR, -3, -3}, {2, 0, 0}},
    {"collarbone", {SKELFIT_JOINT_L_STERNOCLAVICULAR, -3, -3}, {2, 0, 0}},
    {"clav", {SKELFIT_JOINT_L_STERNOCLAVICULAR, -3, -3}, {2, 0, 0}},
    {"sternoclavicular", {SKELFIT_JOINT_L_STERNOCLAVICULAR, -3, -3}, {3, 0, 0}},
    {"acromioclavicular", {SKELFIT_JOINT_L_ACROMIOCLAVICULAR, -3, -3}, {3, 0, 0}},
    // "Shoulder": the glenohumeral joint on its own (Biovision), the clavicle above an arm joint (CMU, Unity),
    // the acromioclavicular joint between a clavicle and an upper arm (MakeHuman's shoulder01).
    {"shoulder",
     {SKELFIT_JOINT_L_SHOULDER, SKELFIT_JOINT_L_STERNOCLAVICULAR, SKELFIT_JOINT_L_ACROMIOCLAVICULAR},
     {2, 1.5f, 1}},
    {"arm", {SKELFIT_JOINT_L_SHOULDER, -3, -3}, {2, 0, 0}},
    {"upperarm", {SKELFIT_JOINT_L_SHOULDER, -3, -3}, {2, 0, 0}},
    {"uparm", {SKELFIT_JOINT_L_SHOULDER, -3, -3}, {2, 0, 0}},
    {"humerus", {SKELFIT_JOINT_L_SHOULDER, -3, -3}, {2, 0, 0}},
    {"forearm", {SKELFIT_JOINT_L_ELBOW, -3, -3}, {2, 0, 0}},
    {"lowerarm", {SKELFIT_JOINT_L_ELBOW, -3, -3}, {2, 0, 0}},
    {"loarm", {SKELFIT_JOINT_L_ELBOW, -3, -3}, {2, 0, 0}},
    {"elbow", {SKELFIT_JOINT_L_ELBOW, -3, -3}, {2, 0, 0}},
    {"hand", {SKELFIT_JOINT_L_RADIOCARPAL, -3, -3}, {2, 0, 0}},
    {"wrist", {SKELFIT_JOINT_L_RADIOCARPAL, -3, -3}, {2, 0, 0}},
    {"radiocarpal", {SKELFIT_JOINT_L_RADIOCARPAL, -3, -3}, {3, 0, 0}},
    {"palm", {SKELFIT_JOINT_L_RADIOCARPAL, -3, -3}, {1, 0, 0}},
    {"neck", {SKELFIT_JOINT_VC7, SKELFIT_ROLE_SPINE, -3}, {2, 1, 0}},
    {"head", {SKELFIT_JOINT_SKULLBASE, -3, -3}, {2, 0, 0}},
    {"skull", {SKELFIT_JOINT_SKULLBASE, -3, -3}, {2, 0, 0}},
    {"skullbase", {SKELFIT_JOINT_SKULLBASE, -3, -3}, {3, 0, 0}},
};
// Words that name a part of the spinal column without its level.
static const char* const kSpineWords[] = {
    "spine", "chest", "upperchest", "abdomen", "ab",     "abs",      "torso",   "lowerback", "back", "upperback",
    "waist", "belly", "stomach",    "lumbar",  "thorax", "thoracic", "ribcage", "ribs",      nullptr};

// H-Anim 200x names that differ from H-Anim 2.0's.
struct NameAlias {
	const char* name;
	int32_t role;
};
static const NameAlias kHanimAliases[] = {
    {"l_ankle", SKELFIT_JOINT_L_TALOCRURAL},
    {"r_ankle", SKELFIT_JOINT_R_TALOCRURAL},
    {"l_wrist", SKELFIT_JOINT_L_RADIOCARPAL},
    {"r_wrist", SKELFIT_JOINT_R_RADIOCARPAL},
    {"l_metatarsal", SKELFIT_JOINT_L_METATARSOPHALANGEAL},
    {"r_metatarsal", SKELFIT_JOINT_R_METATARSOPHALANGEAL},
    {"humanoidroot", SKELFIT_JOINT_HUMANOID_ROOT},
};

static int32_t mirror_role(int32_t role) {
	if (role >= SKELFIT_JOINT_L_HIP && role <= SKELFIT_JOINT_L_METATARSOPHALANGEAL) return role + 4;
	if (role >= SKELFIT_JOINT_L_STERNOCLAVICULAR && role <= SKELFIT_JOINT_L_RADIOCARPAL) return role + 5;
	return role;
}
static bool left_role(int32_t role) {
	return (role >= SKELFIT_JOINT_L_HIP && role <= SKELFIT_JOINT_L_METATARSOPHALANGEAL) ||
	       (role >= SKELFIT_JOINT_L_STERNOCLAVICULAR && role <= SKELFIT_JOINT_L_RADIOCARPAL);
}

// The chains whose roles the hierarchy settles: per side the leg (hip < knee < ankle < ball) and the arm
// (sternoclavicular < acromioclavicular < shoulder < elbow < wrist), proximal to distal.
static int chain_rank(int32_t role) {
	if (role >= SKELFIT_JOINT_L_HIP && role <= SKELFIT_JOINT_L_METATARSOPHALANGEAL) return role - SKELFIT_JOINT_L_HIP;
	if (role >= SKELFIT_JOINT_R_HIP && role <= SKELFIT_JOINT_R_METATARSOPHALANGEAL) return role - SKELFIT_JOINT_R_HIP;
	if (role >= SKELFIT_JOINT_L_STERNOCLAVICULAR && role <= SKELFIT_JOINT_L_RADIOCARPAL)
		return role - SKELFIT_JOINT_L_STERNOCLAVICULAR;
	if (role >= SKELFIT_JOINT_R_STERNOCLAVICULAR && role <= SKELFIT_JOINT_R_RADIOCARPAL)
		return role - SKELFIT_JOINT_R_STERNOCLAVICULAR;
	return -1;
}
static int chain_of(int32_t role) {
	if (role >= SKELFIT_JOINT_L_HIP && role <= SKELFIT_JOINT_L_METATARSOPHALANGEAL) return 0;
	if (role >= SKELFIT_JOINT_R_HIP && role <= SKELFIT_JOINT_R_METATARSOPHALANGEAL) return 1;
	if (role >= SKELFIT_JOINT_L_STERNOCLAVICULAR && role <= SKELFIT_JOINT_L_RADIOCARPAL) return 2;
	if (role >= SKELFIT_JOINT_R_STERNOCLAVICULAR && role <= SKELFIT_JOINT_R_RADIOCARPAL) return 3;
	return -1;
}
// An exact H-Anim name (2.0 or 200x), case-insensitive: its role, else SKELFIT_ROLE_FROM_NAME.
static int32_t hanim_role(const char* name) {
	char lower[32];
	size_t n = 0;
	for (; name[n] && n + 1 < sizeof(lower); ++n) lower[n] = ascii_lower(name[n]);
	if (name[n]) return SKELFIT_ROLE_FROM_NAME;
	lower[n] = 0;
	for (int32_t i = 0; i < SKELFIT_JOINT_COUNT; ++i)
		if (strcmp(lower, kJoints[i].name) == 0) return i;
	for (const NameAlias& a : kHanimAliases)
		if (strcmp(lower, a.name) == 0) return a.role;
	return SKELFIT_ROLE_FROM_NAME;
}

// The roles a name can have, with preferences, and its side. No candidate: roleless.
static void classify_name(const char* name, NameClass& out) {
	out = NameClass();
	if (!name) return;
	int32_t exact = hanim_role(name);
	if (exact != SKELFIT_ROLE_FROM_NAME) {
		out.add(exact, 3);
		out.side = left_role(exact) ? 1 : (chain_of(exact) >= 0 ? 2 : 0);
		return;
	}
	NameWords w;
	split_name(name, w);
	char meaning[64] = "";
	size_t len = 0;
	int alpha_words = 0, numbers_after_toe = 0;
	bool after_toe = false, no_role = false;
	for (int i = 0; i < w.count; ++i) {
		const char* s = w.word[i];
		if (w.number[i]) {
			numbers_after_toe += after_toe;
			continue;
		}
		if (strcmp(s, "l") == 0 || strcmp(s, "left") == 0) {
			out.side = 1;
			continue;
		}
		if (strcmp(s, "r") == 0 || strcmp(s, "right") == 0) {
			out.side = 2;
			continue;
		}
		if (word_in(s, kFillerWords)) continue;
		no_role |= word_in(s, kNoRoleWords);
		after_toe = strcmp(s, "toe") == 0;
		size_t sl = strlen(s);
		if (len + sl + 1 > sizeof(meaning)) return;
		memcpy(meaning + len, s, sl + 1);
		len += sl;
		++alpha_words;
	}
	// A vertebra by its level: "C7", "T12", "L3" (the joint below it, as H-Anim names it).
	if (alpha_words == 1 && len == 1 && out.side == 0) {
		for (int i = 0; i + 1 < w.count; ++i) {
			if (w.number[i] || !w.number[i + 1]) continue;
			int level = atoi(w.word[i + 1]);
			char c = w.word[i][0];
			if (c == 'c' && level >= 1 && level <= 7) out.add(SKELFIT_JOINT_VC1 - (level - 1), 3);
			if (c == 't' && level >= 1 && level <= 12) out.add(SKELFIT_JOINT_VT1 - (level - 1), 3);
			if (c == 'l' && level >= 1 && level <= 5) out.add(SKELFIT_JOINT_VL1 - (level - 1), 3);
			return;
		}
	}
	// "l" was read as the side: "L3" alone is the lumbar level, handled above only without a side word.
	if (len == 0) {
		if (out.side != 0 && w.count == 2 && w.number[1]) {
			int level = atoi(w.word[1]);
			if (level >= 1 && level <= 5 && w.word[0][0] == 'l') {
				out.side = 0;
				out.add(SKELFIT_JOINT_VL1 - (level - 1), 3);
			}
		}
		return;
	}
	// The top of the head is an end bone that has a role (Mixamo HeadTop_End, Biped HeadNub, Blender's head_end).
	static const char* const head_tops[] = {"headtop", "headtopend", "headend", "headnub",
	                                        "headtip", "skulltip",   nullptr};
	if (out.side == 0 && word_in(meaning, head_tops)) {
		out.add(SKELFIT_JOINT_SKULL_TIP, 2);
		return;
	}
	if (no_role) return;
	if (strcmp(meaning, "toe") == 0 && numbers_after_toe >= 2) return; // one phalanx of one toe (MakeHuman toe3-1)
	if (strcmp(meaning, "hipjoint") == 0) return;                      // CMU: the pelvis bone towards the hip
	if ((strcmp(meaning, "pelvis") == 0 || strcmp(meaning, "hip") == 0)) {
		if (out.side == 0) out.add(SKELFIT_JOINT_HUMANOID_ROOT, 2);            // the pelvis of the rig
		else if (strcmp(meaning, "hip") == 0) out.add(SKELFIT_JOINT_L_HIP, 2); // Biovision LeftHip
		if (out.side == 2) out.cand[0].role = mirror_role(out.cand[0].role);
		return;
	}
	for (const WordRoles& wr : kWordRoles) {
		if (strcmp(meaning, wr.word) != 0) continue;
		for (int k = 0; k < 3 && wr.role[k] != -3; ++k) {
			int32_t role = wr.role[k];
			bool sided = left_role(role);
			if (sided && out.side == 0) continue;  // a limb word without a side: no role
			if (!sided && out.side != 0) continue; // a sided axial word (pelvis.L): no role
			out.add(out.side == 2 ? mirror_role(role) : role, wr.preference[k]);
		}
		return;
	}
	// Spine words, alone or combined with each other ("UpperChest", "spine_upper").
	if (out.side == 0) {
		bool all_spine = true;
		for (int i = 0; i < w.count && all_spine; ++i) {
			const char* s = w.word[i];
			if (w.number[i] || word_in(s, kFillerWords)) continue;
			all_spine = word_in(s, kSpineWords) || strcmp(s, "upper") == 0 || strcmp(s, "lower") == 0 ||
			            strcmp(s, "mid") == 0 || strcmp(s, "middle") == 0 || s[1] == 0; // spine_a, Spine_B
		}
		if (all_spine) out.add(SKELFIT_ROLE_SPINE, 2);
	}
}

// ---- naming conventions ----

static const char* const kConventionNames[SKELFIT_CONVENTION_COUNT] = {
    "none", "generic",   "H-Anim", "CMU BVH",    "Biovision BVH", "Mixamo", "Unreal", "Unity/Godot humanoid",
    "VRM",  "MakeHuman", "Rigify", "Quaternius", "3ds Max Biped"};

struct ConventionMark {
	int32_t convention;
	const char* name; // lower case, namespace dropped; a trailing '*' matches any continuation
};
static const ConventionMark kConventionMarks[] = {
    {SKELFIT_CONVENTION_CMU, "lhipjoint"},          {SKELFIT_CONVENTION_CMU, "rhipjoint"},
    {SKELFIT_CONVENTION_CMU, "lowerback"},          {SKELFIT_CONVENTION_CMU, "lthumb"},
    {SKELFIT_CONVENTION_CMU, "leftfingerbase"},     {SKELFIT_CONVENTION_CMU, "neck1"},
    {SKELFIT_CONVENTION_BIOVISION, "leftcollar"},   {SKELFIT_CONVENTION_BIOVISION, "leftelbow"},
    {SKELFIT_CONVENTION_BIOVISION, "leftwrist"},    {SKELFIT_CONVENTION_BIOVISION, "leftknee"},
    {SKELFIT_CONVENTION_BIOVISION, "leftankle"},    {SKELFIT_CONVENTION_BIOVISION, "lefthip"},
    {SKELFIT_CONVENTION_MIXAMO, "headtop_end*"},    {SKELFIT_CONVENTION_MIXAMO, "lefthandindex1*"},
    {SKELFIT_CONVENTION_MIXAMO, "spine2*"},         {SKELFIT_CONVENTION_UNREAL, "thigh_l"},
    {SKELFIT_CONVENTION_UNREAL, "calf_l"},          {SKELFIT_CONVENTION_UNREAL, "upperarm_l"},
    {SKELFIT_CONVENTION_UNREAL, "lowerarm_l"},      {SKELFIT_CONVENTION_UNREAL, "clavicle_l"},
    {SKELFIT_CONVENTION_UNREAL, "spine_01"},        {SKELFIT_CONVENTION_UNREAL, "ball_l"},
    {SKELFIT_CONVENTION_UNITY, "leftupperleg"},     {SKELFIT_CONVENTION_UNITY, "leftlowerleg"},
    {SKELFIT_CONVENTION_UNITY, "leftupperarm"},     {SKELFIT_CONVENTION_UNITY, "leftlowerarm"},
    {SKELFIT_CONVENTION_UNITY, "upperchest"},       {SKELFIT_CONVENTION_UNITY, "lefttoes"},
    {SKELFIT_CONVENTION_MAKEHUMAN, "upperleg01.l"}, {SKELFIT_CONVENTION_MAKEHUMAN, "lowerarm01.l"},
    {SKELFIT_CONVENTION_MAKEHUMAN, "spine05"},      {SKELFIT_CONVENTION_MAKEHUMAN, "clavicle.l"},
    {SKELFIT_CONVENTION_MAKEHUMAN, "wrist.l"},      {SKELFIT_CONVENTION_RIGIFY, "upper_arm.l"},
    {SKELFIT_CONVENTION_RIGIFY, "forearm.l"},       {SKELFIT_CONVENTION_RIGIFY, "shin.l"},
    {SKELFIT_CONVENTION_RIGIFY, "spine.001"},       {SKELFIT_CONVENTION_RIGIFY, "thigh.l"},
    {SKELFIT_CONVENTION_QUATERNIUS, "upperarm.l"},  {SKELFIT_CONVENTION_QUATERNIUS, "lowerarm.l"},
    {SKELFIT_CONVENTION_QUATERNIUS, "upperleg.l"},  {SKELFIT_CONVENTION_QUATERNIUS, "lowerleg.l"},
    {SKELFIT_CONVENTION_QUATERNIUS, "abdomen"},     {SKELFIT_CONVENTION_BIPED, "bip01*"},
    {SKELFIT_CONVENTION_BIPED, "bip001*"},
};

static bool mark_matches(const char* lower, const char* mark) {
	size_t n = strlen(mark);
	if (n && mark[n - 1] == '*') return strncmp(lower, mark, n - 1) == 0;
	return strcmp(lower, mark) == 0;
}

// The convention whose marks the names carry most; VRM is Unity's names in lower camel case, Mixamo also shows by
// its namespace. GENERIC when names gave roles but no convention's marks, NONE when no name gave a role.
static int32_t detect_convention(const skelfit_user_joint* joints, size_t count, size_t roles_from_names) {
	if (roles_from_names == 0) return SKELFIT_CONVENTION_NONE;
	int score[SKELFIT_CONVENTION_COUNT] = {};
	int vrm_case = 0;
	for (size_t i = 0; i < count; ++i) {
		const char* name = joints[i].name;
		if (!name || joints[i].role != SKELFIT_ROLE_FROM_NAME) continue;
		if (strncmp(name, "mixamorig", 9) == 0) score[SKELFIT_CONVENTION_MIXAMO] += 2;
		if (hanim_role(name) != SKELFIT_ROLE_FROM_NAME) score[SKELFIT_CONVENTION_HANIM] += 1;
		const char* start = name;
		for (const char* p = name; *p; ++p)
			if (*p == ':' || *p == '|') start = p + 1;
		char lower[64];
		size_t n = 0;
		for (; start[n] && n + 1 < sizeof(lower); ++n) lower[n] = ascii_lower(start[n]);
		lower[n] = 0;
		for (const ConventionMark& m : kConventionMarks) {
			if (!mark_matches(lower, m.name)) continue;
			score[m.convention] += 1;
			if (m.convention == SKELFIT_CONVENTION_UNITY && start[0] >= 'a' && start[0] <= 'z') ++vrm_case;
		}
	}
	int32_t best = SKELFIT_CONVENTION_GENERIC;
	for (int32_t c = SKELFIT_CONVENTION_HANIM; c < SKELFIT_CONVENTION_COUNT; ++c)
		if (score[c] > score[best] || (best == SKELFIT_CONVENTION_GENERIC && score[c] > 0 && score[c] >= 1))
			if (score[c] > (best == SKELFIT_CONVENTION_GENERIC ? 0 : score[best])) best = c;
	if (best == SKELFIT_CONVENTION_UNITY && vrm_case * 2 > score[SKELFIT_CONVENTION_UNITY])
		best = SKELFIT_CONVENTION_VRM;
	return best;
}

// ---- roles from the hierarchy ----

// One joint as the adaption sees it.
struct AdaptJoint {
	Vec3 p;         // given rest position
	int32_t parent; // -1 root
	int32_t depth;  // number of ancestors (0 without hierarchy)
	int32_t role;   // resolved role
	NameClass cls;  // candidates from the name (or the caller's role)
	double order;   // proximal -> distal order key on its chain
	double height;  // without hierarchy: along the up the limbs give
	Vec3 out;       // placed position
	bool placed;
	float confidence;
	uint32_t flags;
	int32_t anchor;
};

static const int32_t kChainFirst[4] = {SKELFIT_JOINT_L_HIP, SKELFIT_JOINT_R_HIP, SKELFIT_JOINT_L_STERNOCLAVICULAR,
                                       SKELFIT_JOINT_R_STERNOCLAVICULAR};
static const int kChainLength[4] = {4, 4, 5, 5};

// The joints of one chain in proximal -> distal order get strictly increasing roles, each one of its candidates
// or none, with the largest sum of preferences (ties: the more proximal joint takes the role). This is what tells
// CMU's LeftShoulder (above a LeftArm: the clavicle) from Biovision's (below a LeftCollar: the shoulder).
static bool assign_chain_roles(Arena& arena, AdaptJoint* joints, size_t count, int chain, bool hierarchy) {
	Buf<uint32_t> members(arena);
	for (size_t i = 0; i < count; ++i) {
		const NameClass& c = joints[i].cls;
		for (int k = 0; k < c.count; ++k)
			if (chain_of(c.cand[k].role) == chain) {
				if (!members.push_back(uint32_t(i))) return false;
				break;
			}
	}
	size_t n = members.size();
	if (n == 0) return true;
	if (!hierarchy) {
		// Without hierarchy: proximal is far from the chain's distal end (the joints that can be its most distal
		// role: a hand, a foot), whatever the pose; a hand is as far from the spine as its shoulder can be.
		int top = -1;
		Vec3 end;
		int ends = 0;
		for (size_t m = 0; m < n; ++m) {
			const NameClass& c = joints[members[m]].cls;
			for (int k = 0; k < c.count; ++k) {
				if (chain_of(c.cand[k].role) != chain) continue;
				int rank = chain_rank(c.cand[k].role);
				if (rank > top) top = rank, end = Vec3(), ends = 0;
				if (rank == top) end += joints[members[m]].p, ++ends;
			}
		}
		end = end * (1.0 / ends);
		for (size_t m = 0; m < n; ++m) joints[members[m]].order = -distance(joints[members[m]].p, end);
	}
	std::sort(members.begin(), members.end(), [&](uint32_t a, uint32_t b) {
		return joints[a].order < joints[b].order || (joints[a].order == joints[b].order && a < b);
	});
	const int R = kChainLength[chain];
	// best[i][r]: best score of members[i..n) given that every role used there is > r - 1 (r = lowest allowed).
	Buf<double> best(arena);
	Buf<int8_t> pick(arena);
	if (!best.resize((n + 1) * size_t(R + 1)) || !pick.resize(n * size_t(R + 1))) return false;
	for (size_t i = n; i-- > 0;) {
		const NameClass& c = joints[members[i]].cls;
		for (int r = R; r >= 0; --r) {
			double score = best[(i + 1) * size_t(R + 1) + size_t(r)]; // this joint gets no role
			int8_t chosen = -1;
			for (int k = 0; k < c.count; ++k) {
				if (chain_of(c.cand[k].role) != chain) continue;
				int rank = chain_rank(c.cand[k].role);
				if (rank < r) continue;
				// A small bonus for the proximal joint decides ties (upperarm01 before upperarm02).
				double s =
				    c.cand[k].preference + 1e-3 * double(n - i) + best[(i + 1) * size_t(R + 1) + size_t(rank + 1)];
				if (s > score) {
					score = s;
					chosen = int8_t(rank);
				}
			}
			best[i * size_t(R + 1) + size_t(r)] = score;
			pick[i * size_t(R + 1) + size_t(r)] = chosen;
		}
	}
	int r = 0;
	for (size_t i = 0; i < n; ++i) {
		int8_t chosen = pick[i * size_t(R + 1) + size_t(r)];
		AdaptJoint& j = joints[members[i]];
		if (chosen < 0) {
			j.role = SKELFIT_ROLE_NONE;
			continue;
		}
		j.role = kChainFirst[chain] + chosen;
		r = chosen + 1;
	}
	return true;
}

// ---- frames ----

// A skeleton's body frame from the roles both skeletons have: left from the hips and shoulders (else knees,
// ankles, clavicles), up from the joints below the waist to those above it. columns: left, up, front.
struct BodyFrame {
	Vec3 left, up, front;
	Vec3 centre;
	bool ok = false;
};

static BodyFrame skeleton_frame(const Vec3* at, const bool* has) {
	BodyFrame f;
	static const int32_t pairs[][2] = {{SKELFIT_JOINT_L_HIP, SKELFIT_JOINT_R_HIP},
	                                   {SKELFIT_JOINT_L_SHOULDER, SKELFIT_JOINT_R_SHOULDER},
	                                   {SKELFIT_JOINT_L_KNEE, SKELFIT_JOINT_R_KNEE},
	                                   {SKELFIT_JOINT_L_TALOCRURAL, SKELFIT_JOINT_R_TALOCRURAL},
	                                   {SKELFIT_JOINT_L_STERNOCLAVICULAR, SKELFIT_JOINT_R_STERNOCLAVICULAR},
	                                   {SKELFIT_JOINT_L_ELBOW, SKELFIT_JOINT_R_ELBOW}};
	Vec3 left;
	int used = 0;
	for (const auto& pr : pairs) {
		if (!has[pr[0]] || !has[pr[1]]) continue;
		if (used >= 2) break; // the two most reliable pairs available
		left += normalize(at[pr[0]] - at[pr[1]]);
		++used;
	}
	static const int32_t lower[] = {SKELFIT_JOINT_L_TALOCRURAL, SKELFIT_JOINT_R_TALOCRURAL, SKELFIT_JOINT_L_KNEE,
	                                SKELFIT_JOINT_R_KNEE,       SKELFIT_JOINT_L_HIP,        SKELFIT_JOINT_R_HIP,
	                                SKELFIT_JOINT_HUMANOID_ROOT};
	static const int32_t upper[] = {
	    SKELFIT_JOINT_SKULL_TIP,         SKELFIT_JOINT_SKULLBASE,  SKELFIT_JOINT_VC7,
	    SKELFIT_JOINT_L_SHOULDER,        SKELFIT_JOINT_R_SHOULDER, SKELFIT_JOINT_L_STERNOCLAVICULAR,
	    SKELFIT_JOINT_R_STERNOCLAVICULAR};
	Vec3 lo, hi;
	int nlo = 0, nhi = 0;
	for (int32_t id : lower)
		if (has[id]) lo += at[id], ++nlo;
	for (int32_t id : upper)
		if (has[id]) hi += at[id], ++nhi;
	if (used == 0 || nlo == 0 || nhi == 0) return f;
	lo = lo * (1.0 / nlo);
	hi = hi * (1.0 / nhi);
	Vec3 up = hi - lo;
	left = normalize(left);
	up = up - left * dot(up, left);
	if (!(length(up) > 1e-12 * (length(hi) + length(lo) + 1e-30))) return f;
	f.left = left;
	f.up = normalize(up);
	f.front = cross(f.left, f.up);
	f.centre = (lo + hi) * 0.5;
	f.ok = true;
	return f;
}

struct Similarity {
	Mat3 rotation; // source -> target
	double scale = 1;
	Vec3 translation;
	Vec3 up_src, up_dst; // the two frames' up axes
	Vec3 apply(Vec3 p) const {
		return rotation * p * scale + translation;
	}
};

static Mat3 mat_mul(const Mat3& a, const Mat3& b) {
	Mat3 r;
	for (int i = 0; i < 3; ++i)
		for (int j = 0; j < 3; ++j) r.m[i][j] = a.m[i][0] * b.m[0][j] + a.m[i][1] * b.m[1][j] + a.m[i][2] * b.m[2][j];
	return r;
}
static Mat3 mat_from_columns(Vec3 a, Vec3 b, Vec3 c) {
	Mat3 r;
	for (int i = 0; i < 3; ++i) {
		r.m[i][0] = a[i];
		r.m[i][1] = b[i];
		r.m[i][2] = c[i];
	}
	return r;
}
static Mat3 mat_transpose(const Mat3& a) {
	Mat3 r;
	for (int i = 0; i < 3; ++i)
		for (int j = 0; j < 3; ++j) r.m[i][j] = a.m[j][i];
	return r;
}
// The smallest rotation taking unit vector a onto unit vector b (Rodrigues); opposite vectors turn about an
// axis perpendicular to a.
static Mat3 rotation_between(Vec3 a, Vec3 b) {
	Vec3 v = cross(a, b);
	double c = dot(a, b), s = length(v);
	if (s < 1e-12) {
		if (c > 0) return Mat3::identity();
		Vec3 axis = normalize(cross(a, fabs(a.x) < 0.9 ? Vec3(1, 0, 0) : Vec3(0, 1, 0)));
		Mat3 r; // 180 degrees about axis: 2 axis axis^T - I
		for (int i = 0; i < 3; ++i)
			for (int j = 0; j < 3; ++j) r.m[i][j] = 2 * axis[i] * axis[j] - (i == j ? 1 : 0);
		return r;
	}
	Vec3 k = v * (1.0 / s);
	double t = 1 - c;
	Mat3 r;
	r.m[0][0] = c + k.x * k.x * t;
	r.m[0][1] = k.x * k.y * t - k.z * s;
	r.m[0][2] = k.x * k.z * t + k.y * s;
	r.m[1][0] = k.y * k.x * t + k.z * s;
	r.m[1][1] = c + k.y * k.y * t;
	r.m[1][2] = k.y * k.z * t - k.x * s;
	r.m[2][0] = k.z * k.x * t - k.y * s;
	r.m[2][1] = k.z * k.y * t + k.x * s;
	r.m[2][2] = c + k.z * k.z * t;
	return r;
}

// The length of a limb made of the role joints first, first+1, ... first+n-1, or 0 when one is missing.
static double limb_length(const Vec3* at, const bool* has, int32_t first, int n) {
	double total = 0;
	for (int k = 0; k + 1 < n; ++k) {
		if (!has[first + k] || !has[first + k + 1]) return 0;
		total += distance(at[first + k], at[first + k + 1]);
	}
	return total;
}

// Source -> mesh: rotation between the body frames, scale from the legs (hip-knee-ankle) of the sides both
// have, else the arms, else the frames' spans; translation matching the frames' centres.
// A frame turned so that its up is `up` (unit), left kept as near as it can be.
static void set_up(BodyFrame& f, Vec3 up) {
	f.up = up;
	Vec3 left = f.left - up * dot(f.left, up);
	if (length(left) < 1e-9) left = any_orthogonal(up);
	f.left = normalize(left);
	f.front = cross(f.left, f.up);
}

// The coordinate axis nearest a skeleton's own up, where it lies within 25 degrees of it: skeletons are authored
// with an axis up (+Y in BVH, +Z in 3ds Max), and a rest pose that leans (CMU's: 5.5 degrees from its head over
// its ankles) must not tilt the motion by as much.
static Vec3 snapped_up(Vec3 up) {
	for (int k = 0; k < 3; ++k)
		for (double sign : {1.0, -1.0}) {
			Vec3 axis;
			axis[k] = sign;
			if (dot(axis, up) > cos(25.0 * kPi / 180)) return axis;
		}
	return up;
}

// Source -> mesh. Up: the caller's (skelfit_adapt_options), else the source's own, snapped to an axis; for the
// mesh, the fit's up (the gravity the resting plane gave), else the fitted joints'.
static bool skeleton_similarity(const Vec3* src, const bool* src_has, const Vec3* dst, const Vec3* src_up,
                                const Vec3* dst_up, Similarity& out) {
	// Both frames from the roles the source has, so that the two stand for the same landmarks.
	BodyFrame a = skeleton_frame(src, src_has), b = skeleton_frame(dst, src_has);
	if (!a.ok || !b.ok) return false;
	set_up(a, src_up ? *src_up : snapped_up(a.up));
	if (dst_up) set_up(b, *dst_up);
	out.rotation =
	    mat_mul(mat_from_columns(b.left, b.up, b.front), mat_transpose(mat_from_columns(a.left, a.up, a.front)));
	double ls = 0, ld = 0;
	const int32_t firsts[4][2] = {{SKELFIT_JOINT_L_HIP, 3},
	                              {SKELFIT_JOINT_R_HIP, 3},
	                              {SKELFIT_JOINT_L_SHOULDER, 3},
	                              {SKELFIT_JOINT_R_SHOULDER, 3}};
	for (int pass = 0; pass < 2 && ls <= 0; ++pass)
		for (int k = 2 * pass; k < 2 * pass + 2; ++k) {
			double s = limb_length(src, src_has, firsts[k][0], firsts[k][1]);
			if (s <= 0) continue;
			ls += s;
			ld += limb_length(dst, src_has, firsts[k][0], firsts[k][1]);
		}
	if (!(ls > 0)) { // no whole limb: the spans of the two landmark sets about their frames' centres
		ld = 0;
		for (int i = 0; i < SKELFIT_JOINT_COUNT; ++i)
			if (src_has[i]) ls += distance(src[i], a.centre), ld += distance(dst[i], b.centre);
	}
	if (!(ls > 0) || !(ld > 0)) return false;
	out.scale = ld / ls;
	out.up_src = a.up;
	out.up_dst = b.up;
	out.translation = b.centre - out.rotation * a.centre * out.scale;
	return true;
}

// ---- placement ----

// The fitted spinal column as a polyline from humanoid_root up through vl5 ... vc1 and skullbase to skull_tip,
// with the arc length at each joint; level(id) is a joint's index on it, -1 when not on it.
struct Column {
	Vec3 p[SKELFIT_JOINT_COUNT];
	double arc[SKELFIT_JOINT_COUNT];
	int n = 0;
	static int level(int32_t role) {
		if (role == SKELFIT_JOINT_HUMANOID_ROOT) return 0;
		if (role >= SKELFIT_JOINT_VL5 && role <= SKELFIT_JOINT_SKULL_TIP) return role - SKELFIT_JOINT_VL5 + 1;
		return -1;
	}
	// The point at arc length s (clamped to the ends, extrapolated along the first or last segment beyond them).
	Vec3 at_arc(double s) const {
		if (s <= arc[0]) return p[0] + normalize(p[1] - p[0]) * (s - arc[0]);
		for (int i = 1; i < n; ++i)
			if (s <= arc[i]) {
				double seg = arc[i] - arc[i - 1];
				return lerp(p[i - 1], p[i], seg > 0 ? (s - arc[i - 1]) / seg : 0);
			}
		return p[n - 1] + normalize(p[n - 1] - p[n - 2]) * (s - arc[n - 1]);
	}
};

static void build_column(const skelfit_joint* fitted, Column& c) {
	c.n = 0;
	for (int32_t id = 0; id < SKELFIT_JOINT_COUNT; ++id) {
		int lv = Column::level(id);
		if (lv < 0) continue;
		const float* q = fitted[id].position;
		c.p[lv] = Vec3(q[0], q[1], q[2]);
		c.n = std::max(c.n, lv + 1);
	}
	c.arc[0] = 0;
	for (int i = 1; i < c.n; ++i) c.arc[i] = c.arc[i - 1] + distance(c.p[i - 1], c.p[i]);
}

// A spine joint of unknown level: between the nearest joints of known level below (an ancestor) and above (a
// descendant through spine joints), at the same fraction of the given chain's length on the fitted column. With
// no known level above: at the same fraction of the hips-to-shoulders height, measured from the one below.
static bool place_spine_joint(AdaptJoint* js, size_t count, size_t i, const Column& col, const Similarity& sim,
                              const Vec3* src_role, const bool* src_has, const Vec3* dst_role, bool hierarchy) {
	AdaptJoint& j = js[i];
	// Below: the nearest ancestor of known level. Without hierarchy neither exists: the height rule below.
	int32_t below = -1, above = -1;
	double s_below = 0, s_above = 0; // chain arc lengths from j
	if (hierarchy) {
		double s = 0;
		for (int32_t k = j.parent, prev = int32_t(i); k >= 0; prev = k, k = js[k].parent) {
			s += distance(js[prev].p, js[k].p);
			if (Column::level(js[k].role) >= 0) {
				below = k;
				s_below = s;
				break;
			}
		}
		// Above: the first descendant of known level reached through spine joints only (breadth first).
		double best = 1e300;
		for (size_t k = 0; k < count; ++k) {
			if (Column::level(js[k].role) < 0) continue;
			double len = 0;
			bool through = false;
			for (int32_t a = int32_t(k), steps = 0; a >= 0 && steps < int32_t(count); a = js[a].parent, ++steps) {
				int32_t pa = js[a].parent;
				if (pa < 0) break;
				len += distance(js[a].p, js[pa].p);
				if (size_t(pa) == i) {
					through = true;
					break;
				}
				if (js[pa].role != SKELFIT_ROLE_SPINE) break;
			}
			if (through && len < best && (below < 0 || Column::level(js[k].role) > Column::level(js[below].role))) {
				best = len;
				above = int32_t(k);
				s_above = len;
			}
		}
	}
	if (!hierarchy) {
		// The nearest joints of known level below and above along the skeleton's up; the fraction of height.
		double h = dot(j.p, sim.up_src), hb = -1e300, ha = 1e300;
		for (size_t k = 0; k < count; ++k) {
			if (Column::level(js[k].role) < 0) continue;
			double hk = dot(js[k].p, sim.up_src);
			if (hk <= h && hk > hb) hb = hk, below = int32_t(k);
			if (hk >= h && hk < ha) ha = hk, above = int32_t(k);
		}
		if (below >= 0 && above >= 0 && ha > hb) {
			s_below = h - hb;
			s_above = ha - h;
		} else {
			below = above = -1;
		}
	}
	if (below >= 0 && above >= 0 && Column::level(js[above].role) > Column::level(js[below].role)) {
		int lb = Column::level(js[below].role), la = Column::level(js[above].role);
		double t = s_below / (s_below + s_above);
		j.out = col.at_arc(col.arc[lb] + t * (col.arc[la] - col.arc[lb]));
		j.confidence = 0.5f * (js[below].confidence + js[above].confidence);
		j.flags = SKELFIT_ADAPT_FLAG_SPINE;
		j.placed = true;
		return true;
	}
	// Height fractions between the hips and the shoulders, both skeletons.
	bool hips = src_has[SKELFIT_JOINT_L_HIP] && src_has[SKELFIT_JOINT_R_HIP];
	bool shoulders = src_has[SKELFIT_JOINT_L_SHOULDER] && src_has[SKELFIT_JOINT_R_SHOULDER];
	if (!hips || !shoulders) return false;
	Vec3 up_dst = sim.up_dst, up_src = sim.up_src;
	double h0 = dot(src_role[SKELFIT_JOINT_L_HIP] + src_role[SKELFIT_JOINT_R_HIP], up_src) * 0.5;
	double h1 = dot(src_role[SKELFIT_JOINT_L_SHOULDER] + src_role[SKELFIT_JOINT_R_SHOULDER], up_src) * 0.5;
	double d0 = dot(dst_role[SKELFIT_JOINT_L_HIP] + dst_role[SKELFIT_JOINT_R_HIP], up_dst) * 0.5;
	double d1 = dot(dst_role[SKELFIT_JOINT_L_SHOULDER] + dst_role[SKELFIT_JOINT_R_SHOULDER], up_dst) * 0.5;
	if (!(fabs(h1 - h0) > 0) || !(fabs(d1 - d0) > 0)) return false;
	double u = (dot(j.p, up_src) - h0) / (h1 - h0);
	double target = d0 + u * (d1 - d0);
	// The column point at that height (the column rises monotonically in a standing body; first crossing).
	Vec3 q;
	if (target <= dot(col.p[0], up_dst)) {
		q = col.p[0] + up_dst * (target - dot(col.p[0], up_dst));
	} else {
		q = col.p[col.n - 1] + up_dst * (target - dot(col.p[col.n - 1], up_dst));
		for (int k = 1; k < col.n; ++k) {
			double a = dot(col.p[k - 1], up_dst), b = dot(col.p[k], up_dst);
			if (target >= a && target <= b && b > a) {
				q = lerp(col.p[k - 1], col.p[k], (target - a) / (b - a));
				break;
			}
		}
	}
	j.out = q;
	j.confidence = 0.4f;
	j.flags = SKELFIT_ADAPT_FLAG_SPINE;
	j.placed = true;
	return true;
}

// A joint without a role: rigid with its anchor A (the nearest placed ancestor; without hierarchy the nearest
// placed joint), turned and scaled with a segment of A: the one from A to a placed descendant when the joint lies
// on the way to it (a twist joint mid-bone), else the one into A from its placed parent (fingers under the wrist),
// else the skeleton's similarity.
static void place_rigid_joint(AdaptJoint* js, size_t count, size_t i, const Similarity& sim, bool hierarchy,
                              const int32_t* role_index) {
	AdaptJoint& j = js[i];
	int32_t anchor = -1;
	if (hierarchy) {
		for (int32_t k = j.parent; k >= 0; k = js[k].parent)
			if (js[k].placed && !(js[k].flags & SKELFIT_ADAPT_FLAG_RIGID) &&
			    !(js[k].flags & SKELFIT_ADAPT_FLAG_GLOBAL)) {
				anchor = k;
				break;
			}
	} else {
		double best = 1e300;
		for (size_t k = 0; k < count; ++k)
			if (k != i && js[k].placed && (js[k].flags & (SKELFIT_ADAPT_FLAG_ROLE | SKELFIT_ADAPT_FLAG_SPINE))) {
				double d = distance(js[k].p, j.p);
				if (d < best) best = d, anchor = int32_t(k);
			}
	}
	j.placed = true;
	if (anchor < 0) {
		j.out = sim.apply(j.p);
		j.flags = SKELFIT_ADAPT_FLAG_GLOBAL;
		j.confidence = 0.3f;
		return;
	}
	const AdaptJoint& a = js[anchor];
	int32_t other = -1; // the other end of the segment
	bool outgoing = false;
	if (hierarchy) {
		// A placed descendant of j (nearest in the chain below it): j lies on the segment anchor -> it.
		double best = 1e300;
		for (size_t k = 0; k < count; ++k) {
			if (!js[k].placed || !(js[k].flags & (SKELFIT_ADAPT_FLAG_ROLE | SKELFIT_ADAPT_FLAG_SPINE))) continue;
			int steps = 0;
			int32_t b = js[k].parent;
			for (; b >= 0 && size_t(b) != i && steps < int(count); b = js[b].parent, ++steps)
				if (js[b].flags & (SKELFIT_ADAPT_FLAG_ROLE | SKELFIT_ADAPT_FLAG_SPINE)) break;
			if (b < 0 || size_t(b) != i) continue;
			double d = distance(js[k].p, j.p);
			if (d < best) best = d, other = int32_t(k), outgoing = true;
		}
		if (other < 0)
			for (int32_t k = a.parent; k >= 0; k = js[k].parent)
				if (js[k].flags & (SKELFIT_ADAPT_FLAG_ROLE | SKELFIT_ADAPT_FLAG_SPINE)) {
					other = k;
					break;
				}
	} else if (a.role >= 0 && a.role < SKELFIT_JOINT_COUNT) {
		// The anatomical segments at the anchor's role that the skeleton has (into it from the nearest ancestor role,
		// out of it to a child role): the one whose direction is closest to the joint's (a twist joint of the thigh
		// goes with hip -> knee, a finger with elbow -> wrist).
		double best = -2;
		Vec3 dir = normalize(j.p - a.p);
		for (int32_t r = kJoints[a.role].parent; r >= 0; r = kJoints[r].parent)
			if (role_index[r] >= 0) {
				best = dot(normalize(a.p - js[role_index[r]].p), dir);
				other = role_index[r];
				break;
			}
		for (int32_t r = 0; r < SKELFIT_JOINT_COUNT; ++r) {
			if (kJoints[r].parent != a.role || role_index[r] < 0) continue;
			double c = dot(normalize(js[role_index[r]].p - a.p), dir);
			if (c > best) best = c, other = role_index[r], outgoing = true;
		}
	}
	Mat3 rot = sim.rotation;
	double scale = sim.scale;
	if (other >= 0) {
		const AdaptJoint& o = js[other];
		Vec3 ds = outgoing ? o.p - a.p : a.p - o.p, dd = outgoing ? o.out - a.out : a.out - o.out;
		double ls = length(ds), ld = length(dd);
		if (ls > 1e-9 * (length(a.p) + 1e-30) && ld > 0) {
			Vec3 turned = normalize(sim.rotation * ds);
			rot = mat_mul(rotation_between(turned, normalize(dd)), sim.rotation);
			scale = ld / ls;
		}
	}
	j.out = a.out + rot * (j.p - a.p) * scale;
	j.anchor = anchor;
	j.flags = SKELFIT_ADAPT_FLAG_RIGID;
	j.confidence = a.confidence;
}

// The parents as given: in range and without cycles. Depth of every joint.
static bool hierarchy_depths(AdaptJoint* js, size_t count, bool& any_parent) {
	any_parent = false;
	for (size_t i = 0; i < count; ++i) {
		if (js[i].parent < -1 || js[i].parent >= int64_t(count) || js[i].parent == int32_t(i)) return false;
		any_parent |= js[i].parent >= 0;
	}
	for (size_t i = 0; i < count; ++i) {
		int32_t d = 0;
		for (int32_t k = js[i].parent; k >= 0; k = js[k].parent)
			if (++d > int32_t(count)) return false; // a cycle
		js[i].depth = d;
	}
	return true;
}

static int32_t adapt_fail(skelfit_adapt_report* report, int32_t status, const char* message) {
	if (report) {
		report->status = status;
		snprintf(report->message, sizeof(report->message), "%s", message ? message : skelfit_status_string(status));
	}
	return status;
}

static int32_t read_adapt_options(const skelfit_adapt_options* in, skelfit_adapt_options& out) {
	const size_t known[] = {offsetof(skelfit_adapt_options, names), offsetof(skelfit_adapt_options, allocator),
	                        offsetof(skelfit_adapt_options, skeleton_up), sizeof(skelfit_adapt_options)};
	int32_t st =
	    read_versioned(in, in ? in->struct_size : 0, sizeof(out), alignof(skelfit_adapt_options), known, 4, &out);
	if (st != SKELFIT_OK || !in) return st;
	if (out.flags & ~uint32_t(SKELFIT_ADAPT_SEED_FIT)) return SKELFIT_ERROR_INVALID_OPTIONS;
	if (!finite3(out.skeleton_up) || !finite3(out.mesh_up)) return SKELFIT_ERROR_NON_FINITE;
	if ((out.allocator.allocate == nullptr) != (out.allocator.deallocate == nullptr))
		return SKELFIT_ERROR_INVALID_OPTIONS;
	if (out.name_count && !out.names) return SKELFIT_ERROR_NULL_ARGUMENT;
	return SKELFIT_OK;
}

static bool valid_role(int32_t role) {
	return role == SKELFIT_ROLE_NONE || role == SKELFIT_ROLE_SPINE || (role >= 0 && role < SKELFIT_JOINT_COUNT);
}

// Roles of every joint: the caller's, else the caller's table, else the name's candidates settled on each chain by
// the hierarchy; one joint per role. Returns the number of roles that came from names.
static int32_t resolve_roles(Arena& arena, AdaptJoint* js, const skelfit_user_joint* in, size_t count,
                             const skelfit_adapt_options& opt, bool hierarchy, size_t& from_names, char* message,
                             size_t message_size) {
	from_names = 0;
	for (size_t i = 0; i < count; ++i) {
		AdaptJoint& j = js[i];
		int32_t role = in[i].role;
		const char* name = in[i].name;
		if (role == SKELFIT_ROLE_FROM_NAME && name) {
			for (size_t k = 0; k < opt.name_count; ++k)
				if (opt.names[k].name && strcmp(opt.names[k].name, name) == 0) {
					role = opt.names[k].role;
					if (!valid_role(role)) {
						snprintf(message, message_size, "the name table gives '%.60s' an unknown role %d", name, role);
						return SKELFIT_ERROR_INVALID_SKELETON;
					}
					break;
				}
		}
		if (role == SKELFIT_ROLE_FROM_NAME) {
			classify_name(name, j.cls);
			j.role = SKELFIT_ROLE_NONE;
			for (int k = 0; k < j.cls.count; ++k)
				if (chain_of(j.cls.cand[k].role) < 0 && (k == 0 || j.cls.cand[k].preference > j.cls.cand[0].preference))
					j.role = j.cls.cand[k].role; // axial roles: settled below
			if (j.cls.count) ++from_names;
		} else {
			if (!valid_role(role)) {
				snprintf(message, message_size, "joint %zu has an unknown role %d", i, role);
				return SKELFIT_ERROR_INVALID_SKELETON;
			}
			j.role = role;
			j.cls = NameClass();
			if (chain_of(role) >= 0) j.cls.add(role, 100); // a given limb role stays on its chain
			for (size_t k = 0; k < i && role >= 0 && role < SKELFIT_JOINT_COUNT; ++k)
				if (in[k].role == role) {
					snprintf(message, message_size, "joints %zu and %zu are both given the role %s", k, i,
					         kJoints[role].name);
					return SKELFIT_ERROR_INVALID_SKELETON;
				}
		}
	}
	// Proximal -> distal order on a chain: depth in the hierarchy; without one, distance from the nearest joint of
	// the body's axis (pelvis, spine, neck, head by name): a hand is farther out than its elbow in any standing pose.
	Vec3 centroid;
	for (size_t i = 0; i < count; ++i) centroid += js[i].p * (1.0 / double(count));
	for (size_t i = 0; i < count; ++i) {
		if (hierarchy) {
			js[i].order = double(js[i].depth);
			continue;
		}
		double best = -1;
		for (size_t k = 0; k < count; ++k) {
			int32_t r = js[k].role;
			bool axial = r == SKELFIT_ROLE_SPINE || Column::level(r) >= 0 || r == SKELFIT_JOINT_SACROILIAC;
			if (!axial || k == i) continue;
			double d = distance(js[i].p, js[k].p);
			if (best < 0 || d < best) best = d;
		}
		js[i].order = best >= 0 ? best : distance(js[i].p, centroid);
	}
	for (int chain = 0; chain < 4; ++chain)
		if (!assign_chain_roles(arena, js, count, chain, hierarchy)) return SKELFIT_ERROR_OUT_OF_MEMORY;
	// Axial roles from names: one joint each, the most proximal wins (in the hierarchy; without one the lowest along
	// the up the legs and arms give); a second neck is a spine joint (CMU Neck1, UE5 neck_02), other repeats lose
	// their role.
	if (!hierarchy) {
		Vec3 lower, upper;
		int nl = 0, nu = 0;
		for (size_t i = 0; i < count; ++i) {
			int c = chain_of(js[i].role);
			if (c == 0 || c == 1) lower += js[i].p, ++nl;
			if ((c == 2 || c == 3) && chain_rank(js[i].role) <= 2) upper += js[i].p, ++nu;
		}
		Vec3 up = nl && nu ? normalize(upper * (1.0 / nu) - lower * (1.0 / nl)) : Vec3();
		for (size_t i = 0; i < count; ++i) {
			js[i].height = dot(js[i].p, up);
			if (chain_of(js[i].role) < 0) js[i].order = js[i].height;
		}
	}
	int32_t owner[SKELFIT_JOINT_COUNT];
	for (int32_t& o : owner) o = -1;
	for (size_t i = 0; i < count; ++i) {
		int32_t r = js[i].role;
		if (r < 0 || r >= SKELFIT_JOINT_COUNT) continue;
		bool given = in[i].role != SKELFIT_ROLE_FROM_NAME;
		int32_t o = owner[r];
		if (o < 0) {
			owner[r] = int32_t(i);
			continue;
		}
		bool o_given = in[o].role != SKELFIT_ROLE_FROM_NAME;
		if (given && o_given) {
			snprintf(message, message_size, "joints %d and %zu are both given the role %s", o, i, kJoints[r].name);
			return SKELFIT_ERROR_INVALID_SKELETON;
		}
		bool keep_old = o_given || (!given && (js[o].order < js[i].order || (js[o].order == js[i].order)));
		size_t loser = keep_old ? i : size_t(o);
		if (!keep_old) owner[r] = int32_t(i);
		js[loser].role = r == SKELFIT_JOINT_VC7 ? SKELFIT_ROLE_SPINE : SKELFIT_ROLE_NONE;
	}
	// No neck by name (Rigify's spine.004): the first spine joint above where the arms branch off (the clavicles'
	// parent; without hierarchy, the lowest spine joint above the clavicles, else the shoulders). No head either
	// (a metarig's last spine.005): the top of the spine chain above that neck.
	if (owner[SKELFIT_JOINT_VC7] < 0) {
		int32_t neck = -1;
		int32_t arm_roots[2] = {owner[SKELFIT_JOINT_L_STERNOCLAVICULAR], owner[SKELFIT_JOINT_R_STERNOCLAVICULAR]};
		if (arm_roots[0] < 0) arm_roots[0] = owner[SKELFIT_JOINT_L_SHOULDER];
		if (arm_roots[1] < 0) arm_roots[1] = owner[SKELFIT_JOINT_R_SHOULDER];
		for (size_t i = 0; i < count && neck < 0; ++i) {
			if (js[i].role != SKELFIT_ROLE_SPINE) continue;
			for (int32_t root : arm_roots) {
				if (root < 0) continue;
				bool above =
				    hierarchy ? (js[i].parent >= 0 && js[i].parent == js[root].parent) : js[i].height > js[root].height;
				if (above && (neck < 0 || js[i].order < js[neck].order)) neck = int32_t(i);
			}
		}
		if (neck >= 0) {
			js[neck].role = SKELFIT_JOINT_VC7;
			owner[SKELFIT_JOINT_VC7] = neck;
			if (owner[SKELFIT_JOINT_SKULLBASE] < 0) {
				// The top of the chain: the spine joint above the neck with the greatest order (depth or height).
				int32_t top = -1;
				for (size_t i = 0; i < count; ++i) {
					if (js[i].role != SKELFIT_ROLE_SPINE || js[i].order <= js[neck].order) continue;
					bool descends = !hierarchy;
					for (int32_t k = js[i].parent; k >= 0 && hierarchy; k = js[k].parent)
						if (k == neck) descends = true;
					if (descends && (top < 0 || js[i].order > js[top].order)) top = int32_t(i);
				}
				if (top >= 0) {
					js[top].role = SKELFIT_JOINT_SKULLBASE;
					owner[SKELFIT_JOINT_SKULLBASE] = top;
				}
			}
		}
	}
	// No pelvis by name (Rigify's "spine", MakeHuman's spine05): the spine joint nearest the middle of the hips
	// stands for it (without both hips: the most proximal spine joint).
	if (owner[SKELFIT_JOINT_HUMANOID_ROOT] < 0) {
		int32_t lh = -1, rh = -1, best = -1;
		for (size_t i = 0; i < count; ++i) {
			if (js[i].role == SKELFIT_JOINT_L_HIP) lh = int32_t(i);
			if (js[i].role == SKELFIT_JOINT_R_HIP) rh = int32_t(i);
		}
		Vec3 mid = lh >= 0 && rh >= 0 ? (js[lh].p + js[rh].p) * 0.5 : Vec3();
		double best_key = 0;
		for (size_t i = 0; i < count; ++i) {
			if (js[i].role != SKELFIT_ROLE_SPINE || in[i].role != SKELFIT_ROLE_FROM_NAME) continue;
			double key = lh >= 0 && rh >= 0 ? distance(js[i].p, mid) : js[i].order;
			if (best < 0 || key < best_key) best = int32_t(i), best_key = key;
		}
		if (best >= 0) js[best].role = SKELFIT_JOINT_HUMANOID_ROOT;
	}
	return SKELFIT_OK;
}

// The caller's joints as the adaption sees them, with their roles (names, table, hierarchy). On failure the status
// and `message`.
static int32_t skeleton_roles(Arena& arena, const skelfit_user_joint* in, size_t count,
                              const skelfit_adapt_options& opt, Buf<AdaptJoint>& buf, bool& hierarchy,
                              size_t& from_names, char* message, size_t message_size) {
	if (!buf.resize(count)) return SKELFIT_ERROR_OUT_OF_MEMORY;
	AdaptJoint* js = buf.data;
	for (size_t i = 0; i < count; ++i) {
		js[i].p = Vec3(in[i].position[0], in[i].position[1], in[i].position[2]);
		js[i].parent = in[i].parent;
		js[i].anchor = -1;
		js[i].role = SKELFIT_ROLE_NONE;
	}
	if (!hierarchy_depths(js, count, hierarchy)) {
		snprintf(message, message_size, "a parent index is out of range or the parents form a cycle");
		return SKELFIT_ERROR_INVALID_SKELETON;
	}
	return resolve_roles(arena, js, in, count, opt, hierarchy, from_names, message, message_size);
}

// An optional up vector of the options: zero = absent.
static bool read_up(const float* v, Vec3& out) {
	Vec3 u(v[0], v[1], v[2]);
	if (!(length(u) > 0)) return false;
	out = normalize(u);
	return true;
}

static int32_t adapt(skelfit_adapted_joint* out, const skelfit_user_joint* in, size_t count,
                     const skelfit_joint* fitted, uint32_t fitted_count, const skelfit_adapt_options* options_in,
                     skelfit_adapt_report* report, const Vec3* mesh_up = nullptr) {
	if (report) {
		memset(report, 0, sizeof(*report));
		report->struct_size = sizeof(skelfit_adapt_report);
	}
	if (!out || !in || !fitted) return adapt_fail(report, SKELFIT_ERROR_NULL_ARGUMENT, nullptr);
	if (count == 0 || count > SKELFIT_MAX_ADAPT_JOINTS)
		return adapt_fail(report, SKELFIT_ERROR_INVALID_SKELETON, "the skeleton has no joints or more than 4096");
	memset(out, 0, count * sizeof(*out));
	if (fitted_count < SKELFIT_JOINT_COUNT)
		return adapt_fail(report, SKELFIT_ERROR_CAPACITY, "fitted_count is smaller than SKELFIT_JOINT_COUNT");
	for (int32_t i = 0; i < SKELFIT_JOINT_COUNT; ++i)
		if (fitted[i].id != i || !(fitted[i].flags & SKELFIT_JOINT_FLAG_VALID) || !finite3(fitted[i].position))
			return adapt_fail(report, SKELFIT_ERROR_INVALID_ARGUMENT,
			                  "fitted is not a skelfit_fit result (joint i must have id i, be valid and finite)");
	skelfit_adapt_options opt;
	int32_t st = read_adapt_options(options_in, opt);
	if (st != SKELFIT_OK) return adapt_fail(report, st, nullptr);
	for (size_t i = 0; i < count; ++i) {
		if (!finite3(in[i].position))
			return adapt_fail(report, SKELFIT_ERROR_NON_FINITE, "a joint position is NaN or infinite");
		if (!in_range3(in[i].position))
			return adapt_fail(report, SKELFIT_ERROR_COORDINATE_RANGE, "a joint coordinate exceeds 1e7");
		if (in[i].role == SKELFIT_ROLE_FROM_NAME && !in[i].name)
			return adapt_fail(report, SKELFIT_ERROR_NULL_ARGUMENT,
			                  "a joint whose role comes from its name has no name");
	}
	Arena arena(&opt.allocator);
	Buf<AdaptJoint> buf(arena);
	bool hierarchy = false;
	char message[124] = "";
	size_t from_names = 0;
	st = skeleton_roles(arena, in, count, opt, buf, hierarchy, from_names, message, sizeof(message));
	if (st != SKELFIT_OK) return adapt_fail(report, st, message[0] ? message : nullptr);
	AdaptJoint* js = buf.data;
	Vec3 src_role[SKELFIT_JOINT_COUNT], dst_role[SKELFIT_JOINT_COUNT];
	bool src_has[SKELFIT_JOINT_COUNT] = {};
	int32_t role_index[SKELFIT_JOINT_COUNT];
	for (int32_t& r : role_index) r = -1;
	for (int32_t id = 0; id < SKELFIT_JOINT_COUNT; ++id)
		dst_role[id] = Vec3(fitted[id].position[0], fitted[id].position[1], fitted[id].position[2]);
	for (size_t i = 0; i < count; ++i) {
		int32_t r = js[i].role;
		if (r < 0 || r >= SKELFIT_JOINT_COUNT) continue;
		src_role[r] = js[i].p;
		src_has[r] = true;
		role_index[r] = int32_t(i);
	}
	Similarity sim;
	Vec3 up_src, up_dst;
	bool has_src_up = read_up(opt.skeleton_up, up_src), has_dst_up = read_up(opt.mesh_up, up_dst);
	if (!has_dst_up && mesh_up) up_dst = *mesh_up, has_dst_up = true;
	if (!skeleton_similarity(src_role, src_has, dst_role, has_src_up ? &up_src : nullptr,
	                         has_dst_up ? &up_dst : nullptr, sim))
		return adapt_fail(
		    report, SKELFIT_ERROR_INVALID_SKELETON,
		    "the skeleton needs roles for both hips or both shoulders, and a joint above and one below them");
	Column col;
	build_column(fitted, col);
	uint32_t counts[4] = {};
	for (size_t i = 0; i < count; ++i) {
		int32_t r = js[i].role;
		if (r < 0 || r >= SKELFIT_JOINT_COUNT) continue;
		js[i].out = dst_role[r];
		js[i].placed = true;
		js[i].flags = SKELFIT_ADAPT_FLAG_ROLE;
		js[i].confidence = fitted[r].confidence;
		++counts[0];
	}
	for (size_t i = 0; i < count; ++i)
		if (js[i].role == SKELFIT_ROLE_SPINE) {
			if (place_spine_joint(js, count, i, col, sim, src_role, src_has, dst_role, hierarchy)) ++counts[1];
			else js[i].role = SKELFIT_ROLE_NONE; // no level to go by: it moves rigidly
		}
	// Rigid joints in order of depth, so an anchor is placed before what hangs on it.
	Buf<uint32_t> order(arena);
	if (!order.resize(count)) return adapt_fail(report, SKELFIT_ERROR_OUT_OF_MEMORY, nullptr);
	for (size_t i = 0; i < count; ++i) order[i] = uint32_t(i);
	std::sort(order.begin(), order.end(), [&](uint32_t a, uint32_t b) {
		return js[a].depth < js[b].depth || (js[a].depth == js[b].depth && a < b);
	});
	for (size_t k = 0; k < count; ++k) {
		size_t i = order[k];
		if (js[i].placed) continue;
		place_rigid_joint(js, count, i, sim, hierarchy, role_index);
		++counts[(js[i].flags & SKELFIT_ADAPT_FLAG_GLOBAL) ? 3 : 2];
	}
	for (size_t i = 0; i < count; ++i) {
		// Every joint was placed, by role, on the column or with its anchor, at a finite position.
		SKELFIT_ASSERT(js[i].placed && std::isfinite(js[i].out.x + js[i].out.y + js[i].out.z));
		skelfit_adapted_joint& o = out[i];
		o.position[0] = float(js[i].out.x);
		o.position[1] = float(js[i].out.y);
		o.position[2] = float(js[i].out.z);
		o.role = js[i].role;
		o.confidence = js[i].confidence;
		o.flags = js[i].flags;
		o.anchor = js[i].anchor;
	}
	if (report) {
		report->status = SKELFIT_OK;
		report->convention = detect_convention(in, count, from_names);
		report->role_count = counts[0];
		report->spine_count = counts[1];
		report->rigid_count = counts[2];
		report->global_count = counts[3];
		report->scale = float(sim.scale);
		for (int a = 0; a < 3; ++a) {
			for (int b = 0; b < 3; ++b) report->rotation[a][b] = float(sim.rotation.m[a][b]);
			report->translation[a] = float(sim.translation[a]);
		}
		// The roles a full fit has that the skeleton lacks, named (at most a few).
		static const int32_t major[] = {
		    SKELFIT_JOINT_L_HIP,      SKELFIT_JOINT_R_HIP,         SKELFIT_JOINT_L_KNEE,
		    SKELFIT_JOINT_R_KNEE,     SKELFIT_JOINT_L_TALOCRURAL,  SKELFIT_JOINT_R_TALOCRURAL,
		    SKELFIT_JOINT_L_SHOULDER, SKELFIT_JOINT_R_SHOULDER,    SKELFIT_JOINT_L_ELBOW,
		    SKELFIT_JOINT_R_ELBOW,    SKELFIT_JOINT_L_RADIOCARPAL, SKELFIT_JOINT_R_RADIOCARPAL};
		size_t len = 0;
		for (int32_t id : major)
			if (!src_has[id] && len + 24 < sizeof(report->message))
				len += size_t(snprintf(report->message + len, sizeof(report->message) - len, "%s%s",
				                       len ? ", " : "no joint for ", kJoints[id].name));
	}
	return SKELFIT_OK;
}

static int32_t fit_adapt(skelfit_adapted_joint* out, const skelfit_user_joint* in, size_t count, skelfit_joint* fitted,
                         const uint32_t* indices, size_t index_count, const float* positions, size_t vertex_count,
                         size_t stride, const skelfit_options* options, const skelfit_adapt_options* adapt_options,
                         skelfit_report* fit_report, skelfit_adapt_report* adapt_report) {
	if (adapt_report) {
		memset(adapt_report, 0, sizeof(*adapt_report));
		adapt_report->struct_size = sizeof(skelfit_adapt_report);
	}
	if (!out || !in || !fitted) return adapt_fail(adapt_report, SKELFIT_ERROR_NULL_ARGUMENT, nullptr);
	skelfit_adapt_options opt;
	int32_t st = read_adapt_options(adapt_options, opt);
	if (st != SKELFIT_OK) return adapt_fail(adapt_report, st, nullptr);
	if (count == 0 || count > SKELFIT_MAX_ADAPT_JOINTS)
		return adapt_fail(adapt_report, SKELFIT_ERROR_INVALID_SKELETON, "the skeleton has no joints or more than 4096");
	// Seeds: the joints with anatomical roles, as a rough skeleton of unconnected joints.
	skelfit_input_joint seeds[SKELFIT_JOINT_COUNT];
	size_t seed_count = 0;
	if (opt.flags & SKELFIT_ADAPT_SEED_FIT) {
		Arena arena(&opt.allocator);
		Buf<AdaptJoint> buf(arena);
		bool hierarchy = false;
		char message[124] = "";
		size_t from_names = 0;
		st = skeleton_roles(arena, in, count, opt, buf, hierarchy, from_names, message, sizeof(message));
		if (st != SKELFIT_OK) return adapt_fail(adapt_report, st, message[0] ? message : nullptr);
		for (size_t i = 0; i < count && seed_count < SKELFIT_JOINT_COUNT; ++i) {
			int32_t r = buf[i].role;
			if (r < 0 || r >= SKELFIT_JOINT_COUNT) continue;
			skelfit_input_joint& s = seeds[seed_count++];
			s.id = r;
			s.parent = -1;
			memcpy(s.position, in[i].position, sizeof(s.position));
		}
	}
	uint32_t fitted_count = 0;
	skelfit_report own_report;
	skelfit_report* rep = fit_report ? fit_report : &own_report;
	st = fit(fitted, SKELFIT_JOINT_COUNT, &fitted_count, indices, index_count, positions, vertex_count, stride,
	         seed_count ? seeds : nullptr, seed_count, options, rep);
	const float* fit_report_up = rep->frame.up;
	if (st != SKELFIT_OK) {
		memset(out, 0, count * sizeof(*out));
		return adapt_fail(adapt_report, st, "the fit failed (see the fit report)");
	}
	Vec3 up(fit_report_up[0], fit_report_up[1], fit_report_up[2]);
	return adapt(out, in, count, fitted, fitted_count, adapt_options, adapt_report, length(up) > 0 ? &up : nullptr);
}

} // namespace skelfit

// Public struct layout is part of the ABI (mirrored by tests/c99_check.c and the ctypes test).
static_assert(sizeof(skelfit_joint) == 32, "skelfit_joint layout");
static_assert(sizeof(skelfit_input_joint) == 20, "skelfit_input_joint layout");
static_assert(sizeof(skelfit_point) == 16, "skelfit_point layout");
static_assert(sizeof(skelfit_frame) == 64, "skelfit_frame layout");
static_assert(sizeof(skelfit_adapted_joint) == 32, "skelfit_adapted_joint layout");
static_assert(sizeof(skelfit_adapt_report) == 332, "skelfit_adapt_report layout");

extern "C" {

SKELFIT_API const char* skelfit_status_string(int32_t status) {
	switch (status) {
	case SKELFIT_OK:
		return "success";
	case SKELFIT_ERROR_NULL_ARGUMENT:
		return "a required pointer argument is NULL";
	case SKELFIT_ERROR_INVALID_STRIDE:
		return "vertex stride must be at least 12 bytes and a multiple of 4";
	case SKELFIT_ERROR_INVALID_INDEX_COUNT:
		return "index count must be a positive multiple of 3";
	case SKELFIT_ERROR_INDEX_OUT_OF_RANGE:
		return "a triangle index is out of range of the vertex count";
	case SKELFIT_ERROR_NON_FINITE:
		return "a coordinate is NaN or infinite";
	case SKELFIT_ERROR_COORDINATE_RANGE:
		return "a coordinate exceeds the supported magnitude (1e7), or float precision cannot resolve the body";
	case SKELFIT_ERROR_EMPTY_MESH:
		return "the mesh has no non-degenerate triangle or no extent";
	case SKELFIT_ERROR_MESH_TOO_LARGE:
		return "the mesh exceeds the supported vertex or triangle count";
	case SKELFIT_ERROR_CAPACITY:
		return "the joint output array is smaller than SKELFIT_JOINT_COUNT";
	case SKELFIT_ERROR_OUT_OF_MEMORY:
		return "out of memory";
	case SKELFIT_ERROR_STRUCT_SIZE:
		return "struct_size does not match this library's structure";
	case SKELFIT_ERROR_INVALID_OPTIONS:
		return "invalid options (a hint is degenerate, or up is parallel to front)";
	case SKELFIT_ERROR_INVALID_SKELETON:
		return "invalid rough skeleton (bad id, parent order or repeated role)";
	case SKELFIT_ERROR_NOT_HUMAN:
		return "the mesh does not show the structure of a standing human";
	case SKELFIT_ERROR_FRAME:
		return "the body frame could not be determined";
	case SKELFIT_ERROR_STAGE_FAILED:
		return "a fitting stage failed";
	case SKELFIT_ERROR_INVALID_ARGUMENT:
		return "an argument is out of its documented range";
	default:
		return "unknown status";
	}
}

SKELFIT_API uint32_t skelfit_version(void) {
	return SKELFIT_VERSION;
}

SKELFIT_API const char* skelfit_joint_name(int32_t id) {
	if (id < 0 || id >= SKELFIT_JOINT_COUNT) return nullptr;
	return skelfit::kJoints[id].name;
}

SKELFIT_API int32_t skelfit_joint_parent(int32_t id) {
	if (id < 0 || id >= SKELFIT_JOINT_COUNT) return SKELFIT_JOINT_UNKNOWN;
	return skelfit::kJoints[id].parent;
}

SKELFIT_API int32_t skelfit_joint_from_name(const char* name) {
	if (!name) return SKELFIT_JOINT_UNKNOWN;
	for (int32_t i = 0; i < SKELFIT_JOINT_COUNT; ++i)
		if (strcmp(name, skelfit::kJoints[i].name) == 0) return i;
	return SKELFIT_JOINT_UNKNOWN;
}

SKELFIT_API int32_t skelfit_fit(skelfit_joint* joints, uint32_t joint_capacity, uint32_t* joint_count,
                                const uint32_t* indices, size_t index_count, const float* vertex_positions,
                                size_t vertex_count, size_t vertex_positions_stride,
                                const skelfit_input_joint* rough_joints, size_t rough_joint_count,
                                const skelfit_options* options, skelfit_report* report) {
	return skelfit::fit(joints, joint_capacity, joint_count, indices, index_count, vertex_positions, vertex_count,
	                    vertex_positions_stride, rough_joints, rough_joint_count, options, report);
}

SKELFIT_API const char* skelfit_convention_name(int32_t convention) {
	if (convention < 0 || convention >= SKELFIT_CONVENTION_COUNT) return "unknown";
	return skelfit::kConventionNames[convention];
}

SKELFIT_API int32_t skelfit_role_from_name(const char* name) {
	skelfit::NameClass c;
	skelfit::classify_name(name, c);
	int32_t best = SKELFIT_ROLE_NONE;
	float preference = 0;
	for (int k = 0; k < c.count; ++k)
		if (c.cand[k].preference > preference) best = c.cand[k].role, preference = c.cand[k].preference;
	return best;
}

SKELFIT_API int32_t skelfit_adapt(skelfit_adapted_joint* out, const skelfit_user_joint* skeleton, size_t count,
                                  const skelfit_joint* fitted, uint32_t fitted_count,
                                  const skelfit_adapt_options* options, skelfit_adapt_report* report) {
	return skelfit::adapt(out, skeleton, count, fitted, fitted_count, options, report);
}

SKELFIT_API int32_t skelfit_fit_adapt(skelfit_adapted_joint* out, const skelfit_user_joint* skeleton, size_t count,
                                      skelfit_joint* fitted, const uint32_t* indices, size_t index_count,
                                      const float* vertex_positions, size_t vertex_count,
                                      size_t vertex_positions_stride, const skelfit_options* options,
                                      const skelfit_adapt_options* adapt_options, skelfit_report* fit_report,
                                      skelfit_adapt_report* adapt_report) {
	return skelfit::fit_adapt(out, skeleton, count, fitted, indices, index_count, vertex_positions, vertex_count,
	                          vertex_positions_stride, options, adapt_options, fit_report, adapt_report);
}

} // extern "C"
