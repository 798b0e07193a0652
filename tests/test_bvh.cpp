// BVH motion files (examples/bvh_io.hpp): reading real and broken files, writing them back, Euler angles in
// every channel order, forward kinematics, and retargeting a motion onto a different rest pose.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <map>
#include <string>
#include <vector>

#include "examples/bvh_io.hpp"
#include "tests/test_util.hpp"

namespace {

using skelfit_bvh::Bvh;
using skelfit_bvh::Channel;
using skelfit_bvh::Mat3;
using skelfit_bvh::Vec3;

struct Parsed {
	bool ok = false;
	Bvh bvh;
	std::string error;
	std::vector<std::string> warnings;
};

Parsed parse(const std::string& text, const char* name = "t.bvh") {
	Parsed p;
	p.ok = skelfit_bvh::parse_bvh(text.data(), text.size(), name, p.bvh, p.error, &p.warnings);
	return p;
}

// A small deterministic generator (splitmix64).
struct Rng {
	uint64_t state;
	explicit Rng(uint64_t seed) : state(seed) {}
	uint64_t next() {
		uint64_t z = (state += 0x9E3779B97F4A7C15ull);
		z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
		z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
		return z ^ (z >> 31);
	}
	double uniform(double lo, double hi) {
		return lo + (hi - lo) * double(next() >> 11) * (1.0 / 9007199254740992.0);
	}
	size_t below(size_t n) {
		return size_t(next() % n);
	}
};

const double pi = 3.14159265358979323846;

Mat3 rotation_about(Vec3 axis, double degrees) {
	return skelfit_bvh::detail::rotation_about(skelfit_bvh::detail::unit(axis), degrees * pi / 180);
}

double matrix_distance(const Mat3& a, const Mat3& b) {
	double d = 0;
	for (int i = 0; i < 3; i++)
		for (int k = 0; k < 3; k++) d = std::max(d, std::fabs(a.m[i][k] - b.m[i][k]));
	return d;
}

double distance(const Vec3& a, const Vec3& b) {
	return skelfit_bvh::detail::norm(skelfit_bvh::detail::sub(a, b));
}

// The text of `lines` joined with '\n'.
std::string join(const std::vector<std::string>& lines) {
	std::string s;
	for (const std::string& l : lines) s += l + "\n";
	return s;
}

// A small valid file, one statement per line (line numbers in the comments of the error cases refer to it).
const std::vector<std::string> base_lines = {
    "HIERARCHY",                                                                // 1
    "ROOT Hips",                                                                // 2
    "{",                                                                        // 3
    "\tOFFSET 0 0 0",                                                           // 4
    "\tCHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation", // 5
    "\tJOINT Chest",                                                            // 6
    "\t{",                                                                      // 7
    "\t\tOFFSET 0 10 0",                                                        // 8
    "\t\tCHANNELS 3 Zrotation Xrotation Yrotation",                             // 9
    "\t\tEnd Site",                                                             // 10
    "\t\t{",                                                                    // 11
    "\t\t\tOFFSET 0 5 0",                                                       // 12
    "\t\t}",                                                                    // 13
    "\t}",                                                                      // 14
    "}",                                                                        // 15
    "MOTION",                                                                   // 16
    "Frames: 2",                                                                // 17
    "Frame Time: 0.0333333",                                                    // 18
    "0 90 0 1 2 3 4 5 6",                                                       // 19
    "0 90 0 1 2 3 4 5 7",                                                       // 20
};

// base_lines with line `number` (1-based) replaced by `text` (which may hold several lines).
std::string replaced(size_t number, const std::string& text) {
	std::vector<std::string> lines = base_lines;
	lines[number - 1] = text;
	return join(lines);
}

// A file's motion and skeleton as equal as `digits` significant digits allow (0: exactly).
void check_same(const Bvh& a, const Bvh& b, int digits) {
	REQUIRE(a.joints.size() == b.joints.size());
	for (size_t j = 0; j < a.joints.size(); j++) {
		CHECK(a.joints[j].name == b.joints[j].name);
		CHECK(a.joints[j].parent == b.joints[j].parent);
		CHECK(a.joints[j].end_site == b.joints[j].end_site);
		CHECK(a.joints[j].channels == b.joints[j].channels);
		CHECK(a.joints[j].first_channel == b.joints[j].first_channel);
	}
	CHECK(a.channel_count == b.channel_count);
	CHECK(a.frame_count == b.frame_count);
	// Half a unit in the last printed digit, relative.
	double relative = digits ? 0.5 * std::pow(10.0, 1 - digits) * (1 + 1e-9) : 0;
	auto near = [&](double x, double y) { return std::fabs(x - y) <= relative * std::fabs(x); };
	CHECK(near(a.frame_time, b.frame_time));
	size_t offsets_off = 0, values_off = 0;
	for (size_t j = 0; j < a.joints.size(); j++)
		for (int k = 0; k < 3; k++) offsets_off += !near(a.joints[j].offset[k], b.joints[j].offset[k]);
	REQUIRE(a.values.size() == b.values.size());
	for (size_t v = 0; v < a.values.size(); v++) values_off += !near(a.values[v], b.values[v]);
	CHECK(offsets_off == 0);
	CHECK(values_off == 0);
}

// A random skeleton, depth first: up to `budget` joints with random OFFSETs and channel layouts (every rotation
// order or fewer rotation channels unless `full_rotations`, position channels on some non-root joints when
// `child_positions`, then only on single children, the case where retarget keeps directions exactly), End Sites
// on some leaves (none on others), and `frames` frames of random values.
struct RandomSkeleton {
	bool full_rotations = false;
	bool child_positions = false;
	size_t budget = 14;
	size_t frames = 30;
};

void add_random_joint(Bvh& b, Rng& rng, int parent, bool single_child, const RandomSkeleton& o, size_t& budget) {
	skelfit_bvh::Joint j;
	j.parent = parent;
	j.name = "joint" + std::to_string(b.joints.size()) + (rng.below(4) == 0 ? " L Thigh" : "");
	for (int k = 0; k < 3; k++) j.offset[k] = parent < 0 ? rng.uniform(-50, 50) : rng.uniform(-10, 10);
	int axes[3] = {0, 1, 2};
	for (int k = 2; k > 0; k--) std::swap(axes[k], axes[rng.below(size_t(k) + 1)]);
	size_t rotations = o.full_rotations || parent < 0 ? 3 : rng.below(4);
	for (size_t k = 0; k < rotations; k++) j.channels.push_back(Channel(3 + axes[k]));
	bool positions = parent < 0 || (o.child_positions && single_child && rng.below(3) == 0);
	if (positions) {
		for (int a = 0; a < 3; a++) {
			size_t at = rng.below(j.channels.size() + 1);
			j.channels.insert(j.channels.begin() + long(at), Channel(a));
		}
	}
	j.first_channel = b.channel_count;
	b.channel_count += j.channels.size();
	b.joints.push_back(j);
	int self = int(b.joints.size() - 1);
	size_t children = std::min(budget, budget > 0 ? rng.below(3) : 0);
	size_t end_sites = children == 0 ? rng.below(3) : size_t(rng.below(5) == 0);
	budget -= children;
	for (size_t c = 0; c < children; c++) add_random_joint(b, rng, self, children + end_sites == 1, o, budget);
	for (size_t e = 0; e < end_sites; e++) {
		skelfit_bvh::Joint end;
		end.parent = self;
		end.end_site = true;
		end.name = j.name + (e ? "_End" + std::to_string(e + 1) : "_End");
		for (int k = 0; k < 3; k++) end.offset[k] = rng.uniform(-5, 5);
		end.first_channel = b.channel_count;
		b.joints.push_back(end);
	}
}

Bvh random_bvh(Rng& rng, const RandomSkeleton& o) {
	Bvh b;
	size_t budget = o.budget;
	add_random_joint(b, rng, -1, true, o, budget);
	b.frame_count = o.frames;
	b.frame_time = rng.uniform(0.001, 0.1);
	for (size_t f = 0; f < b.frame_count; f++)
		for (const skelfit_bvh::Joint& j : b.joints)
			for (Channel c : j.channels)
				b.values.push_back(skelfit_bvh::is_rotation(c) ? rng.uniform(-180, 180) : rng.uniform(-20, 20));
	return b;
}

std::string bvh_path(const char* file) {
	std::string dir = skelfit_test::data_dir();
	std::string path = dir.empty() ? "" : dir + "/bvh/" + file;
	return skelfit_test::file_exists(path) ? path : "";
}

// The values of motion row `line` (1-based) of a file, read with strtod (the test runs in the C locale).
std::vector<double> row_of_file(const std::string& path, size_t line) {
	FILE* f = fopen(path.c_str(), "rb");
	REQUIRE(f);
	std::string text;
	char buffer[65536];
	for (size_t n; (n = fread(buffer, 1, sizeof(buffer), f)) > 0;) text.append(buffer, n);
	fclose(f);
	size_t at = 0;
	for (size_t l = 1; l < line; l++) at = text.find('\n', at) + 1;
	std::string row = text.substr(at, text.find('\n', at) - at);
	std::vector<double> values;
	const char* p = row.c_str();
	for (char* end = nullptr;; p = end) {
		double v = strtod(p, &end);
		if (end == p) break;
		values.push_back(v);
	}
	return values;
}

} // namespace

// [SECTION] Reading

TEST_CASE("bvh: the two real files read with their joints, channels, frames and values") {
	struct Expected {
		const char* file;
		size_t joints, end_sites, channels, frames;
		double frame_time;
		size_t first_row_line, extra_row_line;
	};
	const Expected cases[] = {{"01_01.bvh", 31, 7, 96, 2752, 0.0083333, 188, 0},
	                          {"Boxing_Toes.bvh", 21, 5, 66, 3069, 0.01, 130, 3199}};
	for (const Expected& c : cases) {
		CAPTURE(std::string(c.file));
		std::string path = bvh_path(c.file);
		if (path.empty()) {
			MESSAGE("skipped: ../shared/data is absent (bvh/", std::string(c.file), ")");
			continue;
		}
		Bvh b;
		std::string error;
		std::vector<std::string> warnings;
		REQUIRE_MESSAGE(skelfit_bvh::read_bvh_file(path.c_str(), b, error, &warnings), error);
		size_t end_sites = 0;
		for (const skelfit_bvh::Joint& j : b.joints) end_sites += j.end_site;
		CHECK(b.joints.size() - end_sites == c.joints);
		CHECK(end_sites == c.end_sites);
		CHECK(b.channel_count == c.channels);
		CHECK(b.frame_count == c.frames);
		CHECK(b.frame_time == c.frame_time);
		CHECK(b.joints[0].name == "Hips");
		CHECK(b.joints[0].channels.size() == 6);
		// The first and the last declared rows as strtod reads them.
		for (size_t f : {size_t(0), c.frames - 1}) {
			std::vector<double> expected = row_of_file(path, c.first_row_line + f);
			REQUIRE(expected.size() == c.channels);
			CHECK(std::equal(expected.begin(), expected.end(), b.frame(f)));
		}
		if (c.extra_row_line) {
			REQUIRE(warnings.size() == 1);
			CHECK(warnings[0] == path + ":" + std::to_string(c.extra_row_line) +
			                         ": 1 motion row after the 3069 that 'Frames:' (line 128) declares: ignored");
		} else {
			CHECK(warnings.empty());
		}
	}
}

TEST_CASE("bvh: CRLF, tabs, a byte order mark, braces on the keyword's line and spacing variants read the same") {
	Parsed plain = parse(join(base_lines));
	REQUIRE_MESSAGE(plain.ok, plain.error);
	CHECK(plain.warnings.empty());
	REQUIRE(plain.bvh.joints.size() == 3);
	CHECK(plain.bvh.joints[2].end_site);
	CHECK(plain.bvh.joints[2].name == "Chest_End");
	CHECK(plain.bvh.joints[1].line == 6);
	std::string crlf;
	for (const std::string& l : base_lines) crlf += l + "\r\n";
	std::vector<std::string> variants = {
	    "\xEF\xBB\xBF" + crlf,
	    join({"HIERARCHY", "ROOT Hips {", " OFFSET\t0  0\t0",
	          "CHANNELS 6 XPOSITION Yposition zposition Zrotation "
	          "Xrotation Yrotation",
	          "JOINT Chest{", "OFFSET 0 10 0 CHANNELS 3 Zrotation Xrotation Yrotation", "End Site { OFFSET 0 5 0 } } }",
	          "MOTION", "Frames:2", "Frame  Time:\t0.0333333", "", "0 90 0 1 2 3 4 5 6   ", "\t",
	          "0\t90 0 1 2 3 4 5 7"}),
	    join({"HIERARCHY",
	          "ROOT Hips",
	          "{",
	          "OFFSET -0.000000 0.0 0e0",
	          "CHANNELS 6 Xposition Yposition Zposition "
	          "Zrotation Xrotation Yrotation",
	          "JOINT Chest",
	          "{",
	          "OFFSET 0 1e1 0",
	          "CHANNELS 3 Zrotation Xrotation "
	          "Yrotation",
	          "End Site",
	          "{",
	          "OFFSET 0 5.000 0",
	          "}",
	          "}",
	          "}",
	          "MOTION",
	          "frames 2",
	          "FrameTime: .0333333",
	          "0 9e1 0 1 2 3 4 5 6",
	          "-0 90 0 1 2 3 4 5 7"}),
	};
	for (size_t v = 0; v < variants.size(); v++) {
		CAPTURE(v);
		Parsed p = parse(variants[v]);
		REQUIRE_MESSAGE(p.ok, p.error);
		CHECK(p.warnings.empty());
		check_same(plain.bvh, p.bvh, 0);
		for (size_t j = 0; j < 3; j++)
			for (int k = 0; k < 3; k++) CHECK(p.bvh.joints[j].offset[k] == plain.bvh.joints[j].offset[k]);
		CHECK(p.bvh.frame_time == 0.0333333);
	}
}

TEST_CASE("bvh: joint names of several words, any rotation order, fewer rotations, positions on any joint") {
	Parsed p = parse(join({"HIERARCHY",
	                       "ROOT Bip01",
	                       "{",
	                       "OFFSET 1 2 3",
	                       "CHANNELS 3 Yrotation Xposition Zrotation",
	                       "JOINT Bip01 L  Thigh",
	                       "{",
	                       "OFFSET 0 -1 0",
	                       "CHANNELS 4 Xposition Yposition Zposition "
	                       "Xrotation",
	                       "}",
	                       "JOINT Bip01 R Thigh",
	                       "{",
	                       "OFFSET 0 -1 0",
	                       "CHANNELS 0",
	                       "End Site",
	                       "{",
	                       "OFFSET 0 -1 0",
	                       "}",
	                       "End Site",
	                       "{",
	                       "OFFSET 0 -2 0",
	                       "}",
	                       "}",
	                       "}",
	                       "MOTION",
	                       "Frames: 1",
	                       "Frame Time: 0.5",
	                       "10 20 30 1 2 3 40"}));
	REQUIRE_MESSAGE(p.ok, p.error);
	REQUIRE(p.bvh.joints.size() == 5);
	CHECK(p.bvh.joints[1].name == "Bip01 L Thigh");
	CHECK(p.bvh.joints[1].parent == 0);
	CHECK(p.bvh.joints[2].name == "Bip01 R Thigh");
	CHECK(p.bvh.joints[2].parent == 0);
	CHECK(p.bvh.joints[3].name == "Bip01 R Thigh_End");
	CHECK(p.bvh.joints[4].name == "Bip01 R Thigh_End2");
	CHECK(p.bvh.joints[4].parent == 2);
	CHECK(p.bvh.joints[0].channels == std::vector<Channel>{Channel::Yrotation, Channel::Xposition, Channel::Zrotation});
	CHECK(p.bvh.joints[1].first_channel == 3);
	CHECK(p.bvh.joints[2].first_channel == 7);
	CHECK(p.bvh.channel_count == 7);
	CHECK(p.warnings.empty());
	// A joint without a CHANNELS line: no channels, with a warning naming its line.
	Parsed r = parse(join({"HIERARCHY", "ROOT a", "{", "OFFSET 0 0 0", "CHANNELS 1 Xrotation", "JOINT b", "{",
	                       "OFFSET 0 1 0", "}", "}", "MOTION", "Frames: 1", "Frame Time: 1", "5"}));
	REQUIRE_MESSAGE(r.ok, r.error);
	REQUIRE(r.warnings.size() == 1);
	CHECK(r.warnings[0] == "t.bvh:6: JOINT 'b' (line 6) has no CHANNELS: it does not move");
}

TEST_CASE("bvh: broken files are refused with a message that names the line") {
	struct Case {
		std::string text;
		size_t line;
		const char* message;
	};
	std::vector<std::string> end_in_hierarchy(base_lines.begin(), base_lines.begin() + 14);
	std::vector<std::string> no_motion(base_lines.begin(), base_lines.begin() + 15);
	std::vector<std::string> no_frame_time(base_lines.begin(), base_lines.begin() + 17);
	const Case cases[] = {
	    {replaced(19, "0 90 0 1 2 3 4 5"), 19, "frame 1 has 8 values, the CHANNELS add up to 9"},
	    {replaced(20, "0 90 0 1 2 3 4 5 6 7"), 20, "frame 2 has 10 values, the CHANNELS add up to 9"},
	    {replaced(20, "0 90 nan 1 2 3 4 5 6"), 20, "frame 2, value 3: 'nan' is not a finite number"},
	    {replaced(19, "0 -inf 0 1 2 3 4 5 6"), 19, "frame 1, value 2: '-inf' is not a finite number"},
	    {replaced(19, "0 1e999 0 1 2 3 4 5 6"), 19, "frame 1, value 2: '1e999' is not a finite number"},
	    {replaced(19, "0 90 0 1 2 3 4 5 6x"), 19, "frame 1, value 9: '6x' is not a number"},
	    {replaced(19, "0,5 90 0 1 2 3 4 5 6"), 19, "frame 1, value 1: '0,5' is not a number"},
	    {replaced(8, "OFFSET 0 NaN 0"), 8, "OFFSET: 'NaN' is not a finite number"},
	    {replaced(8, "OFFSET 0 10"), 8, "OFFSET has 2 numbers, needs 3"},
	    {replaced(8, "OFFSET 0 10 0 1"), 8, "OFFSET has more than 3 numbers"},
	    {replaced(9, "CHANNELS 3 Zrotation Xrotation"), 9, "CHANNELS 3 lists 2 channels"},
	    {replaced(9, "CHANNELS 2 Zrotation Xrotation Yrotation"), 9, "CHANNELS 2 lists more channels"},
	    {replaced(9, "CHANNELS 3 Zrotation Xrotation Wrotation"), 9, "unknown channel 'Wrotation'"},
	    {replaced(9, "CHANNELS 3 Zrotation Xrotation Zrotation"), 9, "channel Zrotation repeated"},
	    {replaced(9, "CHANNELS 7 Zrotation"), 9, "CHANNELS count '7' is not a whole number from 0 to 6"},
	    {replaced(9, "CHANNELS three"), 9, "CHANNELS count 'three' is not a whole number from 0 to 6"},
	    {replaced(6, "JOINT Hips"), 6, "joint 'Hips' repeated (first on line 2)"},
	    {replaced(2, "ROOT"), 2, "ROOT without a name"},
	    {replaced(6, "JOINT Ch\x01st"), 6, "joint name with a control character"},
	    {replaced(6, "JOINT Ch{st"), 6, "unexpected 'st' in JOINT 'Ch' (line 6)"},
	    {replaced(6, "JOINT Chest }"), 6, "expected '{' after JOINT 'Chest' (line 6), found '}'"},
	    {replaced(12, "OFFSET 0 5 0\nCHANNELS 1 Xrotation"), 13, "CHANNELS in an End Site (line 10)"},
	    {replaced(12, "OFFSET 0 5 0\nJOINT x"), 13, "a JOINT inside an End Site (line 10)"},
	    {replaced(7, "OFFSET 0 10 0"), 7, "expected '{' after JOINT 'Chest' (line 6), found 'OFFSET'"},
	    {replaced(10, "End"), 10, "expected 'End Site'"},
	    {replaced(8, ""), 10, "JOINT 'Chest' (line 6) has no OFFSET"},
	    {replaced(12, ""), 13, "the End Site of 'Chest' (line 10) has no OFFSET"},
	    {replaced(13, "}\nOFFSET 1 1 1"), 14, "a second OFFSET for JOINT 'Chest' (line 6)"},
	    {replaced(9, ""), 19, "frame 1 has 9 values, the CHANNELS add up to 6"},
	    {replaced(13, "}\nCHANNELS 1 Xrotation"), 14, "a second CHANNELS line for JOINT 'Chest' (line 6)"},
	    {replaced(16, "ROOT Other"), 16, "a second ROOT: files with more than one skeleton are not read"},
	    {replaced(15, "MOTION"), 15, "MOTION before the HIERARCHY is closed (1 '}' missing)"},
	    {replaced(6, "ROOT Chest"), 6, "ROOT inside ROOT 'Hips' (line 2) (use JOINT)"},
	    {replaced(6, "JOIN Chest"), 6, "unexpected 'JOIN' in ROOT 'Hips' (line 2)"},
	    {replaced(16, "MOTION x"), 16, "unexpected 'x' after MOTION"},
	    {replaced(16, "}"), 16, "expected MOTION after the HIERARCHY, found '}'"},
	    {replaced(1, "HIERARCH"), 1, "expected HIERARCHY, found 'HIERARCH'"},
	    {replaced(2, "JOINT Hips"), 2, "expected ROOT, found 'JOINT'"},
	    {replaced(17, "Frames: 3"), 17, "'Frames: 3' but the file has 2 motion rows (it ends at line 20)"},
	    {replaced(17, "Frames: two"), 17, "expected 'Frames: N' (a whole number of frames), found 'Frames: two'"},
	    {replaced(17, "Frames: -2"), 17, "expected 'Frames: N' (a whole number of frames), found 'Frames: -2'"},
	    {replaced(18, "Frame Time: 0"), 18, "Frame Time must be positive, found '0'"},
	    {replaced(18, "Frame Time: -0.1"), 18, "Frame Time must be positive, found '-0.1'"},
	    {replaced(18, "Frame Time: inf"), 18, "Frame Time: 'inf' is not a finite number"},
	    {replaced(18, "Frame Time: 0.1 s"), 18, "expected 'Frame Time: T' (seconds per frame)"},
	    {replaced(18, "Frame Rate: 30"), 18, "expected 'Frame Time: T' (seconds per frame), found 'Frame Rate: 30'"},
	    {join(end_in_hierarchy), 14, "the file ends inside the HIERARCHY (1 '}' missing)"},
	    {join(no_motion), 15, "no MOTION section after the HIERARCHY"},
	    {join(no_frame_time), 17, "no 'Frame Time:' line after 'Frames:'"},
	    {join({"HIERARCHY"}), 1, "no ROOT after HIERARCHY"},
	};
	for (const Case& c : cases) {
		CAPTURE(c.text);
		Parsed p = parse(c.text);
		CHECK_FALSE(p.ok);
		CHECK(p.error == "t.bvh:" + std::to_string(c.line) + ": " + c.message);
		CHECK(p.bvh.joints.empty());
		CHECK(p.bvh.values.empty());
	}
	// CHANNELS after the joint's first child; an empty file (no line to name).
	Parsed late = parse(join({"HIERARCHY", "ROOT a", "{", "OFFSET 0 0 0", "JOINT b", "{", "OFFSET 0 1 0", "}",
	                          "CHANNELS 1 Xrotation", "}", "MOTION", "Frames: 0", "Frame Time: 1"}));
	CHECK(late.error == "t.bvh:9: CHANNELS after the first child of ROOT 'a' (line 2)");
	Parsed empty = parse("");
	CHECK(empty.error == "t.bvh: no HIERARCHY (empty file)");
	Parsed unnamed = parse("\n\n", nullptr);
	CHECK(unnamed.error == "<input>:2: no HIERARCHY (empty file)");
}

TEST_CASE("bvh: random edits of a valid file are read or refused with a message naming the file, never a crash") {
	std::string base = join(base_lines);
	const char alphabet[] =
	    "{}\n\r\t 0123456789.-+eE:HIERARCHYROOTJOINTEndSiteOFFSETCHANNELSXYZpositionrotationMOTIONFrames";
	Rng rng(23);
	size_t read = 0, refused = 0;
	for (int trial = 0; trial < 4000; trial++) {
		std::string text = base;
		for (size_t edits = 1 + rng.below(4); edits > 0; edits--) {
			size_t at = rng.below(text.size() + 1);
			char c = alphabet[rng.below(sizeof(alphabet) - 1)];
			switch (rng.below(4)) {
			case 0:
				text.insert(text.begin() + long(at), c);
				break;
			case 1:
				if (at < text.size()) text.erase(at, 1 + rng.below(8));
				break;
			case 2:
				if (at < text.size()) text[at] = c;
				break;
			default:
				text.insert(at, text.substr(rng.below(text.size()), rng.below(30)));
				break;
			}
		}
		Parsed p = parse(text);
		if (p.ok) {
			std::string error;
			CHECK_MESSAGE(skelfit_bvh::check_bvh(p.bvh, error), error);
			Parsed again = parse(skelfit_bvh::format_bvh(p.bvh));
			REQUIRE_MESSAGE(again.ok, again.error);
			check_same(p.bvh, again.bvh, 0);
			read++;
		} else {
			CHECK(p.error.rfind("t.bvh", 0) == 0);
			CHECK(p.bvh.joints.empty());
			refused++;
		}
	}
	MESSAGE("random edits: ", read, " read, ", refused, " refused");
	CHECK(read > 50);
	CHECK(refused > 1000);
}

TEST_CASE("bvh: a deep hierarchy and many End Sites read and write in linear time") {
	std::string text = "HIERARCHY\nROOT r\n{\nOFFSET 0 0 0\nCHANNELS 1 Xrotation\n";
	const size_t depth = 20000;
	for (size_t i = 0; i < depth; i++) text += "JOINT j" + std::to_string(i) + " { OFFSET 0 1 0 CHANNELS 0\n";
	for (size_t i = 0; i < 20000; i++) text += "End Site { OFFSET 1 0 0 }\n";
	text += std::string(depth + 1, '}') + "\nMOTION\nFrames: 1\nFrame Time: 1\n30\n";
	Parsed p = parse(text);
	REQUIRE_MESSAGE(p.ok, p.error);
	CHECK(p.bvh.joints.size() == 1 + depth + 20000);
	CHECK(p.bvh.joints.back().name == "j19999_End20000");
	std::string written = skelfit_bvh::format_bvh(p.bvh);
	CHECK(written.size() < 400 * p.bvh.joints.size()); // 32 tabs at most, not 20000
	Parsed again = parse(written);
	REQUIRE_MESSAGE(again.ok, again.error);
	check_same(p.bvh, again.bvh, 0);
}

TEST_CASE("bvh: more motion rows than declared are ignored with a warning, blank lines skipped") {
	std::vector<std::string> lines = base_lines;
	lines.insert(lines.begin() + 19, "");
	lines.push_back("1 2 3 4 5 6 7 8 9");
	lines.push_back("");
	lines.push_back("garbage");
	Parsed p = parse(join(lines));
	REQUIRE_MESSAGE(p.ok, p.error);
	CHECK(p.bvh.frame_count == 2);
	CHECK(p.bvh.values.size() == 18);
	CHECK(p.bvh.values[17] == 7);
	REQUIRE(p.warnings.size() == 1);
	CHECK(p.warnings[0] == "t.bvh:22: 2 motion rows after the 2 that 'Frames:' (line 17) declares: ignored");
	// Zero frames: no rows at all.
	Parsed zero = parse(replaced(17, "Frames: 0"));
	REQUIRE(zero.ok);
	CHECK(zero.bvh.frame_count == 0);
	CHECK(zero.bvh.values.empty());
	REQUIRE(zero.warnings.size() == 1);
}

TEST_CASE("bvh: read_bvh_file refuses what is not a regular file, and a missing one") {
	Bvh b;
	std::string error;
	CHECK_FALSE(skelfit_bvh::read_bvh_file("tests", b, error));
	CHECK(error == "tests: is a directory, not a file");
	CHECK_FALSE(skelfit_bvh::read_bvh_file("/dev/null/none.bvh", b, error));
	CHECK(error.rfind("/dev/null/none.bvh: cannot open", 0) == 0);
	CHECK_FALSE(skelfit_bvh::read_bvh_file("/dev/zero", b, error));
	CHECK(error == "/dev/zero: not a regular file (a device, a FIFO or a socket)");
}

// [SECTION] Writing

TEST_CASE("bvh: format then parse gives the same skeleton and motion, exactly or to the printed digits") {
	Rng rng(7);
	for (int trial = 0; trial < 40; trial++) {
		CAPTURE(trial);
		RandomSkeleton o;
		o.child_positions = trial % 2 == 0;
		Bvh b = random_bvh(rng, o);
		std::string error;
		REQUIRE_MESSAGE(skelfit_bvh::check_bvh(b, error), error);
		for (int digits : {0, 9, 6}) {
			std::string text = skelfit_bvh::format_bvh(b, digits);
			Parsed p = parse(text);
			REQUIRE_MESSAGE(p.ok, p.error);
			CHECK(p.warnings.empty());
			check_same(b, p.bvh, digits);
		}
	}
	for (const char* file : {"01_01.bvh", "Boxing_Toes.bvh"}) {
		std::string path = bvh_path(file);
		if (path.empty()) {
			MESSAGE("skipped: ../shared/data is absent (bvh/", std::string(file), ")");
			continue;
		}
		Bvh b;
		std::string error;
		REQUIRE(skelfit_bvh::read_bvh_file(path.c_str(), b, error));
		for (int digits : {0, 6}) {
			Parsed p = parse(skelfit_bvh::format_bvh(b, digits));
			REQUIRE_MESSAGE(p.ok, p.error);
			CHECK(p.warnings.empty());
			check_same(b, p.bvh, digits);
		}
	}
}

TEST_CASE("bvh: format_bvh writes the layout that was read, and nothing for an inconsistent skeleton") {
	Parsed p = parse(join(base_lines));
	REQUIRE(p.ok);
	std::string expected = "HIERARCHY\nROOT Hips\n{\n\tOFFSET 0 0 0\n\tCHANNELS 6 Xposition Yposition Zposition "
	                       "Zrotation Xrotation Yrotation\n\tJOINT Chest\n\t{\n\t\tOFFSET 0 10 0\n\t\tCHANNELS 3 "
	                       "Zrotation Xrotation Yrotation\n\t\tEnd Site\n\t\t{\n\t\t\tOFFSET 0 5 0\n\t\t}\n\t}\n}\n"
	                       "MOTION\nFrames: 2\nFrame Time: 0.0333333\n0 90 0 1 2 3 4 5 6\n0 90 0 1 2 3 4 5 7\n";
	CHECK(skelfit_bvh::format_bvh(p.bvh) == expected);
	struct Broken {
		void (*edit)(Bvh&);
		const char* message;
	};
	const Broken broken[] = {
	    {[](Bvh& b) { b.values.pop_back(); }, "values has 17 numbers, frame_count x channel_count is 2 x 9"},
	    {[](Bvh& b) { b.values[3] = NAN; }, "frame 0, channel 3: not a finite number"},
	    {[](Bvh& b) { b.joints[1].name = "Hips"; }, "joint 1 'Hips': the name is also joint 0's"},
	    {[](Bvh& b) { b.joints[1].name = "a\nb"; },
	     "joint 1 'a\nb': not a name that can be written (empty, control characters, braces, spaces)"},
	    {[](Bvh& b) { b.joints[1].channels[2] = Channel::Zrotation; }, "joint 1 'Chest': channel Zrotation repeated"},
	    {[](Bvh& b) { b.joints[2].channels.push_back(Channel::Xrotation); },
	     "joint 2 'Chest_End': an End Site has no channels"},
	    {[](Bvh& b) { b.joints[1].first_channel = 5; },
	     "joint 1 'Chest': first_channel is 5, the joints before it have 6 channels"},
	    {[](Bvh& b) { b.channel_count = 8; }, "channel_count is 8, the joints have 9"},
	    {[](Bvh& b) { b.joints[2].parent = 2; },
	     "joint 2 'Chest_End': its parent must be an earlier joint (one root only)"},
	    {[](Bvh& b) { b.joints[1].parent = -1; },
	     "joint 1 'Chest': its parent must be an earlier joint (one root only)"},
	    {[](Bvh& b) { b.frame_time = 0; }, "the frame time must be a positive number of seconds"},
	    {[](Bvh& b) { b.joints[0].offset[1] = INFINITY; }, "joint 0 'Hips': OFFSET is not finite"},
	};
	for (const Broken& c : broken) {
		Bvh b = p.bvh;
		c.edit(b);
		std::string error;
		CHECK_FALSE(skelfit_bvh::check_bvh(b, error));
		CHECK(error == c.message);
		CHECK(skelfit_bvh::format_bvh(b).empty());
	}
	// Not depth first: root, its children A and B, then a child of A after B.
	Bvh b;
	b.frame_time = 1;
	for (const char* name : {"root", "A", "B", "C"}) {
		skelfit_bvh::Joint j;
		j.name = name;
		j.parent = b.joints.empty() ? -1 : b.joints.size() == 3 ? 1 : 0;
		b.joints.push_back(j);
	}
	std::string error;
	CHECK_FALSE(skelfit_bvh::check_bvh(b, error));
	CHECK(error == "joint 3 'C': the joints are not in depth-first file order");
	std::swap(b.joints[2], b.joints[3]);
	b.joints[2].parent = 1;
	b.joints[3].parent = 0;
	CHECK_MESSAGE(skelfit_bvh::check_bvh(b, error), error);
}

// [SECTION] Euler angles

TEST_CASE("bvh: Euler angles of each of the 6 rotation orders round trip through the matrix") {
	const int orders[6][3] = {{0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}};
	Rng rng(11);
	for (const auto& order : orders) {
		CAPTURE(order[0] * 100 + order[1] * 10 + order[2]);
		double worst_angle = 0, worst_matrix = 0, worst_residual = 0;
		for (int trial = 0; trial < 2000; trial++) {
			double angles[3] = {rng.uniform(-180, 180), rng.uniform(-90, 90), rng.uniform(-180, 180)};
			// Some near and at gimbal lock.
			if (trial % 10 == 0) angles[1] = (trial % 20 ? 90 : -90) - std::pow(10.0, -double(trial % 13));
			if (trial % 50 == 0) angles[1] = trial % 100 ? 90 : -90;
			Mat3 m = skelfit_bvh::euler_matrix(order, 3, angles);
			// The same matrix from its axis rotations, multiplied out here.
			Mat3 product =
			    rotation_about(Vec3{double(order[0] == 0), double(order[0] == 1), double(order[0] == 2)}, angles[0]);
			for (int i = 1; i < 3; i++)
				product = skelfit_bvh::detail::mul(
				    product, rotation_about(Vec3{double(order[i] == 0), double(order[i] == 1), double(order[i] == 2)},
				                            angles[i]));
			CHECK(matrix_distance(m, product) < 1e-14);
			double out[3];
			double residual = skelfit_bvh::euler_angles(order, 3, m, nullptr, out);
			REQUIRE((std::isfinite(out[0]) && std::isfinite(out[1]) && std::isfinite(out[2])));
			CHECK(out[1] >= -90);
			CHECK(out[1] <= 90);
			worst_residual = std::max(worst_residual, residual);
			worst_matrix = std::max(worst_matrix, matrix_distance(skelfit_bvh::euler_matrix(order, 3, out), m));
			if (std::fabs(angles[1]) < 89.9)
				for (int i = 0; i < 3; i++) worst_angle = std::max(worst_angle, std::fabs(out[i] - angles[i]));
		}
		CHECK(worst_angle < 1e-9);
		CHECK(worst_matrix < 1e-13);
		CHECK(worst_residual < 1e-9);
	}
	// Rz(90) takes +x to +y: right-handed, column vectors.
	int z = 2;
	double ninety = 90;
	Vec3 y = skelfit_bvh::detail::mul(skelfit_bvh::euler_matrix(&z, 1, &ninety), Vec3{1, 0, 0});
	CHECK(distance(y, Vec3{0, 1, 0}) < 1e-15);
}

TEST_CASE("bvh: Euler angles follow the previous frame: whole turns and the second angle set, locks without jumps") {
	const int orders[6][3] = {{0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}};
	for (const auto& order : orders) {
		// Two full turns about a skew axis, in 2-degree steps: consecutive angle sets differ by a few degrees.
		double previous[3] = {0, 0, 0}, angles[3];
		double largest_step = 0, worst = 0;
		for (int step = 0; step <= 360; step++) {
			Mat3 m = rotation_about(Vec3{0.3, 1, -0.5}, 2.0 * step);
			skelfit_bvh::euler_angles(order, 3, m, step ? previous : nullptr, angles);
			worst = std::max(worst, matrix_distance(skelfit_bvh::euler_matrix(order, 3, angles), m));
			if (step)
				for (int i = 0; i < 3; i++) largest_step = std::max(largest_step, std::fabs(angles[i] - previous[i]));
			std::copy(angles, angles + 3, previous);
		}
		// No flip to the other angle set (180 degrees) or a whole turn (360); steps above 2 degrees come from
		// passing near gimbal lock, where the outer angles turn faster than the rotation.
		CHECK(largest_step < 45);
		CHECK(worst < 1e-12);
		// Through the lock: the middle angle sweeps over 90 degrees; the outer angles stay put.
		double start[3] = {20, 80, -30};
		std::copy(start, start + 3, previous);
		largest_step = 0;
		for (int step = 0; step <= 40; step++) {
			double wanted[3] = {20, 80 + 0.5 * step, -30};
			Mat3 m = skelfit_bvh::euler_matrix(order, 3, wanted);
			skelfit_bvh::euler_angles(order, 3, m, previous, angles);
			CHECK(matrix_distance(skelfit_bvh::euler_matrix(order, 3, angles), m) < 1e-12);
			for (int i = 0; i < 3; i++) largest_step = std::max(largest_step, std::fabs(angles[i] - previous[i]));
			std::copy(angles, angles + 3, previous);
		}
		CHECK(largest_step < 1 + 1e-6);
		CHECK(std::fabs(angles[1] - 100) < 1e-6); // beyond 90: the second angle set, nearest the previous frame
	}
}

TEST_CASE("bvh: fewer than 3 rotation channels: exact when the rotation allows it, else a least-squares fit") {
	Rng rng(5);
	const int pairs[6][2] = {{0, 1}, {1, 0}, {0, 2}, {2, 0}, {1, 2}, {2, 1}};
	for (const auto& pair : pairs) {
		for (int trial = 0; trial < 200; trial++) {
			double angles[2] = {rng.uniform(-179, 179), rng.uniform(-179, 179)};
			Mat3 m = skelfit_bvh::euler_matrix(pair, 2, angles);
			double out[2];
			double residual = skelfit_bvh::euler_angles(pair, 2, m, nullptr, out);
			CHECK(residual < 1e-9);
			CHECK(matrix_distance(skelfit_bvh::euler_matrix(pair, 2, out), m) < 1e-12);
			// A rotation about the missing axis as well: the fit is at least as near as dropping that angle.
			int third = 3 - pair[0] - pair[1];
			int full[3] = {pair[0], pair[1], third};
			double three[3] = {angles[0], angles[1], rng.uniform(-60, 60)};
			Mat3 n = skelfit_bvh::euler_matrix(full, 3, three);
			residual = skelfit_bvh::euler_angles(pair, 2, n, nullptr, out);
			double dropped = skelfit_bvh::detail::rotation_angle(
			    skelfit_bvh::detail::mul(skelfit_bvh::detail::transpose(skelfit_bvh::euler_matrix(pair, 2, three)), n));
			CHECK(residual <= dropped + 1e-9);
			CHECK(std::isfinite(out[0]));
		}
	}
	for (int axis = 0; axis < 3; axis++) {
		double angle = 123.25, out = 0;
		Mat3 m = skelfit_bvh::euler_matrix(&axis, 1, &angle);
		CHECK(skelfit_bvh::euler_angles(&axis, 1, m, nullptr, &out) < 1e-9);
		CHECK(std::fabs(out - angle) < 1e-9);
		// Continuity: a previous frame at 350 degrees takes 123.25 + 360.
		double previous = 400;
		skelfit_bvh::euler_angles(&axis, 1, m, &previous, &out);
		CHECK(std::fabs(out - (angle + 360)) < 1e-9);
		// A rotation about another axis by 30 degrees: nothing to match, the residual is all of it.
		int other = (axis + 1) % 3;
		double thirty = 30;
		CHECK(std::fabs(
		          skelfit_bvh::euler_angles(&axis, 1, skelfit_bvh::euler_matrix(&other, 1, &thirty), nullptr, &out) -
		          30) < 1e-9);
	}
	double none = 0;
	int no_axis = 0;
	double forty = 40;
	int y_axis = 1;
	CHECK(std::fabs(
	          skelfit_bvh::euler_angles(&no_axis, 0, skelfit_bvh::euler_matrix(&y_axis, 1, &forty), nullptr, &none) -
	          40) < 1e-9);
}

// [SECTION] Forward kinematics

TEST_CASE("bvh: forward kinematics against positions worked out by hand") {
	Parsed p = parse(join({"HIERARCHY",
	                       "ROOT root",
	                       "{",
	                       "OFFSET 5 5 5",
	                       "CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation",
	                       "JOINT a",
	                       "{",
	                       "OFFSET 0 1 0",
	                       "CHANNELS 3 Xrotation Yrotation Zrotation",
	                       "JOINT b",
	                       "{",
	                       "OFFSET 0 0 2",
	                       "CHANNELS 1 Yrotation",
	                       "End Site",
	                       "{",
	                       "OFFSET 3 0 0",
	                       "}",
	                       "}",
	                       "}",
	                       "}",
	                       "MOTION",
	                       "Frames: 3",
	                       "Frame Time: 0.04",
	                       "0 0 0 0 0 0 0 0 0 0",
	                       "1 2 3 90 0 0 90 0 0 90",
	                       "0 0 0 90 90 0 0 0 0 0"}));
	REQUIRE_MESSAGE(p.ok, p.error);
	std::vector<Vec3> rest;
	skelfit_bvh::rest_positions(p.bvh, rest);
	// Rest: the accumulated OFFSETs, the root at its OFFSET.
	const Vec3 expected_rest[4] = {{5, 5, 5}, {5, 6, 5}, {5, 6, 7}, {8, 6, 7}};
	// Frame 0: the position channels replace the root's OFFSET. Frame 1: Rz(90) on the root, Rx(90) on a,
	// Ry(90) on b. Frame 2: root "Zrotation 90 Xrotation 90" is Rz(90) * Rx(90), not Rx(90) * Rz(90).
	const Vec3 expected[3][4] = {{{0, 0, 0}, {0, 1, 0}, {0, 1, 2}, {3, 1, 2}},
	                             {{1, 2, 3}, {0, 2, 3}, {2, 2, 3}, {-1, 2, 3}},
	                             {{0, 0, 0}, {0, 0, 1}, {2, 0, 1}, {2, 3, 1}}};
	for (size_t j = 0; j < 4; j++) CHECK(distance(rest[j], expected_rest[j]) < 1e-12);
	std::vector<Mat3> rotation;
	std::vector<Vec3> position;
	for (size_t f = 0; f < 3; f++) {
		CAPTURE(f);
		REQUIRE(skelfit_bvh::pose(p.bvh, f, rotation, position));
		for (size_t j = 0; j < 4; j++) CHECK(distance(position[j], expected[f][j]) < 1e-12);
		CHECK(matrix_distance(rotation[3], rotation[2]) == 0); // an End Site turns with its parent
	}
	CHECK_FALSE(skelfit_bvh::pose(p.bvh, 3, rotation, position));
	// A position channel on a non-root joint replaces that component of its OFFSET only.
	Parsed q = parse(join({"HIERARCHY", "ROOT r", "{", "OFFSET 0 0 0", "CHANNELS 0", "JOINT c", "{", "OFFSET 1 2 3",
	                       "CHANNELS 2 Yposition Zrotation", "End Site", "{", "OFFSET 1 0 0", "}", "}", "}", "MOTION",
	                       "Frames: 1", "Frame Time: 1", "7 90"}));
	REQUIRE_MESSAGE(q.ok, q.error);
	REQUIRE(skelfit_bvh::pose(q.bvh, 0, rotation, position));
	CHECK(distance(position[1], Vec3{1, 7, 3}) < 1e-12);
	CHECK(distance(position[2], Vec3{1, 8, 3}) < 1e-12);
}

TEST_CASE("bvh: motion_reference is the root's first position horizontally and the lowest joint vertically") {
	Parsed p = parse(join({"HIERARCHY",
	                       "ROOT r",
	                       "{",
	                       "OFFSET 0 0 0",
	                       "CHANNELS 4 Xposition Yposition Zposition "
	                       "Xrotation",
	                       "JOINT leg",
	                       "{",
	                       "OFFSET 0 -10 0",
	                       "CHANNELS 0",
	                       "End Site",
	                       "{",
	                       "OFFSET 0 -1 0",
	                       "}",
	                       "}",
	                       "}",
	                       "MOTION",
	                       "Frames: 3",
	                       "Frame Time: 1",
	                       "3 20 4 0",
	                       "5 15 6 0",
	                       "7 30 8 90"}));
	REQUIRE_MESSAGE(p.ok, p.error);
	double up[3] = {0, 2, 0}, ref[3];
	std::string error;
	REQUIRE(skelfit_bvh::motion_reference(p.bvh, up, ref, error));
	// Frame 1 has the lowest End Site: 15 - 11 = 4.
	CHECK(ref[0] == 3);
	CHECK(ref[1] == doctest::Approx(4).epsilon(1e-12));
	CHECK(ref[2] == 4);
	double z_up[3] = {0, 0, 1};
	REQUIRE(skelfit_bvh::motion_reference(p.bvh, z_up, ref, error));
	CHECK(ref[0] == 3);
	CHECK(ref[1] == 20);
	CHECK(ref[2] == doctest::Approx(-3).epsilon(1e-12)); // frame 2's End Site, turned by Rx(90)
	double zero[3] = {0, 0, 0};
	CHECK_FALSE(skelfit_bvh::motion_reference(p.bvh, zero, ref, error));
	CHECK(error == "the up direction must be a finite nonzero vector");
}

// [SECTION] Retargeting

namespace {

// A rest pose for `b` in the output's frame that differs substantially from b's: each segment scaled by a
// factor in [0.8, 1.3], the arms below `left_arm` and `right_arm` lowered by 45 degrees about +z (into an
// A-pose from the T-pose of a +y up, +z forward file), each segment tilted by up to `tilt` degrees, all scaled
// by `size`, turned by g and moved to `at`.
std::vector<Vec3> new_rest_pose(const Bvh& b, const std::string& left_arm, const std::string& right_arm, const Mat3& g,
                                double size, double tilt, Vec3 at, uint64_t seed) {
	using namespace skelfit_bvh::detail;
	std::vector<Vec3> rest;
	skelfit_bvh::rest_positions(b, rest);
	Rng rng(seed);
	std::vector<int> side(b.joints.size(), 0); // +1 below the left arm, -1 below the right arm
	std::vector<Vec3> out(b.joints.size());
	out[0] = add(at, scale(mul(g, rest[0]), size));
	for (size_t j = 1; j < b.joints.size(); j++) {
		size_t p = size_t(b.joints[j].parent);
		side[j] = b.joints[p].name == left_arm ? 1 : b.joints[p].name == right_arm ? -1 : side[p];
		Vec3 segment = scale(sub(rest[j], rest[p]), size * rng.uniform(0.8, 1.3));
		if (side[j]) segment = mul(rotation_about(Vec3{0, 0, 1}, -45.0 * side[j]), segment);
		if (tilt > 0)
			segment = mul(rotation_about(Vec3{rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1)},
			                             rng.uniform(-tilt, tilt)),
			              segment);
		out[j] = add(out[p], mul(g, segment));
	}
	return out;
}

struct RetargetFigures {
	double max_bone = 0, max_branched_segment = 0, root_error = 0, reread_bone = 0, reread_digits_bone = 0;
	double max_rotation_residual = 0, largest_step = 0;
	std::string worst_branched;
};

// Retargets b onto new_rest and checks the layout, the rest pose, the bone directions, the root's trajectory
// and a write-read round trip of the result.
RetargetFigures check_retarget(const Bvh& b, const std::vector<Vec3>& new_rest, const skelfit_bvh::Retarget& r) {
	using namespace skelfit_bvh::detail;
	RetargetFigures figures;
	Bvh out;
	std::string error;
	skelfit_bvh::RetargetReport report;
	REQUIRE_MESSAGE(skelfit_bvh::retarget(b, new_rest, r, out, error, &report), error);
	figures.max_rotation_residual = report.max_rotation_residual;
	// The largest change of a rotation channel from one frame to the next.
	for (size_t f = 1; f < out.frame_count; f++)
		for (const skelfit_bvh::Joint& j : out.joints)
			for (size_t k = 0; k < j.channels.size(); k++)
				if (skelfit_bvh::is_rotation(j.channels[k]))
					figures.largest_step =
					    std::max(figures.largest_step,
					             std::fabs(out.frame(f)[j.first_channel + k] - out.frame(f - 1)[j.first_channel + k]));
	// The same layout; its rest pose is new_rest.
	REQUIRE(out.joints.size() == b.joints.size());
	for (size_t j = 0; j < b.joints.size(); j++) {
		CHECK(out.joints[j].name == b.joints[j].name);
		CHECK(out.joints[j].parent == b.joints[j].parent);
		CHECK(out.joints[j].channels == b.joints[j].channels);
	}
	CHECK(out.frame_count == b.frame_count);
	CHECK(out.frame_time == b.frame_time);
	std::vector<Vec3> rest;
	skelfit_bvh::rest_positions(out, rest);
	for (size_t j = 0; j < rest.size(); j++) CHECK(distance(rest[j], new_rest[j]) < 1e-9 * (1 + norm(new_rest[j])));
	// Bone directions.
	skelfit_bvh::DirectionErrors errors;
	REQUIRE_MESSAGE(skelfit_bvh::direction_errors(b, out, r.rotation, errors, error), error);
	figures.max_bone = errors.max_bone;
	figures.max_branched_segment = errors.max_branched_segment;
	for (size_t j = 1; j < b.joints.size(); j++)
		if (errors.segment[j] == errors.max_branched_segment && errors.max_branched_segment > 0)
			figures.worst_branched = b.joints[size_t(b.joints[j].parent)].name + " -> " + b.joints[j].name;
	// The root's trajectory: dst_ref + root_scale * G * (source root - src_ref).
	Mat3 g;
	for (int i = 0; i < 3; i++)
		for (int k = 0; k < 3; k++) g.m[i][k] = r.rotation[i][k];
	std::vector<Mat3> rotation_src, rotation_out;
	std::vector<Vec3> position_src, position_out;
	double size = 0;
	for (const Vec3& p : new_rest) size = std::max(size, norm(p));
	for (size_t f = 0; f < b.frame_count; f++) {
		skelfit_bvh::pose(b, f, rotation_src, position_src);
		skelfit_bvh::pose(out, f, rotation_out, position_out);
		Vec3 expected =
		    add(Vec3{r.dst_ref[0], r.dst_ref[1], r.dst_ref[2]},
		        scale(mul(g, sub(position_src[0], Vec3{r.src_ref[0], r.src_ref[1], r.src_ref[2]})), r.root_scale));
		figures.root_error = std::max(figures.root_error, distance(position_out[0], expected) / size);
	}
	// Written and read back: the same world directions, exactly with the shortest round-trip numbers and
	// within the printed precision with 9 significant digits.
	double identity[3][3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
	for (int digits : {0, 9}) {
		Parsed back = parse(skelfit_bvh::format_bvh(out, digits));
		REQUIRE_MESSAGE(back.ok, back.error);
		skelfit_bvh::DirectionErrors reread;
		REQUIRE_MESSAGE(skelfit_bvh::direction_errors(out, back.bvh, identity, reread, error), error);
		(digits ? figures.reread_digits_bone : figures.reread_bone) = std::max(reread.max_bone, reread.max_segment);
	}
	return figures;
}

} // namespace

TEST_CASE("bvh: retargeting the real motions onto an A-pose in another frame keeps every bone's world direction") {
	struct File {
		const char* name;
		const char* left_arm;
		const char* right_arm;
	};
	const File files[] = {{"01_01.bvh", "LeftArm", "RightArm"}, {"Boxing_Toes.bvh", "LeftShoulder", "RightShoulder"}};
	const Vec3 axes[2] = {{1, 0, 0}, {1, 2, 3}};
	for (const File& file : files) {
		std::string path = bvh_path(file.name);
		if (path.empty()) {
			MESSAGE("skipped: ../shared/data is absent (bvh/", std::string(file.name), ")");
			continue;
		}
		Bvh b;
		std::string error;
		REQUIRE(skelfit_bvh::read_bvh_file(path.c_str(), b, error));
		for (const Vec3& axis : axes) {
			for (double tilt : {0.0, 10.0}) {
				CAPTURE(std::string(file.name));
				CAPTURE(axis[1]);
				CAPTURE(tilt);
				Mat3 g = rotation_about(axis, 90);
				skelfit_bvh::Retarget r;
				for (int i = 0; i < 3; i++)
					for (int k = 0; k < 3; k++) r.rotation[i][k] = g.m[i][k];
				r.root_scale = 2.5;
				double up[3] = {0, 1, 0};
				REQUIRE(skelfit_bvh::motion_reference(b, up, r.src_ref, error));
				r.dst_ref[0] = 10;
				r.dst_ref[1] = -20;
				r.dst_ref[2] = 30;
				std::vector<Vec3> new_rest =
				    new_rest_pose(b, file.left_arm, file.right_arm, g, 2.5, tilt, {1, 2, 3}, 99);
				RetargetFigures figures = check_retarget(b, new_rest, r);
				CHECK(figures.max_bone < 0.01);
				CHECK(figures.root_error < 1e-12);
				CHECK(figures.reread_bone < 1e-9);
				CHECK(figures.reread_digits_bone < 1e-4);
				CHECK(figures.max_rotation_residual < 1e-6);
				// Continuous channels: no whole turn or flip to the other angle set between frames (01_01's source has
				// a step of 154 degrees in frame 1, Boxing_Toes' a wrap of 360 at 180 degrees).
				CHECK(figures.largest_step < 170);
				MESSAGE(std::string(file.name), ", G 90 degrees about (", axis[0], ",", axis[1], ",", axis[2],
				        "), tilt ", tilt, ": max bone error ", figures.max_bone,
				        " deg; max per-child error on branched joints ", figures.max_branched_segment, " deg (",
				        figures.worst_branched, "); root ", figures.root_error, " of the size; written and read back ",
				        figures.reread_bone, " deg, with 9 digits ", figures.reread_digits_bone,
				        " deg; largest channel step ", figures.largest_step, " deg");
			}
		}
	}
}

TEST_CASE("bvh: retargeting random skeletons in every channel order onto random rest poses keeps bone directions") {
	Rng rng(2026);
	double worst = 0;
	for (int trial = 0; trial < 30; trial++) {
		CAPTURE(trial);
		RandomSkeleton o;
		o.full_rotations = true;
		o.child_positions = true;
		o.budget = 20;
		Bvh b = random_bvh(rng, o);
		// A rest pose with unrelated segment directions and lengths.
		std::vector<Vec3> new_rest(b.joints.size());
		new_rest[0] = {rng.uniform(-5, 5), rng.uniform(-5, 5), rng.uniform(-5, 5)};
		for (size_t j = 1; j < b.joints.size(); j++) {
			Vec3 step = {rng.uniform(-3, 3), rng.uniform(-3, 3), rng.uniform(-3, 3)};
			new_rest[j] = skelfit_bvh::detail::add(new_rest[size_t(b.joints[j].parent)], step);
		}
		Mat3 g =
		    rotation_about(Vec3{rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1)}, rng.uniform(-180, 180));
		skelfit_bvh::Retarget r;
		for (int i = 0; i < 3; i++)
			for (int k = 0; k < 3; k++) r.rotation[i][k] = g.m[i][k];
		r.root_scale = rng.uniform(0.1, 10);
		for (int k = 0; k < 3; k++) {
			r.src_ref[k] = rng.uniform(-10, 10);
			r.dst_ref[k] = rng.uniform(-10, 10);
		}
		RetargetFigures figures = check_retarget(b, new_rest, r);
		CHECK(figures.max_bone < 0.01);
		CHECK(figures.root_error < 1e-12);
		CHECK(figures.reread_bone < 1e-9);
		worst = std::max(worst, figures.max_bone);
	}
	MESSAGE("random skeletons: max bone error ", worst, " deg");
}

TEST_CASE("bvh: retargeting onto a turned and scaled copy of the rest pose keeps every child's direction") {
	// new_rest = s * H * rest + t, with G unrelated to H: every rest correction is the same rotation (H^T G
	// turned into the source's terms), which the twist about each bone must find from the directions to the
	// children, so that branched joints keep the direction to every child.
	Rng rng(17);
	double worst = 0;
	for (int trial = 0; trial < 20; trial++) {
		CAPTURE(trial);
		RandomSkeleton o;
		o.full_rotations = true;
		o.budget = 20;
		Bvh b = random_bvh(rng, o);
		std::vector<Vec3> rest;
		skelfit_bvh::rest_positions(b, rest);
		Mat3 h = rotation_about(Vec3{rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1)}, rng.uniform(30, 150));
		Mat3 g = rotation_about(Vec3{rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1)}, rng.uniform(30, 150));
		for (Vec3& p : rest)
			p = skelfit_bvh::detail::add(skelfit_bvh::detail::scale(skelfit_bvh::detail::mul(h, p), 1.7),
			                             Vec3{4, 5, 6});
		skelfit_bvh::Retarget r;
		for (int i = 0; i < 3; i++)
			for (int k = 0; k < 3; k++) r.rotation[i][k] = g.m[i][k];
		RetargetFigures figures = check_retarget(b, rest, r);
		CHECK(figures.max_bone < 1e-6);
		CHECK(figures.max_branched_segment < 1e-6);
		worst = std::max(worst, figures.max_branched_segment);
	}
	MESSAGE("turned copies: max per-child error on branched joints ", worst, " deg");
}

TEST_CASE("bvh: retargeting onto the same rest pose in the same frame gives the same motion") {
	Rng rng(3);
	for (int trial = 0; trial < 20; trial++) {
		RandomSkeleton o;
		o.child_positions = true;
		Bvh b = random_bvh(rng, o);
		std::vector<Vec3> rest;
		skelfit_bvh::rest_positions(b, rest);
		Bvh out;
		std::string error;
		skelfit_bvh::RetargetReport report;
		REQUIRE_MESSAGE(skelfit_bvh::retarget(b, rest, skelfit_bvh::Retarget(), out, error, &report), error);
		CHECK(report.max_rotation_residual < 1e-9);
		CHECK(report.max_translation_residual < 1e-9);
		std::vector<Mat3> rotation_src, rotation_out;
		std::vector<Vec3> position_src, position_out;
		double worst_rotation = 0, worst_position = 0;
		for (size_t f = 0; f < b.frame_count; f++) {
			skelfit_bvh::pose(b, f, rotation_src, position_src);
			skelfit_bvh::pose(out, f, rotation_out, position_out);
			for (size_t j = 0; j < b.joints.size(); j++) {
				worst_rotation = std::max(worst_rotation, matrix_distance(rotation_src[j], rotation_out[j]));
				worst_position = std::max(worst_position, distance(position_src[j], position_out[j]));
			}
		}
		CHECK(worst_rotation < 1e-12);
		CHECK(worst_position < 1e-10);
	}
}

TEST_CASE("bvh: retarget reports what fewer rotation channels or partial position channels cannot follow") {
	// A hinge (Xrotation only) in a skeleton turned by G = Rz(90): its rotation about x becomes one about y in
	// the output, which the channel cannot make.
	Parsed p = parse(join({"HIERARCHY",
	                       "ROOT r",
	                       "{",
	                       "OFFSET 0 0 0",
	                       "CHANNELS 2 Yposition Zrotation",
	                       "JOINT knee",
	                       "{",
	                       "OFFSET 0 -1 0",
	                       "CHANNELS 1 Xrotation",
	                       "End Site",
	                       "{",
	                       "OFFSET 0 -1 0",
	                       "}",
	                       "}",
	                       "}",
	                       "MOTION",
	                       "Frames: 2",
	                       "Frame Time: 1",
	                       "0 0 0",
	                       "3 0 30"}));
	REQUIRE_MESSAGE(p.ok, p.error);
	std::vector<Vec3> new_rest = {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}};
	Bvh out;
	std::string error;
	skelfit_bvh::RetargetReport report;
	skelfit_bvh::Retarget r;
	Mat3 g = rotation_about(Vec3{0, 0, 1}, 90);
	for (int i = 0; i < 3; i++)
		for (int k = 0; k < 3; k++) r.rotation[i][k] = g.m[i][k];
	// The root's world position (5, 1, 0) + G (0, y, 0): its x (5 in frame 0, 2 in frame 1) has no channel.
	r.dst_ref[0] = 5;
	r.dst_ref[1] = 1;
	REQUIRE_MESSAGE(skelfit_bvh::retarget(p.bvh, new_rest, r, out, error, &report), error);
	CHECK(report.rotation_residual[1] == doctest::Approx(30).epsilon(1e-9));
	CHECK(report.rotation_residual[0] < 1e-9);
	CHECK(report.max_rotation_residual == report.rotation_residual[1]);
	CHECK(report.translation_residual[0] == doctest::Approx(5).epsilon(1e-12));
	CHECK(out.frame(1)[0] == doctest::Approx(1).epsilon(1e-12)); // the Yposition channel follows the formula
	for (double v : out.values) CHECK(std::isfinite(v));
}

TEST_CASE("bvh: retarget and direction_errors refuse bad arguments") {
	Parsed p = parse(join(base_lines));
	REQUIRE(p.ok);
	std::vector<Vec3> rest;
	skelfit_bvh::rest_positions(p.bvh, rest);
	Bvh out;
	std::string error;
	skelfit_bvh::Retarget r;
	std::vector<Vec3> short_rest(rest.begin(), rest.end() - 1);
	CHECK_FALSE(skelfit_bvh::retarget(p.bvh, short_rest, r, out, error));
	CHECK(error == "new_rest has 2 positions for 3 joints");
	std::vector<Vec3> nan_rest = rest;
	nan_rest[1][2] = NAN;
	CHECK_FALSE(skelfit_bvh::retarget(p.bvh, nan_rest, r, out, error));
	CHECK(error == "new_rest of joint 1 'Chest' is not finite");
	skelfit_bvh::Retarget mirror;
	mirror.rotation[0][0] = -1;
	CHECK_FALSE(skelfit_bvh::retarget(p.bvh, rest, mirror, out, error));
	CHECK(error == "the rotation is not a proper rotation (orthonormal with determinant +1)");
	skelfit_bvh::Retarget stretched;
	stretched.rotation[1][1] = 1.01;
	CHECK_FALSE(skelfit_bvh::retarget(p.bvh, rest, stretched, out, error));
	skelfit_bvh::Retarget zero_scale;
	zero_scale.root_scale = 0;
	CHECK_FALSE(skelfit_bvh::retarget(p.bvh, rest, zero_scale, out, error));
	CHECK(error == "root_scale must be positive and the references finite");
	CHECK(out.joints.empty());
	Bvh broken = p.bvh;
	broken.values.pop_back();
	CHECK_FALSE(skelfit_bvh::retarget(broken, rest, r, out, error));
	skelfit_bvh::DirectionErrors errors;
	Bvh fewer = p.bvh;
	fewer.frame_count = 1;
	fewer.values.resize(9);
	CHECK_FALSE(skelfit_bvh::direction_errors(p.bvh, fewer, r.rotation, errors, error));
	CHECK(error == "the two skeletons differ in their joints, parents or frame count");
}
