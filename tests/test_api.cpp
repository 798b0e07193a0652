// The public C API's contracts: names and ids, status codes for every class of bad input, zeroed outputs on
// failure, allocator use, strides, determinism, thread safety and invariance of the result under the input's
// representation (welding, degenerate triangles, unused vertices, interleaved buffers, transforms).
#include <doctest/doctest.h>

#include <pthread.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstddef>
#include <cstdio>
#include <cstring>
#include <memory>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "skelfit.hpp"
#include "tests/synth.hpp"
#include "tests/test_util.hpp"

using skelfit_test::Fit;

namespace {

const skelfit_synth::Human& default_human() {
	static const skelfit_synth::Human h = [] {
		skelfit_synth::Params p;
		p.target_triangles = 20000;
		return skelfit_synth::generate(p);
	}();
	return h;
}

// A valid tiny mesh (one tetrahedron) for the validation tests: validation runs before any fitting.
struct Tetra {
	std::vector<float> pos = {0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1};
	std::vector<uint32_t> idx = {0, 2, 1, 0, 1, 3, 0, 3, 2, 1, 2, 3};
};

int32_t call(const std::vector<float>& pos, const std::vector<uint32_t>& idx, size_t stride = 12,
             uint32_t capacity = SKELFIT_JOINT_COUNT, const skelfit_options* o = nullptr,
             const skelfit_input_joint* rough = nullptr, size_t rough_count = 0, skelfit_report* report = nullptr) {
	skelfit_joint joints[SKELFIT_JOINT_COUNT + 4];
	uint32_t count = 77;
	return skelfit_fit(joints, capacity, &count, idx.data(), idx.size(), pos.data(), pos.size() / 3, stride, rough,
	                   rough_count, o, report);
}

bool all_zero(const void* p, size_t n) {
	const unsigned char* b = static_cast<const unsigned char*>(p);
	for (size_t i = 0; i < n; ++i)
		if (b[i]) return false;
	return true;
}

// The default human's fit, once: the reference of the tests that alter its mesh.
const Fit& default_fit() {
	static const Fit f = skelfit_test::fit(default_human().positions, default_human().indices);
	return f;
}

double max_joint_difference(const Fit& a, const Fit& b) {
	double m = 0;
	for (int j = 0; j < SKELFIT_JOINT_COUNT; ++j)
		m = std::max(m, skelfit_test::distance(a.joints[j].position, b.joints[j].position));
	return m;
}

// A fit of an altered mesh that must come out as the reference: the same body triangles, the same joints.
void check_same_body_and_skeleton(const Fit& ref, const Fit& f) {
	REQUIRE(f.status == SKELFIT_OK);
	CHECK(f.report.body_triangles == ref.report.body_triangles);
	CHECK(max_joint_difference(ref, f) < 1e-6);
}

} // namespace

TEST_CASE("api: version number matches the header's macros") {
	CHECK(skelfit_version() == uint32_t(SKELFIT_VERSION));
	CHECK(SKELFIT_VERSION == ((SKELFIT_VERSION_MAJOR << 16) | (SKELFIT_VERSION_MINOR << 8) | SKELFIT_VERSION_PATCH));
}

TEST_CASE("api: every status code has its own message and unknown codes say so") {
	std::set<std::string> seen;
	for (int32_t s = SKELFIT_OK; s <= SKELFIT_ERROR_INVALID_ARGUMENT; ++s) {
		const char* m = skelfit_status_string(s);
		REQUIRE(m != nullptr);
		CHECK(std::strlen(m) > 3);
		CHECK(std::string(m) != "unknown status");
		seen.insert(m);
	}
	CHECK(seen.size() == size_t(SKELFIT_ERROR_INVALID_ARGUMENT + 1));
	CHECK(std::string(skelfit_status_string(-1)) == "unknown status");
	CHECK(std::string(skelfit_status_string(9999)) == "unknown status");
}

TEST_CASE("api: joint names are the H-Anim names and round-trip through the lookup") {
	std::set<std::string> names;
	for (int32_t j = 0; j < SKELFIT_JOINT_COUNT; ++j) {
		const char* n = skelfit_joint_name(j);
		REQUIRE(n != nullptr);
		names.insert(n);
		CHECK(skelfit_joint_from_name(n) == j);
	}
	CHECK(names.size() == size_t(SKELFIT_JOINT_COUNT));
	CHECK(std::string(skelfit_joint_name(SKELFIT_JOINT_VL5)) == "vl5");
	CHECK(std::string(skelfit_joint_name(SKELFIT_JOINT_VT6)) == "vt6");
	CHECK(std::string(skelfit_joint_name(SKELFIT_JOINT_VC1)) == "vc1");
	CHECK(std::string(skelfit_joint_name(SKELFIT_JOINT_L_TALOCRURAL)) == "l_talocrural");
	CHECK(std::string(skelfit_joint_name(SKELFIT_JOINT_R_RADIOCARPAL)) == "r_radiocarpal");
	CHECK(skelfit_joint_name(-1) == nullptr);
	CHECK(skelfit_joint_name(SKELFIT_JOINT_COUNT) == nullptr);
	CHECK(skelfit_joint_from_name(nullptr) == SKELFIT_JOINT_UNKNOWN);
	CHECK(skelfit_joint_from_name("") == SKELFIT_JOINT_UNKNOWN);
	CHECK(skelfit_joint_from_name("L_HIP") == SKELFIT_JOINT_UNKNOWN);
	CHECK(skelfit_joint_from_name("LeftUpLeg") == SKELFIT_JOINT_UNKNOWN);
}

TEST_CASE("api: the joint hierarchy is one tree rooted at humanoid_root") {
	CHECK(skelfit_joint_parent(SKELFIT_JOINT_HUMANOID_ROOT) == SKELFIT_JOINT_UNKNOWN);
	CHECK(skelfit_joint_parent(-3) == SKELFIT_JOINT_UNKNOWN);
	CHECK(skelfit_joint_parent(SKELFIT_JOINT_COUNT) == SKELFIT_JOINT_UNKNOWN);
	for (int32_t j = 1; j < SKELFIT_JOINT_COUNT; ++j) {
		int32_t p = j, steps = 0;
		while (p != SKELFIT_JOINT_HUMANOID_ROOT && steps <= SKELFIT_JOINT_COUNT) {
			p = skelfit_joint_parent(p);
			REQUIRE(p >= 0);
			++steps;
		}
		CHECK(steps <= SKELFIT_JOINT_COUNT);
	}
	CHECK(skelfit_joint_parent(SKELFIT_JOINT_L_KNEE) == SKELFIT_JOINT_L_HIP);
	CHECK(skelfit_joint_parent(SKELFIT_JOINT_L_HIP) == SKELFIT_JOINT_SACROILIAC);
	CHECK(skelfit_joint_parent(SKELFIT_JOINT_VL5) == SKELFIT_JOINT_HUMANOID_ROOT);
	CHECK(skelfit_joint_parent(SKELFIT_JOINT_VT12) == SKELFIT_JOINT_VL1);
	CHECK(skelfit_joint_parent(SKELFIT_JOINT_VC7) == SKELFIT_JOINT_VT1);
	CHECK(skelfit_joint_parent(SKELFIT_JOINT_SKULLBASE) == SKELFIT_JOINT_VC1);
	CHECK(skelfit_joint_parent(SKELFIT_JOINT_SKULL_TIP) == SKELFIT_JOINT_SKULLBASE);
	CHECK(skelfit_joint_parent(SKELFIT_JOINT_R_STERNOCLAVICULAR) == SKELFIT_JOINT_VT1);
	CHECK(skelfit_joint_parent(SKELFIT_JOINT_R_SHOULDER) == SKELFIT_JOINT_R_ACROMIOCLAVICULAR);
	CHECK(skelfit_joint_parent(SKELFIT_JOINT_R_RADIOCARPAL) == SKELFIT_JOINT_R_ELBOW);
	CHECK(skelfit_joint_parent(SKELFIT_JOINT_L_METATARSOPHALANGEAL) == SKELFIT_JOINT_L_TALOCRURAL);
}

TEST_CASE("api: NULL pointers give SKELFIT_ERROR_NULL_ARGUMENT") {
	Tetra t;
	skelfit_joint joints[SKELFIT_JOINT_COUNT];
	uint32_t count = 5;
	CHECK(skelfit_fit(nullptr, SKELFIT_JOINT_COUNT, &count, t.idx.data(), 12, t.pos.data(), 4, 12, nullptr, 0, nullptr,
	                  nullptr) == SKELFIT_ERROR_NULL_ARGUMENT);
	CHECK(count == 0);
	CHECK(skelfit_fit(joints, SKELFIT_JOINT_COUNT, nullptr, t.idx.data(), 12, t.pos.data(), 4, 12, nullptr, 0, nullptr,
	                  nullptr) == SKELFIT_ERROR_NULL_ARGUMENT);
	CHECK(skelfit_fit(joints, SKELFIT_JOINT_COUNT, &count, nullptr, 12, t.pos.data(), 4, 12, nullptr, 0, nullptr,
	                  nullptr) == SKELFIT_ERROR_NULL_ARGUMENT);
	CHECK(skelfit_fit(joints, SKELFIT_JOINT_COUNT, &count, t.idx.data(), 12, nullptr, 4, 12, nullptr, 0, nullptr,
	                  nullptr) == SKELFIT_ERROR_NULL_ARGUMENT);
	CHECK(call(t.pos, t.idx, 12, SKELFIT_JOINT_COUNT, nullptr, nullptr, 3) == SKELFIT_ERROR_NULL_ARGUMENT);
}

TEST_CASE("api: bad strides, index counts and indices get their own codes") {
	Tetra t;
	CHECK(call(t.pos, t.idx, 8) == SKELFIT_ERROR_INVALID_STRIDE);
	CHECK(call(t.pos, t.idx, 14) == SKELFIT_ERROR_INVALID_STRIDE);
	CHECK(call(t.pos, t.idx, 0) == SKELFIT_ERROR_INVALID_STRIDE);
	std::vector<uint32_t> four = {0, 1, 2, 3};
	CHECK(call(t.pos, four) == SKELFIT_ERROR_INVALID_INDEX_COUNT);
	std::vector<uint32_t> none;
	skelfit_joint joints[SKELFIT_JOINT_COUNT];
	uint32_t count = 1;
	uint32_t dummy = 0;
	CHECK(skelfit_fit(joints, SKELFIT_JOINT_COUNT, &count, &dummy, 0, t.pos.data(), 4, 12, nullptr, 0, nullptr,
	                  nullptr) == SKELFIT_ERROR_INVALID_INDEX_COUNT);
	std::vector<uint32_t> out_of_range = t.idx;
	out_of_range[7] = 4;
	CHECK(call(t.pos, out_of_range) == SKELFIT_ERROR_INDEX_OUT_OF_RANGE);
	out_of_range[7] = 0xFFFFFFFFu;
	CHECK(call(t.pos, out_of_range) == SKELFIT_ERROR_INDEX_OUT_OF_RANGE);
}

TEST_CASE("api: NaN, infinite and huge coordinates are rejected") {
	Tetra t;
	std::vector<float> p = t.pos;
	p[4] = std::nanf("");
	CHECK(call(p, t.idx) == SKELFIT_ERROR_NON_FINITE);
	p = t.pos;
	p[11] = INFINITY;
	CHECK(call(p, t.idx) == SKELFIT_ERROR_NON_FINITE);
	p = t.pos;
	p[0] = -1e8f;
	CHECK(call(p, t.idx) == SKELFIT_ERROR_COORDINATE_RANGE);
	p[0] = 9.9e6f;
	CHECK(call(p, t.idx) != SKELFIT_ERROR_COORDINATE_RANGE);
}

TEST_CASE("api: vertex_count x stride that overflows the address space gives SKELFIT_ERROR_INVALID_STRIDE") {
	Tetra t;
	skelfit_joint joints[SKELFIT_JOINT_COUNT];
	uint32_t count = 0;
	// Multiples of 4 that pass the old check: 2^63 (1 x stride wraps to 2^63 away, 2 x to 0) and SIZE_MAX - 3
	// (1 x stride reads 4 bytes before the array).
	for (size_t stride : {size_t(1) << 63, SIZE_MAX - 3, SIZE_MAX / 3 + 1 - (SIZE_MAX / 3 + 1) % 4}) {
		CAPTURE(stride);
		skelfit_report r;
		CHECK(skelfit_fit(joints, SKELFIT_JOINT_COUNT, &count, t.idx.data(), t.idx.size(), t.pos.data(), 4, stride,
		                  nullptr, 0, nullptr, &r) == SKELFIT_ERROR_INVALID_STRIDE);
		CHECK(r.failed_stage == SKELFIT_STAGE_VALIDATE);
		// One vertex spans 12 bytes whatever the stride: not an overflow (the index check refuses the tetra).
		CHECK(skelfit_fit(joints, SKELFIT_JOINT_COUNT, &count, t.idx.data(), t.idx.size(), t.pos.data(), 1, stride,
		                  nullptr, 0, nullptr, nullptr) == SKELFIT_ERROR_INDEX_OUT_OF_RANGE);
	}
}

TEST_CASE("api: misaligned vertex_positions, indices or rough_joints give SKELFIT_ERROR_INVALID_ARGUMENT") {
	Tetra t;
	alignas(16) unsigned char pos[sizeof(float) * 12 + 16], idx[sizeof(uint32_t) * 12 + 16];
	alignas(16) unsigned char rough[sizeof(skelfit_input_joint) + 16];
	skelfit_input_joint root = {SKELFIT_JOINT_HUMANOID_ROOT, -1, {0, 0, 0}};
	skelfit_joint joints[SKELFIT_JOINT_COUNT];
	uint32_t count = 0;
	for (size_t offset = 0; offset < 4; ++offset) {
		CAPTURE(offset);
		std::memcpy(pos + offset, t.pos.data(), sizeof(float) * 12);
		std::memcpy(idx + offset, t.idx.data(), sizeof(uint32_t) * 12);
		std::memcpy(rough + offset, &root, sizeof(root));
		const float* p = reinterpret_cast<const float*>(pos + offset);
		const uint32_t* i = reinterpret_cast<const uint32_t*>(idx + offset);
		const skelfit_input_joint* r = reinterpret_cast<const skelfit_input_joint*>(rough + offset);
		// Misaligned: refused. Aligned (offset 0), the tetrahedron gets past validation (and is refused as no human).
		auto misaligned = [&](int32_t st) { return st == SKELFIT_ERROR_INVALID_ARGUMENT; };
		CHECK(misaligned(skelfit_fit(joints, SKELFIT_JOINT_COUNT, &count, i, 12, reinterpret_cast<const float*>(pos), 4,
		                             12, nullptr, 0, nullptr, nullptr)) == (offset != 0));
		CHECK(misaligned(skelfit_fit(joints, SKELFIT_JOINT_COUNT, &count, reinterpret_cast<const uint32_t*>(idx), 12, p,
		                             4, 12, nullptr, 0, nullptr, nullptr)) == (offset != 0));
		std::memcpy(pos, t.pos.data(), sizeof(float) * 12);
		std::memcpy(idx, t.idx.data(), sizeof(uint32_t) * 12);
		CHECK(misaligned(skelfit_fit(joints, SKELFIT_JOINT_COUNT, &count, reinterpret_cast<const uint32_t*>(idx), 12,
		                             reinterpret_cast<const float*>(pos), 4, 12, r, 1, nullptr, nullptr)) ==
		      (offset != 0));
	}
}

TEST_CASE("api: a joint_capacity beyond SKELFIT_JOINT_COUNT is not trusted: nothing past 46 entries is written") {
	Tetra t;
	std::vector<skelfit_joint> joints(100);
	std::memset(joints.data(), 0xAB, joints.size() * sizeof(skelfit_joint));
	uint32_t count = 5;
	// A failing fit (no human) with capacity 100 zeroes 46 entries; a capacity of 2^32 - 1 gets no further.
	CHECK(skelfit_fit(joints.data(), 100, &count, t.idx.data(), t.idx.size(), t.pos.data(), 4, 12, nullptr, 0, nullptr,
	                  nullptr) != SKELFIT_OK);
	CHECK(all_zero(joints.data(), SKELFIT_JOINT_COUNT * sizeof(skelfit_joint)));
	for (size_t j = SKELFIT_JOINT_COUNT; j < joints.size(); ++j) CHECK(joints[j].id == int32_t(0xABABABAB));
	CHECK(skelfit_fit(joints.data(), UINT32_MAX, &count, t.idx.data(), t.idx.size(), t.pos.data(), 4, 14, nullptr, 0,
	                  nullptr, nullptr) == SKELFIT_ERROR_INVALID_STRIDE);
	CHECK(joints[SKELFIT_JOINT_COUNT].id == int32_t(0xABABABAB));
	// A successful fit likewise.
	const auto& h = default_human();
	CHECK(skelfit_fit(joints.data(), 100, &count, h.indices.data(), h.indices.size(), h.positions.data(),
	                  h.positions.size() / 3, 12, nullptr, 0, nullptr, nullptr) == SKELFIT_OK);
	CHECK(count == SKELFIT_JOINT_COUNT);
	CHECK(std::memcmp(joints.data(), default_fit().joints, SKELFIT_JOINT_COUNT * sizeof(skelfit_joint)) == 0);
	for (size_t j = SKELFIT_JOINT_COUNT; j < joints.size(); ++j) CHECK(joints[j].id == int32_t(0xABABABAB));
}

TEST_CASE("api: an allocator with one callback set gives SKELFIT_ERROR_INVALID_OPTIONS, not a silent malloc") {
	Tetra t;
	for (int which = 0; which < 2; ++which) {
		CAPTURE(which);
		skelfit_options o = {};
		if (which == 0) o.allocator.allocate = [](void*, size_t size) -> void* { return std::malloc(size); };
		else o.allocator.deallocate = [](void*, void* p) { std::free(p); };
		skelfit_report r;
		CHECK(call(t.pos, t.idx, 12, SKELFIT_JOINT_COUNT, &o, nullptr, 0, &r) == SKELFIT_ERROR_INVALID_OPTIONS);
		CHECK(r.failed_stage == SKELFIT_STAGE_VALIDATE);
		CHECK(std::string(r.message).find("allocator") != std::string::npos);
	}
	// user_data alone (both callbacks NULL) is the default allocator.
	skelfit_options o = {};
	int dummy = 0;
	o.allocator.user_data = &dummy;
	CHECK(call(t.pos, t.idx, 12, SKELFIT_JOINT_COUNT, &o) != SKELFIT_ERROR_INVALID_OPTIONS);
}

TEST_CASE("api: a small joint array gives SKELFIT_ERROR_CAPACITY") {
	Tetra t;
	CHECK(call(t.pos, t.idx, 12, SKELFIT_JOINT_COUNT - 1) == SKELFIT_ERROR_CAPACITY);
	CHECK(call(t.pos, t.idx, 12, 0) == SKELFIT_ERROR_CAPACITY);
}

TEST_CASE("api: the report is an output: whatever it held is overwritten, never read") {
	// An uninitialised report as the README declares it (MSVC debug and -ftrivial-auto-var-init=pattern fill it
	// with such bytes): the fit must not take its struct_size for an input.
	const auto& h = default_human();
	for (int fill : {0x00, 0xFE, 0xCD, 0x01}) {
		CAPTURE(fill);
		skelfit_report r;
		std::memset(&r, fill, sizeof(r));
		skelfit_joint joints[SKELFIT_JOINT_COUNT];
		uint32_t count = 0;
		int32_t st = skelfit_fit(joints, SKELFIT_JOINT_COUNT, &count, h.indices.data(), h.indices.size(),
		                         h.positions.data(), h.positions.size() / 3, 12, nullptr, 0, nullptr, &r);
		REQUIRE(st == SKELFIT_OK);
		CHECK(r.struct_size == sizeof(skelfit_report));
		CHECK(r.status == SKELFIT_OK);
		CHECK(r.failed_stage == SKELFIT_STAGE_NONE);
		CHECK(r.input_triangles == uint32_t(h.indices.size() / 3));
		CHECK(all_zero(r.reserved, sizeof(r.reserved)));
		CHECK(std::memcmp(joints, default_fit().joints, sizeof(joints)) == 0);
		CHECK(std::memcmp(&r, &default_fit().report, sizeof(r)) == 0);
	}
	// On a validation failure too: the report says what failed, not "struct_size".
	Tetra t;
	skelfit_report r;
	std::memset(&r, 0xFE, sizeof(r));
	CHECK(call(t.pos, t.idx, 14, SKELFIT_JOINT_COUNT, nullptr, nullptr, 0, &r) == SKELFIT_ERROR_INVALID_STRIDE);
	CHECK(r.status == SKELFIT_ERROR_INVALID_STRIDE);
	CHECK(r.struct_size == sizeof(skelfit_report));
	CHECK(std::string(r.message) == skelfit_status_string(SKELFIT_ERROR_INVALID_STRIDE));
}

TEST_CASE("api: options.struct_size: 0, this size, an older caller's prefix, a newer caller's zero-tailed struct") {
	Tetra t;
	const auto& h = default_human();
	skelfit_options up = {};
	up.up[1] = 1;
	Fit ref = skelfit_test::fit(h.positions, h.indices, &up);
	REQUIRE(ref.status == SKELFIT_OK);
	// Sizes that are no version's: refused before anything is read past the struct's first field.
	for (uint32_t size : {1u, 4u, 7u, 9u, 12u, 24u, 33u, 40u, uint32_t(sizeof(skelfit_options) + 1),
	                      uint32_t(sizeof(skelfit_options) + alignof(skelfit_options) / 2), 8192u, 0xFFFFFFFFu}) {
		CAPTURE(size);
		skelfit_options o = up;
		o.struct_size = size;
		CHECK(call(t.pos, t.idx, 12, SKELFIT_JOINT_COUNT, &o) == SKELFIT_ERROR_STRUCT_SIZE);
	}
	// 0 and this version's size read every field.
	for (uint32_t size : {0u, uint32_t(sizeof(skelfit_options))}) {
		skelfit_options o = up;
		o.struct_size = size;
		Fit f = skelfit_test::fit(h.positions, h.indices, &o);
		REQUIRE(f.status == SKELFIT_OK);
		CHECK(std::memcmp(f.joints, ref.joints, sizeof(f.joints)) == 0);
	}
	// An older caller's prefix (struct_size, flags, up): the fields past it are not read (a NaN front and a
	// half-set allocator there would be refused), they take their defaults.
	{
		skelfit_options o = up;
		o.struct_size = uint32_t(offsetof(skelfit_options, front));
		o.front[0] = std::nanf("");
		o.allocator.allocate = [](void*, size_t) -> void* { return nullptr; };
		Fit f = skelfit_test::fit(h.positions, h.indices, &o);
		REQUIRE(f.status == SKELFIT_OK);
		CHECK(std::memcmp(f.joints, ref.joints, sizeof(f.joints)) == 0);
		o.struct_size = uint32_t(offsetof(skelfit_options, up)); // struct_size and flags: no hint at all
		Fit g = skelfit_test::fit(h.positions, h.indices, &o);
		CHECK(g.status == SKELFIT_OK);
		CHECK(std::memcmp(g.joints, default_fit().joints, sizeof(g.joints)) == 0);
	}
	// A newer caller's larger struct: accepted when the fields this version does not know are zero.
	struct Newer {
		skelfit_options base;
		uint64_t added[3];
	} n;
	std::memset(&n, 0, sizeof(n));
	n.base = up;
	n.base.struct_size = uint32_t(sizeof(Newer));
	Fit f = skelfit_test::fit(h.positions, h.indices, &n.base);
	REQUIRE(f.status == SKELFIT_OK);
	CHECK(std::memcmp(f.joints, ref.joints, sizeof(f.joints)) == 0);
	n.added[2] = 1; // a field this version would ignore: refused, not silently dropped
	CHECK(call(t.pos, t.idx, 12, SKELFIT_JOINT_COUNT, &n.base) == SKELFIT_ERROR_STRUCT_SIZE);
}

TEST_CASE("api: nonzero reserved options.flags give SKELFIT_ERROR_INVALID_OPTIONS") {
	Tetra t;
	for (uint32_t flags : {1u, 0x80000000u}) {
		skelfit_options o = {};
		o.flags = flags;
		skelfit_report r;
		CHECK(call(t.pos, t.idx, 12, SKELFIT_JOINT_COUNT, &o, nullptr, 0, &r) == SKELFIT_ERROR_INVALID_OPTIONS);
		CHECK(r.failed_stage == SKELFIT_STAGE_VALIDATE);
	}
}

TEST_CASE("api: bad hints give SKELFIT_ERROR_NON_FINITE or SKELFIT_ERROR_INVALID_OPTIONS") {
	Tetra t;
	skelfit_options o = {};
	o.up[1] = std::nanf("");
	CHECK(call(t.pos, t.idx, 12, SKELFIT_JOINT_COUNT, &o) == SKELFIT_ERROR_NON_FINITE);
	o = skelfit_options();
	o.up[1] = 1;
	o.front[1] = -2;
	CHECK(call(t.pos, t.idx, 12, SKELFIT_JOINT_COUNT, &o) == SKELFIT_ERROR_INVALID_OPTIONS);
	o = skelfit_options();
	o.front[0] = 1e-30f;
	CHECK(call(t.pos, t.idx, 12, SKELFIT_JOINT_COUNT, &o) == SKELFIT_ERROR_INVALID_OPTIONS);
}

TEST_CASE("api: a bad rough skeleton gives SKELFIT_ERROR_INVALID_SKELETON") {
	Tetra t;
	skelfit_input_joint r[3] = {};
	r[0] = {SKELFIT_JOINT_HUMANOID_ROOT, -1, {0, 0, 0}};
	r[1] = {SKELFIT_JOINT_L_HIP, 0, {0, 0, 0}};
	r[2] = {SKELFIT_JOINT_L_KNEE, 2, {0, 0, 0}}; // its own parent
	CHECK(call(t.pos, t.idx, 12, SKELFIT_JOINT_COUNT, nullptr, r, 3) == SKELFIT_ERROR_INVALID_SKELETON);
	r[2].parent = 1;
	r[2].id = SKELFIT_JOINT_L_HIP; // repeated role
	CHECK(call(t.pos, t.idx, 12, SKELFIT_JOINT_COUNT, nullptr, r, 3) == SKELFIT_ERROR_INVALID_SKELETON);
	r[2].id = 46;
	CHECK(call(t.pos, t.idx, 12, SKELFIT_JOINT_COUNT, nullptr, r, 3) == SKELFIT_ERROR_INVALID_SKELETON);
	r[2].id = SKELFIT_JOINT_UNKNOWN;
	r[2].parent = -2;
	CHECK(call(t.pos, t.idx, 12, SKELFIT_JOINT_COUNT, nullptr, r, 3) == SKELFIT_ERROR_INVALID_SKELETON);
	r[2].parent = 1;
	r[2].position[1] = INFINITY;
	CHECK(call(t.pos, t.idx, 12, SKELFIT_JOINT_COUNT, nullptr, r, 3) == SKELFIT_ERROR_NON_FINITE);
	r[2].position[1] = 3e7f;
	CHECK(call(t.pos, t.idx, 12, SKELFIT_JOINT_COUNT, nullptr, r, 3) == SKELFIT_ERROR_COORDINATE_RANGE);
}

TEST_CASE("api: degenerate-only meshes give SKELFIT_ERROR_EMPTY_MESH") {
	std::vector<float> p = {0, 0, 0, 1, 0, 0, 2, 0, 0};
	std::vector<uint32_t> collinear = {0, 1, 2};
	CHECK(call(p, collinear) == SKELFIT_ERROR_EMPTY_MESH);
	std::vector<uint32_t> repeated = {0, 0, 1, 2, 2, 2};
	CHECK(call(p, repeated) == SKELFIT_ERROR_EMPTY_MESH);
	std::vector<float> same = {1, 1, 1, 1, 1, 1, 1, 1, 1};
	std::vector<uint32_t> tri = {0, 1, 2};
	CHECK(call(same, tri) == SKELFIT_ERROR_EMPTY_MESH);
}

TEST_CASE("api: non-human shapes give SKELFIT_ERROR_NOT_HUMAN, not a skeleton") {
	std::vector<float> p;
	std::vector<uint32_t> i;
	skelfit_test::append_sphere(p, i, 0, 0, 0, 1);
	skelfit_report r = {};
	CHECK(call(p, i, 12, SKELFIT_JOINT_COUNT, nullptr, nullptr, 0, &r) == SKELFIT_ERROR_NOT_HUMAN);
	CHECK(r.status == SKELFIT_ERROR_NOT_HUMAN);
	CHECK(r.failed_stage == SKELFIT_STAGE_PREALIGN);
	CHECK(std::strlen(r.message) > 0);
	// Two separate spheres side by side: two "legs" but no body above them.
	std::vector<float> p2;
	std::vector<uint32_t> i2;
	skelfit_test::append_sphere(p2, i2, -1, 0, 0, 0.5);
	skelfit_test::append_sphere(p2, i2, 1, 0, 0, 0.5);
	skelfit_options o = {};
	o.up[1] = 1;
	CHECK(call(p2, i2, 12, SKELFIT_JOINT_COUNT, &o) == SKELFIT_ERROR_NOT_HUMAN);
	// A square of two triangles.
	std::vector<float> p3 = {0, 0, 0, 1, 0, 0, 0, 1, 0, 1, 1, 0};
	std::vector<uint32_t> i3 = {0, 1, 2, 1, 3, 2};
	CHECK(call(p3, i3) == SKELFIT_ERROR_NOT_HUMAN);
	// A single triangle shares no edge: nothing is left of the mesh.
	std::vector<uint32_t> i4 = {0, 1, 2};
	CHECK(call(p3, i4, 12, SKELFIT_JOINT_COUNT, nullptr, nullptr, 0, &r) == SKELFIT_ERROR_EMPTY_MESH);
	CHECK(std::string(r.message).find("no two triangles share an edge") != std::string::npos);
}

TEST_CASE("api: a table and an upside-down human are refused, not fitted") {
	// A table: a top 1.2 m wide on four legs, 0.75 m tall (legs and top as separate closed boxes).
	std::vector<float> p;
	std::vector<uint32_t> i;
	const float top_lo[3] = {-0.6f, 0.70f, -0.4f}, top_hi[3] = {0.6f, 0.75f, 0.4f};
	skelfit_test::append_box(p, i, top_lo, top_hi);
	for (float x : {-0.55f, 0.5f})
		for (float z : {-0.35f, 0.3f}) {
			const float lo[3] = {x, 0.0f, z}, hi[3] = {x + 0.05f, 0.71f, z + 0.05f};
			skelfit_test::append_box(p, i, lo, hi);
		}
	skelfit_options o = {};
	o.up[1] = 1;
	skelfit_report r = {};
	CHECK(call(p, i, 12, SKELFIT_JOINT_COUNT, &o, nullptr, 0, &r) == SKELFIT_ERROR_NOT_HUMAN);
	CHECK(std::strlen(r.message) > 0);
	CHECK(call(p, i) == SKELFIT_ERROR_NOT_HUMAN);
	// The synthetic human with a wrong up hint (its head down).
	const auto& h = default_human();
	skelfit_options down = {};
	down.up[1] = -1;
	skelfit_test::Fit f = skelfit_test::fit(h.positions, h.indices, &down);
	CHECK(f.status == SKELFIT_ERROR_NOT_HUMAN);
	CHECK(f.count == 0u);
}

TEST_CASE("api: on failure the outputs are zeroed and the report names the stage") {
	Tetra t;
	skelfit_joint joints[SKELFIT_JOINT_COUNT + 2];
	std::memset(joints, 0xAB, sizeof(joints));
	uint32_t count = 99;
	skelfit_report r;
	std::memset(&r, 0xCD, sizeof(r));
	r.struct_size = sizeof(r);
	int32_t st = skelfit_fit(joints, SKELFIT_JOINT_COUNT + 1, &count, t.idx.data(), t.idx.size(), t.pos.data(), 4, 14,
	                         nullptr, 0, nullptr, &r);
	CHECK(st == SKELFIT_ERROR_INVALID_STRIDE);
	CHECK(count == 0);
	CHECK(all_zero(joints, sizeof(skelfit_joint) * SKELFIT_JOINT_COUNT));
	// Nothing written past the SKELFIT_JOINT_COUNT entries a fit uses, whatever the capacity.
	CHECK(joints[SKELFIT_JOINT_COUNT].id == int32_t(0xABABABAB));
	CHECK(joints[SKELFIT_JOINT_COUNT + 1].id == int32_t(0xABABABAB));
	CHECK(r.status == SKELFIT_ERROR_INVALID_STRIDE);
	CHECK(r.failed_stage == SKELFIT_STAGE_VALIDATE);
	CHECK(r.struct_size == sizeof(skelfit_report));
	CHECK(r.warnings == 0);
}

namespace {
struct CountingAllocator {
	size_t allocations = 0, frees = 0, fail_after = SIZE_MAX;
	static void* allocate(void* user, size_t size) {
		CountingAllocator* a = static_cast<CountingAllocator*>(user);
		if (a->allocations >= a->fail_after) return nullptr;
		a->allocations++;
		return std::malloc(size);
	}
	static void deallocate(void* user, void* p) {
		static_cast<CountingAllocator*>(user)->frees++;
		std::free(p);
	}
};
} // namespace

TEST_CASE("api: the caller's allocator gets every allocation back") {
	const auto& h = default_human();
	CountingAllocator ca;
	skelfit_options o = {};
	o.allocator.allocate = CountingAllocator::allocate;
	o.allocator.deallocate = CountingAllocator::deallocate;
	o.allocator.user_data = &ca;
	Fit f = skelfit_test::fit(h.positions, h.indices, &o);
	CHECK(f.status == SKELFIT_OK);
	CHECK(ca.allocations > 10);
	CHECK(ca.allocations == ca.frees);
}

TEST_CASE("api: running out of memory is SKELFIT_ERROR_OUT_OF_MEMORY at every point, without leaks") {
	const auto& h = default_human();
	for (size_t fail_after : {size_t(0), size_t(1), size_t(5), size_t(20), size_t(60), size_t(200), size_t(1000)}) {
		CAPTURE(fail_after);
		CountingAllocator ca;
		ca.fail_after = fail_after;
		skelfit_options o = {};
		o.allocator.allocate = CountingAllocator::allocate;
		o.allocator.deallocate = CountingAllocator::deallocate;
		o.allocator.user_data = &ca;
		Fit f = skelfit_test::fit(h.positions, h.indices, &o);
		if (f.status != SKELFIT_OK) {
			CHECK(f.status == SKELFIT_ERROR_OUT_OF_MEMORY);
			CHECK(f.count == 0);
		}
		CHECK(ca.allocations == ca.frees);
	}
}

// Under ASan and UBSan a fit costs several times more: there the sweep below fails every 7th allocation only.
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_UNDEFINED__)
#define SKELFIT_TEST_SANITIZED 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(undefined_behavior_sanitizer)
#define SKELFIT_TEST_SANITIZED 1
#endif
#endif

namespace {
// Fails the allocation numbered `fail_at` (0-based) and only that one; counts what is live.
struct FailOneAllocator {
	size_t calls = 0, live = 0, fail_at = SIZE_MAX;
	static void* allocate(void* user, size_t size) {
		FailOneAllocator* a = static_cast<FailOneAllocator*>(user);
		if (a->calls++ == a->fail_at) return nullptr;
		void* p = std::malloc(size);
		if (p) a->live++;
		return p;
	}
	static void deallocate(void* user, void* p) {
		static_cast<FailOneAllocator*>(user)->live--;
		std::free(p);
	}
};
} // namespace

TEST_CASE("api: failing each allocation of a fit in turn gives SKELFIT_ERROR_OUT_OF_MEMORY, without leaks") {
	// A small body: every allocation of its fit is counted, then each one fails in its own fit (on two threads).
	skelfit_synth::Params params;
	params.target_triangles = 3000;
	const skelfit_synth::Human h = skelfit_synth::generate(params);
	auto run = [&](FailOneAllocator& a, Fit& f) {
		skelfit_options o = {};
		o.allocator.allocate = FailOneAllocator::allocate;
		o.allocator.deallocate = FailOneAllocator::deallocate;
		o.allocator.user_data = &a;
		f = skelfit_test::fit(h.positions, h.indices, &o);
	};
	FailOneAllocator counting;
	Fit full;
	run(counting, full);
	REQUIRE(full.status == SKELFIT_OK);
	REQUIRE(counting.live == 0);
	const size_t n = counting.calls;
	CHECK(n > 1000);
#ifdef SKELFIT_TEST_SANITIZED
	const size_t step = 7;
#else
	const size_t step = 1;
#endif
	struct Bad {
		size_t k;
		int32_t status, stage;
		std::string message;
	};
	std::vector<Bad> bad[2];
	size_t leaked[2] = {0, 0}, not_zeroed[2] = {0, 0}, tried[2] = {0, 0};
	auto sweep = [&](int t) {
		for (size_t k = size_t(t) * step; k < n; k += 2 * step) {
			FailOneAllocator a;
			a.fail_at = k;
			Fit f;
			run(a, f);
			tried[t]++;
			if (a.live != 0) leaked[t]++;
			if (f.count != 0 || !all_zero(f.joints, sizeof(f.joints))) not_zeroed[t]++;
			if (f.status != SKELFIT_ERROR_OUT_OF_MEMORY || f.report.status != SKELFIT_ERROR_OUT_OF_MEMORY)
				bad[t].push_back({k, f.status, f.report.failed_stage, f.report.message});
		}
	};
	std::thread other(sweep, 1);
	sweep(0);
	other.join();
	MESSAGE(n << " allocations in one fit; " << tried[0] + tried[1] << " fits with one of them failed");
	CHECK(tried[0] + tried[1] == (n + step - 1) / step);
	for (int t = 0; t < 2; ++t) {
		for (size_t i = 0; i < bad[t].size() && i < 5; ++i) {
			const Bad& b = bad[t][i];
			MESSAGE("allocation " << b.k << " failed: status " << b.status << ", stage " << b.stage << " (" << b.message
			                      << ")");
		}
		CHECK(bad[t].size() == 0);
		CHECK(leaked[t] == 0);
		CHECK(not_zeroed[t] == 0);
	}
}

TEST_CASE("api: a successful fit fills every joint and the report") {
	const auto& h = default_human();
	Fit f = skelfit_test::fit(h.positions, h.indices);
	REQUIRE(f.status == SKELFIT_OK);
	CHECK(f.count == uint32_t(SKELFIT_JOINT_COUNT));
	for (int j = 0; j < SKELFIT_JOINT_COUNT; ++j) {
		CAPTURE(j);
		CHECK(f.joints[j].id == j);
		CHECK(f.joints[j].parent == skelfit_joint_parent(j));
		CHECK((f.joints[j].flags & SKELFIT_JOINT_FLAG_VALID) != 0);
		CHECK(f.joints[j].confidence >= 0.0f);
		CHECK(f.joints[j].confidence <= 1.0f);
		CHECK(std::isfinite(f.joints[j].position[0]));
		CHECK(f.joints[j].reserved == 0);
	}
	const skelfit_report& r = f.report;
	CHECK(r.status == SKELFIT_OK);
	CHECK(r.failed_stage == SKELFIT_STAGE_NONE);
	CHECK(r.input_vertices == h.positions.size() / 3);
	CHECK(r.input_triangles == h.indices.size() / 3);
	CHECK(r.body_component_count == 1);
	CHECK(r.open_edges == 0);
	CHECK(r.frame.height == doctest::Approx(h.height).epsilon(0.01));
	for (int s : {SKELFIT_STAGE_VALIDATE, SKELFIT_STAGE_PREPARE, SKELFIT_STAGE_PREALIGN, SKELFIT_STAGE_FRAME,
	              SKELFIT_STAGE_HEAD, SKELFIT_STAGE_TORSO, SKELFIT_STAGE_SPINE, SKELFIT_STAGE_JOINTS})
		CHECK((r.stages_done & (1u << s)) != 0);
	// The frame is orthonormal and right-handed: left = up x front.
	const float *u = r.frame.up, *fr = r.frame.front, *l = r.frame.left;
	CHECK(u[0] * u[0] + u[1] * u[1] + u[2] * u[2] == doctest::Approx(1).epsilon(1e-5));
	CHECK(u[0] * fr[0] + u[1] * fr[1] + u[2] * fr[2] == doctest::Approx(0).epsilon(1e-5));
	CHECK(u[1] * fr[2] - u[2] * fr[1] == doctest::Approx(l[0]).epsilon(1e-5));
	CHECK(u[2] * fr[0] - u[0] * fr[2] == doctest::Approx(l[1]).epsilon(1e-5));
	CHECK(u[0] * fr[1] - u[1] * fr[0] == doctest::Approx(l[2]).epsilon(1e-5));
	CHECK(r.prealign_mask == (uint64_t(1) << SKELFIT_JOINT_COUNT) - 1);
	CHECK(r.head_slice_count >= 10);
	CHECK(r.spine_control_count == 6u);
	for (int p : {SKELFIT_POINT_HEAD_CENTROID, SKELFIT_POINT_NECK, SKELFIT_POINT_BACK, SKELFIT_POINT_LUMBAR,
	              SKELFIT_POINT_SACROILIAC, SKELFIT_POINT_THROAT, SKELFIT_POINT_CROTCH})
		CHECK(r.points[p].valid == 1u);
}

TEST_CASE("api: the same input gives the same bits, also from two threads at once") {
	const auto& h = default_human();
	Fit a = skelfit_test::fit(h.positions, h.indices);
	Fit b, c;
	std::thread t1([&] { b = skelfit_test::fit(h.positions, h.indices); });
	std::thread t2([&] { c = skelfit_test::fit(h.positions, h.indices); });
	t1.join();
	t2.join();
	REQUIRE(a.status == SKELFIT_OK);
	CHECK(std::memcmp(a.joints, b.joints, sizeof(a.joints)) == 0);
	CHECK(std::memcmp(a.joints, c.joints, sizeof(a.joints)) == 0);
	CHECK(std::memcmp(&a.report, &b.report, sizeof(a.report)) == 0);
}

TEST_CASE("api: interleaved vertex buffers (stride 32) give the same skeleton as packed ones") {
	const auto& h = default_human();
	size_t n = h.positions.size() / 3;
	std::vector<float> wide(n * 8, -7.0f); // xyz + normal + uv
	for (size_t v = 0; v < n; ++v)
		for (int k = 0; k < 3; ++k) wide[v * 8 + size_t(k)] = h.positions[v * 3 + size_t(k)];
	Fit a = skelfit_test::fit(h.positions, h.indices);
	Fit b;
	b.status = skelfit_fit(b.joints, SKELFIT_JOINT_COUNT, &b.count, h.indices.data(), h.indices.size(), wide.data(), n,
	                       32, nullptr, 0, nullptr, &b.report);
	REQUIRE(b.status == SKELFIT_OK);
	CHECK(std::memcmp(a.joints, b.joints, sizeof(a.joints)) == 0);
}

TEST_CASE("api: seams, degenerate triangles and unused vertices do not change the skeleton") {
	const auto& h = default_human();
	const Fit& ref = default_fit();
	REQUIRE(ref.status == SKELFIT_OK);
	// Triangle soup: every triangle with its own three vertices (a mesh split at every edge).
	std::vector<float> soup;
	std::vector<uint32_t> soup_idx;
	for (size_t t = 0; t < h.indices.size(); ++t) {
		for (int k = 0; k < 3; ++k) soup.push_back(h.positions[h.indices[t] * 3 + size_t(k)]);
		soup_idx.push_back(uint32_t(t));
	}
	// A far-away unused vertex and some degenerate triangles.
	soup.insert(soup.end(), {1000.f, -500.f, 3.f});
	for (uint32_t t = 0; t < 30; ++t) soup_idx.insert(soup_idx.end(), {t * 3, t * 3, t * 3 + 1});
	Fit f = skelfit_test::fit(soup, soup_idx);
	check_same_body_and_skeleton(ref, f);
	CHECK(f.report.welded_vertices == ref.report.welded_vertices + 1);
	CHECK(f.report.degenerate_triangles == 30u);
}

TEST_CASE("api: repeated triangles (double-sided exports, merged copies) do not change the skeleton") {
	const auto& h = default_human();
	const Fit& ref = default_fit();
	REQUIRE(ref.status == SKELFIT_OK);
	size_t n = h.indices.size() / 3;
	for (bool flipped : {false, true}) {
		CAPTURE(flipped);
		// Every triangle twice: the copy as it is, or with the opposite winding (a double-sided mesh).
		std::vector<uint32_t> idx = h.indices;
		for (size_t t = 0; t < n; ++t) {
			const uint32_t* c = &h.indices[t * 3];
			if (flipped) idx.insert(idx.end(), {c[0], c[2], c[1]});
			else idx.insert(idx.end(), {c[1], c[2], c[0]});
		}
		Fit f = skelfit_test::fit(h.positions, idx);
		check_same_body_and_skeleton(ref, f);
		CHECK(f.report.degenerate_triangles == ref.report.degenerate_triangles + uint32_t(n));
	}
}

TEST_CASE("api: the triangles' winding (outward, inward, mixed) does not change the skeleton") {
	// Engines and exporters differ in their winding convention; a mesh may even mix both. Every triangle reversed,
	// or every other one: the same joints to 0.1 mm (before, the armpit's resampling followed the sections'
	// direction and moved a shoulder by 4.6 mm on male_average).
	const auto& h = default_human();
	const Fit& ref = default_fit();
	REQUIRE(ref.status == SKELFIT_OK);
	for (int mode : {0, 1}) {
		CAPTURE(mode);
		std::vector<uint32_t> idx = h.indices;
		for (size_t t = 0; t < idx.size() / 3; ++t)
			if (mode == 0 || t % 2 == 1) std::swap(idx[t * 3 + 1], idx[t * 3 + 2]);
		Fit f = skelfit_test::fit(h.positions, idx);
		REQUIRE(f.status == SKELFIT_OK);
		CHECK(max_joint_difference(ref, f) < 1e-4);
	}
}

TEST_CASE("api: small holes (1% of the triangles missing at random) are closed before the fit") {
	const auto& h = default_human();
	const Fit& ref = default_fit();
	REQUIRE(ref.status == SKELFIT_OK);
	// Drop every triangle whose (deterministic) hash falls under 1%.
	std::vector<uint32_t> idx;
	size_t dropped = 0;
	for (size_t t = 0; t < h.indices.size() / 3; ++t) {
		uint32_t x = uint32_t(t) * 2654435761u;
		x ^= x >> 15;
		if (x % 100 == 0) {
			++dropped;
			continue;
		}
		idx.insert(idx.end(), {h.indices[t * 3], h.indices[t * 3 + 1], h.indices[t * 3 + 2]});
	}
	REQUIRE(dropped > 100);
	Fit f = skelfit_test::fit(h.positions, idx);
	REQUIRE(f.status == SKELFIT_OK);
	int worst = 0;
	for (int j = 0; j < SKELFIT_JOINT_COUNT; ++j)
		if (skelfit_test::distance(ref.joints[j].position, f.joints[j].position) >
		    skelfit_test::distance(ref.joints[worst].position, f.joints[worst].position))
			worst = j;
	MESSAGE(dropped, " triangles dropped; open edges left ", f.report.open_edges, "; largest joint change ",
	        max_joint_difference(ref, f) * 1000, " mm (", std::string(skelfit_joint_name(worst)), ")");
	// Single missing triangles and small clusters of them are filled: of the ~3 open edges per dropped triangle
	// under a tenth is left (holes that touch at a vertex stay open: measured 36 of 507).
	CHECK(f.report.open_edges < 3 * dropped / 10);
	// Measured: 28 mm at most (a shoulder, whose armpit outline crosses a hole left open); the other joints
	// within a few millimetres. Without the filling the fit of such meshes went wrong in most runs.
	CHECK(max_joint_difference(ref, f) < 0.035);
}

TEST_CASE("api: a ground plane and a large object standing apart are not body parts") {
	const auto& h = default_human();
	const Fit& ref = default_fit();
	REQUIRE(ref.status == SKELFIT_OK);
	std::vector<float> pos = h.positions;
	std::vector<uint32_t> idx = h.indices;
	uint32_t base = uint32_t(pos.size() / 3);
	SUBCASE("a 3 x 3 m floor quad 1 mm under the soles (as scans bring it; the generator's soles are at y = 0)") {
		for (float x : {-1.5f, 1.5f})
			for (float z : {-1.5f, 1.5f}) pos.insert(pos.end(), {x, -0.001f, z});
		idx.insert(idx.end(), {base, base + 1, base + 3, base, base + 3, base + 2});
	}
	SUBCASE("a closed 0.5 m cube (its area ~80% of the body's) 3 m to the side") {
		const float lo[3] = {3.0f, 0.0f, 0.0f}, hi[3] = {3.5f, 0.5f, 0.5f};
		skelfit_test::append_box(pos, idx, lo, hi);
	}
	Fit f = skelfit_test::fit(pos, idx);
	check_same_body_and_skeleton(ref, f);
	CHECK(f.report.component_count == ref.report.component_count + 1);
	CHECK((f.report.warnings & SKELFIT_WARNING_PARTS_DROPPED) != 0);
}

TEST_CASE("api: a body too far from the origin for float precision gives SKELFIT_ERROR_COORDINATE_RANGE") {
	const auto& h = default_human();
	for (float offset : {1e3f, 1e5f}) {
		CAPTURE(offset);
		std::vector<float> pos = h.positions;
		for (size_t i = 0; i < pos.size(); i += 3) pos[i] += offset;
		Fit f = skelfit_test::fit(pos, h.indices);
		if (offset < 1e4f) {
			// 1 km away: floats still resolve 0.06 mm there.
			CHECK(f.status == SKELFIT_OK);
		} else {
			// 100 km away the body comes in 8 mm steps: refused, saying why.
			CHECK(f.status == SKELFIT_ERROR_COORDINATE_RANGE);
			CHECK(f.report.failed_stage == SKELFIT_STAGE_PREPARE);
			CHECK(std::string(f.report.message).find("origin") != std::string::npos);
		}
	}
}

TEST_CASE("api: small detached parts (eyes, debris) are left out of the body") {
	const auto& h = default_human();
	Fit ref = skelfit_test::fit(h.positions, h.indices);
	std::vector<float> p = h.positions;
	std::vector<uint32_t> i = h.indices;
	const auto* skull = h.find("skullbase");
	REQUIRE(skull != nullptr);
	// Two eyeballs inside the head, a pebble on the floor next to a foot.
	skelfit_test::append_sphere(p, i, skull->position[0] + 0.03, skull->position[1] + 0.02, skull->position[2] + 0.03,
	                            0.012, 8, 12);
	skelfit_test::append_sphere(p, i, skull->position[0] - 0.03, skull->position[1] + 0.02, skull->position[2] + 0.03,
	                            0.012, 8, 12);
	skelfit_test::append_sphere(p, i, 0.6, 0.02, 0.3, 0.02, 8, 12);
	Fit f = skelfit_test::fit(p, i);
	REQUIRE(f.status == SKELFIT_OK);
	CHECK(f.report.component_count == 4u);
	CHECK(f.report.body_component_count == 1u);
	CHECK((f.report.warnings & SKELFIT_WARNING_PARTS_DROPPED) != 0);
	CHECK(max_joint_difference(ref, f) < 1e-6);
}

TEST_CASE("api: translating, rotating and scaling the mesh moves the skeleton exactly alike") {
	const auto& h = default_human();
	const Fit& ref = default_fit();
	REQUIRE(ref.status == SKELFIT_OK);
	struct Case {
		double axis[3], angle, scale, t[3];
	};
	const Case cases[] = {{{0, 1, 0}, 0.0, 1.0, {3, -2, 5}},
	                      {{0, 1, 0}, 2.1, 1.0, {0, 0, 0}},
	                      {{1, 0, 0}, 1.5707963, 100.0, {0, 0, 0}},
	                      {{0.3, 0.8, -0.5}, 2.5, 0.01, {-0.4, 0.2, 0.1}},
	                      {{0, 0, 1}, 3.14159265, 2.0, {10, 0, 0}}};
	for (const Case& c : cases) {
		CAPTURE(c.angle);
		CAPTURE(c.scale);
		double R[9];
		skelfit_test::rotation_matrix(c.axis[0], c.axis[1], c.axis[2], c.angle, R);
		std::vector<float> p(h.positions.size());
		for (size_t v = 0; v < p.size(); v += 3) {
			double in[3] = {h.positions[v], h.positions[v + 1], h.positions[v + 2]}, out[3];
			skelfit_test::apply(R, c.scale, c.t, in, out);
			for (int k = 0; k < 3; ++k) p[v + size_t(k)] = float(out[k]);
		}
		Fit f = skelfit_test::fit(p, h.indices);
		REQUIRE(f.status == SKELFIT_OK);
		double worst = 0;
		for (int j = 0; j < SKELFIT_JOINT_COUNT; ++j) {
			double in[3] = {ref.joints[j].position[0], ref.joints[j].position[1], ref.joints[j].position[2]}, out[3];
			skelfit_test::apply(R, c.scale, c.t, in, out);
			worst = std::max(worst, skelfit_test::distance(f.joints[j].position, out) / c.scale);
		}
		// 2 mm at 1.75 m: float rounding of the moved vertices may shift a section by a hair.
		CHECK(worst < 0.002);
		CHECK(f.report.frame.height == doctest::Approx(ref.report.frame.height * c.scale).epsilon(1e-4));
	}
}

TEST_CASE("api: a mirrored mesh gives the mirrored skeleton with left and right swapped") {
	const auto& h = default_human();
	Fit ref = skelfit_test::fit(h.positions, h.indices);
	std::vector<float> p = h.positions;
	for (size_t v = 0; v < p.size(); v += 3) p[v] = -p[v];
	std::vector<uint32_t> i = h.indices;
	for (size_t t = 0; t < i.size(); t += 3) std::swap(i[t + 1], i[t + 2]);
	Fit f = skelfit_test::fit(p, i);
	REQUIRE(f.status == SKELFIT_OK);
	for (int j = 0; j < SKELFIT_JOINT_COUNT; ++j) {
		std::string name = skelfit_joint_name(j);
		int m = j;
		if (name.rfind("l_", 0) == 0) m = skelfit_joint_from_name(("r_" + name.substr(2)).c_str());
		if (name.rfind("r_", 0) == 0) m = skelfit_joint_from_name(("l_" + name.substr(2)).c_str());
		CAPTURE(name);
		float mirrored[3] = {-ref.joints[m].position[0], ref.joints[m].position[1], ref.joints[m].position[2]};
		CHECK(skelfit_test::distance(f.joints[j].position, mirrored) < 0.003);
	}
}

TEST_CASE("api: a rough skeleton's roles guide the fit and its legs give the up axis") {
	const auto& h = default_human();
	std::vector<skelfit_input_joint> rough;
	const char* names[] = {"humanoid_root", "l_hip",        "l_knee",       "l_talocrural", "r_hip",
	                       "r_knee",        "r_talocrural", "l_shoulder",   "l_elbow",      "l_radiocarpal",
	                       "r_shoulder",    "r_elbow",      "r_radiocarpal"};
	const int parents[] = {-1, 0, 1, 2, 0, 4, 5, 0, 7, 8, 0, 10, 11};
	// A rough rig: the true joints, each pushed 2 cm off in a fixed pattern (the paper's Fig. 6: the rough
	// skeleton only guides the segmentation).
	for (int k = 0; k < 13; ++k) {
		const auto* j = h.find(names[k]);
		REQUIRE(j != nullptr);
		float off[3] = {0.02f * ((k % 3) - 1), 0.0f, 0.02f * ((k % 2) ? 1 : -1)};
		skelfit_input_joint ij = {
		    skelfit_joint_from_name(names[k]),
		    parents[k],
		    {float(j->position[0]) + off[0], float(j->position[1]) + off[1], float(j->position[2]) + off[2]}};
		rough.push_back(ij);
	}
	// A finger without a role is allowed.
	rough.push_back({SKELFIT_JOINT_UNKNOWN, 9, {0.5f, 0.8f, 0.1f}});
	Fit f = skelfit_test::fit(h.positions, h.indices, nullptr, rough.data(), rough.size());
	REQUIRE(f.status == SKELFIT_OK);
	CHECK(f.report.frame.up_cue == uint32_t(SKELFIT_CUE_ROUGH_SKELETON));
	// The mean ankle -> hip vector of a straight-legged synthetic human is vertical within a degree; the same
	// offsets at hip and ankle of a side cancel in it.
	CHECK(f.report.frame.up[1] > std::cos(2.0 * 3.14159265 / 180));
	CHECK((f.report.warnings & SKELFIT_WARNING_ROUGH_INCOMPLETE) == 0);
	// The limb stages re-place the joints from the mesh: close to the truth, not to the displaced seeds.
	for (int k = 1; k < 13; ++k) {
		int id = rough[size_t(k)].id;
		const auto* g = h.find(names[k]);
		CAPTURE(names[k]);
		CHECK(skelfit_test::distance(f.joints[id].position, g->position) < 0.05);
		CHECK((f.joints[id].flags & SKELFIT_JOINT_FLAG_FROM_ROUGH) == 0);
	}
}

// [SECTION] The build and the examples: what a user copies, builds and runs.
namespace {

std::string read_text(const char* path) {
	std::string text;
	FILE* f = fopen(path, "rb");
	if (!f) return text;
	char buffer[4096];
	for (size_t n; (n = fread(buffer, 1, sizeof(buffer), f)) > 0;) text.append(buffer, n);
	fclose(f);
	return text;
}

// Runs a shell command, its stdout and stderr captured together; the exit status, -1 if it did not exit.
int run_command(const std::string& command, std::string& output) {
	output.clear();
	FILE* p = popen((command + " 2>&1").c_str(), "r");
	if (!p) return -1;
	char buffer[4096];
	for (size_t n; (n = fread(buffer, 1, sizeof(buffer), p)) > 0;) output.append(buffer, n);
	int raw = pclose(p);
	return raw != -1 && WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
}

} // namespace

TEST_CASE("example: examples/minimal.c holds the README's usage snippet, character for character") {
	std::string readme = read_text("README.md"), example = read_text("examples/minimal.c");
	REQUIRE(!readme.empty());
	REQUIRE(!example.empty());
	const std::string begin = "/* README snippet begin */\n", end = "/* README snippet end */";
	size_t a = example.find(begin), b = example.find(end);
	REQUIRE(a != std::string::npos);
	REQUIRE(b != std::string::npos);
	std::string snippet = example.substr(a + begin.size(), b - a - begin.size());
	CHECK(snippet.find("skelfit_report report;") != std::string::npos); // uninitialised, as users write it
	CHECK(readme.find("```c\n" + snippet + "```\n") != std::string::npos);
}

#ifdef SKELFIT_MINIMAL
TEST_CASE("example: minimal (built with -ftrivial-auto-var-init=pattern) prints the library's 46 joints") {
	// The OBJ of the default human; minimal's output against an in-process fit of the same mesh (%g: 6 digits).
	char dir[] = "/tmp/skelfit_minimal_XXXXXX";
	REQUIRE(mkdtemp(dir) != nullptr);
	std::string mesh = std::string(dir) + "/human.obj";
	REQUIRE(skelfit_synth::write_obj(default_human(), mesh.c_str()));
	std::string out;
	int status = run_command(std::string("'") + SKELFIT_MINIMAL + "' '" + mesh + "'", out);
	std::string bad_out;
	int bad = run_command(std::string("'") + SKELFIT_MINIMAL + "' '" + dir + "/missing.obj'", bad_out);
	remove(mesh.c_str());
	rmdir(dir);
	CHECK(status == 0);
	CHECK(bad == 2);
	// The reference: the positions as the OBJ holds them (written with 7 digits, read back as floats).
	std::vector<float> rounded = default_human().positions;
	for (float& v : rounded) {
		char text[32];
		snprintf(text, sizeof(text), "%.7g", double(v));
		v = strtof(text, nullptr);
	}
	Fit ref = skelfit_test::fit(rounded, default_human().indices);
	REQUIRE(ref.status == SKELFIT_OK);
	size_t lines = 0, pos = 0;
	for (size_t nl; (nl = out.find('\n', pos)) != std::string::npos; pos = nl + 1, ++lines) {
		std::string line = out.substr(pos, nl - pos);
		char name[64];
		float p[3];
		REQUIRE(sscanf(line.c_str(), "%63s %f %f %f", name, &p[0], &p[1], &p[2]) == 4);
		REQUIRE(lines < SKELFIT_JOINT_COUNT);
		CAPTURE(line);
		CHECK(std::string(name) == skelfit_joint_name(int32_t(lines)));
		for (int k = 0; k < 3; ++k)
			CHECK(std::fabs(p[k] - ref.joints[lines].position[k]) <= 1e-5f * std::max(1.0f, std::fabs(p[k])));
	}
	CHECK(lines == SKELFIT_JOINT_COUNT);
	CHECK(pos == out.size());
}
#endif

TEST_CASE("build: make builds without -Werror unless werror=1 (a newer compiler's warning must not break it)") {
	std::string plain, strict;
	// make's own variables cleared: make test werror=1 (CI) must not leak into the default being checked.
	const std::string make =
	    "env -u MAKEFLAGS -u MFLAGS -u MAKELEVEL -u werror -u config make -n -B --no-print-directory";
	REQUIRE(run_command(make + " build/skelfit_impl.o", plain) == 0);
	REQUIRE(run_command(make + " werror=1 build/skelfit_impl.o", strict) == 0);
	CHECK(plain.find("skelfit_impl.cpp") != std::string::npos);
	CHECK(plain.find("-Werror") == std::string::npos);
	CHECK(strict.find("-Werror") != std::string::npos);
}

// [SECTION] Stack: a fit runs on an engine's job or fiber stack.
#ifndef SKELFIT_TEST_SANITIZED
namespace {

struct StackJob {
	const skelfit_synth::Human* human = nullptr; // nullptr: an empty job (the thread's own overhead)
	int32_t status = -1;
	static void* run(void* arg) {
		StackJob* job = static_cast<StackJob*>(arg);
		if (!job->human) return nullptr;
		// Outputs and report (8 KB) on the heap: the stack measured is the fit's own.
		std::unique_ptr<Fit> f(new Fit);
		const std::vector<float>& pos = job->human->positions;
		const std::vector<uint32_t>& idx = job->human->indices;
		job->status = skelfit_fit(f->joints, SKELFIT_JOINT_COUNT, &f->count, idx.data(), idx.size(), pos.data(),
		                          pos.size() / 3, 12, nullptr, 0, nullptr, &f->report);
		return nullptr;
	}
};

// Runs the job on a thread whose stack (`size` bytes, painted first) is ours; the bytes of it that were touched.
size_t stack_touched(size_t size, StackJob& job) {
	void* stack = nullptr;
	if (posix_memalign(&stack, 65536, size) != 0) return SIZE_MAX;
	std::memset(stack, 0xA5, size);
	pthread_attr_t attr;
	pthread_t thread;
	size_t used = SIZE_MAX;
	if (pthread_attr_init(&attr) == 0 && pthread_attr_setstack(&attr, stack, size) == 0 &&
	    pthread_create(&thread, &attr, StackJob::run, &job) == 0 && pthread_join(thread, nullptr) == 0) {
		const unsigned char* b = static_cast<const unsigned char*>(stack);
		size_t lowest = 0;
		while (lowest < size && b[lowest] == 0xA5) ++lowest;
		used = size - lowest;
	}
	pthread_attr_destroy(&attr);
	std::free(stack);
	return used;
}

// Runs the job on a thread with a stack of `size` bytes that the system allocates (with its guard page).
bool run_on_small_stack(size_t size, StackJob& job) {
	pthread_attr_t attr;
	pthread_t thread;
	bool ok = pthread_attr_init(&attr) == 0 && pthread_attr_setstacksize(&attr, size) == 0 &&
	          pthread_create(&thread, &attr, StackJob::run, &job) == 0 && pthread_join(thread, nullptr) == 0;
	pthread_attr_destroy(&attr);
	return ok;
}

} // namespace

TEST_CASE("stack: a fit uses under 16 KB of stack (the held-object retry included)") {
	// High-water marks on a painted 1 MB stack, less the thread's own (TLS, start-up): the default human, and the
	// 90-degree-arms body holding a box, whose fit runs twice.
	StackJob empty;
	const size_t base = stack_touched(1 << 20, empty);
	REQUIRE(base < 65536);
	skelfit_synth::Params p;
	p.arm_abduction_deg = 90;
	skelfit_synth::Human held = skelfit_synth::generate(p);
	float tip[3] = {-1e30f, 0, 0};
	for (size_t v = 0; v + 2 < held.positions.size(); v += 3)
		if (held.positions[v] > tip[0])
			tip[0] = held.positions[v], tip[1] = held.positions[v + 1], tip[2] = held.positions[v + 2];
	const float lo[3] = {tip[0] + 0.01f, tip[1] - 0.06f, tip[2] - 0.06f};
	const float hi[3] = {tip[0] + 0.13f, tip[1] + 0.06f, tip[2] + 0.06f};
	skelfit_test::append_box(held.positions, held.indices, lo, hi);
	for (const skelfit_synth::Human* h : {&default_human(), static_cast<const skelfit_synth::Human*>(&held)}) {
		StackJob job;
		job.human = h;
		const size_t used = stack_touched(1 << 20, job);
		REQUIRE(job.status == SKELFIT_OK);
		MESSAGE("stack of a fit: " << used - base << " bytes (" << used << " with the thread's own " << base << ")");
		CHECK(used - base < 16384);
	}
}

TEST_CASE("stack: a full fit runs on a thread with a 32 KB stack") {
	// PTHREAD_STACK_MIN is 16 KB on glibc x86-64; 32 KB is a fit's 16 KB with a margin (engine fibers: 64 KB).
	StackJob job;
	job.human = &default_human();
	REQUIRE(run_on_small_stack(32768, job));
	CHECK(job.status == SKELFIT_OK);
}
#else
TEST_CASE("stack: skipped under sanitizers (ASan's redzones make every frame larger)") {
	MESSAGE("the stack tests run in the release build only");
}
#endif

#if defined(SKELFIT_CXX) && defined(SKELFIT_CC)
TEST_CASE("build: the library compiles without a warning under -Wconversion -Wshadow (gcc and clang, C and C++)") {
	// An engine vendoring the two files with its strict warnings and -Werror must build them unchanged.
	const std::string strict = " -Wall -Wextra -Wpedantic -Wconversion -Wshadow -Werror -fsyntax-only";
	struct Compiler {
		std::string cxx, cc;
	};
	std::vector<Compiler> compilers = {{SKELFIT_CXX, SKELFIT_CC}};
	std::string found;
	if (run_command("command -v clang++ && command -v clang", found) == 0) compilers.push_back({"clang++", "clang"});
	for (const Compiler& c : compilers) {
		CAPTURE(c.cxx);
		std::string out;
		CHECK(run_command(c.cxx + " -std=c++17 -fno-exceptions -fno-rtti" + strict + " skelfit_impl.cpp", out) == 0);
		CHECK(out == "");
		CHECK(run_command(c.cc + " -std=c99 -x c" + strict + " skelfit.hpp", out) == 0);
		CHECK(out == "");
	}
	MESSAGE(compilers.size() << " compiler pair(s) checked");
}
#endif

#if defined(SKELFIT_CXX)
TEST_CASE("build: -ffast-math is refused at compile time with a message that says why and what to do") {
	// -ffast-math moved spine joints by up to 106 mm and turned NaN input into COORDINATE_RANGE: refused.
	std::vector<std::string> compilers = {SKELFIT_CXX};
	std::string found;
	if (run_command("command -v clang++", found) == 0) compilers.push_back("clang++");
	for (const std::string& cxx : compilers) {
		CAPTURE(cxx);
		const std::string compile = cxx + " -std=c++17 -fno-exceptions -fno-rtti -fsyntax-only";
		std::string out;
		for (const char* flag : {" -ffast-math", " -ffinite-math-only"}) {
			CAPTURE(flag);
			CHECK(run_command(compile + flag + " skelfit_impl.cpp", out) != 0);
			CHECK(out.find("needs IEEE float semantics") != std::string::npos);
			CHECK(out.find("-fno-fast-math") != std::string::npos);
		}
		// The advice works: -fno-fast-math for this file in a -ffast-math build; the header itself is unaffected.
		CHECK(run_command(compile + " -ffast-math -fno-fast-math skelfit_impl.cpp", out) == 0);
		CHECK(run_command(compile + " -ffast-math -x c++ skelfit.hpp", out) == 0);
	}
}
#endif

#ifndef SKELFIT_TEST_SANITIZED
TEST_CASE("build: a C-only CMake project links skelfit::skelfit by add_subdirectory and by find_package") {
	// tests/cmake_consumer builds examples/minimal.c (LANGUAGES C) both ways and runs it; skipped without cmake.
	// Before, the C linker found no sqrt, floor, ...: libm was not passed on. (Release builds only: it is slow.)
	std::string out;
	if (run_command("command -v cmake", out) != 0) {
		MESSAGE("skipped: no cmake on PATH");
		return;
	}
	char dir[] = "/tmp/skelfit_consumer_XXXXXX";
	REQUIRE(mkdtemp(dir) != nullptr);
	const std::string mesh = std::string(dir) + "/human.obj";
	REQUIRE(skelfit_synth::write_obj(default_human(), mesh.c_str()));
	int status = run_command("sh tests/cmake_consumer/check.sh '" + mesh + "' '" + dir + "/work'", out);
	std::string ignored;
	run_command(std::string("rm -rf '") + dir + "'", ignored);
	CAPTURE(out);
	CHECK(status == 0);
	CHECK(out.find("add_subdirectory: 46 joints") != std::string::npos);
	CHECK(out.find("find_package: 46 joints") != std::string::npos);
}
#endif
