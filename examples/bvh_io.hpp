// BVH motion capture files for the skelfit tools: reading and writing them in their own layout, forward
// kinematics, and retargeting a motion onto a new rest pose (a skeleton adapted to a mesh) so that every bone
// keeps, frame by frame, the world direction it has in the original motion. Header-only, like obj_io.hpp, whose
// number scanning, line reading and "file:line: message" errors it uses: no exception leaves it (running out of
// memory is an error message too), numbers are read and written the same whatever the C locale, a UTF-8 byte
// order mark is skipped, lines may end in "\n" or "\r\n" and words may be separated by spaces or tabs.
//
// Conventions (those of Blender's BVH importer and of most tools):
// - Rotation channels compose in the order they are listed: "Zrotation Xrotation Yrotation" is
//   R = Rz * Rx * Ry, acting on column vectors, right-handed (Rz(90) takes +x to +y), angles in degrees.
//   A joint may have any of the 6 orders, or fewer than 3 rotation channels (each axis at most once).
// - A joint's world rotation is W(j) = W(parent) * R(j) (the root's is R(root)); a child's world position is
//   p(child) = p(j) + W(j) * t(child), where t(child) is the child's translation: its OFFSET.
// - Position channels REPLACE the OFFSET component of their axis in the joint's translation, on the root (its
//   translation is its world position) and on any other joint. For the usual root OFFSET of 0 this is also
//   what readers that add the channels to the OFFSET compute.
// - The rest pose is every rotation zero and every translation its OFFSET: rest positions are the accumulated
//   OFFSETs and every joint's rest frame is the file's frame.
// - An End Site is a joint of its own (end_site = true, no channels, no children) named "<parent>_End"
//   ("<parent>_End2", ... for a second one under the same parent); the name is never written, and it is not
//   checked against the names of the other joints.
// - The "bone" of a joint runs from it to the mean of its children's rest positions (Blender's tail rule: one
//   child: that child; an End Site is a child like any other). A joint without children has no bone.
//
// [SECTION] index: Types · Vector math · Euler angles · Checking · Reading · Writing · Forward kinematics ·
// Retargeting · Direction errors
//
// Copyright (c) 2026 the skelfit authors. MIT License, see README.md.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <map>
#include <new>
#include <string>
#include <vector>

#include "examples/obj_io.hpp"
#include "skelfit.hpp"

namespace skelfit_bvh {

// [SECTION] Types

// The largest file read_bvh_file opens (a 3000-frame capture of 30 joints is about 2.5 MiB; this allows
// a hundred times that) and the most joints (End Sites included) a file may have.
const uint64_t max_bvh_file_bytes = uint64_t(256) << 20;
const size_t max_bvh_joints = 65536;

enum class Channel : uint8_t { Xposition, Yposition, Zposition, Xrotation, Yrotation, Zrotation };

inline bool is_rotation(Channel c) {
	return c >= Channel::Xrotation;
}

// 0 for x, 1 for y, 2 for z.
inline int channel_axis(Channel c) {
	return int(c) % 3;
}

inline const char* channel_name(Channel c) {
	static const char* const names[6] = {"Xposition", "Yposition", "Zposition", "Xrotation", "Yrotation", "Zrotation"};
	return names[int(c)];
}

// One joint of the HIERARCHY, or an End Site. Its channels' values in a frame are
// values[frame * channel_count + first_channel + k] for its k-th channel.
struct Joint {
	std::string name;
	int parent = -1; // index into Bvh::joints, -1 for the root
	bool end_site = false;
	double offset[3] = {0, 0, 0};
	std::vector<Channel> channels; // in the order of the file's CHANNELS line
	size_t first_channel = 0;
	size_t line = 0; // the line of its ROOT, JOINT or End Site keyword (0 when not read from a file)
};

// A whole file. Joints are in file order (depth first: every parent before its children, each subtree
// contiguous); the channels are numbered in the same order, which is how the motion rows lay them out.
struct Bvh {
	std::vector<Joint> joints;
	size_t channel_count = 0;
	size_t frame_count = 0;
	double frame_time = 0;      // seconds, > 0
	std::vector<double> values; // frame_count x channel_count

	const double* frame(size_t f) const {
		return values.data() + f * channel_count;
	}
};

typedef std::array<double, 3> Vec3;

// A 3x3 matrix, m[row][column], acting on column vectors.
struct Mat3 {
	double m[3][3];
};

// [SECTION] Vector math

namespace detail {

const double pi = 3.14159265358979323846;

inline double radians(double degrees) {
	return degrees * (pi / 180);
}

inline double degrees(double radians) {
	return radians * (180 / pi);
}

inline Vec3 add(const Vec3& a, const Vec3& b) {
	return {a[0] + b[0], a[1] + b[1], a[2] + b[2]};
}

inline Vec3 sub(const Vec3& a, const Vec3& b) {
	return {a[0] - b[0], a[1] - b[1], a[2] - b[2]};
}

inline Vec3 scale(const Vec3& a, double s) {
	return {a[0] * s, a[1] * s, a[2] * s};
}

inline double dot(const Vec3& a, const Vec3& b) {
	return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

inline Vec3 cross(const Vec3& a, const Vec3& b) {
	return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}

inline double norm(const Vec3& a) {
	return std::sqrt(dot(a, a));
}

// a / |a|, or zero for a zero vector.
inline Vec3 unit(const Vec3& a) {
	double n = norm(a);
	return n > 0 ? scale(a, 1 / n) : Vec3{0, 0, 0};
}

inline Mat3 identity() {
	return Mat3{{{1, 0, 0}, {0, 1, 0}, {0, 0, 1}}};
}

inline Mat3 mul(const Mat3& a, const Mat3& b) {
	Mat3 r;
	for (int i = 0; i < 3; i++)
		for (int k = 0; k < 3; k++) r.m[i][k] = a.m[i][0] * b.m[0][k] + a.m[i][1] * b.m[1][k] + a.m[i][2] * b.m[2][k];
	return r;
}

inline Vec3 mul(const Mat3& a, const Vec3& v) {
	return {a.m[0][0] * v[0] + a.m[0][1] * v[1] + a.m[0][2] * v[2],
	        a.m[1][0] * v[0] + a.m[1][1] * v[1] + a.m[1][2] * v[2],
	        a.m[2][0] * v[0] + a.m[2][1] * v[1] + a.m[2][2] * v[2]};
}

inline Mat3 transpose(const Mat3& a) {
	Mat3 r;
	for (int i = 0; i < 3; i++)
		for (int k = 0; k < 3; k++) r.m[i][k] = a.m[k][i];
	return r;
}

// The rotation by `angle` degrees about coordinate axis `axis` (0 x, 1 y, 2 z).
inline Mat3 axis_rotation(int axis, double angle) {
	double c = std::cos(radians(angle)), s = std::sin(radians(angle));
	int p = (axis + 1) % 3, q = (axis + 2) % 3;
	Mat3 r = identity();
	r.m[p][p] = c;
	r.m[p][q] = -s;
	r.m[q][p] = s;
	r.m[q][q] = c;
	return r;
}

// The rotation by `angle` radians about the unit vector k (Rodrigues).
inline Mat3 rotation_about(const Vec3& k, double angle) {
	double c = std::cos(angle), s = std::sin(angle), t = 1 - c;
	return Mat3{{{c + t * k[0] * k[0], t * k[0] * k[1] - s * k[2], t * k[0] * k[2] + s * k[1]},
	             {t * k[1] * k[0] + s * k[2], c + t * k[1] * k[1], t * k[1] * k[2] - s * k[0]},
	             {t * k[2] * k[0] - s * k[1], t * k[2] * k[1] + s * k[0], c + t * k[2] * k[2]}}};
}

// The angle of a rotation matrix, degrees in [0, 180].
inline double rotation_angle(const Mat3& r) {
	Vec3 v = {r.m[2][1] - r.m[1][2], r.m[0][2] - r.m[2][0], r.m[1][0] - r.m[0][1]};
	return degrees(std::atan2(norm(v) / 2, (r.m[0][0] + r.m[1][1] + r.m[2][2] - 1) / 2));
}

// The angle between two vectors in degrees (0 when one is zero); accurate for small angles too.
inline double angle_between(const Vec3& a, const Vec3& b) {
	return degrees(std::atan2(norm(cross(a, b)), dot(a, b)));
}

// The rotation about an axis perpendicular to both unit vectors that takes `from` onto `to`, one step.
inline Mat3 minimal_rotation_step(const Vec3& from, const Vec3& to) {
	Vec3 axis = cross(from, to);
	double s = norm(axis), c = dot(from, to);
	if (s > 0) return rotation_about(scale(axis, 1 / s), std::atan2(s, c));
	if (c >= 0) return identity();
	// Opposite directions: half a turn about the perpendicular nearest to the coordinate axis least along `from`.
	int least = 0;
	for (int k = 1; k < 3; k++)
		if (std::fabs(from[size_t(k)]) < std::fabs(from[size_t(least)])) least = k;
	Vec3 e = {0, 0, 0};
	e[size_t(least)] = 1;
	return rotation_about(unit(cross(from, e)), pi);
}

// The smallest rotation taking unit vector `from` onto unit vector `to`. A second step corrects the rounding of
// the first, whose axis is poorly determined for nearly opposite directions.
inline Mat3 minimal_rotation(const Vec3& from, const Vec3& to) {
	Mat3 first = minimal_rotation_step(from, to);
	Vec3 moved = unit(mul(first, from));
	return mul(minimal_rotation_step(moved, to), first);
}

inline bool finite(const Vec3& v) {
	return std::isfinite(v[0]) && std::isfinite(v[1]) && std::isfinite(v[2]);
}

} // namespace detail

// [SECTION] Euler angles

// The rotation of `count` rotation channels about `axes` (0 x, 1 y, 2 z) by `angles` (degrees), composed in the
// listed order: R = R(axes[0], angles[0]) * R(axes[1], angles[1]) * ... (the identity for count 0).
inline Mat3 euler_matrix(const int* axes, size_t count, const double* angles) {
	Mat3 r = detail::identity();
	for (size_t i = 0; i < count; i++) r = detail::mul(r, detail::axis_rotation(axes[i], angles[i]));
	return r;
}

namespace detail {

// The angle (degrees) of a rotation about `axis` nearest to n, the one that maximises trace(R^T n); `keep` when
// n has no component that a rotation about the axis can match.
inline double best_axis_angle(int axis, const Mat3& n, double keep) {
	int p = (axis + 1) % 3, q = (axis + 2) % 3;
	double s = n.m[q][p] - n.m[p][q], c = n.m[p][p] + n.m[q][q];
	return s == 0 && c == 0 ? keep : degrees(std::atan2(s, c));
}

// `angle` plus the multiple of 360 degrees that brings it nearest to `reference`.
inline double nearest_turn(double angle, double reference) {
	return angle + 360 * std::round((reference - angle) / 360);
}

// Coordinate ascent on trace(euler_matrix(angles)^T m), each angle in turn optimal given the others, from
// `angles` (updated): the least-squares fit of fewer than 3 rotation channels (or of repeated axes).
inline void fit_axes(const int* axes, size_t count, const Mat3& m, double* angles) {
	for (int sweep = 0; sweep < 200; sweep++) {
		double change = 0;
		for (size_t i = 0; i < count; i++) {
			Mat3 before = euler_matrix(axes, i, angles);
			Mat3 after = euler_matrix(axes + i + 1, count - i - 1, angles + i + 1);
			Mat3 n = mul(mul(transpose(before), m), transpose(after));
			double a = nearest_turn(best_axis_angle(axes[i], n, angles[i]), angles[i]);
			change = std::max(change, std::fabs(a - angles[i]));
			angles[i] = a;
		}
		if (change < 1e-12) break;
	}
}

inline double angle_distance(const double* a, const double* b, size_t count) {
	double d = 0;
	for (size_t i = 0; i < count; i++) d += (a[i] - b[i]) * (a[i] - b[i]);
	return d;
}

} // namespace detail

// Angles (degrees) for rotation channels about `axes` whose euler_matrix is nearest to the rotation m; returns
// the residual, the angle (degrees) between euler_matrix(axes, count, angles) and m (0 up to rounding when
// count is 3 with distinct axes).
// - 3 distinct axes (any of the 6 orders): exact. Of the two equivalent angle sets (a, b, c) and
//   (a + 180, 180 - b, c + 180), each angle shifted by whole turns, the one nearest to `previous` (the previous
//   frame's angles) is taken; without `previous` the set with the middle angle in [-90, 90] and the others in
//   (-180, 180]. At gimbal lock (middle angle +-90, where only the sum or difference of the outer angles is
//   defined) the first angle keeps its `previous` value (0 without) and the last takes the rest.
// - 1 or 2 axes, or repeated axes: the least-squares fit (maximum of trace(R^T m)), each angle shifted by whole
//   turns to be nearest to `previous`.
// Finite input gives finite angles (no NaN at gimbal lock). `fitted`, when not null, receives
// euler_matrix(axes, count, angles).
inline double euler_angles(const int* axes, size_t count, const Mat3& m, const double* previous, double* angles,
                           Mat3* fitted = nullptr) {
	using namespace detail;
	bool distinct = count == 3 && axes[0] != axes[1] && axes[1] != axes[2] && axes[0] != axes[2];
	if (distinct) {
		int a = axes[0], b = axes[1], c = axes[2];
		double s = b == (a + 1) % 3 ? 1 : -1; // +1 for the cyclic orders XYZ, YZX, ZXY
		double cos_middle = std::hypot(m.m[a][a], m.m[a][b]);
		double middle = std::atan2(s * m.m[a][c], cos_middle);
		double first = 0;
		if (cos_middle > 1e-14) first = std::atan2(-s * m.m[b][c], m.m[c][c]);
		else if (previous) first = radians(previous[0]);
		// The last angle from what the first two leave: accurate near the lock too (an error e in the first angle
		// leaves a residual of e times the middle angle's cosine; below 1e-14 the first angle is free).
		Mat3 rest =
		    mul(mul(transpose(axis_rotation(b, degrees(middle))), transpose(axis_rotation(a, degrees(first)))), m);
		int p = (c + 1) % 3, q = (c + 2) % 3;
		double last = std::atan2(rest.m[q][p], rest.m[p][p]);
		double set[2][3] = {{degrees(first), degrees(middle), degrees(last)},
		                    {degrees(first) + 180, 180 - degrees(middle), degrees(last) + 180}};
		int chosen = 0;
		if (previous) {
			for (int k = 0; k < 2; k++)
				for (size_t i = 0; i < 3; i++) set[k][i] = nearest_turn(set[k][i], previous[i]);
			if (angle_distance(set[1], previous, 3) < angle_distance(set[0], previous, 3)) chosen = 1;
		}
		for (size_t i = 0; i < 3; i++) angles[i] = set[chosen][i];
	} else if (count > 0) {
		// Starts: both 3-axis solutions with the missing axis dropped, and the previous frame's angles.
		double best[3] = {0, 0, 0}, best_trace = -1e300;
		for (int t = 0; t < 3; t++) {
			double trial[3] = {0, 0, 0};
			if (t < 2 && count == 2 && axes[0] != axes[1]) {
				int full[3] = {axes[0], axes[1], 3 - axes[0] - axes[1]};
				double three[3];
				euler_angles(full, 3, m, nullptr, three);
				trial[0] = t ? three[0] + 180 : three[0];
				trial[1] = t ? 180 - three[1] : three[1];
			} else if (t == 2 && previous) {
				for (size_t i = 0; i < count; i++) trial[i] = previous[i];
			} else if (t > 0) {
				continue;
			}
			fit_axes(axes, count, m, trial);
			Mat3 f = euler_matrix(axes, count, trial);
			double trace = 0;
			for (int i = 0; i < 3; i++)
				for (int k = 0; k < 3; k++) trace += f.m[i][k] * m.m[i][k];
			if (trace > best_trace + 1e-12) {
				best_trace = trace;
				for (size_t i = 0; i < count; i++) best[i] = trial[i];
			}
		}
		for (size_t i = 0; i < count; i++) angles[i] = previous ? nearest_turn(best[i], previous[i]) : best[i];
		if (!previous)
			for (size_t i = 0; i < count; i++) angles[i] = nearest_turn(angles[i], 0);
	}
	Mat3 f = euler_matrix(axes, count, angles);
	if (fitted) *fitted = f;
	return rotation_angle(mul(transpose(f), m));
}

// [SECTION] Checking

namespace detail {

// A joint name that format_bvh can write and parse_bvh reads back the same: not empty, no control characters or
// braces, no space at either end or two in a row.
inline bool valid_name(const std::string& name) {
	if (name.empty() || name.front() == ' ' || name.back() == ' ') return false;
	for (size_t i = 0; i < name.size(); i++) {
		if ((unsigned char)name[i] < 0x20 || name[i] == 0x7f || name[i] == '{' || name[i] == '}') return false;
		if (name[i] == ' ' && name[i + 1] == ' ') return false;
	}
	return true;
}

inline std::string joint_label(const Bvh& bvh, size_t j) {
	return "joint " + std::to_string(j) + " '" + bvh.joints[j].name + "'";
}

} // namespace detail

// Whether `bvh` is consistent, as parse_bvh makes it and format_bvh, the forward kinematics and retarget need
// it: one root (joint 0), the joints depth first with every parent before its children, End Sites without
// channels or children, joint names valid and unique (End Sites aside), no axis twice among a joint's position
// or rotation channels, channels numbered in joint order (first_channel, channel_count), values of
// frame_count x channel_count finite numbers, finite OFFSETs, a finite positive frame time. Otherwise false
// with the first problem in `error`.
inline bool check_bvh(const Bvh& bvh, std::string& error) {
	using detail::joint_label;
	if (bvh.joints.empty()) {
		error = "the skeleton has no joints";
		return false;
	}
	if (bvh.joints.size() > max_bvh_joints) {
		error = "more than " + std::to_string(max_bvh_joints) + " joints";
		return false;
	}
	std::vector<int> path; // the ancestors of the joint at hand, root first
	std::map<std::string, size_t> index_of;
	size_t channels = 0;
	for (size_t i = 0; i < bvh.joints.size(); i++) {
		const Joint& j = bvh.joints[i];
		if (i == 0 ? j.parent != -1 : (j.parent < 0 || size_t(j.parent) >= i)) {
			error = joint_label(bvh, i) + (i == 0 ? ": the first joint must be the root (parent -1)"
			                                      : ": its parent must be an earlier joint (one root only)");
			return false;
		}
		while (!path.empty() && path.back() != j.parent) path.pop_back();
		if (i > 0 && path.empty()) {
			error = joint_label(bvh, i) + ": the joints are not in depth-first file order";
			return false;
		}
		if (j.parent >= 0 && bvh.joints[size_t(j.parent)].end_site) {
			error = joint_label(bvh, i) + ": its parent is an End Site";
			return false;
		}
		if (j.end_site && (i == 0 || !j.channels.empty())) {
			error = joint_label(bvh, i) + (i == 0 ? ": the root is an End Site" : ": an End Site has no channels");
			return false;
		}
		if (!j.end_site) {
			if (!detail::valid_name(j.name)) {
				error = joint_label(bvh, i) +
				        ": not a name that can be written (empty, control characters, braces, spaces)";
				return false;
			}
			auto inserted = index_of.emplace(j.name, i);
			if (!inserted.second) {
				error =
				    joint_label(bvh, i) + ": the name is also joint " + std::to_string(inserted.first->second) + "'s";
				return false;
			}
		}
		if (!std::isfinite(j.offset[0]) || !std::isfinite(j.offset[1]) || !std::isfinite(j.offset[2])) {
			error = joint_label(bvh, i) + ": OFFSET is not finite";
			return false;
		}
		unsigned seen = 0;
		for (Channel c : j.channels) {
			unsigned bit = unsigned(c) > 5 ? 0 : 1u << unsigned(c);
			if (bit == 0 || (seen & bit)) {
				error = joint_label(bvh, i) + ": channel " + (unsigned(c) > 5 ? "out of range" : channel_name(c)) +
				        " repeated";
				return false;
			}
			seen |= bit;
		}
		if (j.first_channel != channels) {
			error = joint_label(bvh, i) + ": first_channel is " + std::to_string(j.first_channel) +
			        ", the joints before it have " + std::to_string(channels) + " channels";
			return false;
		}
		channels += j.channels.size();
		path.push_back(int(i));
	}
	if (bvh.channel_count != channels) {
		error =
		    "channel_count is " + std::to_string(bvh.channel_count) + ", the joints have " + std::to_string(channels);
		return false;
	}
	if (!std::isfinite(bvh.frame_time) || bvh.frame_time <= 0) {
		error = "the frame time must be a positive number of seconds";
		return false;
	}
	if ((channels && bvh.frame_count > SIZE_MAX / channels) || bvh.values.size() != bvh.frame_count * channels) {
		error = "values has " + std::to_string(bvh.values.size()) + " numbers, frame_count x channel_count is " +
		        std::to_string(bvh.frame_count) + " x " + std::to_string(channels);
		return false;
	}
	for (size_t v = 0; v < bvh.values.size(); v++) {
		if (!std::isfinite(bvh.values[v])) {
			error = "frame " + std::to_string(v / channels) + ", channel " + std::to_string(v % channels) +
			        ": not a finite number";
			return false;
		}
	}
	return true;
}

// [SECTION] Reading

namespace detail {

struct Span {
	const char* begin;
	const char* end;
};

inline bool equals(Span s, const char* word) {
	size_t n = strlen(word);
	return size_t(s.end - s.begin) == n && memcmp(s.begin, word, n) == 0;
}

inline bool equals_nocase(const char* p, const char* e, const char* word) {
	size_t n = strlen(word);
	if (size_t(e - p) != n) return false;
	for (size_t i = 0; i < n; i++)
		if ((p[i] | 0x20) != (word[i] | 0x20)) return false;
	return true;
}

// "Xrotation", "yposition", ...: the six channel names, any case.
inline bool parse_channel(Span s, Channel& c) {
	for (int k = 0; k < 6; k++) {
		if (equals_nocase(s.begin, s.end, channel_name(Channel(k)))) {
			c = Channel(k);
			return true;
		}
	}
	return false;
}

inline std::string quoted(Span s) {
	return skelfit_io::detail::quoted(s.begin, s.end);
}

// A whole token as a finite number, or why not ("'x' is not a number", "'nan' is not a finite number").
inline bool parse_value(Span s, double& value, std::string& why) {
	const char* q = skelfit_io::detail::parse_number(s.begin, s.end, value);
	if (q == s.end && std::isfinite(value)) return true;
	const char* p = s.begin + (s.begin < s.end && (*s.begin == '+' || *s.begin == '-'));
	bool named = equals_nocase(p, s.end, "nan") || equals_nocase(p, s.end, "inf") ||
	             equals_nocase(p, s.end, "infinity") || (q == s.end && !std::isfinite(value));
	why = quoted(s) + (named ? " is not a finite number" : " is not a number");
	return false;
}

// The parser's state over the lines of a file; line() takes one line, finish() the end of the file.
struct BvhParser {
	enum Phase { kStart, kTop, kBody, kAfterRoot, kFrames, kFrameTime, kRows };
	struct Open {
		bool offset = false, channels = false, child = false;
		size_t end_sites = 0;
	};

	const char* name;
	Bvh& out;
	std::string& error;
	std::vector<std::string>* warnings;
	Phase phase = kStart;
	std::vector<size_t> open;              // joints whose '{' has been read and whose '}' not yet, innermost last
	int pending = -1;                      // a joint declared whose '{' is still to come
	std::vector<Open> state;               // per joint
	std::map<std::string, size_t> line_of; // joint name (End Sites aside) -> its line
	std::vector<Span> tokens;
	size_t text_size = 0, last_line = 0, frames_line = 0, declared = 0, rows = 0, extra = 0, first_extra_line = 0;

	BvhParser(const char* n, Bvh& o, std::string& e, std::vector<std::string>* w)
	    : name(n), out(o), error(e), warnings(w) {}

	bool fail(size_t line, const std::string& message) {
		error = skelfit_io::detail::located(name, line, message);
		return false;
	}

	void warn(size_t line, const std::string& message) {
		if (warnings) warnings->push_back(skelfit_io::detail::located(name, line, message));
	}

	std::string describe(size_t j) const {
		const Joint& joint = out.joints[j];
		std::string where = " (line " + std::to_string(joint.line) + ")";
		if (joint.end_site) return "the End Site of '" + out.joints[size_t(joint.parent)].name + "'" + where;
		return std::string(joint.parent < 0 ? "ROOT" : "JOINT") + " '" + joint.name + "'" + where;
	}

	// A ROOT, JOINT or End Site keyword at tokens[i]: the joint is added and `i` moved to its last token. A
	// name is the tokens up to the line's end or a '{' (joined by single spaces; "Bip01 L Thigh" is one name).
	bool declare(size_t line, size_t& i, bool end_site) {
		int parent = open.empty() ? -1 : int(open.back());
		if (out.joints.size() >= max_bvh_joints)
			return fail(line, "more than " + std::to_string(max_bvh_joints) + " joints");
		Joint joint;
		joint.parent = parent;
		joint.end_site = end_site;
		joint.line = line;
		joint.first_channel = out.channel_count;
		bool brace = false;
		if (end_site) {
			if (i + 1 >= tokens.size() || !equals_nocase(tokens[i + 1].begin, tokens[i + 1].end, "Site"))
				return fail(line, "expected 'End Site'");
			i++;
			size_t number = ++state[size_t(parent)].end_sites;
			joint.name = out.joints[size_t(parent)].name + "_End" + (number > 1 ? std::to_string(number) : "");
		} else {
			const char* keyword = parent < 0 ? "ROOT" : "JOINT";
			for (i++; i < tokens.size(); i++) {
				Span t = tokens[i];
				if (equals(t, "{") || equals(t, "}")) {
					brace = equals(t, "{");
					if (!brace) i--; // "JOINT }": no name, the '}' is an error of its own
					break;
				}
				if (!joint.name.empty()) joint.name += ' ';
				joint.name.append(t.begin, t.end);
			}
			if (i >= tokens.size()) i = tokens.size() - 1;
			if (joint.name.empty()) return fail(line, std::string(keyword) + " without a name");
			if (!valid_name(joint.name)) return fail(line, "joint name with a control character");
			auto inserted = line_of.emplace(joint.name, line);
			if (!inserted.second) {
				std::string first = std::to_string(inserted.first->second);
				return fail(line, "joint '" + joint.name + "' repeated (first on line " + first + ")");
			}
		}
		out.joints.push_back(joint);
		state.push_back(Open());
		pending = int(out.joints.size() - 1);
		if (brace) {
			open.push_back(size_t(pending));
			pending = -1;
		}
		return true;
	}

	// The joint at the top of `open` must have its OFFSET before a child or its '}'.
	bool need_offset(size_t line, size_t j) {
		return state[j].offset || fail(line, describe(j) + " has no OFFSET");
	}

	bool hierarchy_line(size_t line) {
		for (size_t i = 0; i < tokens.size(); i++) {
			Span t = tokens[i];
			if (phase == kStart) {
				if (!equals(t, "HIERARCHY")) return fail(line, "expected HIERARCHY, found " + quoted(t));
				phase = kTop;
				continue;
			}
			if (pending >= 0) {
				if (!equals(t, "{"))
					return fail(line, "expected '{' after " + describe(size_t(pending)) + ", found " + quoted(t));
				open.push_back(size_t(pending));
				pending = -1;
				phase = kBody;
				continue;
			}
			if (phase == kTop || phase == kAfterRoot) {
				if (equals(t, "ROOT")) {
					if (phase == kAfterRoot)
						return fail(line, "a second ROOT: files with more than one skeleton are not read");
					if (!declare(line, i, false)) return false;
					if (pending < 0) phase = kBody;
				} else if (phase == kAfterRoot && equals(t, "MOTION")) {
					if (i + 1 < tokens.size())
						return fail(line, "unexpected " + quoted(tokens[i + 1]) + " after MOTION");
					phase = kFrames;
					return true;
				} else {
					return fail(line,
					            std::string(phase == kTop ? "expected ROOT" : "expected MOTION after the HIERARCHY") +
					                ", found " + quoted(t));
				}
				continue;
			}
			// Inside a joint's braces.
			size_t top = open.back();
			Joint& joint = out.joints[top];
			Open& st = state[top];
			if (equals(t, "OFFSET")) {
				if (st.offset) return fail(line, "a second OFFSET for " + describe(top));
				if (st.child) return fail(line, "OFFSET after the first child of " + describe(top));
				for (int k = 0; k < 3; k++) {
					std::string why;
					if (++i >= tokens.size())
						return fail(line, "OFFSET has " + std::to_string(k) + " numbers, needs 3");
					if (!parse_value(tokens[i], joint.offset[k], why)) return fail(line, "OFFSET: " + why);
				}
				double ignored;
				std::string why;
				if (i + 1 < tokens.size() && parse_value(tokens[i + 1], ignored, why))
					return fail(line, "OFFSET has more than 3 numbers");
				st.offset = true;
			} else if (equals(t, "CHANNELS")) {
				if (joint.end_site)
					return fail(line, "CHANNELS in an End Site (line " + std::to_string(joint.line) + ")");
				if (st.channels) return fail(line, "a second CHANNELS line for " + describe(top));
				if (st.child) return fail(line, "CHANNELS after the first child of " + describe(top));
				if (++i >= tokens.size()) return fail(line, "CHANNELS without a count");
				size_t count = 0;
				const char* p = tokens[i].begin;
				for (; p < tokens[i].end && unsigned(*p - '0') < 10 && count < 100; p++)
					count = count * 10 + size_t(*p - '0');
				if (p == tokens[i].begin || p != tokens[i].end || count > 6)
					return fail(line, "CHANNELS count " + quoted(tokens[i]) + " is not a whole number from 0 to 6");
				unsigned seen = 0;
				for (size_t k = 0; k < count; k++) {
					Channel c;
					if (++i >= tokens.size())
						return fail(line,
						            "CHANNELS " + std::to_string(count) + " lists " + std::to_string(k) + " channels");
					if (!parse_channel(tokens[i], c)) return fail(line, "unknown channel " + quoted(tokens[i]));
					if (seen & (1u << unsigned(c)))
						return fail(line, std::string("channel ") + channel_name(c) + " repeated");
					seen |= 1u << unsigned(c);
					joint.channels.push_back(c);
				}
				Channel c;
				if (i + 1 < tokens.size() && parse_channel(tokens[i + 1], c))
					return fail(line, "CHANNELS " + std::to_string(count) + " lists more channels");
				out.channel_count += count;
				st.channels = true;
			} else if (equals(t, "JOINT") || equals(t, "End")) {
				bool end_site = equals(t, "End");
				if (joint.end_site)
					return fail(line, std::string(end_site ? "an End Site" : "a JOINT") + " inside an End Site (line " +
					                      std::to_string(joint.line) + ")");
				if (!need_offset(line, top)) return false;
				st.child = true;
				if (!declare(line, i, end_site)) return false;
			} else if (equals(t, "}")) {
				if (!need_offset(line, top)) return false;
				if (!joint.end_site && !st.channels)
					warn(joint.line, describe(top) + " has no CHANNELS: it does not move");
				open.pop_back();
				if (open.empty()) phase = kAfterRoot;
			} else if (equals(t, "ROOT")) {
				return fail(line, "ROOT inside " + describe(top) + " (use JOINT)");
			} else if (equals(t, "MOTION")) {
				return fail(line,
				            "MOTION before the HIERARCHY is closed (" + std::to_string(open.size()) + " '}' missing)");
			} else {
				return fail(line, "unexpected " + quoted(t) + " in " + describe(top));
			}
		}
		return true;
	}

	// "Frames: N", also "Frames:N", "frames N".
	bool frames_header(size_t line, const char* p, const char* e) {
		using skelfit_io::detail::skip_space;
		const char* q = p;
		if (e - p >= 6 && equals_nocase(p, p + 6, "Frames")) {
			q = skip_space(p + 6, e);
			if (q < e && *q == ':') q = skip_space(q + 1, e);
			const char* digits = q;
			uint64_t n = 0;
			for (; q < e && unsigned(*q - '0') < 10; q++) n = n < UINT64_MAX / 20 ? n * 10 + uint64_t(*q - '0') : n;
			if (q > digits && skip_space(q, e) == e) {
				declared = n > SIZE_MAX ? SIZE_MAX : size_t(n);
				frames_line = line;
				return true;
			}
		}
		return fail(line, "expected 'Frames: N' (a whole number of frames), found " + skelfit_io::detail::quoted(p, e));
	}

	// "Frame Time: T", also "Frame Time:T", "Frame  Time:\tT", "FrameTime: T"; T a positive number of seconds.
	bool frame_time_header(size_t line, const char* p, const char* e) {
		using skelfit_io::detail::skip_space;
		using skelfit_io::detail::skip_token;
		const char* q = p;
		bool ok = e - q >= 5 && equals_nocase(q, q + 5, "Frame");
		if (ok) q = skip_space(q + 5, e);
		ok = ok && e - q >= 4 && equals_nocase(q, q + 4, "Time");
		if (ok) {
			q = skip_space(q + 4, e);
			if (q < e && *q == ':') q = skip_space(q + 1, e);
			Span value = {q, skip_token(q, e)};
			std::string why;
			if (q == e || skip_space(value.end, e) != e)
				return fail(line, "expected 'Frame Time: T' (seconds per frame)");
			if (!parse_value(value, out.frame_time, why)) return fail(line, "Frame Time: " + why);
			if (out.frame_time <= 0) return fail(line, "Frame Time must be positive, found " + quoted(value));
			return true;
		}
		return fail(line, "expected 'Frame Time: T' (seconds per frame), found " + skelfit_io::detail::quoted(p, e));
	}

	bool row(size_t line, const char* p, const char* e) {
		using skelfit_io::detail::skip_space;
		using skelfit_io::detail::skip_token;
		size_t channels = out.channel_count, base = out.values.size(), n = 0;
		out.values.resize(base + channels);
		double* values = out.values.data() + base;
		for (p = skip_space(p, e); p < e; p = skip_space(p, e)) {
			Span t = {p, skip_token(p, e)};
			p = t.end;
			if (n == channels) {
				for (n++, p = skip_space(p, e); p < e; p = skip_space(skip_token(p, e), e)) n++;
				break;
			}
			const char* q = skelfit_io::detail::parse_number(t.begin, t.end, values[n]);
			if (q != t.end || !std::isfinite(values[n])) {
				std::string why;
				parse_value(t, values[n], why);
				return fail(line,
				            "frame " + std::to_string(rows + 1) + ", value " + std::to_string(n + 1) + ": " + why);
			}
			n++;
		}
		if (n != channels)
			return fail(line, "frame " + std::to_string(rows + 1) + " has " + std::to_string(n) +
			                      " values, the CHANNELS add up to " + std::to_string(channels));
		rows++;
		return true;
	}

	bool line(size_t number, const char* p, const char* e) {
		last_line = number;
		if (phase <= kAfterRoot) {
			// Words, and each brace a token of its own ("Hips{", "}}" and "0}" are two tokens).
			tokens.clear();
			for (p = skelfit_io::detail::skip_space(p, e); p < e; p = skelfit_io::detail::skip_space(p, e)) {
				const char* t = p;
				if (*p == '{' || *p == '}') p++;
				else
					while (p < e && !skelfit_io::detail::is_space(*p) && *p != '{' && *p != '}') p++;
				tokens.push_back({t, p});
			}
			return hierarchy_line(number);
		}
		const char* q = skelfit_io::detail::skip_space(p, e);
		if (q == e) return true; // blank lines are skipped in the MOTION section
		if (phase == kFrames) {
			if (!frames_header(number, q, e)) return false;
			phase = kFrameTime;
			return true;
		}
		if (phase == kFrameTime) {
			if (!frame_time_header(number, q, e)) return false;
			phase = kRows;
			// Room for the declared rows, but never more than the rest of the text can hold (2 bytes a value).
			size_t channels = out.channel_count;
			if (channels) out.values.reserve(std::min(declared, text_size / (2 * channels)) * channels);
			return true;
		}
		if (rows == declared || out.channel_count == 0) {
			if (out.channel_count == 0)
				return fail(number, "a motion row, but the CHANNELS add up to 0 (the rows must be empty)");
			if (extra++ == 0) first_extra_line = number;
			return true;
		}
		return row(number, p, e);
	}

	bool finish() {
		size_t line = last_line;
		switch (phase) {
		case kStart:
			return fail(line, "no HIERARCHY (empty file)");
		case kTop:
			return fail(line, "no ROOT after HIERARCHY");
		case kBody:
			return fail(line, "the file ends inside the HIERARCHY (" + std::to_string(open.size() + (pending >= 0)) +
			                      " '}' missing)");
		case kAfterRoot:
			return fail(line, "no MOTION section after the HIERARCHY");
		case kFrames:
			return fail(line, "no 'Frames:' line after MOTION");
		case kFrameTime:
			return fail(line, "no 'Frame Time:' line after 'Frames:'");
		case kRows:
			break;
		}
		if (out.channel_count == 0) rows = declared;
		if (rows < declared)
			return fail(frames_line, "'Frames: " + std::to_string(declared) + "' but the file has " +
			                             std::to_string(rows) + " motion rows (it ends at line " +
			                             std::to_string(last_line) + ")");
		out.frame_count = rows;
		if (extra)
			warn(first_extra_line, std::to_string(extra) + " motion row" + (extra > 1 ? "s" : "") + " after the " +
			                           std::to_string(declared) + " that 'Frames:' (line " +
			                           std::to_string(frames_line) + ") declares: ignored");
		return true;
	}
};

} // namespace detail

// Parses BVH text into `out`; on failure returns false with "name:line: message" in `error` (name "<input>"
// when null) and `out` emptied. Warnings ("name:line: message", for files that are read anyway) are appended to
// `warnings` when it is not null. Read: CRLF or LF lines, tabs, a UTF-8 BOM, keywords and braces anywhere on
// their lines ("JOINT Hips {", "End Site{"), joint names of several words, channel names in any case, any
// channel order, position channels on any joint, joints without an End Site, "Frames:"/"Frame Time:" with any
// spacing, numbers such as "-0.000000", ".0083333" or "1e-5", blank lines among the motion rows. More motion
// rows than "Frames:" declares: the declared number is read, the rest ignored with a warning. A joint without
// CHANNELS: no channels, with a warning. Refused, naming the line: fewer rows than declared (the "Frames:"
// line), a row with the wrong number of values, a value or OFFSET that is not a finite number (nan, inf,
// 1e999), a repeated joint name, a second ROOT, an unknown or repeated channel, CHANNELS in an End Site,
// OFFSET or CHANNELS after a joint's first child, a joint without OFFSET, a missing '{', '}' or MOTION section,
// a non-positive frame time, more than max_bvh_joints joints.
inline bool parse_bvh(const char* text, size_t size, const char* name, Bvh& out, std::string& error,
                      std::vector<std::string>* warnings = nullptr) {
	out = Bvh();
	try {
		text = skelfit_io::detail::skip_bom(text, size);
		detail::BvhParser parser(name, out, error, warnings);
		parser.text_size = size;
		bool ok = skelfit_io::detail::for_each_line(
		    text, size, [&](size_t line, const char* p, const char* e) { return parser.line(line, p, e); });
		if (ok && parser.finish()) return true;
	} catch (const std::bad_alloc&) {
		error = std::string("out of memory reading ") + (name ? name : "<input>");
	}
	out = Bvh();
	return false;
}

// Reads a BVH file: a regular file of at most max_bvh_file_bytes (refused otherwise, as read_lines refuses it),
// parsed as parse_bvh does with the path as its name.
inline bool read_bvh_file(const char* path, Bvh& out, std::string& error,
                          std::vector<std::string>* warnings = nullptr) {
	out = Bvh();
	try {
		std::string text;
		auto append = [&](size_t, const char* begin, const char* end) {
			text.append(begin, end);
			text += '\n';
			return true;
		};
		if (!skelfit_io::detail::read_lines(path, max_bvh_file_bytes, append, error)) return false;
		return parse_bvh(text.data(), text.size(), path, out, error, warnings);
	} catch (const std::bad_alloc&) {
		out = Bvh();
		error = std::string("out of memory reading ") + path;
		return false;
	}
}

// [SECTION] Writing

namespace detail {

// v in C-locale text: the shortest that reads back as the same double (digits 0), or `digits` significant ones.
inline void append_number(std::string& s, double v, int digits) {
	char buffer[64];
	std::to_chars_result r = digits > 0
	                             ? std::to_chars(buffer, buffer + sizeof(buffer), v, std::chars_format::general, digits)
	                             : std::to_chars(buffer, buffer + sizeof(buffer), v);
	s.append(buffer, r.ec == std::errc() ? r.ptr : buffer);
}

} // namespace detail

// The BVH text of `bvh` (which must pass check_bvh; otherwise, or out of memory, the result is empty): the same
// hierarchy, names, OFFSETs, channels in their order (names in the standard case), frame count and frame time,
// tab-indented (up to 32 levels) with LF line ends. Numbers: significant_digits 0 writes each as the shortest text that
// reads back as the same double, so that parse_bvh(format_bvh(b)) == b exactly; 1 to 17 rounds to that many significant
// digits (9 keeps angles to about 1e-6 degree at 180 degrees and makes a smaller file).
inline std::string format_bvh(const Bvh& bvh, int significant_digits = 0) {
	std::string error;
	if (!check_bvh(bvh, error)) return std::string();
	int digits = significant_digits < 0 ? 0 : significant_digits > 17 ? 17 : significant_digits;
	try {
		std::string s;
		s.reserve(bvh.values.size() * 12 + bvh.joints.size() * 80 + 64);
		s += "HIERARCHY\n";
		std::vector<size_t> open;
		const size_t max_indent = 32; // tabs: deeper levels are not indented further (the text stays linear in size)
		auto close_to = [&](int parent) {
			while (!open.empty() && int(open.back()) != parent) {
				open.pop_back();
				s.append(std::min(open.size(), max_indent), '\t');
				s += "}\n";
			}
		};
		for (size_t i = 0; i < bvh.joints.size(); i++) {
			const Joint& j = bvh.joints[i];
			close_to(j.parent);
			std::string indent(std::min(open.size(), max_indent), '\t');
			s += indent;
			s += j.end_site ? std::string("End Site") : (j.parent < 0 ? "ROOT " : "JOINT ") + j.name;
			s += "\n" + indent + "{\n" + indent + "\tOFFSET";
			for (int k = 0; k < 3; k++) {
				s += ' ';
				detail::append_number(s, j.offset[k], digits);
			}
			s += '\n';
			if (!j.end_site) {
				s += indent + "\tCHANNELS " + std::to_string(j.channels.size());
				for (Channel c : j.channels) s += std::string(" ") + channel_name(c);
				s += '\n';
			}
			open.push_back(i);
		}
		close_to(-1);
		s += "MOTION\nFrames: " + std::to_string(bvh.frame_count) + "\nFrame Time: ";
		detail::append_number(s, bvh.frame_time, digits);
		s += '\n';
		for (size_t f = 0; f < bvh.frame_count; f++) {
			const double* row = bvh.frame(f);
			for (size_t c = 0; c < bvh.channel_count; c++) {
				if (c) s += ' ';
				detail::append_number(s, row[c], digits);
			}
			s += '\n';
		}
		return s;
	} catch (const std::bad_alloc&) {
		return std::string();
	}
}

// [SECTION] Forward kinematics

// A joint's translation in a row of channel values (nullptr: the rest pose): its OFFSET, with each position
// channel replacing the component of its axis.
inline Vec3 joint_translation(const Joint& joint, const double* row) {
	Vec3 t = {joint.offset[0], joint.offset[1], joint.offset[2]};
	if (row)
		for (size_t k = 0; k < joint.channels.size(); k++)
			if (!is_rotation(joint.channels[k]))
				t[size_t(channel_axis(joint.channels[k]))] = row[joint.first_channel + k];
	return t;
}

// A joint's local rotation in a row of channel values (nullptr: the rest pose, the identity): its rotation
// channels composed in their listed order.
inline Mat3 joint_rotation(const Joint& joint, const double* row) {
	Mat3 r = detail::identity();
	if (row)
		for (size_t k = 0; k < joint.channels.size(); k++)
			if (is_rotation(joint.channels[k]))
				r = detail::mul(r,
				                detail::axis_rotation(channel_axis(joint.channels[k]), row[joint.first_channel + k]));
	return r;
}

// World rotations and positions of all joints (End Sites included) for one row of channel values, nullptr
// for the rest pose. `bvh` must pass check_bvh.
inline void pose_row(const Bvh& bvh, const double* row, std::vector<Mat3>& world_rotation,
                     std::vector<Vec3>& world_position) {
	size_t n = bvh.joints.size();
	world_rotation.resize(n);
	world_position.resize(n);
	for (size_t j = 0; j < n; j++) {
		const Joint& joint = bvh.joints[j];
		Vec3 t = joint_translation(joint, row);
		Mat3 r = joint_rotation(joint, row);
		if (joint.parent < 0) {
			world_position[j] = t;
			world_rotation[j] = r;
		} else {
			size_t p = size_t(joint.parent);
			world_position[j] = detail::add(world_position[p], detail::mul(world_rotation[p], t));
			world_rotation[j] = detail::mul(world_rotation[p], r);
		}
	}
}

// The pose of frame `frame` (false when frame >= frame_count).
inline bool pose(const Bvh& bvh, size_t frame, std::vector<Mat3>& world_rotation, std::vector<Vec3>& world_position) {
	if (frame >= bvh.frame_count) return false;
	pose_row(bvh, bvh.frame(frame), world_rotation, world_position);
	return true;
}

// The rest positions of all joints: the accumulated OFFSETs.
inline void rest_positions(const Bvh& bvh, std::vector<Vec3>& out) {
	std::vector<Mat3> rotation;
	pose_row(bvh, nullptr, rotation, out);
}

// A reference point of a motion for placing it (Retarget::src_ref): horizontally the root's position in frame 0,
// vertically the floor, the lowest height along `up` (the motion's up direction, need not be unit) that any
// joint or End Site reaches in any frame (in the rest pose when there are no frames). False when `bvh` fails
// check_bvh or `up` is zero or not finite.
inline bool motion_reference(const Bvh& bvh, const double up[3], double out[3], std::string& error) {
	using namespace detail;
	Vec3 u = {up[0], up[1], up[2]};
	if (!finite(u) || norm(u) == 0) {
		error = "the up direction must be a finite nonzero vector";
		return false;
	}
	if (!check_bvh(bvh, error)) return false;
	u = unit(u);
	std::vector<Mat3> rotation;
	std::vector<Vec3> position;
	pose_row(bvh, bvh.frame_count ? bvh.frame(0) : nullptr, rotation, position);
	Vec3 root = position[0];
	double floor = dot(root, u);
	for (size_t f = 0; f < std::max<size_t>(bvh.frame_count, 1); f++) {
		if (bvh.frame_count) pose_row(bvh, bvh.frame(f), rotation, position);
		for (const Vec3& p : position) floor = std::min(floor, dot(p, u));
	}
	Vec3 r = add(sub(root, scale(u, dot(root, u))), scale(u, floor));
	for (size_t k = 0; k < 3; k++) out[k] = r[k];
	return true;
}

// [SECTION] Retargeting

// How a motion is carried over to a new rest pose. All-default is the identity: same frame, same scale.
struct Retarget {
	// G: from the source's frame into the output's, a proper rotation (orthonormal within 1e-6, determinant +1;
	// it is re-orthonormalised before use).
	double rotation[3][3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
	// The factor on the root's translation (e.g. the ratio of leg lengths), > 0.
	double root_scale = 1;
	// The root's world position in a frame is dst_ref + root_scale * G * (source root position - src_ref):
	// src_ref in the source's frame (motion_reference gives one), dst_ref in the output's.
	double src_ref[3] = {0, 0, 0};
	double dst_ref[3] = {0, 0, 0};
};

// What retarget could not represent, per joint (End Sites included, 0 for them), maxima over all frames.
struct RetargetReport {
	// Degrees between the local rotation wanted and the one the joint's rotation channels give: 0 up to rounding
	// for 3 rotation channels, the least-squares residual for fewer (retarget never moves a joint's error onto
	// its children: they are fitted to the rotation their parent really got).
	std::vector<double> rotation_residual;
	// Output units between the translation wanted and the one written: nonzero for a joint with position
	// channels on some axes only (the others stay at the OFFSET).
	std::vector<double> translation_residual;
	double max_rotation_residual = 0;
	double max_translation_residual = 0;
};

namespace detail {

// A fraction of a skeleton's size below which a bone or segment has no direction (CMU's Hips, LHipJoint, ...
// have children at offset 0).
const double zero_length_fraction = 1e-9;

// The largest distance of a rest position from the root's, at least the smallest normal double.
inline double skeleton_size(const std::vector<Vec3>& rest) {
	double size = 0;
	for (const Vec3& p : rest) size = std::max(size, norm(sub(p, rest[0])));
	return std::max(size, 2.2250738585072014e-308);
}

// For each joint, its children (End Sites included), in order.
inline std::vector<std::vector<size_t>> children_of(const Bvh& bvh) {
	std::vector<std::vector<size_t>> children(bvh.joints.size());
	for (size_t j = 1; j < bvh.joints.size(); j++) children[size_t(bvh.joints[j].parent)].push_back(j);
	return children;
}

// The bone vector of joint j in a pose: from j to the mean of its children's positions (zero without children).
inline Vec3 bone_vector(const std::vector<Vec3>& position, const std::vector<size_t>& children, size_t j) {
	Vec3 sum = {0, 0, 0};
	if (children.empty()) return sum;
	for (size_t k : children) sum = add(sum, position[k]);
	return sub(scale(sum, 1.0 / double(children.size())), position[j]);
}

} // namespace detail

// Carries the motion of `src` over to a skeleton of the same joints whose rest pose is `new_rest` (the world
// rest position of every joint, End Sites included, in the output's frame), so that every bone keeps in every
// frame the world direction it has in the source (turned by G). `out` gets src's joints, names, channels,
// frame count and frame time; its OFFSETs are the differences of new_rest (the root's is new_rest[root]), so its
// rest pose is new_rest; its channel values are the new motion. False with a message when src fails check_bvh,
// new_rest has the wrong size or non-finite entries, G is not a rotation, root_scale is not positive, or a
// reference is not finite (out is then emptied).
// The method:
// - Each joint j gets a fixed rest correction: the output's world rotation in frame f is
//   W'(j, f) = G * W(j, f) * D(j) * G^T, with W the source's world rotation and D(j) a rotation in the source's
//   frame that takes the new bone's direction, turned back by G^T, onto the source bone's direction (so that
//   W' maps the new bone onto G times the source bone in every frame; C(j) = D(j) * G^T is the correction in the
//   terms W' = G * W * C). Its twist about the bone: with several children, the angle that best maps the
//   directions to the individual children (least squares, each weighted by its source length); with one, the
//   minimal rotation. A zero-length bone (in either rest pose), a joint without children and an End Site have
//   no direction to keep and take their parent's D (the identity for the root).
// - Local rotations R'(j) = W'(parent)^-1 W'(j), with W'(parent) what the parent's channels really give, are
//   written as the joint's own rotation channels in their order (euler_angles: exact for 3 channels, each frame
//   the equivalent set nearest the previous frame's, the least-squares fit for fewer channels with the residual
//   in `report`).
// - The root's position channels: its world position dst_ref + root_scale * G * (source root position - src_ref)
//   (components without a channel stay at new_rest[root]; without position channels the root stays there).
// - Position channels on other joints: the source's displacement from its OFFSET, d = t - OFFSET, is carried
//   over as t' = OFFSET' + s * W'(parent)^-1 * G * W(parent) * d, the same world displacement turned by G and
//   scaled by s, the ratio of the new segment length to the source's (root_scale for a zero-length segment),
//   which keeps the world direction of a single-child bone.
inline bool retarget(const Bvh& src, const std::vector<Vec3>& new_rest, const Retarget& r, Bvh& out, std::string& error,
                     RetargetReport* report = nullptr) {
	using namespace detail;
	out = Bvh();
	if (!check_bvh(src, error)) return false;
	size_t n = src.joints.size();
	if (new_rest.size() != n) {
		error = "new_rest has " + std::to_string(new_rest.size()) + " positions for " + std::to_string(n) + " joints";
		return false;
	}
	for (size_t j = 0; j < n; j++) {
		if (!finite(new_rest[j])) {
			error = "new_rest of " + joint_label(src, j) + " is not finite";
			return false;
		}
	}
	// G, checked and re-orthonormalised (Gram-Schmidt on its columns).
	Mat3 g;
	for (int i = 0; i < 3; i++)
		for (int k = 0; k < 3; k++) g.m[i][k] = r.rotation[i][k];
	Mat3 gtg = mul(transpose(g), g);
	double deviation = 0;
	for (int i = 0; i < 3; i++)
		for (int k = 0; k < 3; k++) deviation = std::max(deviation, std::fabs(gtg.m[i][k] - (i == k ? 1.0 : 0.0)));
	Vec3 c0 = {g.m[0][0], g.m[1][0], g.m[2][0]}, c1 = {g.m[0][1], g.m[1][1], g.m[2][1]};
	Vec3 c2 = {g.m[0][2], g.m[1][2], g.m[2][2]};
	if (!(deviation < 1e-6) || dot(cross(c0, c1), c2) <= 0) {
		error = "the rotation is not a proper rotation (orthonormal with determinant +1)";
		return false;
	}
	c0 = unit(c0);
	c1 = unit(sub(c1, scale(c0, dot(c0, c1))));
	c2 = cross(c0, c1);
	for (size_t i = 0; i < 3; i++) {
		g.m[i][0] = c0[i];
		g.m[i][1] = c1[i];
		g.m[i][2] = c2[i];
	}
	Mat3 gt = transpose(g);
	Vec3 src_ref = {r.src_ref[0], r.src_ref[1], r.src_ref[2]}, dst_ref = {r.dst_ref[0], r.dst_ref[1], r.dst_ref[2]};
	if (!std::isfinite(r.root_scale) || r.root_scale <= 0 || !finite(src_ref) || !finite(dst_ref)) {
		error = "root_scale must be positive and the references finite";
		return false;
	}
	try {
		// The output skeleton: src's layout with OFFSETs from new_rest.
		out.joints = src.joints;
		out.channel_count = src.channel_count;
		out.frame_count = src.frame_count;
		out.frame_time = src.frame_time;
		for (size_t j = 0; j < n; j++) {
			int p = src.joints[j].parent;
			Vec3 o = p < 0 ? new_rest[j] : sub(new_rest[j], new_rest[size_t(p)]);
			for (size_t k = 0; k < 3; k++) out.joints[j].offset[k] = o[k];
		}
		out.values.assign(src.values.size(), 0.0);
		if (!check_bvh(out, error)) { // new_rest differences may overflow
			out = Bvh();
			return false;
		}
		std::vector<Vec3> rest;
		rest_positions(src, rest);
		double src_zero = zero_length_fraction * skeleton_size(rest);
		double new_zero = zero_length_fraction * skeleton_size(new_rest);
		std::vector<std::vector<size_t>> children = children_of(src);
		// The rest corrections D, parents first.
		std::vector<Mat3> d(n, identity());
		std::vector<double> segment_scale(n, r.root_scale);
		for (size_t j = 0; j < n; j++) {
			int parent = src.joints[j].parent;
			if (parent >= 0) {
				d[j] = d[size_t(parent)];
				double a = norm(sub(rest[j], rest[size_t(parent)]));
				double b = norm(sub(new_rest[j], new_rest[size_t(parent)]));
				if (a > src_zero) segment_scale[j] = b / a;
			}
			Vec3 bone = bone_vector(rest, children[j], j);
			Vec3 new_bone = mul(gt, bone_vector(new_rest, children[j], j));
			if (children[j].empty() || norm(bone) <= src_zero || norm(new_bone) <= new_zero) continue;
			Vec3 axis = unit(bone);
			Mat3 d0 = minimal_rotation(unit(new_bone), axis);
			// The twist about the bone that best maps the directions to the children (weights: source lengths).
			double ca = 0, sa = 0, weights = 0;
			if (children[j].size() > 1) {
				for (size_t k : children[j]) {
					Vec3 u = sub(rest[k], rest[j]), v = mul(gt, sub(new_rest[k], new_rest[j]));
					if (norm(u) <= src_zero || norm(v) <= new_zero) continue;
					Vec3 x = mul(d0, unit(v)), w = unit(u);
					Vec3 x_perp = sub(x, scale(axis, dot(x, axis))), w_perp = sub(w, scale(axis, dot(w, axis)));
					ca += norm(u) * dot(w_perp, x_perp);
					sa += norm(u) * dot(w, cross(axis, x_perp));
					weights += norm(u);
				}
			}
			double twist = std::hypot(ca, sa) > 1e-12 * weights ? std::atan2(sa, ca) : 0;
			d[j] = mul(rotation_about(axis, twist), d0);
		}
		// Per joint: its rotation axes and their channel indices, its position channels.
		struct Layout {
			int axes[3];
			size_t rotation_channel[3];
			size_t rotations = 0;
		};
		std::vector<Layout> layout(n);
		for (size_t j = 0; j < n; j++) {
			const Joint& joint = src.joints[j];
			for (size_t k = 0; k < joint.channels.size() && layout[j].rotations < 3; k++) {
				if (!is_rotation(joint.channels[k])) continue;
				layout[j].axes[layout[j].rotations] = channel_axis(joint.channels[k]);
				layout[j].rotation_channel[layout[j].rotations++] = joint.first_channel + k;
			}
		}
		std::vector<double> rotation_residual(n, 0.0), translation_residual(n, 0.0);
		std::vector<Mat3> world, achieved(n);
		std::vector<Vec3> position;
		for (size_t f = 0; f < src.frame_count; f++) {
			const double* row = src.frame(f);
			double* out_row = out.values.data() + f * out.channel_count;
			const double* previous_row = f ? out_row - out.channel_count : nullptr;
			pose_row(src, row, world, position);
			for (size_t j = 0; j < n; j++) {
				const Joint& joint = src.joints[j];
				int parent = joint.parent;
				const Layout& l = layout[j];
				if (joint.end_site) {
					achieved[j] = achieved[size_t(parent)];
					continue;
				}
				// The rotation wanted, relative to what the parent really got, as this joint's channels.
				Mat3 wanted = mul(mul(g, world[j]), mul(d[j], gt));
				Mat3 local = parent < 0 ? wanted : mul(transpose(achieved[size_t(parent)]), wanted);
				double angles[3] = {0, 0, 0}, previous[3] = {0, 0, 0};
				if (previous_row)
					for (size_t i = 0; i < l.rotations; i++) previous[i] = previous_row[l.rotation_channel[i]];
				Mat3 fitted;
				double residual =
				    euler_angles(l.axes, l.rotations, local, previous_row ? previous : nullptr, angles, &fitted);
				rotation_residual[j] = std::max(rotation_residual[j], residual);
				for (size_t i = 0; i < l.rotations; i++) out_row[l.rotation_channel[i]] = angles[i];
				achieved[j] = parent < 0 ? fitted : mul(achieved[size_t(parent)], fitted);
				// Position channels: the root's world position; others' displacement from their OFFSET.
				if (joint.channels.size() == l.rotations) continue;
				Vec3 t;
				Vec3 offset = {out.joints[j].offset[0], out.joints[j].offset[1], out.joints[j].offset[2]};
				if (parent < 0) {
					t = add(dst_ref, scale(mul(g, sub(position[j], src_ref)), r.root_scale));
				} else {
					Vec3 source_offset = {joint.offset[0], joint.offset[1], joint.offset[2]};
					Vec3 shift = mul(world[size_t(parent)], sub(joint_translation(joint, row), source_offset));
					Vec3 turned = mul(transpose(achieved[size_t(parent)]), mul(g, shift));
					t = add(offset, scale(turned, segment_scale[j]));
				}
				Vec3 written = offset;
				for (size_t k = 0; k < joint.channels.size(); k++) {
					if (is_rotation(joint.channels[k])) continue;
					size_t axis = size_t(channel_axis(joint.channels[k]));
					out_row[joint.first_channel + k] = t[axis];
					written[axis] = t[axis];
				}
				translation_residual[j] = std::max(translation_residual[j], norm(sub(t, written)));
			}
		}
		if (report) {
			report->rotation_residual = rotation_residual;
			report->translation_residual = translation_residual;
			report->max_rotation_residual = 0;
			report->max_translation_residual = 0;
			for (size_t j = 0; j < n; j++) {
				report->max_rotation_residual = std::max(report->max_rotation_residual, rotation_residual[j]);
				report->max_translation_residual = std::max(report->max_translation_residual, translation_residual[j]);
			}
		}
		if (!check_bvh(out, error)) { // e.g. a root_scale that overflows
			out = Bvh();
			return false;
		}
		return true;
	} catch (const std::bad_alloc&) {
		out = Bvh();
		error = "out of memory retargeting the motion";
		return false;
	}
}

// [SECTION] Direction errors

// How far the world directions of `out`'s bones are from G times those of `src`'s, maxima over all frames, in
// degrees (-1 where not defined).
struct DirectionErrors {
	// Per joint: its bone (from it to the mean of its children's positions), where the bone has a nonzero rest
	// length in both skeletons.
	std::vector<double> bone;
	// Per joint: the segment from its parent to it (the direction to one child, which shows how far each child of
	// a branched joint is from its source direction), where the segment has a nonzero rest length in both.
	std::vector<double> segment;
	double max_bone = 0;
	double max_segment = 0;          // over all segments
	double max_branched_segment = 0; // over the segments from joints with two or more children
};

// The direction errors of `out` against `src` under the rotation G (source frame -> output frame), from the world
// positions of both in every frame (position channels on non-root joints included). False with a message when
// either fails check_bvh or they differ in joints, parents or frame count.
inline bool direction_errors(const Bvh& src, const Bvh& out, const double rotation[3][3], DirectionErrors& result,
                             std::string& error) {
	using namespace detail;
	result = DirectionErrors();
	if (!check_bvh(src, error) || !check_bvh(out, error)) return false;
	size_t n = src.joints.size();
	bool same = out.joints.size() == n && out.frame_count == src.frame_count;
	for (size_t j = 0; same && j < n; j++)
		same = out.joints[j].parent == src.joints[j].parent && out.joints[j].end_site == src.joints[j].end_site;
	if (!same) {
		error = "the two skeletons differ in their joints, parents or frame count";
		return false;
	}
	try {
		Mat3 g;
		for (int i = 0; i < 3; i++)
			for (int k = 0; k < 3; k++) g.m[i][k] = rotation[i][k];
		std::vector<Vec3> src_rest, out_rest;
		rest_positions(src, src_rest);
		rest_positions(out, out_rest);
		double src_zero = zero_length_fraction * skeleton_size(src_rest);
		double out_zero = zero_length_fraction * skeleton_size(out_rest);
		std::vector<std::vector<size_t>> children = children_of(src);
		result.bone.assign(n, -1.0);
		result.segment.assign(n, -1.0);
		std::vector<bool> has_bone(n, false), has_segment(n, false);
		for (size_t j = 0; j < n; j++) {
			has_bone[j] = !children[j].empty() && norm(bone_vector(src_rest, children[j], j)) > src_zero &&
			              norm(bone_vector(out_rest, children[j], j)) > out_zero;
			if (j == 0) continue;
			size_t p = size_t(src.joints[j].parent);
			has_segment[j] =
			    norm(sub(src_rest[j], src_rest[p])) > src_zero && norm(sub(out_rest[j], out_rest[p])) > out_zero;
		}
		std::vector<Mat3> rotation_src, rotation_out;
		std::vector<Vec3> position_src, position_out;
		for (size_t f = 0; f < src.frame_count; f++) {
			pose_row(src, src.frame(f), rotation_src, position_src);
			pose_row(out, out.frame(f), rotation_out, position_out);
			for (size_t j = 0; j < n; j++) {
				if (has_bone[j]) {
					double e = angle_between(bone_vector(position_out, children[j], j),
					                         mul(g, bone_vector(position_src, children[j], j)));
					result.bone[j] = std::max(result.bone[j], e);
				}
				if (has_segment[j]) {
					size_t p = size_t(src.joints[j].parent);
					double e = angle_between(sub(position_out[j], position_out[p]),
					                         mul(g, sub(position_src[j], position_src[p])));
					result.segment[j] = std::max(result.segment[j], e);
				}
			}
		}
		for (size_t j = 0; j < n; j++) {
			result.max_bone = std::max(result.max_bone, result.bone[j]);
			result.max_segment = std::max(result.max_segment, result.segment[j]);
			if (j > 0 && children[size_t(src.joints[j].parent)].size() > 1)
				result.max_branched_segment = std::max(result.max_branched_segment, result.segment[j]);
		}
		return true;
	} catch (const std::bad_alloc&) {
		result = DirectionErrors();
		error = "out of memory measuring the direction errors";
		return false;
	}
}

// [SECTION] Onto a skeleton adapted by skelfit

// A motion carried over to its skeleton as skelfit_fit_adapt placed it in a mesh: `joints` (one per BVH joint,
// End Sites included) are the new rest pose, the adaption's rotation is G and its scale the root's; the root's path
// starts over the adapted root with the motion's floor (motion_reference) on the mesh's lowest point along the
// fit's up (frame.origin). False with a message when the motion or the sizes do not fit.
inline bool retarget_adapted(const Bvh& motion, const std::vector<skelfit_adapted_joint>& joints,
                             const skelfit_adapt_report& adaption, const skelfit_frame& frame, Bvh& out,
                             std::string& error) {
	Retarget r;
	for (int i = 0; i < 3; i++)
		for (int k = 0; k < 3; k++) r.rotation[i][k] = double(adaption.rotation[i][k]);
	r.root_scale = double(adaption.scale);
	double up[3] = {double(frame.up[0]), double(frame.up[1]), double(frame.up[2])};
	double up_source[3];
	for (int i = 0; i < 3; i++) // G^T up: the mesh's up in the motion's frame
		up_source[i] = r.rotation[0][i] * up[0] + r.rotation[1][i] * up[1] + r.rotation[2][i] * up[2];
	if (!motion_reference(motion, up_source, r.src_ref, error)) return false;
	std::vector<Vec3> rest(joints.size());
	for (size_t i = 0; i < joints.size(); i++)
		for (size_t k = 0; k < 3; k++) rest[i][k] = double(joints[i].position[k]);
	if (rest.empty()) {
		error = "no joints";
		return false;
	}
	// dst_ref: the root's rest position, lowered along up onto the mesh's lowest point.
	double height = 0;
	for (size_t k = 0; k < 3; k++) height += (rest[0][k] - double(frame.origin[k])) * up[k];
	for (size_t k = 0; k < 3; k++) r.dst_ref[k] = rest[0][k] - height * up[k];
	return retarget(motion, rest, r, out, error);
}

} // namespace skelfit_bvh
