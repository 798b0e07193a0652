// Tests of the synthetic-human generator: mesh validity, proportions, pose parameters and ground truth.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <map>
#include <string>
#include <unordered_map>
#include <vector>

#include "synth.hpp"

namespace {

using skelfit_synth::Human;
using skelfit_synth::Joint;
using skelfit_synth::Params;

const double kPi = 3.14159265358979323846;

struct D3 {
	double x, y, z;
};
D3 operator-(D3 a, D3 b) {
	return {a.x - b.x, a.y - b.y, a.z - b.z};
}
D3 operator+(D3 a, D3 b) {
	return {a.x + b.x, a.y + b.y, a.z + b.z};
}
D3 operator*(D3 a, double s) {
	return {a.x * s, a.y * s, a.z * s};
}
double dot(D3 a, D3 b) {
	return a.x * b.x + a.y * b.y + a.z * b.z;
}
D3 cross(D3 a, D3 b) {
	return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
double norm(D3 a) {
	return std::sqrt(dot(a, a));
}

D3 vert(const Human& h, uint32_t i) {
	return {double(h.positions[3 * i]), double(h.positions[3 * i + 1]), double(h.positions[3 * i + 2])};
}
D3 joint(const Human& h, const char* name) {
	const Joint* j = h.find(name);
	REQUIRE_MESSAGE(j != nullptr, name);
	return {j->position[0], j->position[1], j->position[2]};
}

Human make(double arms = 45, double legs = 4, int triangles = 30000) {
	Params p;
	p.arm_abduction_deg = arms;
	p.leg_spread_deg = legs;
	p.target_triangles = triangles;
	return skelfit_synth::generate(p);
}

// Edge-use census: every undirected edge twice, once in each direction.
struct Topology {
	bool manifold = true;
	long vertices = 0, edges = 0, faces = 0, components = 0, unused_vertices = 0;
};

Topology topology(const Human& h) {
	Topology t;
	size_t nv = h.positions.size() / 3;
	std::unordered_map<uint64_t, int> directed;
	directed.reserve(h.indices.size() * 2);
	std::vector<uint32_t> parent(nv);
	for (size_t i = 0; i < nv; ++i) parent[i] = uint32_t(i);
	auto root = [&](uint32_t a) {
		while (parent[a] != a) a = parent[a] = parent[parent[a]];
		return a;
	};
	std::vector<char> used(nv, 0);
	for (size_t f = 0; f < h.indices.size(); f += 3) {
		for (int e = 0; e < 3; ++e) {
			uint32_t a = h.indices[f + e], b = h.indices[f + (e + 1) % 3];
			used[a] = 1;
			if (++directed[(uint64_t(a) << 32) | b] != 1) t.manifold = false;
			parent[root(a)] = root(b);
		}
	}
	for (const auto& d : directed) {
		uint64_t rev = (d.first << 32) | (d.first >> 32);
		auto it = directed.find(rev);
		if (it == directed.end() || it->second != 1) t.manifold = false;
	}
	t.vertices = long(nv);
	t.faces = long(h.indices.size() / 3);
	t.edges = long(directed.size() / 2);
	for (size_t i = 0; i < nv; ++i) {
		if (!used[i]) ++t.unused_vertices;
		else if (root(uint32_t(i)) == i) ++t.components;
	}
	return t;
}

double signed_volume(const Human& h) {
	double v = 0;
	for (size_t f = 0; f < h.indices.size(); f += 3)
		v += dot(vert(h, h.indices[f]), cross(vert(h, h.indices[f + 1]), vert(h, h.indices[f + 2]))) / 6;
	return v;
}

// Generalised winding number (sum of signed solid angles, Van Oosterom & Strackee).
double winding(const Human& h, D3 p) {
	double w = 0;
	for (size_t f = 0; f < h.indices.size(); f += 3) {
		D3 a = vert(h, h.indices[f]) - p, b = vert(h, h.indices[f + 1]) - p, c = vert(h, h.indices[f + 2]) - p;
		double la = norm(a), lb = norm(b), lc = norm(c);
		double num = dot(a, cross(b, c));
		double den = la * lb * lc + dot(a, b) * lc + dot(a, c) * lb + dot(b, c) * la;
		w += 2 * std::atan2(num, den);
	}
	return w / (4 * kPi);
}

// Distance from p to triangle abc (closest point by region, Ericson 5.1.5).
double point_triangle(D3 p, D3 a, D3 b, D3 c) {
	D3 ab = b - a, ac = c - a, ap = p - a;
	double d1 = dot(ab, ap), d2 = dot(ac, ap);
	if (d1 <= 0 && d2 <= 0) return norm(ap);
	D3 bp = p - b;
	double d3 = dot(ab, bp), d4 = dot(ac, bp);
	if (d3 >= 0 && d4 <= d3) return norm(bp);
	double vc = d1 * d4 - d3 * d2;
	if (vc <= 0 && d1 >= 0 && d3 <= 0) return norm(p - (a + ab * (d1 / (d1 - d3))));
	D3 cp = p - c;
	double d5 = dot(ab, cp), d6 = dot(ac, cp);
	if (d6 >= 0 && d5 <= d6) return norm(cp);
	double vb = d5 * d2 - d1 * d6;
	if (vb <= 0 && d2 >= 0 && d6 <= 0) return norm(p - (a + ac * (d2 / (d2 - d6))));
	double va = d3 * d6 - d5 * d4;
	if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0)
		return norm(p - (b + (c - b) * ((d4 - d3) / ((d4 - d3) + (d5 - d6)))));
	double den = 1 / (va + vb + vc);
	return norm(p - (a + ab * (vb * den) + ac * (vc * den)));
}

double surface_distance(const Human& h, D3 p) {
	double best = 1e30;
	for (size_t f = 0; f < h.indices.size(); f += 3)
		best = std::min(best,
		                point_triangle(p, vert(h, h.indices[f]), vert(h, h.indices[f + 1]), vert(h, h.indices[f + 2])));
	return best;
}

struct Box {
	D3 lo{1e30, 1e30, 1e30}, hi{-1e30, -1e30, -1e30};
};
Box bounds(const Human& h) {
	Box b;
	for (size_t i = 0; i < h.positions.size() / 3; ++i) {
		D3 v = vert(h, uint32_t(i));
		b.lo = {std::min(b.lo.x, v.x), std::min(b.lo.y, v.y), std::min(b.lo.z, v.z)};
		b.hi = {std::max(b.hi.x, v.x), std::max(b.hi.y, v.y), std::max(b.hi.z, v.z)};
	}
	return b;
}

// Points where the mesh crosses the line {x = 0, y = y0}: the z values of the median section at that height.
std::vector<double> median_line(const Human& h, double y0) {
	std::vector<double> zs;
	for (size_t f = 0; f < h.indices.size(); f += 3) {
		D3 p[3] = {vert(h, h.indices[f]), vert(h, h.indices[f + 1]), vert(h, h.indices[f + 2])};
		// Segment of the triangle in the plane x = 0, then its point at height y0.
		D3 s[2];
		int n = 0;
		for (int e = 0; e < 3 && n < 2; ++e) {
			D3 a = p[e], b = p[(e + 1) % 3];
			if ((a.x < 0) != (b.x < 0)) s[n++] = a + (b - a) * (a.x / (a.x - b.x));
		}
		if (n == 2 && (s[0].y - y0) * (s[1].y - y0) <= 0 && s[0].y != s[1].y)
			zs.push_back(s[0].z + (s[1].z - s[0].z) * (y0 - s[0].y) / (s[1].y - s[0].y));
	}
	std::sort(zs.begin(), zs.end());
	return zs;
}

// x coordinates (sorted) where the line {y = y0, z = z0} crosses the mesh.
std::vector<double> x_line(const Human& h, double y0, double z0) {
	std::vector<double> xs;
	for (size_t f = 0; f < h.indices.size(); f += 3) {
		D3 a = vert(h, h.indices[f]), b = vert(h, h.indices[f + 1]), c = vert(h, h.indices[f + 2]);
		// 2D barycentric test in the (y, z) plane.
		double d = (b.y - a.y) * (c.z - a.z) - (c.y - a.y) * (b.z - a.z);
		if (d == 0) continue;
		double u = ((y0 - a.y) * (c.z - a.z) - (c.y - a.y) * (z0 - a.z)) / d;
		double v = ((b.y - a.y) * (z0 - a.z) - (y0 - a.y) * (b.z - a.z)) / d;
		if (u < 0 || v < 0 || u + v > 1) continue;
		xs.push_back(a.x + u * (b.x - a.x) + v * (c.x - a.x));
	}
	std::sort(xs.begin(), xs.end());
	return xs;
}

// Length of the mesh section by the plane through c with normal n, counting only parts within r of c.
double section_perimeter(const Human& h, D3 c, D3 n, double r) {
	double total = 0;
	for (size_t f = 0; f < h.indices.size(); f += 3) {
		D3 p[3] = {vert(h, h.indices[f]), vert(h, h.indices[f + 1]), vert(h, h.indices[f + 2])};
		D3 s[2];
		int k = 0;
		for (int e = 0; e < 3 && k < 2; ++e) {
			double da = dot(p[e] - c, n), db = dot(p[(e + 1) % 3] - c, n);
			if ((da < 0) != (db < 0)) s[k++] = p[e] + (p[(e + 1) % 3] - p[e]) * (da / (da - db));
		}
		if (k == 2 && norm(s[0] - c) < r && norm(s[1] - c) < r) total += norm(s[1] - s[0]);
	}
	return total;
}

double angle_deg(D3 a, D3 b) {
	return std::acos(std::max(-1.0, std::min(1.0, dot(a, b) / (norm(a) * norm(b))))) * 180 / kPi;
}

} // namespace

TEST_CASE("synth: mesh is closed, manifold and welded") {
	for (int tris : {2000, 30000}) {
		Human h = make(45, 4, tris);
		Topology t = topology(h);
		CHECK(t.manifold);
		CHECK(t.unused_vertices == 0);
		// Welded: no two vertices share a position.
		std::map<std::vector<float>, int> seen;
		bool duplicate = false;
		for (size_t i = 0; i < h.positions.size(); i += 3)
			duplicate |=
			    !seen.emplace(std::vector<float>(h.positions.begin() + long(i), h.positions.begin() + long(i) + 3), 0)
			         .second;
		CHECK_FALSE(duplicate);
	}
}

TEST_CASE("synth: faces point outward, none is degenerate, volume is that of an adult") {
	Human h = make();
	// 1.75 m, BMI about 23: about 70 kg at 1.01 kg/l, so 0.07 m^3; accept 0.05..0.09.
	double v = signed_volume(h);
	CHECK(v > 0.05);
	CHECK(v < 0.09);
	double min_area = 1e30;
	bool repeated = false;
	for (size_t f = 0; f < h.indices.size(); f += 3) {
		uint32_t a = h.indices[f], b = h.indices[f + 1], c = h.indices[f + 2];
		repeated |= a == b || b == c || a == c;
		min_area = std::min(min_area, 0.5 * norm(cross(vert(h, b) - vert(h, a), vert(h, c) - vert(h, a))));
	}
	CHECK_FALSE(repeated);
	CHECK(min_area > 1e-10); // m^2
}

TEST_CASE("synth: one closed genus-0 surface (Euler characteristic 2) across arm and leg poses") {
	const double poses[][2] = {{45, 4}, {90, 4}, {25, 0}, {35, 8}, {60, 15}, {90, 15}, {25, 15}, {70, 0}};
	for (const auto& pose : poses) {
		Human h = make(pose[0], pose[1]);
		Topology t = topology(h);
		INFO("arms " << pose[0] << " legs " << pose[1]);
		CHECK(t.manifold);
		CHECK(t.components == 1);
		CHECK(t.vertices - t.edges + t.faces == 2);
	}
}

TEST_CASE("synth: body shape parameters keep one genus-0 surface with the joints inside") {
	struct Shape {
		double girth, shoulders, hips, legs, elbows;
	};
	const Shape shapes[] = {{0.8, 1, 1, 1, 0},    {1.5, 1, 1, 1, 0}, {1, 1.2, 0.85, 1, 0},
	                        {1, 0.85, 1.2, 1, 0}, {1, 1, 1, 0.9, 0}, {1.2, 1, 1, 1.1, 90}};
	for (const Shape& sh : shapes) {
		Params p;
		p.girth = sh.girth, p.shoulder_width = sh.shoulders, p.hip_width = sh.hips;
		p.leg_length = sh.legs, p.elbow_flexion_deg = sh.elbows;
		p.target_triangles = 20000;
		Human h = skelfit_synth::generate(p);
		Topology t = topology(h);
		INFO("girth " << sh.girth << " shoulders " << sh.shoulders << " hips " << sh.hips << " legs " << sh.legs
		              << " elbows " << sh.elbows);
		CHECK(t.manifold);
		CHECK(t.components == 1);
		CHECK(t.vertices - t.edges + t.faces == 2);
		CHECK(bounds(h).hi.y == doctest::Approx(1.75).epsilon(0.01));
		for (const char* name : {"l_radiocarpal", "l_elbow", "l_talocrural", "vt6", "vl3", "skullbase", "l_hip"})
			CHECK(winding(h, joint(h, name)) > 0.5);
	}
	// Girth scales the volume.
	Params slim, heavy;
	slim.girth = 0.8, heavy.girth = 1.5;
	slim.target_triangles = heavy.target_triangles = 20000;
	CHECK(signed_volume(skelfit_synth::generate(heavy)) > 1.8 * signed_volume(skelfit_synth::generate(slim)));
}

TEST_CASE("synth: bounding-box height equals Params.height within 1% for any leg spread") {
	const double cases[][2] = {{1.75, 4}, {1.5, 0}, {2.0, 15}, {1.62, 10}};
	for (const auto& c : cases) {
		Params p;
		p.height = c[0];
		p.leg_spread_deg = c[1];
		Human h = skelfit_synth::generate(p);
		Box b = bounds(h);
		INFO("height " << c[0] << " spread " << c[1]);
		CHECK(std::fabs((b.hi.y - b.lo.y) - c[0]) < 0.01 * c[0]);
		CHECK(std::fabs(b.lo.y) < 0.002 * c[0]); // soles on the ground
		CHECK(h.height == doctest::Approx(c[0]).epsilon(1e-9));
	}
}

TEST_CASE("synth: triangle count is within a factor 1.5 of the target") {
	for (int target : {2000, 30000, 200000}) {
		Human h = make(45, 4, target);
		double n = double(h.indices.size() / 3);
		INFO("target " << target << " got " << n);
		CHECK(n > target / 1.5);
		CHECK(n < target * 1.5);
	}
	// Heavier bodies and other poses stay within the bound too.
	Params p;
	p.girth = 1.5;
	p.arm_abduction_deg = 90;
	double n = double(skelfit_synth::generate(p).indices.size() / 3);
	CHECK(n > 30000 / 1.5);
	CHECK(n < 30000 * 1.5);
}

TEST_CASE("synth: every joint is inside the body, limb joints at least 5 mm below the skin") {
	Human h = make();
	REQUIRE(h.joints.size() == 46);
	for (const Joint& j : h.joints) {
		D3 p{j.position[0], j.position[1], j.position[2]};
		INFO(j.name);
		if (j.name == "skull_tip") {
			CHECK(surface_distance(h, p) < 0.01);
			CHECK(p.y > bounds(h).hi.y - 0.01);
			continue;
		}
		CHECK(winding(h, p) > 0.5);
		bool limb = j.name.find("hip") != std::string::npos || j.name.find("knee") != std::string::npos ||
		            j.name.find("talocrural") != std::string::npos || j.name.find("metatarso") != std::string::npos ||
		            j.name.find("shoulder") != std::string::npos || j.name.find("elbow") != std::string::npos ||
		            j.name.find("radiocarpal") != std::string::npos;
		if (limb) CHECK(surface_distance(h, p) >= 0.005);
		else CHECK(surface_distance(h, p) >= 0.002);
	}
}

TEST_CASE("synth: joints carry the H-Anim names and parents") {
	Human h = make();
	const char* const chain[][2] = {{"humanoid_root", ""},
	                                {"sacroiliac", "humanoid_root"},
	                                {"l_hip", "sacroiliac"},
	                                {"r_hip", "sacroiliac"},
	                                {"l_knee", "l_hip"},
	                                {"r_talocrural", "r_knee"},
	                                {"l_metatarsophalangeal", "l_talocrural"},
	                                {"vl5", "humanoid_root"},
	                                {"vl4", "vl5"},
	                                {"vl1", "vl2"},
	                                {"vt12", "vl1"},
	                                {"vt1", "vt2"},
	                                {"vc7", "vt1"},
	                                {"vc1", "vc2"},
	                                {"skullbase", "vc1"},
	                                {"skull_tip", "skullbase"},
	                                {"l_sternoclavicular", "vt1"},
	                                {"r_acromioclavicular", "r_sternoclavicular"},
	                                {"l_shoulder", "l_acromioclavicular"},
	                                {"r_elbow", "r_shoulder"},
	                                {"l_radiocarpal", "l_elbow"}};
	for (const auto& c : chain) {
		const Joint* j = h.find(c[0]);
		REQUIRE_MESSAGE(j != nullptr, c[0]);
		CHECK(j->parent == c[1]);
	}
	CHECK(h.find("no_such_joint") == nullptr);
	// Every parent named exists, and names are unique.
	std::map<std::string, int> names;
	for (const Joint& j : h.joints) ++names[j.name];
	for (const Joint& j : h.joints) {
		CHECK(names[j.name] == 1);
		if (!j.parent.empty()) CHECK(names.count(j.parent) == 1);
	}
}

TEST_CASE("synth: left and right mirror each other (x -> -x) within 1 mm") {
	Human h = make(45, 4, 30000);
	Box b = bounds(h);
	CHECK(std::fabs(b.lo.x + b.hi.x) < 0.001);
	for (const Joint& j : h.joints) {
		std::string mate = j.name;
		if (mate.compare(0, 2, "l_") == 0) mate[0] = 'r';
		else if (mate.compare(0, 2, "r_") == 0) mate[0] = 'l';
		D3 a = joint(h, j.name.c_str()), m = joint(h, mate.c_str());
		INFO(j.name);
		CHECK(std::fabs(a.x + m.x) < 0.001);
		CHECK(std::fabs(a.y - m.y) < 0.001);
		CHECK(std::fabs(a.z - m.z) < 0.001);
	}
}

TEST_CASE("synth: rotation, scale and translation move mesh and joints identically") {
	Params p;
	p.target_triangles = 8000;
	Human base = skelfit_synth::generate(p);
	double a = 0.7, c = std::cos(a), s = std::sin(a);
	// Rotation about the axis (1, 1, 0)/sqrt(2) composed by hand: R = rot_z(0.7) * rot_x(0.7).
	double R[9] = {c, -s * c, s * s, s, c * c, -c * s, 0, s, c};
	std::memcpy(p.rotation, R, sizeof R);
	p.scale = 2.5;
	p.translation[0] = 10, p.translation[1] = -3, p.translation[2] = 0.5;
	Human moved = skelfit_synth::generate(p);
	REQUIRE(moved.positions.size() == base.positions.size());
	REQUIRE(moved.indices == base.indices);
	auto xf = [&](D3 v) {
		return D3{p.scale * (R[0] * v.x + R[1] * v.y + R[2] * v.z) + 10,
		          p.scale * (R[3] * v.x + R[4] * v.y + R[5] * v.z) - 3,
		          p.scale * (R[6] * v.x + R[7] * v.y + R[8] * v.z) + 0.5};
	};
	double worst = 0;
	for (uint32_t i = 0; i < base.positions.size() / 3; ++i)
		worst = std::max(worst, norm(xf(vert(base, i)) - vert(moved, i)));
	CHECK(worst < 1e-5);
	for (size_t i = 0; i < base.joints.size(); ++i) {
		const double* q = base.joints[i].position;
		CHECK(norm(xf({q[0], q[1], q[2]}) -
		           D3{moved.joints[i].position[0], moved.joints[i].position[1], moved.joints[i].position[2]}) < 1e-9);
	}
	CHECK(moved.height == doctest::Approx(base.height * 2.5));
	CHECK(signed_volume(moved) == doctest::Approx(signed_volume(base) * 2.5 * 2.5 * 2.5).epsilon(1e-4));
	// A mirroring transform keeps the faces outward.
	Params mir;
	mir.target_triangles = 8000;
	mir.rotation[0] = -1;
	CHECK(signed_volume(skelfit_synth::generate(mir)) > 0);
}

TEST_CASE("synth: spine descends from skullbase to vl5 with cervical < thoracic < lumbar spacing") {
	Human h = make();
	std::vector<std::string> names = {"skullbase"};
	for (int i = 1; i <= 7; ++i) names.push_back("vc" + std::to_string(i));
	for (int i = 1; i <= 12; ++i) names.push_back("vt" + std::to_string(i));
	for (int i = 1; i <= 5; ++i) names.push_back("vl" + std::to_string(i));
	double sum[3] = {0, 0, 0};
	int count[3] = {0, 0, 0};
	for (size_t i = 0; i + 1 < names.size(); ++i) {
		D3 a = joint(h, names[i].c_str()), b = joint(h, names[i + 1].c_str());
		INFO(names[i]);
		CHECK(b.y < a.y);
		CHECK(a.x == 0);
		int region = i < 7 ? 0 : (i < 19 ? 1 : 2);
		sum[region] += norm(b - a), ++count[region];
	}
	double c = sum[0] / count[0], t = sum[1] / count[1], l = sum[2] / count[2];
	CHECK(c < t);
	CHECK(t < l);
	// Realistic sizes for 1.75 m: cervical about 16 mm, thoracic about 22 mm, lumbar about 35 mm.
	CHECK(c == doctest::Approx(0.016).epsilon(0.2));
	CHECK(t == doctest::Approx(0.022).epsilon(0.2));
	CHECK(l == doctest::Approx(0.035).epsilon(0.2));
	// Heights (Drillis & Contini): C7/T1 a little above the shoulders, L5/S1 above the hips.
	CHECK(joint(h, "vc7").y > joint(h, "l_shoulder").y);
	CHECK(joint(h, "vl5").y > joint(h, "l_hip").y + 0.05);
	CHECK(joint(h, "sacroiliac").y > joint(h, "l_hip").y);
}

TEST_CASE("synth: back bulges behind T6/T7, is hollow at L3/L4, spine 0.035-0.045 H in front of the skin") {
	Human h = make(45, 4, 200000);
	const double H = 1.75;
	auto back = [&](double y) {
		std::vector<double> zs = median_line(h, y);
		REQUIRE(zs.size() >= 2);
		return zs.front();
	};
	D3 t6 = joint(h, "vt6"), l3 = joint(h, "vl3");
	double depth_t6 = t6.z - back(t6.y), depth_l3 = l3.z - back(l3.y);
	CHECK(depth_t6 > 0.035 * H);
	CHECK(depth_t6 < 0.045 * H);
	CHECK(depth_l3 > 0.035 * H);
	CHECK(depth_l3 < 0.045 * H);
	// Kyphosis: the back is furthest behind at T6/T7; lordosis: furthest forward at L3/L4; buttocks behind that.
	double b6 = back(t6.y);
	for (double dy : {-0.06, -0.03, 0.03, 0.06}) CHECK(back(t6.y + dy * H) > b6);
	double b3 = back(l3.y);
	for (double dy : {-0.03, 0.03, 0.06}) CHECK(back(l3.y + dy * H) < b3);
	CHECK(back(joint(h, "sacroiliac").y - 0.03 * H) < b3 - 0.02 * H);
	// Chest and belly in front of the spine.
	CHECK(median_line(h, t6.y).back() > t6.z + 0.06 * H);
}

TEST_CASE("synth: T-pose arms are horizontal within 1 degree") {
	Human h = make(90, 4);
	for (const char* side : {"l_", "r_"}) {
		D3 s = joint(h, (std::string(side) + "shoulder").c_str()), e = joint(h, (std::string(side) + "elbow").c_str());
		D3 w = joint(h, (std::string(side) + "radiocarpal").c_str());
		CHECK(std::fabs(std::atan2(e.y - s.y, std::fabs(e.x - s.x)) * 180 / kPi) < 1);
		CHECK(std::fabs(std::atan2(w.y - e.y, std::fabs(w.x - e.x)) * 180 / kPi) < 1);
	}
}

TEST_CASE("synth: arm abduction and elbow flexion follow the parameters within 0.1 degree") {
	for (double a : {25.0, 45.0, 70.0, 90.0}) {
		for (double flex : {0.0, 40.0}) {
			Params p;
			p.arm_abduction_deg = a;
			p.elbow_flexion_deg = flex;
			p.target_triangles = 2000;
			Human h = skelfit_synth::generate(p);
			D3 s = joint(h, "l_shoulder"), e = joint(h, "l_elbow"), w = joint(h, "l_radiocarpal");
			INFO("abduction " << a << " flexion " << flex);
			CHECK(std::fabs(angle_deg(e - s, D3{0, -1, 0}) - a) < 0.1);
			CHECK(std::fabs(e.z - s.z) < 1e-12); // in the frontal plane
			CHECK(std::fabs(angle_deg(w - e, e - s) - flex) < 0.1);
			CHECK(w.z - e.z == doctest::Approx(std::sin(flex * kPi / 180) * norm(w - e)));
		}
	}
}

TEST_CASE("synth: leg spread follows the parameter within 0.1 degree, feet stay forward") {
	for (double spread : {0.0, 4.0, 10.0, 15.0}) {
		Human h = make(45, spread, 2000);
		D3 hip = joint(h, "l_hip"), knee = joint(h, "l_knee"), ankle = joint(h, "l_talocrural");
		D3 mtp = joint(h, "l_metatarsophalangeal");
		INFO("spread " << spread);
		CHECK(std::fabs(angle_deg(knee - hip, D3{0, -1, 0}) - spread) < 0.1);
		CHECK(std::fabs(angle_deg(ankle - knee, D3{0, -1, 0}) - spread) < 0.1);
		CHECK(knee.x >= hip.x);
		CHECK(std::fabs(mtp.x - ankle.x) < 0.01);
		CHECK(mtp.z > ankle.z + 0.05 * 1.75);
	}
}

TEST_CASE("synth: feet point forward from the ankle, heels behind it") {
	Human h = make();
	const double H = 1.75;
	for (const char* name : {"l_talocrural", "r_talocrural"}) {
		D3 a = joint(h, name);
		double front = -1e30, back = 1e30;
		for (uint32_t i = 0; i < h.positions.size() / 3; ++i) {
			D3 v = vert(h, i);
			if (v.y > 0.06 * H || std::fabs(v.x - a.x) > 0.06 * H) continue;
			front = std::max(front, v.z), back = std::min(back, v.z);
		}
		INFO(name);
		CHECK(front - a.z > 0.08 * H);
		CHECK(a.z - back > 0.02 * H);
		CHECK(a.y == doctest::Approx(0.039 * H).epsilon(0.05));
	}
}

TEST_CASE("synth: the nose is the most forward point of the head, skullbase mid-head at nose height") {
	Human h = make(45, 4, 100000);
	D3 sb = joint(h, "skullbase");
	double chin = 0.870 * 1.75;
	uint32_t best = 0;
	double zmin = 1e30, zmax = -1e30, xmax = 0;
	for (uint32_t i = 0; i < h.positions.size() / 3; ++i) {
		D3 v = vert(h, i);
		if (v.y < chin) continue;
		if (v.z > vert(h, best).z || vert(h, best).y < chin) best = i;
		zmin = std::min(zmin, v.z), zmax = std::max(zmax, v.z), xmax = std::max(xmax, std::fabs(v.x));
	}
	D3 nose = vert(h, best);
	CHECK(std::fabs(nose.x) < 0.01);
	CHECK(std::fabs(nose.y - sb.y) < 0.03); // nose tip at about skullbase height
	CHECK(zmax - zmin > 2 * xmax);          // head longer front-to-back than wide
	CHECK(sb.z - zmin > 0.3 * (zmax - zmin));
	CHECK(zmax - sb.z > 0.3 * (zmax - zmin));
	// The neck is thinner than the head: median depth at the throat vs at the skull base.
	double neck_y = 0.5 * (joint(h, "vc7").y + chin);
	std::vector<double> neck = median_line(h, neck_y), head = median_line(h, sb.y + 0.03);
	CHECK(neck.back() - neck.front() < 0.8 * (head.back() - head.front()));
	// Chin overhangs the throat.
	CHECK(median_line(h, chin + 0.01).back() > neck.back() + 0.01);
}

TEST_CASE("synth: arms leave the torso with a gap below the armpit for abduction >= 25 degrees") {
	for (double a : {25.0, 35.0, 45.0, 60.0}) {
		Human h = make(a, 4);
		D3 s = joint(h, "l_shoulder"), e = joint(h, "l_elbow");
		D3 mid = (s + e) * 0.5;
		std::vector<double> xs = x_line(h, mid.y, mid.z);
		std::vector<double> right;
		for (double x : xs)
			if (x > 0) right.push_back(x);
		INFO("abduction " << a);
		// Torso side, arm entry, arm exit; the gap between torso and arm at least 1 cm.
		REQUIRE(right.size() >= 3);
		CHECK(right[1] - right[0] > 0.01);
		CHECK(right[0] < mid.x);
		CHECK(right[1] < mid.x);
		CHECK(right[2] > mid.x);
	}
}

TEST_CASE("synth: the wrist is a thickness minimum between forearm and palm") {
	Human h = make(45, 4, 200000);
	D3 e = joint(h, "l_elbow"), w = joint(h, "l_radiocarpal");
	D3 d = (w - e) * (1 / norm(w - e));
	const double H = 1.75;
	auto perim = [&](double s) { return section_perimeter(h, w + d * (s * H), d, 0.06 * H); };
	// The narrowest section along the forearm-hand axis lies within 0.012 H of the radiocarpal joint.
	double best_s = 0, best = 1e30;
	for (int i = -12; i <= 10; ++i) {
		double v = perim(0.005 * i);
		if (v < best) best = v, best_s = 0.005 * i;
	}
	CHECK(std::fabs(best_s) <= 0.012);
	CHECK(best > 0.08 * H);
	CHECK(best < 0.92 * perim(-0.04)); // forearm
	CHECK(best < 0.85 * perim(0.03));  // palm
	CHECK(perim(0) < 1.05 * best);
}

TEST_CASE("synth: crotch gap between the legs") {
	for (double spread : {0.0, 4.0}) {
		Human h = make(45, spread);
		D3 hip = joint(h, "l_hip"), knee = joint(h, "l_knee");
		// Along x at a mid-thigh height, through the thigh centre line: the two legs are separate.
		double y = hip.y - 0.3 * (hip.y - knee.y);
		std::vector<double> xs = x_line(h, y, 0.5 * (hip.z + knee.z));
		INFO("spread " << spread);
		REQUIRE(xs.size() == 4);
		CHECK(xs[2] - xs[1] > 0.02);
		CHECK(xs[1] < 0);
		CHECK(xs[2] > 0);
	}
}

TEST_CASE("synth: output is deterministic") {
	Human a = make(50, 6, 20000), b = make(50, 6, 20000);
	CHECK(a.positions == b.positions);
	CHECK(a.indices == b.indices);
}

TEST_CASE("synth: write_obj and write_joints write what generate built, and fail on bad paths") {
	Human h = make(45, 4, 2000);
	const char* obj = "build/test_synth_tmp.obj";
	const char* jts = "build/test_synth_tmp.joints";
	std::string obj_path = obj, jts_path = jts;
	std::FILE* probe = std::fopen(obj, "w");
	if (!probe) obj_path = "/tmp/test_synth_tmp.obj", jts_path = "/tmp/test_synth_tmp.joints";
	else std::fclose(probe);
	REQUIRE(skelfit_synth::write_obj(h, obj_path.c_str()));
	REQUIRE(skelfit_synth::write_joints(h, jts_path.c_str()));
	std::FILE* f = std::fopen(obj_path.c_str(), "r");
	REQUIRE(f);
	char line[256];
	size_t nv = 0, nf = 0;
	double first[3] = {0, 0, 0};
	while (std::fgets(line, sizeof line, f)) {
		if (line[0] == 'v' && line[1] == ' ') {
			if (nv == 0) std::sscanf(line + 2, "%lf %lf %lf", &first[0], &first[1], &first[2]);
			++nv;
		} else if (line[0] == 'f' && line[1] == ' ') {
			unsigned a, b, c;
			if (nf == 0) {
				REQUIRE(std::sscanf(line + 2, "%u %u %u", &a, &b, &c) == 3);
				CHECK(a == h.indices[0] + 1);
				CHECK(c == h.indices[2] + 1);
			}
			++nf;
		}
	}
	std::fclose(f);
	CHECK(nv == h.positions.size() / 3);
	CHECK(nf == h.indices.size() / 3);
	CHECK(first[0] == doctest::Approx(h.positions[0]).epsilon(1e-6));
	f = std::fopen(jts_path.c_str(), "r");
	REQUIRE(f);
	size_t nj = 0;
	bool header = false;
	while (std::fgets(line, sizeof line, f)) {
		if (line[0] == '#') {
			header = true;
			continue;
		}
		char name[64], parent[64] = "";
		double x, y, z;
		int got = std::sscanf(line, "%63s %lf %lf %lf %63s", name, &x, &y, &z, parent);
		REQUIRE(got >= 4);
		const Joint* j = h.find(name);
		REQUIRE(j != nullptr);
		CHECK(x == doctest::Approx(j->position[0]).epsilon(1e-7));
		CHECK(std::string(parent) == j->parent);
		++nj;
	}
	std::fclose(f);
	CHECK(header);
	CHECK(nj == h.joints.size());
	std::remove(obj_path.c_str());
	std::remove(jts_path.c_str());
	CHECK_FALSE(skelfit_synth::write_obj(h, "/nonexistent_dir_skelfit/x.obj"));
	CHECK_FALSE(skelfit_synth::write_joints(h, "/nonexistent_dir_skelfit/x.joints"));
}
