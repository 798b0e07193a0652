// libFuzzer target for skelfit_fit (`make fuzz`: clang++ -fsanitize=fuzzer,address,undefined, skelfit_impl.cpp
// compiled in). Oracle: no crash and no sanitizer report; a known status with a static message; on failure the
// joints and *joint_count zeroed; on success SKELFIT_JOINT_COUNT joints in id order with finite positions, a
// finite report, every allocation given back, and the same bits again for another vertex stride.
//
// Input: an 8-byte header, then data read on demand (missing bytes read as 0).
//   h[0] mode       bit 0: OBJ text (the rest of the input, parsed by skelfit_io::parse_obj, fitted if it parses);
//                   else bit 1: a crude standing body of tubes whose shape, pose and noise come from the bytes;
//                   with bit 2 also an adversarial part (tests/adversarial.hpp) from the next bytes: a spike fan
//                   on a vertex of the body, nested closed shells, pillars or a floor slab, sized by the bytes;
//                   else raw arrays: u16 vertex count, u16 index count, int16 coordinates, u16 indices (mostly
//                   modulo vertex_count + 2, 0xFFFF = UINT32_MAX, 0xFFF0.. just past the end).
//   h[1] bits 0-2   stride: 12, 16, 20, 32 or the invalid 0, 8, 13, 18 bytes; bits 3-4 raw coordinate unit
//   h[2] bits 0-2   up/front hints: none, true up, true up+front, up from bytes, both from bytes, parallel,
//                   too short, non-finite; bit 3 flips the front hint
//   h[3] bits 0-1   rough skeleton: none, from bytes (ids -2..47, parents -1..i), plausible (body mode: near the
//                   true joints), NULL/empty/oversized; bits 2-5 its size; bit 6 indices NULL; bit 7 positions NULL
//   h[4] bits 0-2   joint capacity: 46, 46, 47, 100, 45, 0, joints NULL, joint_count NULL
//                   bit 3 options NULL, bit 4 bad options struct_size, bit 5 report NULL, bit 6 bad report
//                   struct_size, bit 7 allocations fail from number h[6] | h[7] << 8 (mod 4096) on
//   h[5] bits 0-3   number of coordinates replaced by NaN, +-Inf, huge, the coordinate limit or a denormal;
//                   bits 4-7 == 15: a non-zero reserved options.flags
//
// Copyright (c) 2026 the skelfit authors. MIT License, see README.md.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "examples/obj_io.hpp"
#include "skelfit.hpp"
#include "tests/adversarial.hpp"

namespace {

// A violated oracle: say which, then stop with a trap so that libFuzzer keeps the input.
void require(bool ok, const char* what) {
	if (ok) return;
	fprintf(stderr, "fuzz_fit: oracle violated: %s\n", what);
	__builtin_trap();
}

// [SECTION] Reading the input

struct Bytes {
	const uint8_t* p;
	size_t n;
	uint8_t u8() {
		if (!n) return 0;
		n--;
		return *p++;
	}
	uint16_t u16() {
		uint16_t lo = u8();
		return uint16_t(lo | uint16_t(u8()) << 8);
	}
	int16_t i16() {
		uint16_t v = u16();
		int16_t s;
		memcpy(&s, &v, sizeof(s));
		return s;
	}
	// A signed value in [-1, 1].
	float unit() {
		return float(int(u8()) - 128) / 128.0f;
	}
};

// [SECTION] Counting allocator that can fail, with a 16-byte size header (payload stays 16-aligned)

struct Counter {
	size_t current = 0, allocations = 0, fail_from = SIZE_MAX, failures = 0;
};

void* counting_allocate(void* user, size_t size) {
	Counter* c = static_cast<Counter*>(user);
	if (c->allocations++ >= c->fail_from || size > (SIZE_MAX >> 2)) {
		c->failures++;
		return nullptr;
	}
	unsigned char* block = static_cast<unsigned char*>(malloc(size + 16));
	if (!block) return nullptr;
	memcpy(block, &size, sizeof(size));
	c->current += size;
	return block + 16;
}

void counting_deallocate(void* user, void* pointer) {
	if (!pointer) return;
	Counter* c = static_cast<Counter*>(user);
	unsigned char* block = static_cast<unsigned char*>(pointer) - 16;
	size_t size = 0;
	memcpy(&size, block, sizeof(size));
	c->current -= size;
	free(block);
}

// [SECTION] A crude standing body: closed tubes along polylines, overlapping like a game character's parts

struct V3 {
	float x, y, z;
};
V3 operator+(V3 a, V3 b) {
	return {a.x + b.x, a.y + b.y, a.z + b.z};
}
V3 operator-(V3 a, V3 b) {
	return {a.x - b.x, a.y - b.y, a.z - b.z};
}
V3 operator*(float s, V3 a) {
	return {s * a.x, s * a.y, s * a.z};
}
V3 cross(V3 a, V3 b) {
	return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
V3 normalized(V3 a) {
	float l = std::sqrt(a.x * a.x + a.y * a.y + a.z * a.z);
	return l > 0 ? (1.0f / l) * a : V3{0, 1, 0};
}

struct Body {
	std::vector<float> positions;
	std::vector<uint32_t> indices;
	std::vector<skelfit_input_joint> rough; // root, hips, knees, ankles, skull base, shoulders, elbows, wrists
	float rotation[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
	float scale = 1;
	V3 translation = {0, 0, 0};
	V3 place(V3 p) const {
		const float* r = rotation;
		V3 q = {r[0] * p.x + r[1] * p.y + r[2] * p.z, r[3] * p.x + r[4] * p.y + r[5] * p.z,
		        r[6] * p.x + r[7] * p.y + r[8] * p.z};
		return scale * q + translation;
	}
	V3 turn(V3 d) const {
		const float* r = rotation;
		return {r[0] * d.x + r[1] * d.y + r[2] * d.z, r[3] * d.x + r[4] * d.y + r[5] * d.z,
		        r[6] * d.x + r[7] * d.y + r[8] * d.z};
	}
	void vertex(V3 p) {
		V3 q = place(p);
		positions.push_back(q.x);
		positions.push_back(q.y);
		positions.push_back(q.z);
	}
	void joint(int32_t id, int32_t parent, V3 p) {
		V3 q = place(p);
		rough.push_back(skelfit_input_joint{id, parent, {q.x, q.y, q.z}});
	}
	// A tube through `points` (radii `radii`), `rings` rings per segment and `sides` corners, capped by fans.
	void tube(const std::vector<V3>& points, const std::vector<float>& radii, int rings, int sides) {
		uint32_t first = uint32_t(positions.size() / 3);
		int ring_count = 0;
		for (size_t s = 0; s + 1 < points.size(); s++) {
			V3 t = normalized(points[s + 1] - points[s]);
			V3 ref = std::fabs(t.z) < 0.9f ? V3{0, 0, 1} : V3{1, 0, 0};
			V3 u = normalized(cross(t, ref)), v = cross(t, u);
			for (int k = s == 0 ? 0 : 1; k <= rings; k++) {
				float a = float(k) / float(rings);
				V3 c = (1 - a) * points[s] + a * points[s + 1];
				float r = (1 - a) * radii[s] + a * radii[s + 1];
				for (int j = 0; j < sides; j++) {
					float phi = 6.2831853f * float(j) / float(sides);
					vertex(c + r * (std::cos(phi) * u + std::sin(phi) * v));
				}
				ring_count++;
			}
		}
		// Side quads, then a fan at each end around its centre point.
		for (int k = 0; k + 1 < ring_count; k++)
			for (int j = 0; j < sides; j++) {
				uint32_t a = first + uint32_t(k * sides + j), b = first + uint32_t(k * sides + (j + 1) % sides);
				uint32_t c = a + uint32_t(sides), d = b + uint32_t(sides);
				indices.insert(indices.end(), {a, b, d, a, d, c});
			}
		uint32_t bottom = uint32_t(positions.size() / 3);
		vertex(points.front());
		uint32_t top = uint32_t(positions.size() / 3);
		vertex(points.back());
		uint32_t last = first + uint32_t((ring_count - 1) * sides);
		for (int j = 0; j < sides; j++) {
			uint32_t j1 = uint32_t((j + 1) % sides);
			indices.insert(indices.end(), {bottom, first + j1, first + uint32_t(j)});
			indices.insert(indices.end(), {top, last + uint32_t(j), last + j1});
		}
	}
};

// Builds the body from the bytes: +Y up, facing +Z, +X the person's left, height 1 before scaling.
Body make_body(Bytes& in, float unit) {
	Body b;
	int sides = 3 + in.u8() % 10, rings = 1 + in.u8() % 6;
	float arm = 3.14159265f * float(in.u8()) / 255.0f;   // abduction from straight down
	float elbow = 2.6f * float(in.u8()) / 255.0f;        // forward flexion
	float spread = 0.7f * float(in.u8()) / 255.0f;       // legs from vertical
	float girth = 0.5f + 1.5f * float(in.u8()) / 255.0f; // radius factor
	float yaw = 6.2831853f * float(in.u8()) / 256.0f, pitch = 6.2831853f * float(in.u8()) / 256.0f;
	b.scale = unit * (0.2f + 2.0f * float(in.u8()) / 255.0f);
	b.translation = {in.unit() * b.scale * 3, in.unit() * b.scale * 3, in.unit() * b.scale * 3};
	float cy = std::cos(yaw), sy = std::sin(yaw), cp = std::cos(pitch), sp = std::sin(pitch);
	float r[9] = {cy, sy * sp, sy * cp, 0, cp, -sp, -sy, cy * sp, cy * cp}; // R = Ry(yaw) * Rx(pitch)
	memcpy(b.rotation, r, sizeof(r));
	b.joint(SKELFIT_JOINT_HUMANOID_ROOT, -1, {0, 0.53f, 0});
	// Legs: hip, knee, ankle, toes.
	for (int side = 0; side < 2; side++) {
		float sx = side == 0 ? 1.0f : -1.0f;
		V3 hip = {sx * 0.09f, 0.53f, 0}, knee = hip + 0.245f * V3{sx * std::sin(spread), -std::cos(spread), 0};
		V3 ankle = knee + 0.245f * V3{sx * std::sin(spread), -std::cos(spread), 0};
		V3 toe = ankle + V3{0, -0.03f, 0.13f};
		b.tube({hip, knee, ankle, toe}, {girth * 0.07f, girth * 0.05f, girth * 0.035f, girth * 0.025f}, rings, sides);
		int32_t base = int32_t(b.rough.size());
		int32_t id = side == 0 ? SKELFIT_JOINT_L_HIP : SKELFIT_JOINT_R_HIP;
		b.joint(id, 0, hip);
		b.joint(id + 1, base, knee);
		b.joint(id + 2, base + 1, ankle);
	}
	// Torso, neck, head.
	b.tube({{0, 0.48f, 0}, {0, 0.66f, 0}, {0, 0.83f, 0}}, {girth * 0.14f, girth * 0.12f, girth * 0.15f}, rings, sides);
	b.tube({{0, 0.80f, 0}, {0, 0.89f, 0}}, {girth * 0.05f, girth * 0.05f}, rings, sides);
	b.tube({{0, 0.87f, 0.01f}, {0, 0.92f, 0.02f}, {0, 1.0f, 0}}, {girth * 0.07f, girth * 0.08f, girth * 0.03f}, rings,
	       sides);
	b.joint(SKELFIT_JOINT_SKULLBASE, 0, {0, 0.9f, 0});
	// Arms: shoulder, elbow, wrist, fingertips.
	for (int side = 0; side < 2; side++) {
		float sx = side == 0 ? 1.0f : -1.0f;
		V3 shoulder = {sx * 0.18f, 0.81f, 0};
		V3 upper = {sx * std::sin(arm), -std::cos(arm), 0};
		V3 el = shoulder + 0.186f * upper;
		V3 fore = normalized(std::cos(elbow) * upper + std::sin(elbow) * V3{0, 0, 1});
		V3 wrist = el + 0.146f * fore, tip = wrist + 0.1f * fore;
		b.tube({shoulder, el, wrist, tip}, {girth * 0.045f, girth * 0.035f, girth * 0.025f, girth * 0.02f}, rings,
		       sides);
		int32_t base = int32_t(b.rough.size());
		int32_t id = side == 0 ? SKELFIT_JOINT_L_SHOULDER : SKELFIT_JOINT_R_SHOULDER;
		b.joint(id, 0, shoulder);
		b.joint(id + 1, base, el);
		b.joint(id + 2, base + 1, wrist);
	}
	// Noise: single coordinates pushed by up to 1% of the height, or the whole body flattened onto a plane.
	size_t coordinates = b.positions.size();
	for (int k = in.u8(); k > 0; k--) {
		size_t at = in.u16() % coordinates;
		b.positions[at] += in.unit() * 0.01f * b.scale;
	}
	uint8_t flatten = in.u8();
	if (flatten >= 250)
		for (size_t i = size_t(flatten - 250) % 3; i < coordinates; i += 3) b.positions[i] = b.translation.x;
	return b;
}

// [SECTION] One call and its oracle

struct Call {
	std::vector<float> xyz; // 3 floats per vertex, before the stride layout
	std::vector<uint32_t> indices;
	size_t index_count = 0;
	bool null_indices = false, null_positions = false;
	size_t stride = 12;
	std::vector<skelfit_input_joint> rough;
	bool null_rough = false;
	size_t rough_count = 0;
	uint32_t capacity = SKELFIT_JOINT_COUNT;
	bool null_joints = false, null_joint_count = false;
	bool use_options = true, use_report = true;
	skelfit_options options;
	uint32_t report_struct_size = 0;
	size_t fail_from = SIZE_MAX;
};

struct Outcome {
	int32_t status = -1;
	std::vector<skelfit_joint> joints;
	uint32_t joint_count = 0;
	skelfit_report report;
	Counter counter;
};

// Lays the vertices out `stride` bytes apart (at least 12, so that a wrong read of a rejected stride stays in
// bounds) with `filler` in the gaps, and runs skelfit_fit.
void run(const Call& c, size_t stride, float filler, Outcome& out) {
	size_t vertices = c.xyz.size() / 3;
	size_t step = stride < 12 ? 12 : stride;
	std::vector<float> layout((vertices * step + 12) / 4 + 4, filler);
	for (size_t i = 0; i < vertices; i++) memcpy(reinterpret_cast<char*>(layout.data()) + i * step, &c.xyz[3 * i], 12);
	std::vector<uint32_t> indices = c.indices;
	if (indices.empty()) indices.push_back(0);
	out.joints.assign(c.capacity ? c.capacity : 1, skelfit_joint{});
	memset(out.joints.data(), 0xA5, out.joints.size() * sizeof(skelfit_joint));
	out.joint_count = 0xA5A5A5A5u;
	memset(&out.report, 0x5A, sizeof(out.report));
	out.report.struct_size = c.report_struct_size;
	out.counter = Counter();
	out.counter.fail_from = c.fail_from;
	skelfit_options options = c.options;
	options.allocator.allocate = counting_allocate;
	options.allocator.deallocate = counting_deallocate;
	options.allocator.user_data = &out.counter;
	// No rough skeleton: NULL when asked, else a valid pointer (its count is then 0).
	skelfit_input_joint unused = {-1, -1, {0, 0, 0}};
	const skelfit_input_joint* rough = c.null_rough ? nullptr : c.rough.empty() ? &unused : c.rough.data();
	out.status = skelfit_fit(c.null_joints ? nullptr : out.joints.data(), c.capacity,
	                         c.null_joint_count ? nullptr : &out.joint_count, c.null_indices ? nullptr : indices.data(),
	                         c.index_count, c.null_positions ? nullptr : layout.data(), vertices, stride, rough,
	                         c.rough_count, c.use_options ? &options : nullptr, c.use_report ? &out.report : nullptr);
}

bool finite3(const float* p) {
	return std::isfinite(p[0]) && std::isfinite(p[1]) && std::isfinite(p[2]);
}

bool is_zero(const void* p, size_t size) {
	const unsigned char* b = static_cast<const unsigned char*>(p);
	for (size_t i = 0; i < size; i++)
		if (b[i]) return false;
	return true;
}

void check(const Call& c, const Outcome& o) {
	int32_t s = o.status;
	require(s >= SKELFIT_OK && s <= SKELFIT_ERROR_INVALID_ARGUMENT, "status is a known code (0..17)");
	require(skelfit_status_string(s) != nullptr, "skelfit_status_string(status) is not NULL");
	bool null_required = c.null_joints || c.null_joint_count || c.null_indices || c.null_positions;
	if (null_required) require(s != SKELFIT_OK, "a NULL required pointer is not accepted");
	if (c.use_options) require(o.counter.current == 0, "every allocation is given back");
	if (o.counter.failures) require(s != SKELFIT_OK, "a failed allocation does not end in SKELFIT_OK");
	bool report_filled = c.use_report && (c.report_struct_size == 0 || c.report_struct_size == sizeof(skelfit_report));
	if (report_filled) {
		require(o.report.struct_size == sizeof(skelfit_report), "report.struct_size is set");
		require(o.report.status == s, "report.status equals the return value");
		require(memchr(o.report.message, 0, sizeof(o.report.message)) != nullptr, "report.message is terminated");
	}
	// Failure: outputs zeroed.
	if (s != SKELFIT_OK) {
		if (!c.null_joint_count) require(o.joint_count == 0, "on failure *joint_count is 0");
		if (!c.null_joints && c.capacity) {
			size_t n = std::min<size_t>(c.capacity, SKELFIT_JOINT_COUNT);
			require(is_zero(o.joints.data(), n * sizeof(skelfit_joint)), "on failure the joints are zeroed");
		}
		if (report_filled)
			require(o.report.failed_stage > SKELFIT_STAGE_NONE && o.report.failed_stage < SKELFIT_STAGE_COUNT,
			        "on failure report.failed_stage names a stage");
		return;
	}
	// Success: every joint in id order, parents as documented, finite positions and confidences in [0, 1].
	require(o.joint_count == SKELFIT_JOINT_COUNT, "on success *joint_count is SKELFIT_JOINT_COUNT");
	for (int32_t i = 0; i < SKELFIT_JOINT_COUNT; i++) {
		const skelfit_joint& j = o.joints[size_t(i)];
		require(j.id == i, "joints[i].id == i");
		require(j.parent == skelfit_joint_parent(i), "joints[i].parent == skelfit_joint_parent(i)");
		require(finite3(j.position), "joint positions are finite");
		require(std::isfinite(j.confidence) && j.confidence >= 0 && j.confidence <= 1, "confidence in [0, 1]");
		require(j.reserved == 0, "joints[i].reserved is 0");
	}
	if (!report_filled) return;
	// Success: the report's numbers are finite where they are defined.
	const skelfit_report& r = o.report;
	require(r.failed_stage == SKELFIT_STAGE_NONE, "on success report.failed_stage is NONE");
	require(finite3(r.bbox_min) && finite3(r.bbox_max), "report bbox is finite");
	const skelfit_frame& f = r.frame;
	require(finite3(f.origin) && finite3(f.up) && finite3(f.front) && finite3(f.left), "report frame is finite");
	require(std::isfinite(f.height) && f.height > 0, "report frame height is finite and positive");
	for (int i = 0; i < SKELFIT_JOINT_COUNT; i++)
		if (r.prealign_mask >> i & 1) require(finite3(r.prealign[i]), "valid pre-alignment seeds are finite");
	for (int i = 0; i < SKELFIT_POINT_COUNT; i++)
		if (r.points[i].valid) require(finite3(r.points[i].position), "valid characteristic points are finite");
	require(r.spine_control_count <= SKELFIT_MAX_SPINE_CONTROL_POINTS, "spine_control_count within its array");
	for (uint32_t i = 0; i < r.spine_control_count && i < SKELFIT_MAX_SPINE_CONTROL_POINTS; i++)
		require(finite3(r.spine_control[i]), "spine control points are finite");
	for (const skelfit_limb_report& l : r.limbs)
		require(std::isfinite(l.length) && std::isfinite(l.knee_or_elbow_angle_degrees), "limb reports are finite");
}

// [SECTION] Building a call from the bytes

// Replaces `count` coordinates by values at or past the validation limits.
void inject_specials(Bytes& in, std::vector<float>& xyz, int count) {
	const float specials[8] = {NAN,
	                           INFINITY,
	                           -INFINITY,
	                           1e30f,
	                           SKELFIT_MAX_COORDINATE,
	                           std::nextafter(SKELFIT_MAX_COORDINATE, INFINITY),
	                           -SKELFIT_MAX_COORDINATE * 1.0000002f,
	                           1e-45f};
	for (; count > 0 && !xyz.empty(); count--) {
		size_t at = in.u16() % xyz.size();
		xyz[at] = specials[in.u8() % 8];
	}
}

// A direction from three bytes, or a fixed one.
void direction(Bytes& in, float out[3]) {
	out[0] = in.unit();
	out[1] = in.unit();
	out[2] = in.unit();
}

} // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
	Bytes in{data, size};
	uint8_t h[8];
	for (uint8_t& b : h) b = in.u8();
	Call c;
	static const size_t strides[8] = {12, 16, 20, 32, 0, 8, 13, 18};
	static const float units[4] = {1e-4f, 1e-2f, 1.0f, 1e3f};
	c.stride = strides[h[1] & 7];
	float unit = units[(h[1] >> 3) & 3];
	bool body_mode = !(h[0] & 1) && (h[0] & 2);
	Body body;

	// The mesh: OBJ text, a body of tubes, or raw arrays.
	if (h[0] & 1) {
		skelfit_io::ObjMesh mesh;
		std::string error;
		if (!skelfit_io::parse_obj(reinterpret_cast<const char*>(in.p), in.n, "fuzz", mesh, error)) {
			require(!error.empty(), "parse_obj explains its failure");
			return 0;
		}
		c.xyz = std::move(mesh.positions);
		c.indices = std::move(mesh.indices);
		in.n = 0;
	} else if (body_mode) {
		body = make_body(in, unit * 1e4f);
		c.xyz = body.positions;
		c.indices = body.indices;
		if (h[0] & 4) {
			// An adversarial part in the body's frame (height 1 before scaling), placed as the body is.
			skelfit_adversarial::Soup a;
			uint8_t kind = in.u8() % 4;
			uint32_t base = uint32_t(c.xyz.size() / 3);
			if (kind == 0) {
				size_t n = 1 + in.u16() % 20000;
				uint32_t at = c.xyz.empty() ? 0 : in.u16() % uint32_t(c.xyz.size() / 3);
				a.vertex(0, 0, 0); // placeholder for the shared vertex, replaced below
				skelfit_adversarial::add_spike_fan(a, 0, 0, 0, n, 0.01 + 0.5 * in.u8() / 255.0, 0);
				// Move the fan onto body vertex `at` (in body coordinates: undo nothing, offset by its position).
				float px = c.xyz[3 * size_t(at)], py = c.xyz[3 * size_t(at) + 1], pz = c.xyz[3 * size_t(at) + 2];
				for (size_t v = 1; v < a.vertices(); ++v) {
					a.positions[3 * v] = a.positions[3 * v] * body.scale + px;
					a.positions[3 * v + 1] = a.positions[3 * v + 1] * body.scale + py;
					a.positions[3 * v + 2] = a.positions[3 * v + 2] * body.scale + pz;
				}
				for (uint32_t& i : a.indices) i = i == 0 ? at - base : i - 1;
				a.positions.erase(a.positions.begin(), a.positions.begin() + 3);
			} else {
				if (kind == 1)
					a = skelfit_adversarial::nested_shells(1 + in.u8() % 200, 3 + in.u8() % 16, 1 + in.u8() % 8);
				else if (kind == 2) a = skelfit_adversarial::pillars(1 + in.u16() % 5000);
				else
					skelfit_adversarial::add_base(a, 0.3 + in.u8() / 128.0, 0.3 + in.u8() / 128.0,
					                              0.005 + in.u8() / 1000.0, in.u8() / 2000.0, in.u8() & 1);
				for (size_t v = 0; v < a.vertices(); ++v) {
					V3 q = body.place(
					    {a.positions[3 * v] / 1.7f, a.positions[3 * v + 1] / 1.7f, a.positions[3 * v + 2] / 1.7f});
					a.positions[3 * v] = q.x;
					a.positions[3 * v + 1] = q.y;
					a.positions[3 * v + 2] = q.z;
				}
			}
			c.xyz.insert(c.xyz.end(), a.positions.begin(), a.positions.end());
			for (uint32_t i : a.indices) c.indices.push_back(base + i);
		}
	} else {
		size_t vertices = in.u16() % 600, index_count = in.u16() % 1800;
		c.xyz.resize(3 * vertices);
		for (float& v : c.xyz) v = float(in.i16()) * unit;
		c.indices.resize(index_count);
		for (uint32_t& i : c.indices) {
			uint16_t r = in.u16();
			i = r == 0xFFFF ? UINT32_MAX : r >= 0xFFF0 ? uint32_t(vertices) + (r & 15u) : r % uint32_t(vertices + 2);
		}
	}
	c.index_count = c.indices.size();
	inject_specials(in, c.xyz, h[5] & 15);

	// Options: hints, reserved flags, the allocator's failure point.
	memset(&c.options, 0, sizeof(c.options));
	c.options.struct_size = (h[4] & 16) ? uint32_t(sizeof(skelfit_options) - 4) : uint32_t(sizeof(skelfit_options));
	if ((h[5] >> 4) == 15) c.options.flags = 1;
	float* up = c.options.up;
	float* front = c.options.front;
	V3 true_up = body_mode ? body.turn({0, 1, 0}) : V3{0, 1, 0};
	V3 true_front = body_mode ? body.turn({0, 0, 1}) : V3{0, 0, 1};
	switch (h[2] & 7) {
	case 1:
		memcpy(up, &true_up, 12);
		break;
	case 2:
		memcpy(up, &true_up, 12);
		memcpy(front, &true_front, 12);
		break;
	case 3:
		direction(in, up);
		break;
	case 4:
		direction(in, up);
		direction(in, front);
		break;
	case 5:
		memcpy(up, &true_up, 12);
		memcpy(front, &true_up, 12);
		break;
	case 6:
		up[0] = 1e-30f;
		break;
	case 7:
		front[in.u8() % 3] = (in.u8() & 1) ? NAN : INFINITY;
		break;
	default:
		break;
	}
	if (h[2] & 8)
		for (int k = 0; k < 3; k++) front[k] = -front[k];
	if (h[4] & 128) c.fail_from = size_t(h[6] | h[7] << 8) % 4096;
	c.use_options = !(h[4] & 8);
	c.use_report = !(h[4] & 32);
	c.report_struct_size = (h[4] & 64) ? 1u : uint32_t(sizeof(skelfit_report));

	// Output arguments.
	static const uint32_t capacities[8] = {46, 46, 47, 100, 45, 0, 46, 46};
	c.capacity = capacities[h[4] & 7];
	c.null_joints = (h[4] & 7) == 6;
	c.null_joint_count = (h[4] & 7) == 7;
	c.null_indices = (h[3] & 64) != 0;
	c.null_positions = (h[3] & 128) != 0;

	// Rough skeleton.
	size_t rough_size = ((h[3] >> 2) & 15) + 1;
	switch (h[3] & 3) {
	case 1:
		for (size_t i = 0; i < rough_size; i++) {
			skelfit_input_joint j;
			j.id = int32_t(in.u8() % 50) - 2;
			j.parent = int32_t(in.u8() % (i + 2)) - 1;
			for (float& v : j.position) v = float(in.i16()) * unit;
			c.rough.push_back(j);
		}
		break;
	case 2:
		if (body_mode) {
			c.rough = body.rough;
			for (skelfit_input_joint& j : c.rough)
				for (float& v : j.position) v += in.unit() * 0.05f * body.scale;
		} else {
			for (int32_t i = 0; i < SKELFIT_JOINT_COUNT; i++) {
				int32_t parent = skelfit_joint_parent(i);
				skelfit_input_joint j = {i, parent, {0, 0, 0}};
				for (float& v : j.position) v = float(in.i16()) * unit;
				c.rough.push_back(j);
			}
		}
		break;
	case 3:
		if (rough_size == 15) c.rough.assign(SKELFIT_MAX_ROUGH_JOINTS + 1, skelfit_input_joint{-1, -1, {0, 0, 0}});
		else c.null_rough = (rough_size & 1) != 0;
		break;
	default: // none: NULL and 0, the usual call
		c.null_rough = true;
		break;
	}
	bool null_with_count = (h[3] & 3) == 3 && c.null_rough;
	c.rough_count = null_with_count ? rough_size : c.rough.size();

	// Fit, check, and on success fit again with another stride and other padding: the same bits.
	Outcome first;
	run(c, c.stride, NAN, first);
	check(c, first);
	if (first.status == SKELFIT_OK) {
		Outcome second;
		run(c, c.stride == 12 ? 20 : 12, -1e30f, second);
		check(c, second);
		require(second.status == SKELFIT_OK, "the fit does not depend on the vertex stride");
		bool same = memcmp(first.joints.data(), second.joints.data(), SKELFIT_JOINT_COUNT * sizeof(skelfit_joint)) == 0;
		require(same, "the same joints, bit for bit, for another stride (deterministic, padding not read)");
	}
	return 0;
}
