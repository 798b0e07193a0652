// Synthetic human generator (see synth.hpp).
//
// Proportions: segment lengths and joint heights as fractions of stature H after Drillis & Contini (1966),
// as reproduced in D. A. Winter, "Biomechanics and Motor Control of Human Movement", 4th ed., Fig. 4.1:
// hip 0.530 H, knee 0.285 H, ankle 0.039 H, shoulder 0.818 H, chin 0.870 H, shoulder breadth 0.259 H,
// hip breadth 0.191 H, upper arm 0.186 H, forearm 0.146 H, hand 0.108 H, foot length 0.152 H, foot breadth
// 0.055 H. Circumferences (neck, chest, waist, limbs) from typical adult anthropometric survey means, spine
// heights per vertebra (body + disc) from published vertebral morphometry (e.g. Panjabi et al., Spine 1991/92),
// scaled to the available spine length.
//
// Construction: a lofted torso (horizontal elliptical sections whose back edge follows the S-shaped spine) and
// ellipsoids / tapered elliptic capsules for head, neck, shoulders and limbs. Each limb is blended with the core
// (torso + head) only, never with another limb, so the legs and the arms stay apart. The field is polygonised
// by marching cubes (face-traced, no case tables) on a grid visited by following the surface from seeds, which
// yields a closed, oriented, welded 2-manifold; x = 0 is a grid plane, so the mesh is left/right symmetric.
#include "synth.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <utility>

namespace skelfit_synth {
namespace detail {

// [SECTION] small vector kit
struct V3 {
	double x, y, z;
};
inline V3 operator+(V3 a, V3 b) {
	return {a.x + b.x, a.y + b.y, a.z + b.z};
}
inline V3 operator-(V3 a, V3 b) {
	return {a.x - b.x, a.y - b.y, a.z - b.z};
}
inline V3 operator*(V3 a, double s) {
	return {a.x * s, a.y * s, a.z * s};
}
inline V3 operator*(double s, V3 a) {
	return {a.x * s, a.y * s, a.z * s};
}
inline double dot(V3 a, V3 b) {
	return a.x * b.x + a.y * b.y + a.z * b.z;
}
inline V3 cross(V3 a, V3 b) {
	return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
inline double len(V3 a) {
	return std::sqrt(dot(a, a));
}
inline V3 normalized(V3 a) {
	double l = len(a);
	return l > 0 ? a * (1.0 / l) : V3{0, 0, 0};
}
inline V3 mirror_x(V3 a) {
	return {-a.x, a.y, a.z};
}
inline double clampd(double v, double lo, double hi) {
	return v < lo ? lo : (v > hi ? hi : v);
}
inline double smoothstep(double e0, double e1, double v) {
	double t = clampd((v - e0) / (e1 - e0), 0.0, 1.0);
	return t * t * (3 - 2 * t);
}

const double kBig = 1e9;
const double kPi = 3.14159265358979323846;

// Polynomial smooth minimum: blends where |a - b| < k, never above min(a, b).
inline double smin(double a, double b, double k) {
	double m = a < b ? a : b;
	double h = k - std::fabs(a - b);
	if (h <= 0) return m;
	h /= k;
	return m - h * h * k * 0.25;
}
inline double smax(double a, double b, double k) {
	return -smin(-a, -b, k);
}

// [SECTION] primitives
// A tapered elliptic capsule from a (t = 0) to a + len * ax (t = 1); section radii ru (along eu) and rv (along
// ev) interpolate linearly; half-ellipsoid caps with axial semi-axes rc0 / rc1. len = 0 gives an ellipsoid.
struct Prim {
	V3 a, ax, eu, ev;
	double length;
	double ru0, rv0, ru1, rv1, rc0, rc1;
	V3 lo, hi; // culling box including the margin
	int group;
};

// Inigo Quilez's ellipsoid distance bound applied to the local section: exact zero set, distance-like nearby.
inline double prim_eval(const Prim& q, V3 p) {
	V3 d = p - q.a;
	double w = dot(d, q.ax), t = 0, wc = w, rc = q.rc0;
	if (q.length > 0) {
		t = clampd(w / q.length, 0.0, 1.0);
		wc = w - t * q.length;
		if (w > q.length) rc = q.rc1;
	}
	double ru = q.ru0 + (q.ru1 - q.ru0) * t, rv = q.rv0 + (q.rv1 - q.rv0) * t;
	double X = dot(d, q.eu) / ru, Y = dot(d, q.ev) / rv, Z = wc / rc;
	double k0 = std::sqrt(X * X + Y * Y + Z * Z);
	double k1 = std::sqrt(X * X / (ru * ru) + Y * Y / (rv * rv) + Z * Z / (rc * rc));
	if (k1 < 1e-300) return -std::min(ru, std::min(rv, rc));
	return k0 * (k0 - 1) / k1;
}

// Segment a->b; `u_hint` fixes the first section axis (made orthogonal to the segment).
inline Prim make_seg(V3 a, V3 b, V3 u_hint, double ru0, double rv0, double ru1, double rv1, int group) {
	Prim q{};
	q.a = a;
	q.length = len(b - a);
	q.ax = normalized(b - a);
	q.eu = normalized(u_hint - q.ax * dot(u_hint, q.ax));
	q.ev = cross(q.ax, q.eu);
	q.ru0 = ru0, q.rv0 = rv0, q.ru1 = ru1, q.rv1 = rv1;
	q.rc0 = std::min(ru0, rv0), q.rc1 = std::min(ru1, rv1);
	q.group = group;
	return q;
}

// Ellipsoid with semi-axis r_ax along `axis`, ru along the orthogonalised `u_hint`, rv along the third axis.
inline Prim make_ellipsoid(V3 c, V3 axis, V3 u_hint, double r_ax, double ru, double rv, int group) {
	Prim q = make_seg(c, c + normalized(axis), u_hint, ru, rv, ru, rv, group);
	q.length = 0;
	q.rc0 = q.rc1 = r_ax;
	return q;
}

inline Prim mirrored(const Prim& q, int group) {
	Prim m = q;
	m.a = mirror_x(q.a), m.ax = mirror_x(q.ax), m.eu = mirror_x(q.eu), m.ev = mirror_x(q.ev);
	m.group = group;
	return m;
}

// Conservative axis-aligned box of a primitive, grown by `margin`.
inline void set_box(Prim& q, double margin) {
	double r = std::max(std::max(std::max(q.ru0, q.rv0), std::max(q.ru1, q.rv1)), std::max(q.rc0, q.rc1)) + margin;
	V3 b = q.a + q.ax * q.length;
	q.lo = {std::min(q.a.x, b.x) - r, std::min(q.a.y, b.y) - r, std::min(q.a.z, b.z) - r};
	q.hi = {std::max(q.a.x, b.x) + r, std::max(q.a.y, b.y) + r, std::max(q.a.z, b.z) + r};
}

inline bool in_box(V3 p, V3 lo, V3 hi) {
	return p.x >= lo.x && p.x <= hi.x && p.y >= lo.y && p.y <= hi.y && p.z >= lo.z && p.z <= hi.z;
}

// [SECTION] lofted torso
// Horizontal elliptical sections (half-width a, centre zc, half-depth b) tabulated over height. The field is
// F / |grad F| with F = rho - 1, rho the normalised section radius, so it is distance-like near the surface
// even where the sections change quickly with height (shoulders, buttocks, end caps).
struct Loft {
	double y0 = 0, dy = 1;
	std::vector<double> a, zc, b, da, dzc, db;
	V3 lo{}, hi{};

	double y_cut0 = 0, y_cut1 = 0, k_cut = 0; // flat ends, rounded by a smooth maximum

	double eval(V3 p) const {
		int n = int(a.size());
		double s = clampd((p.y - y0) / dy, 0.0, n - 1.0);
		bool inside_table = s > 0 && s < n - 1;
		int i = std::min(int(s), n - 2);
		double f = s - i, g = 1 - f;
		double A = g * a[i] + f * a[i + 1], ZC = g * zc[i] + f * zc[i + 1], B = g * b[i] + f * b[i + 1];
		double u = p.x / A, v = (p.z - ZC) / B, rho = std::sqrt(u * u + v * v), side;
		if (rho < 1e-12) side = -std::min(A, B);
		else {
			double gx = u / (A * rho), gz = v / (B * rho), gy = 0;
			if (inside_table) {
				double dA = g * da[i] + f * da[i + 1], dZ = g * dzc[i] + f * dzc[i + 1], dB = g * db[i] + f * db[i + 1];
				gy = -(u * u * dA / A + v * v * dB / B + v * dZ / B) / rho;
			}
			side = (rho - 1) / std::sqrt(gx * gx + gy * gy + gz * gz);
		}
		return smax(smax(side, y_cut0 - p.y, k_cut), p.y - y_cut1, k_cut);
	}
};

// Monotone piecewise-cubic interpolation (Fritsch-Carlson) through knots (x ascending), clamped outside.
inline double pchip(const double (*k)[2], int n, double x) {
	if (x <= k[0][0]) return k[0][1];
	if (x >= k[n - 1][0]) return k[n - 1][1];
	int i = 0;
	while (x > k[i + 1][0]) ++i;
	auto slope = [&](int j) {
		if (j == 0 || j == n - 1) {
			int a = j == 0 ? 0 : n - 2;
			return (k[a + 1][1] - k[a][1]) / (k[a + 1][0] - k[a][0]);
		}
		double s0 = (k[j][1] - k[j - 1][1]) / (k[j][0] - k[j - 1][0]);
		double s1 = (k[j + 1][1] - k[j][1]) / (k[j + 1][0] - k[j][0]);
		if (s0 * s1 <= 0) return 0.0;
		double w0 = 2 * (k[j + 1][0] - k[j][0]) + (k[j][0] - k[j - 1][0]);
		double w1 = (k[j + 1][0] - k[j][0]) + 2 * (k[j][0] - k[j - 1][0]);
		return (w0 + w1) / (w0 / s0 + w1 / s1);
	};
	double h = k[i + 1][0] - k[i][0], t = (x - k[i][0]) / h;
	double m0 = slope(i) * h, m1 = slope(i + 1) * h;
	double t2 = t * t, t3 = t2 * t;
	return (2 * t3 - 3 * t2 + 1) * k[i][1] + (t3 - 2 * t2 + t) * m0 + (-2 * t3 + 3 * t2) * k[i + 1][1] + (t3 - t2) * m1;
}

// [SECTION] spine
// The 25 spine joints from skullbase down to vl5 (L5/S1), in that order, and the vertebra between each pair:
// C1..C7, T1..T12, L1..L5. Heights in mm for a 1.75 m adult (vertebral body + one disc; the atlas has no
// body, its entry is the occiput-C1-C2 distance); only their ratios are used.
const char* const kSpineNames[25] = {"skullbase", "vc1",  "vc2", "vc3", "vc4", "vc5", "vc6", "vc7", "vt1",
                                     "vt2",       "vt3",  "vt4", "vt5", "vt6", "vt7", "vt8", "vt9", "vt10",
                                     "vt11",      "vt12", "vl1", "vl2", "vl3", "vl4", "vl5"};
const double kVertebraMm[24] = {12, 20, 16, 16, 16, 16, 17, 19, 20, 20, 21, 21,
                                22, 22, 23, 23, 24, 25, 26, 33, 35, 36, 36, 35};

// Planar S-curve in the sagittal plane, parametrised by the fraction of spine length sigma (0 = skullbase,
// 1 = L5/S1). z(sigma) is a cubic Hermite through the curvature apexes with zero slope there: cervical lordosis
// apex at C4/C5 (forward), thoracic kyphosis apex at T6/T7 (back), lumbar lordosis apex at L3/L4 (forward).
// Units: fractions of the upper-body scale; y is solved so that the curve spans exactly y_top - y_bottom.
struct Spine {
	double sigma[25];
	double y[25], z[25];        // joint positions (fractions, y absolute fraction of H)
	std::vector<double> sy, sz; // dense samples top -> bottom, y descending

	double z_at(double yq) const { // z on the curve at height yq (clamped to the ends)
		if (yq >= sy.front()) return sz.front();
		if (yq <= sy.back()) return sz.back();
		size_t lo = 0, hi = sy.size() - 1;
		while (hi - lo > 1) {
			size_t mid = (lo + hi) / 2;
			(sy[mid] > yq ? lo : hi) = mid;
		}
		double t = (sy[lo] - yq) / (sy[lo] - sy[hi]);
		return sz[lo] + t * (sz[hi] - sz[lo]);
	}
};

inline Spine build_spine(double y_top, double y_bottom) {
	Spine s{};
	double total = 0;
	for (double mm : kVertebraMm) total += mm;
	s.sigma[0] = 0;
	for (int i = 0; i < 24; ++i) s.sigma[i + 1] = s.sigma[i] + kVertebraMm[i] / total;
	s.sigma[24] = 1;
	// Knots (sigma, z, slope dz/dsigma): skullbase, C4/C5, T6/T7, L3/L4, L5/S1.
	const int nk = 5;
	double ks[nk] = {0, s.sigma[4], s.sigma[13], s.sigma[22], 1};
	double kz[nk] = {-0.004, 0.004, -0.036, -0.004, -0.018};
	double km[nk] = {1.2 * (kz[1] - kz[0]) / ks[1], 0, 0, 0, 1.5 * (kz[4] - kz[3]) / (1 - ks[3])};
	auto hermite = [&](double sg, double* dz) {
		int i = 0;
		while (i < nk - 2 && sg > ks[i + 1]) ++i;
		double h = ks[i + 1] - ks[i], t = (sg - ks[i]) / h, t2 = t * t, t3 = t2 * t;
		double m0 = km[i] * h, m1 = km[i + 1] * h;
		*dz = ((6 * t2 - 6 * t) * kz[i] + (3 * t2 - 4 * t + 1) * m0 + (-6 * t2 + 6 * t) * kz[i + 1] +
		       (3 * t2 - 2 * t) * m1) /
		      h;
		return (2 * t3 - 3 * t2 + 1) * kz[i] + (t3 - 2 * t2 + t) * m0 + (-2 * t3 + 3 * t2) * kz[i + 1] + (t3 - t2) * m1;
	};
	// Arc length L such that the vertical extent matches: V(L) = int sqrt(L^2 - z'^2) dsigma.
	const int m = 4000;
	std::vector<double> zs(m + 1), dzs(m + 1);
	for (int i = 0; i <= m; ++i) zs[i] = hermite(double(i) / m, &dzs[i]);
	double target = y_top - y_bottom, L = target;
	for (int it = 0; it < 30; ++it) {
		double v = 0;
		for (int i = 0; i < m; ++i) {
			double a = std::sqrt(std::max(L * L - dzs[i] * dzs[i], 0.0));
			double b = std::sqrt(std::max(L * L - dzs[i + 1] * dzs[i + 1], 0.0));
			v += 0.5 * (a + b) / m;
		}
		L += target - v;
	}
	// Dense samples and joints (joint sigmas interpolated in the cumulative integral).
	s.sy.resize(m + 1), s.sz = zs;
	s.sy[0] = y_top;
	for (int i = 0; i < m; ++i) {
		double a = std::sqrt(std::max(L * L - dzs[i] * dzs[i], 0.0));
		double b = std::sqrt(std::max(L * L - dzs[i + 1] * dzs[i + 1], 0.0));
		s.sy[i + 1] = s.sy[i] - 0.5 * (a + b) / m;
	}
	s.sy[m] = y_bottom;
	for (int j = 0; j < 25; ++j) {
		double f = s.sigma[j] * m;
		int i = std::min(int(f), m - 1);
		double t = f - i, dz;
		s.y[j] = s.sy[i] + t * (s.sy[i + 1] - s.sy[i]);
		s.z[j] = hermite(s.sigma[j], &dz);
	}
	return s;
}

// [SECTION] body
enum Group { kTorso = 0, kHead = 1, kArmL = 2, kArmR = 3, kLegL = 4, kLegR = 5, kGroups = 6 };

struct Body {
	std::vector<Prim> prims;
	Loft loft;
	std::vector<int> members[kGroups];
	V3 glo[kGroups], ghi[kGroups];
	double k_group[kGroups]; // blend radius inside each group
	double k_head_torso = 0, k_leg = 0, k_arm_lo = 0, k_arm_hi = 0, y_arm_lo = 0, y_arm_hi = 0;
	std::vector<Joint> joints;
	V3 lo{}, hi{}; // bounding box of the shapes (no margin)
	double stature = 0, top = 0;

	double group_value(int g, V3 p) const {
		double v = kBig;
		if (!in_box(p, glo[g], ghi[g])) return v;
		if (g == kTorso && in_box(p, loft.lo, loft.hi)) v = loft.eval(p);
		for (int i : members[g]) {
			const Prim& q = prims[size_t(i)];
			if (in_box(p, q.lo, q.hi)) v = smin(v, prim_eval(q, p), k_group[g]);
		}
		return v;
	}

	// Signed field: negative inside. Limbs blend with the core only; the ground plane y = 0 cuts the soles flat.
	double eval(V3 p) const {
		double torso = group_value(kTorso, p), head = group_value(kHead, p);
		double core = smin(torso, head, k_head_torso), r = core;
		double k_arm = k_arm_lo + (k_arm_hi - k_arm_lo) * smoothstep(y_arm_lo, y_arm_hi, p.y);
		for (int g = kArmL; g < kGroups; ++g) {
			double v = group_value(g, p);
			if (v >= kBig) continue;
			r = std::min(r, smin(core, v, g <= kArmR ? k_arm : k_leg));
		}
		return std::max(r, -p.y);
	}
};

struct BodyBuilder {
	Body& body;
	void add(const Prim& q) {
		body.prims.push_back(q);
	}
	void joint(const char* name, V3 p, const char* parent) {
		body.joints.push_back({name, {p.x, p.y, p.z}, parent});
	}
};

inline V3 rot_z(V3 v, double c, double s) {
	return {c * v.x - s * v.y, s * v.x + c * v.y, v.z};
}

inline void build_body(const Params& P, Body& B) {
	const double deg = kPi / 180;
	double g = P.girth, sg = std::sqrt(g), sw = P.shoulder_width, hw = P.hip_width, ll = P.leg_length;
	double th = P.leg_spread_deg * deg;
	// Stature Hs so that the spread pose is exactly P.height tall (or Hs = P.height); Hu scales everything above
	// the hips.
	double leg = 0.491 * ll; // hip to ankle, fraction of stature (0.245 + 0.246)
	double Hs = P.height_is_stature ? P.height : P.height / (1 - leg * (1 - std::cos(th)));
	double Hu = Hs * (1 - 0.039 - leg) / 0.47;
	double y_hip = Hs * (0.039 + leg * std::cos(th));
	auto Y = [&](double f) { return y_hip + (f - 0.53) * Hu; };
	B.stature = Hs;
	B.top = Y(1.0);
	BodyBuilder bb{B};
	V3 ex{1, 0, 0}, ey{0, 1, 0}, ez{0, 0, 1};

	// Spine from skullbase (nose height, 0.905 H) to L5/S1 (0.585 H, about 0.055 H above the hip centres).
	Spine sp = build_spine(0.905, 0.585);
	auto spine_pt = [&](int j) { return V3{0, Y(sp.y[j]), sp.z[j] * Hu}; };
	double f_vl3 = sp.y[22];
	V3 sb = spine_pt(0), c7 = spine_pt(7);

	// Torso loft profiles: half-width and front as functions of the height fraction (before girth).
	static const double kWidth[][2] = {{0.470, 0.075}, {0.50, 0.088}, {0.53, 0.093}, {0.56, 0.091}, {0.59, 0.085},
	                                   {0.62, 0.079},  {0.65, 0.080}, {0.69, 0.083}, {0.73, 0.086}, {0.77, 0.088},
	                                   {0.80, 0.088},  {0.82, 0.078}, {0.84, 0.052}, {0.86, 0.038}};
	static const double kFront[][2] = {{0.47, -0.005}, {0.49, 0.025}, {0.52, 0.042}, {0.56, 0.052},
	                                   {0.60, 0.056},  {0.64, 0.053}, {0.68, 0.056}, {0.72, 0.066},
	                                   {0.76, 0.062},  {0.80, 0.050}, {0.83, 0.036}, {0.86, 0.024}};
	const double f_bot = 0.465, f_top = 0.862, f_pad = 0.02; // flat ends (crotch, inside the neck), table margin
	const double back_depth = 0.040 * (0.4 + 0.6 * g);       // spine to back skin at T6/T7 and L3/L4
	const double butt = 0.033 * g, f_butt = 0.505;
	auto back_z = [&](double f) { // back skin z (fraction) at height fraction f
		if (f >= f_vl3) return sp.z_at(f) - back_depth;
		double base = sp.z_at(f_vl3) - back_depth;
		if (f >= f_butt) return base - butt * smoothstep(f_vl3, f_butt, f);
		double t = std::min((f_butt - f) / 0.035, 1.2);
		return base - butt * (1 - 0.35 * t * t);
	};
	{
		Loft& L = B.loft;
		int n = 640;
		L.y0 = Y(f_bot - f_pad);
		L.dy = (Y(f_top + f_pad) - L.y0) / (n - 1);
		L.y_cut0 = Y(f_bot), L.y_cut1 = Y(f_top), L.k_cut = 0.03 * Hu;
		L.a.resize(size_t(n)), L.zc.resize(size_t(n)), L.b.resize(size_t(n));
		double amax = 0, zmin = 0, zmax = 0;
		for (int i = 0; i < n; ++i) {
			double f = f_bot - f_pad + (f_top - f_bot + 2 * f_pad) * i / (n - 1);
			double a = pchip(kWidth, 14, f) * g;
			a *= 1 + (sw - 1) * smoothstep(0.70, 0.80, f);
			a *= 1 + (hw - 1) * (1 - smoothstep(0.56, 0.64, f));
			double zf0 = pchip(kFront, 12, f), zf = zf0 + (g - 1) * (zf0 + 0.01), zb = back_z(f);
			L.a[size_t(i)] = a * Hu;
			L.b[size_t(i)] = 0.5 * (zf - zb) * Hu;
			L.zc[size_t(i)] = 0.5 * (zf + zb) * Hu;
			amax = std::max(amax, L.a[size_t(i)]);
			zmin = std::min(zmin, L.zc[size_t(i)] - L.b[size_t(i)]);
			zmax = std::max(zmax, L.zc[size_t(i)] + L.b[size_t(i)]);
		}
		auto deriv = [&](const std::vector<double>& v, std::vector<double>& d) {
			d.resize(v.size());
			for (int i = 0; i < n; ++i) {
				int i0 = std::max(i - 1, 0), i1 = std::min(i + 1, n - 1);
				d[size_t(i)] = (v[size_t(i1)] - v[size_t(i0)]) / ((i1 - i0) * L.dy);
			}
		};
		deriv(L.a, L.da), deriv(L.zc, L.dzc), deriv(L.b, L.db);
		L.lo = {-amax, L.y_cut0, zmin};
		L.hi = {amax, L.y_cut1, zmax};
	}

	// Neck, trapezius ridges, clavicles and shoulder caps (torso group).
	V3 sc{0.018 * Hu * sw, Y(0.822), 0.022 * Hu};
	V3 ac{0.112 * Hu * sw, Y(0.828), -0.006 * Hu};
	V3 gh{0.108 * Hu * sw, Y(0.812), 0.0};
	bb.add(make_seg(c7 + V3{0, -0.015 * Hu, 0.012 * Hu}, sb + V3{0, 0, 0.012 * Hu}, ex, 0.033 * Hu * g, 0.035 * Hu * g,
	                0.033 * Hu * g, 0.035 * Hu * g, kTorso));
	Prim trap =
	    make_seg(V3{0.022 * Hu, c7.y + 0.004 * Hu, c7.z - 0.004 * Hu}, ac + V3{-0.004 * Hu, 0.002 * Hu, -0.004 * Hu},
	             ey, 0.022 * Hu * g, 0.032 * Hu * g, 0.018 * Hu * g, 0.026 * Hu * g, kTorso);
	Prim clav = make_seg(sc, ac, ey, 0.012 * Hu, 0.012 * Hu, 0.011 * Hu, 0.011 * Hu, kTorso);
	Prim cap = make_ellipsoid(ac + V3{0.006 * Hu, -0.004 * Hu, 0.004 * Hu}, ey, ex, 0.026 * Hu * g, 0.026 * Hu * g,
	                          0.026 * Hu * g, kTorso);
	for (const Prim& q : {trap, clav, cap}) bb.add(q), bb.add(mirrored(q, kTorso));

	// Head (not scaled by girth): cranium, mid-face, mandible to the chin (0.870 H), nose, ears.
	double zs = sb.z, ys = sb.y;
	bb.add(
	    make_ellipsoid(V3{0, B.top - 0.064 * Hu, zs + 0.006 * Hu}, ey, ex, 0.064 * Hu, 0.047 * Hu, 0.055 * Hu, kHead));
	bb.add(make_ellipsoid(V3{0, ys + 0.007 * Hu, zs + 0.024 * Hu}, ey, ex, 0.036 * Hu, 0.042 * Hu, 0.034 * Hu, kHead));
	bb.add(make_seg(V3{0, ys - 0.007 * Hu, zs + 0.004 * Hu}, V3{0, ys - 0.023 * Hu, zs + 0.044 * Hu}, ex, 0.036 * Hu,
	                0.016 * Hu, 0.017 * Hu, 0.012 * Hu, kHead));
	Prim nose = make_seg(V3{0, ys + 0.030 * Hu, zs + 0.054 * Hu}, V3{0, ys + 0.008 * Hu, zs + 0.067 * Hu}, ex,
	                     0.0065 * Hu, 0.005 * Hu, 0.008 * Hu, 0.0065 * Hu, kHead);
	nose.rc1 = 0.0075 * Hu;
	bb.add(nose);
	Prim ear = make_ellipsoid(V3{0.046 * Hu, ys + 0.012 * Hu, zs - 0.004 * Hu}, ey, ex, 0.018 * Hu, 0.007 * Hu,
	                          0.011 * Hu, kHead);
	bb.add(ear), bb.add(mirrored(ear, kHead));

	// Left arm, built in the arm's own frame: du down the upper arm, no outward in the frontal plane, ez forward.
	double al = P.arm_abduction_deg * deg, ph = P.elbow_flexion_deg * deg;
	V3 du{std::sin(al), -std::cos(al), 0}, no{std::cos(al), std::sin(al), 0};
	V3 fd = du * std::cos(ph) + ez * std::sin(ph), wd = ez * std::cos(ph) - du * std::sin(ph);
	V3 el = gh + du * (0.186 * Hu), wr = el + fd * (0.146 * Hu);
	size_t arm_first = B.prims.size();
	bb.add(make_ellipsoid(gh + du * (0.022 * Hu) + no * (0.006 * Hu), du, no, 0.056 * Hu, 0.034 * Hu * g,
	                      0.037 * Hu * g, kArmL));
	bb.add(make_seg(gh, el, ez, 0.031 * Hu * g, 0.030 * Hu * g, 0.025 * Hu * g, 0.024 * Hu * g, kArmL));
	bb.add(make_ellipsoid(gh + du * (0.105 * Hu) + ez * (0.008 * Hu), du, ez, 0.06 * Hu, 0.024 * Hu * g, 0.022 * Hu * g,
	                      kArmL));
	bb.add(make_ellipsoid(el - ez * (0.004 * Hu), du, ez, 0.024 * Hu * g, 0.024 * Hu * g, 0.024 * Hu * g, kArmL));
	bb.add(make_seg(el, wr, wd, 0.026 * Hu * g, 0.023 * Hu * g, 0.0175 * Hu * sg, 0.0115 * Hu * sg, kArmL));
	bb.add(make_ellipsoid(el + fd * (0.04 * Hu) + wd * (0.002 * Hu), fd, wd, 0.055 * Hu, 0.0265 * Hu * g,
	                      0.0235 * Hu * g, kArmL));
	bb.add(make_ellipsoid(wr + fd * (0.0425 * Hu), fd, wd, 0.040 * Hu, 0.026 * Hu, 0.0115 * Hu, kArmL));
	Prim fingers = make_seg(wr + fd * (0.07 * Hu), wr + fd * (0.1 * Hu), wd, 0.0225 * Hu, 0.0095 * Hu, 0.0165 * Hu,
	                        0.0065 * Hu, kArmL);
	fingers.rc1 = 0.008 * Hu;
	bb.add(fingers);
	bb.add(make_seg(wr + fd * (0.028 * Hu) + wd * (0.016 * Hu),
	                wr + fd * (0.058 * Hu) + wd * (0.030 * Hu) - no * (0.004 * Hu), no, 0.0085 * Hu, 0.0085 * Hu,
	                0.007 * Hu, 0.007 * Hu, kArmL));
	size_t arm_last = B.prims.size();

	// Left leg, built straight down from the hip centre, then rotated by the spread in the frontal plane.
	V3 hip{0.05 * Hs * hw, y_hip, 0};
	double Lt = 0.245 * Hs * ll, Ls = 0.246 * Hs * ll, c = std::cos(th), s = std::sin(th);
	V3 kn = hip + V3{0, -Lt, 0}, an = kn + V3{0, -Ls, 0};
	size_t leg_first = B.prims.size();
	bb.add(make_seg(hip + V3{0.006 * Hs, 0.006 * Hs, -0.004 * Hs}, kn + V3{0, 0.012 * Hs, 0}, ez, 0.047 * Hs * g,
	                0.047 * Hs * g, 0.034 * Hs * g, 0.034 * Hs * g, kLegL));
	bb.add(make_ellipsoid(hip + V3{0.004 * Hs, -0.10 * Hs, 0.01 * Hs}, ey, ex, 0.09 * Hs, 0.040 * Hs * g,
	                      0.040 * Hs * g, kLegL));
	bb.add(make_ellipsoid(kn + V3{0, 0, 0.004 * Hs}, ey, ex, 0.036 * Hs, 0.034 * Hs * g, 0.034 * Hs * g, kLegL));
	bb.add(make_seg(kn + V3{0, -0.01 * Hs, 0}, an + V3{0, 0.022 * Hs, 0}, ez, 0.031 * Hs * g, 0.031 * Hs * g,
	                0.0195 * Hs * sg, 0.0195 * Hs * sg, kLegL));
	bb.add(make_ellipsoid(kn + V3{0, -0.075 * Hs, -0.011 * Hs}, ey, ex, 0.072 * Hs, 0.030 * Hs * g, 0.029 * Hs * g,
	                      kLegL));
	bb.add(make_ellipsoid(an, ey, ex, 0.017 * Hs, 0.021 * Hs * sg, 0.019 * Hs * sg, kLegL));
	for (size_t i = leg_first; i < B.prims.size(); ++i) {
		Prim& q = B.prims[i];
		q.a = hip + rot_z(q.a - hip, c, s);
		q.ax = rot_z(q.ax, c, s), q.eu = rot_z(q.eu, c, s), q.ev = rot_z(q.ev, c, s);
	}
	kn = hip + rot_z(kn - hip, c, s), an = hip + rot_z(an - hip, c, s);
	// Foot (unrotated, flat on the ground, pointing +Z): heel, sole to the ball, toes, instep.
	double fx = an.x, fz = an.z;
	bb.add(make_ellipsoid(V3{fx, 0.022 * Hs, fz - 0.016 * Hs}, ez, ex, 0.022 * Hs, 0.021 * Hs, 0.022 * Hs, kLegL));
	bb.add(make_seg(V3{fx, 0.012 * Hs, fz - 0.016 * Hs}, V3{fx + 0.004 * Hs, 0.012 * Hs, fz + 0.071 * Hs}, ex,
	                0.021 * Hs, 0.012 * Hs, 0.0275 * Hs, 0.012 * Hs, kLegL));
	Prim toes =
	    make_seg(V3{fx + 0.004 * Hs, 0.009 * Hs, fz + 0.071 * Hs}, V3{fx + 0.004 * Hs, 0.009 * Hs, fz + 0.105 * Hs}, ex,
	             0.026 * Hs, 0.009 * Hs, 0.021 * Hs, 0.008 * Hs, kLegL);
	toes.rc1 = 0.009 * Hs;
	bb.add(toes);
	bb.add(make_seg(an + V3{0, -0.004 * Hs, 0}, V3{fx + 0.002 * Hs, 0.018 * Hs, fz + 0.055 * Hs}, ex, 0.022 * Hs,
	                0.02 * Hs, 0.02 * Hs, 0.015 * Hs, kLegL));
	V3 mtp{fx + 0.004 * Hs, 0.012 * Hs, fz + 0.071 * Hs};
	size_t leg_last = B.prims.size();

	// Right side: mirror images of the left limbs.
	for (size_t i = arm_first; i < arm_last; ++i) bb.add(mirrored(B.prims[i], kArmR));
	for (size_t i = leg_first; i < leg_last; ++i) bb.add(mirrored(B.prims[i], kLegR));

	// Blend radii (fractions of stature): small under the arm for a clear armpit, larger over the shoulder.
	for (double& k : B.k_group) k = 0.014 * Hs;
	B.k_group[kTorso] = 0.02 * Hs;
	B.k_group[kHead] = 0.012 * Hs;
	B.k_head_torso = 0.02 * Hs;
	B.k_leg = 0.018 * Hs;
	B.k_arm_lo = 0.008 * Hs, B.k_arm_hi = 0.025 * Hs;
	B.y_arm_lo = gh.y - 0.035 * Hu, B.y_arm_hi = gh.y + 0.005 * Hu;

	// Ground truth, H-Anim names; right side mirrored.
	double root_y = y_hip + 0.035 * Hu;
	bb.joint("humanoid_root", V3{0, root_y, -0.01 * Hu}, "");
	bb.joint("sacroiliac", V3{0, y_hip + 0.03 * Hu, -0.04 * Hu}, "humanoid_root");
	for (int j = 24; j >= 0; --j) bb.joint(kSpineNames[j], spine_pt(j), j == 24 ? "humanoid_root" : kSpineNames[j + 1]);
	// skull_tip: straight above the skullbase on the cranial roof (the cranium ellipsoid's top surface there).
	{
		double cz = zs + 0.006 * Hu, dz = (sb.z - cz) / (0.055 * Hu);
		bb.joint("skull_tip", V3{0, B.top - 0.064 * Hu + 0.064 * Hu * std::sqrt(1 - dz * dz), sb.z}, "skullbase");
	}
	size_t side_first = B.joints.size();
	bb.joint("l_hip", hip, "sacroiliac");
	bb.joint("l_knee", kn, "l_hip");
	bb.joint("l_talocrural", an, "l_knee");
	bb.joint("l_metatarsophalangeal", mtp, "l_talocrural");
	bb.joint("l_sternoclavicular", sc, "vt1");
	bb.joint("l_acromioclavicular", ac, "l_sternoclavicular");
	bb.joint("l_shoulder", gh, "l_acromioclavicular");
	bb.joint("l_elbow", el, "l_shoulder");
	bb.joint("l_radiocarpal", wr, "l_elbow");
	size_t side_last = B.joints.size();
	for (size_t i = side_first; i < side_last; ++i) {
		Joint j = B.joints[i];
		j.name[0] = 'r';
		if (j.parent[0] == 'l' && j.parent[1] == '_') j.parent[0] = 'r';
		j.position[0] = -j.position[0];
		B.joints.push_back(j);
	}
}

// Groups, culling boxes (grown by `margin`) and the overall box.
inline void finish_body(Body& B, double margin) {
	for (int g = 0; g < kGroups; ++g) {
		B.members[g].clear();
		B.glo[g] = {kBig, kBig, kBig}, B.ghi[g] = {-kBig, -kBig, -kBig};
	}
	B.lo = {B.loft.lo.x, B.loft.lo.y, B.loft.lo.z}, B.hi = B.loft.hi;
	auto grow = [](V3& lo, V3& hi, V3 a, V3 b) {
		lo = {std::min(lo.x, a.x), std::min(lo.y, a.y), std::min(lo.z, a.z)};
		hi = {std::max(hi.x, b.x), std::max(hi.y, b.y), std::max(hi.z, b.z)};
	};
	for (size_t i = 0; i < B.prims.size(); ++i) {
		Prim& q = B.prims[i];
		set_box(q, 0);
		grow(B.lo, B.hi, q.lo, q.hi);
		set_box(q, margin);
		B.members[q.group].push_back(int(i));
		grow(B.glo[q.group], B.ghi[q.group], q.lo, q.hi);
	}
	V3 m{margin, margin, margin};
	B.loft.lo = B.loft.lo - m, B.loft.hi = B.loft.hi + m;
	grow(B.glo[kTorso], B.ghi[kTorso], B.loft.lo, B.loft.hi);
}

// [SECTION] hash table (open addressing, linear probing, 64-bit keys)
template <class V>
struct Table {
	std::vector<uint64_t> keys;
	std::vector<V> vals;
	size_t mask = 0, count = 0;
	static constexpr uint64_t kEmpty = ~uint64_t(0);

	explicit Table(size_t expected) {
		size_t cap = 1024;
		while (cap < expected * 2) cap <<= 1;
		keys.assign(cap, uint64_t(kEmpty)), vals.resize(cap), mask = cap - 1;
	}
	static size_t hash(uint64_t k) {
		k ^= k >> 31, k *= 0x7fb5d329728ea185ull, k ^= k >> 27, k *= 0x81dadef4bc2dd44dull, k ^= k >> 33;
		return size_t(k);
	}
	// Slot for `key`; `fresh` tells whether it was just inserted.
	V& get(uint64_t key, bool& fresh) {
		if ((count + 1) * 2 > keys.size()) rehash();
		size_t i = hash(key) & mask;
		while (keys[i] != kEmpty && keys[i] != key) i = (i + 1) & mask;
		fresh = keys[i] == kEmpty;
		if (fresh) keys[i] = key, vals[i] = V(), ++count;
		return vals[i];
	}
	void rehash() {
		std::vector<uint64_t> ok;
		std::vector<V> ov;
		ok.swap(keys), ov.swap(vals);
		keys.assign(ok.size() * 2, uint64_t(kEmpty)), vals.resize(ok.size() * 2), mask = keys.size() - 1;
		for (size_t j = 0; j < ok.size(); ++j) {
			if (ok[j] == kEmpty) continue;
			size_t i = hash(ok[j]) & mask;
			while (keys[i] != kEmpty) i = (i + 1) & mask;
			keys[i] = ok[j], vals[i] = ov[j];
		}
	}
};

// [SECTION] marching cubes by face tracing
// Grid point (i, j, k) sits at (i h, oy + j h, oz + k h); x = 0 is a grid plane, so sampling is symmetric.
// Per cube, each face contributes directed segments between its cut edges (inside on the right, seen from
// outside the cube); a face with four cuts is resolved by the sign of its centre value, which both cubes
// sharing the face compute alike. The segments link into closed cycles (each cut edge has one incoming and
// one outgoing segment), which are triangulated inside the cube. Shared faces carry the same segments in
// opposite directions, so the result is a closed, consistently oriented 2-manifold.
const int kBias = 1 << 18;
inline uint64_t pack(int i, int j, int k) {
	return (uint64_t(uint32_t(i + kBias)) << 38) | (uint64_t(uint32_t(j + kBias)) << 19) |
	       uint64_t(uint32_t(k + kBias));
}

struct CubeTables {
	int edge_a[12], edge_b[12]; // corner indices (bit 0 = x, bit 1 = y, bit 2 = z), a < b
	int face_corner[6][4];      // counter-clockwise seen from outside the cube
	int face_edge[6][4];        // edge k joins face_corner[k] and face_corner[k + 1]
	int face_step[6][3];        // neighbour cube across the face
	bool share_face[12][12];
	CubeTables() {
		int e = 0, edge_of[8][8];
		for (int axis = 0; axis < 3; ++axis)
			for (int c = 0; c < 8; ++c)
				if (!(c & (1 << axis)))
					edge_a[e] = c, edge_b[e] = c | (1 << axis), edge_of[c][c | (1 << axis)] = e, ++e;
		auto corner = [](int c) { return V3{double(c & 1), double((c >> 1) & 1), double((c >> 2) & 1)}; };
		std::memset(share_face, 0, sizeof share_face);
		for (int f = 0; f < 6; ++f) {
			int axis = f / 2, side = f % 2, u = (axis + 1) % 3, v = (axis + 2) % 3;
			int base = side << axis;
			int q[4] = {base, base | (1 << u), base | (1 << u) | (1 << v), base | (1 << v)};
			V3 n{0, 0, 0};
			(axis == 0 ? n.x : axis == 1 ? n.y : n.z) = side ? 1 : -1;
			if (dot(cross(corner(q[1]) - corner(q[0]), corner(q[2]) - corner(q[1])), n) < 0) std::swap(q[1], q[3]);
			for (int k = 0; k < 4; ++k) {
				face_corner[f][k] = q[k];
				int a = std::min(q[k], q[(k + 1) % 4]), b = std::max(q[k], q[(k + 1) % 4]);
				face_edge[f][k] = edge_of[a][b];
			}
			for (int k = 0; k < 4; ++k)
				for (int l = 0; l < 4; ++l) share_face[face_edge[f][k]][face_edge[f][l]] = true;
			face_step[f][0] = face_step[f][1] = face_step[f][2] = 0;
			face_step[f][axis] = side ? 1 : -1;
		}
	}
};

struct Mesher {
	const Body& body;
	double h, oy, oz;
	CubeTables tab;
	Table<double> values;
	Table<uint32_t> edge_vertex;
	Table<char> visited;
	std::vector<uint64_t> queue;
	std::vector<double> pos;
	std::vector<uint32_t> tris;

	Mesher(const Body& b, double cell, size_t expected_vertices)
	    : body(b), h(cell), values(expected_vertices * 2), edge_vertex(expected_vertices), visited(expected_vertices) {
		oy = -0.5 * h; // soles at y = 0 fall between grid planes
		oz = -0.5 * h;
	}

	V3 point(int i, int j, int k) const {
		return {i * h, oy + j * h, oz + k * h};
	}

	double value(int i, int j, int k) {
		bool fresh;
		double& v = values.get(pack(i, j, k), fresh);
		if (fresh) v = body.eval(point(i, j, k));
		return v;
	}

	// Vertex on the grid edge from point a along `axis` (one end inside, one outside): linear interpolation
	// refined by one regula-falsi step, kept off the end points so that no triangle degenerates.
	uint32_t vertex(const int* a, int axis, double fa, double fb) {
		bool fresh;
		uint32_t& idx = edge_vertex.get((pack(a[0], a[1], a[2]) << 2) | uint64_t(axis), fresh);
		if (!fresh) return idx;
		V3 pa = point(a[0], a[1], a[2]), pb = pa;
		(axis == 0 ? pb.x : axis == 1 ? pb.y : pb.z) += h;
		double t = fa / (fa - fb);
		double ft = body.eval(pa + (pb - pa) * t);
		if ((ft < 0) == (fa < 0)) t = t + (1 - t) * ft / (ft - fb);
		else t = t * fa / (fa - ft);
		t = clampd(t, 0.01, 0.99);
		V3 p = pa + (pb - pa) * t;
		idx = uint32_t(pos.size() / 3);
		pos.push_back(p.x), pos.push_back(p.y), pos.push_back(p.z);
		return idx;
	}

	void push(int i, int j, int k) {
		bool fresh;
		visited.get(pack(i, j, k), fresh);
		if (fresh) queue.push_back(pack(i, j, k));
	}

	double dist2(uint32_t x, uint32_t y) const {
		double dx = pos[3 * x] - pos[3 * y], dy = pos[3 * x + 1] - pos[3 * y + 1], dz = pos[3 * x + 2] - pos[3 * y + 2];
		return dx * dx + dy * dy + dz * dz;
	}

	// Triangulates one oriented cycle. Diagonals between two points of one face could be repeated by the
	// neighbouring cube, so a cycle holding such a pair gets a fan around a new centre vertex instead.
	void polygon(const uint32_t* v, const int* e, int n) {
		if (n < 3) return; // cannot happen: a cycle crosses at least three faces
		bool risky = false;
		for (int x = 0; x < n; ++x)
			for (int y = x + 2; y < n; ++y)
				if (!(x == 0 && y == n - 1) && tab.share_face[e[x]][e[y]]) risky = true;
		if (risky) {
			V3 c{0, 0, 0};
			for (int x = 0; x < n; ++x) c = c + V3{pos[3 * v[x]], pos[3 * v[x] + 1], pos[3 * v[x] + 2]};
			c = c * (1.0 / n);
			uint32_t ci = uint32_t(pos.size() / 3);
			pos.push_back(c.x), pos.push_back(c.y), pos.push_back(c.z);
			for (int x = 0; x < n; ++x) tris.push_back(ci), tris.push_back(v[x]), tris.push_back(v[(x + 1) % n]);
			return;
		}
		// Ear clipping, always cutting the shortest available diagonal.
		uint32_t r[12];
		int m = std::min(std::max(n, 3), 12);
		for (int x = 0; x < m; ++x) r[x] = v[x];
		while (m > 3) {
			int best = 0;
			double bd = 1e300;
			for (int x = 0; x < m; ++x) {
				double d = dist2(r[(x + m - 1) % m], r[(x + 1) % m]);
				if (d < bd) bd = d, best = x;
			}
			tris.push_back(r[(best + m - 1) % m]), tris.push_back(r[best]), tris.push_back(r[(best + 1) % m]);
			for (int x = best; x + 1 < m; ++x) r[x] = r[x + 1];
			--m;
		}
		tris.push_back(r[0]), tris.push_back(r[1]), tris.push_back(r[2]);
	}

	void cube(int i, int j, int k) {
		int g[8][3];
		double f[8];
		bool in[8];
		int n_in = 0;
		for (int c = 0; c < 8; ++c) {
			g[c][0] = i + (c & 1), g[c][1] = j + ((c >> 1) & 1), g[c][2] = k + ((c >> 2) & 1);
			f[c] = value(g[c][0], g[c][1], g[c][2]);
			in[c] = f[c] < 0;
			n_in += in[c];
		}
		if (n_in == 0 || n_in == 8) return;
		// Directed segments per face: from an outside->inside cut to an inside->outside cut (CCW walk).
		int next[12];
		for (int& x : next) x = -1;
		for (int q = 0; q < 6; ++q) {
			const int* fc = tab.face_corner[q];
			int cuts = 0, s = in[fc[0]] + in[fc[1]] + in[fc[2]] + in[fc[3]];
			if (s == 0 || s == 4) continue;
			push(i + tab.face_step[q][0], j + tab.face_step[q][1], k + tab.face_step[q][2]);
			for (int x = 0; x < 4; ++x) cuts += in[fc[x]] != in[fc[(x + 1) % 4]];
			bool joined = cuts == 4 && f[fc[0]] + f[fc[1]] + f[fc[2]] + f[fc[3]] < 0;
			for (int x = 0; x < 4; ++x) {
				if (in[fc[x]] || !in[fc[(x + 1) % 4]]) continue; // not an outside->inside cut
				int partner = x;
				if (cuts == 2) {
					do partner = (partner + 1) % 4;
					while (!(in[fc[partner]] && !in[fc[(partner + 1) % 4]]));
				} else partner = joined ? (x + 3) % 4 : (x + 1) % 4;
				next[tab.face_edge[q][x]] = tab.face_edge[q][partner];
			}
		}
		// Follow the cycles.
		bool done[12] = {false};
		for (int e0 = 0; e0 < 12; ++e0) {
			if (next[e0] < 0 || done[e0]) continue;
			uint32_t v[12];
			int es[12], n = 0;
			for (int e = e0; !done[e] && n < 12; e = next[e]) {
				done[e] = true;
				int a = tab.edge_a[e], b = tab.edge_b[e], axis = (b ^ a) == 1 ? 0 : ((b ^ a) == 2 ? 1 : 2);
				es[n] = e;
				v[n++] = vertex(g[a], axis, f[a], f[b]);
			}
			polygon(v, es, n);
		}
	}

	// Seed: from a point inside, walk along +x to the first outside grid point; the cube on that edge is cut.
	void seed(V3 p) {
		int i = int(std::floor(p.x / h + 0.5)), j = int(std::floor((p.y - oy) / h + 0.5));
		int k = int(std::floor((p.z - oz) / h + 0.5));
		if (value(i, j, k) >= 0) return;
		for (int n = 0; n < 100000 && value(i + 1, j, k) < 0; ++n) ++i;
		push(i, j, k);
	}

	void run() {
		for (size_t q = 0; q < queue.size(); ++q) {
			uint64_t key = queue[q];
			int i = int((key >> 38) & 0x7ffff) - kBias, j = int((key >> 19) & 0x7ffff) - kBias;
			int k = int(key & 0x7ffff) - kBias;
			cube(i, j, k);
		}
	}
};

} // namespace detail

const Joint* Human::find(const char* name) const {
	for (const Joint& j : joints)
		if (j.name == name) return &j;
	return nullptr;
}

Human generate(const Params& in) {
	using namespace detail;
	Params p = in;
	auto fix = [](double v, double lo, double hi, double def) { return std::isfinite(v) ? clampd(v, lo, hi) : def; };
	p.height = fix(p.height, 0.1, 1e4, 1.75);
	p.girth = fix(p.girth, 0.5, 2.0, 1.0);
	p.shoulder_width = fix(p.shoulder_width, 0.6, 1.6, 1.0);
	p.hip_width = fix(p.hip_width, 0.6, 1.6, 1.0);
	p.leg_length = fix(p.leg_length, 0.8, 1.2, 1.0);
	p.arm_abduction_deg = fix(p.arm_abduction_deg, -30, 180, 45);
	p.elbow_flexion_deg = fix(p.elbow_flexion_deg, 0, 150, 0);
	p.leg_spread_deg = fix(p.leg_spread_deg, 0, 30, 4);
	p.scale = std::isfinite(p.scale) && p.scale > 0 ? p.scale : 1.0;
	int target = std::min(std::max(p.target_triangles, 2000), 1000000);

	// Cell size from the triangle budget: triangles ~ kTriPerArea * area / cell^2 (measured for this mesher),
	// with the skin area estimated from stature and girth.
	const double kTriPerArea = 2.9;
	double area = 0.60 * p.height * p.height * (0.45 + 0.55 * p.girth);
	double cell = std::sqrt(kTriPerArea * area / target);

	Body body;
	build_body(p, body);
	// Coarse grids cannot resolve wrists, fingers and ankles thinner than a cell: thicken limb parts to at least
	// 0.7 cell so that the mesh stays one piece (no effect from about 20k triangles up).
	double floor_r = 0.7 * cell;
	for (Prim& q : body.prims) {
		if (q.group < kArmL) continue;
		for (double* r : {&q.ru0, &q.rv0, &q.ru1, &q.rv1, &q.rc0, &q.rc1}) *r = std::max(*r, floor_r);
	}
	finish_body(body, 2 * cell + 0.06 * body.stature);

	Mesher m(body, cell, size_t(target) / 2 + 16);
	for (const Prim& q : body.prims) m.seed(q.a + q.ax * (0.5 * q.length));
	for (const Joint& j : body.joints) m.seed(V3{j.position[0], j.position[1], j.position[2]});
	m.run();

	// Transform p' = scale R p + t; a reflecting R flips the winding so that faces stay outward.
	Human out;
	const double* R = p.rotation;
	double s = p.scale;
	auto xf = [&](const double* v, double* o) {
		for (int r = 0; r < 3; ++r)
			o[r] = s * (R[3 * r] * v[0] + R[3 * r + 1] * v[1] + R[3 * r + 2] * v[2]) + p.translation[r];
	};
	out.positions.resize(m.pos.size());
	for (size_t i = 0; i < m.pos.size(); i += 3) {
		double o[3];
		xf(&m.pos[i], o);
		out.positions[i] = float(o[0]), out.positions[i + 1] = float(o[1]), out.positions[i + 2] = float(o[2]);
	}
	double det =
	    R[0] * (R[4] * R[8] - R[5] * R[7]) - R[1] * (R[3] * R[8] - R[5] * R[6]) + R[2] * (R[3] * R[7] - R[4] * R[6]);
	out.indices = std::move(m.tris);
	if (det < 0)
		for (size_t i = 0; i < out.indices.size(); i += 3) std::swap(out.indices[i + 1], out.indices[i + 2]);
	out.joints = body.joints;
	for (Joint& j : out.joints) {
		double o[3];
		xf(j.position, o);
		std::memcpy(j.position, o, sizeof o);
	}
	out.height = body.top * s;
	out.cell_size = cell;
	return out;
}

bool write_obj(const Human& h, const char* path) {
	FILE* f = std::fopen(path, "w");
	if (!f) return false;
	std::fprintf(f, "# skelfit synthetic human: %zu vertices, %zu triangles\n", h.positions.size() / 3,
	             h.indices.size() / 3);
	for (size_t i = 0; i + 2 < h.positions.size(); i += 3)
		std::fprintf(f, "v %.7g %.7g %.7g\n", double(h.positions[i]), double(h.positions[i + 1]),
		             double(h.positions[i + 2]));
	for (size_t i = 0; i + 2 < h.indices.size(); i += 3)
		std::fprintf(f, "f %u %u %u\n", h.indices[i] + 1, h.indices[i + 1] + 1, h.indices[i + 2] + 1);
	bool ok = !std::ferror(f);
	return std::fclose(f) == 0 && ok;
}

bool write_joints(const Human& h, const char* path) {
	FILE* f = std::fopen(path, "w");
	if (!f) return false;
	std::fprintf(f, "# skelfit synthetic human ground truth (H-Anim names): name x y z parent\n");
	for (const Joint& j : h.joints) {
		std::fprintf(f, "%s %.9g %.9g %.9g", j.name.c_str(), j.position[0], j.position[1], j.position[2]);
		if (!j.parent.empty()) std::fprintf(f, " %s", j.parent.c_str());
		std::fprintf(f, "\n");
	}
	bool ok = !std::ferror(f);
	return std::fclose(f) == 0 && ok;
}

} // namespace skelfit_synth
