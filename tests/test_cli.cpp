// The command-line tool build/skelfit (SKELFIT_TOOL): exit statuses, the one-line error contract, empty stdout
// on failure, .joints output that reads back and equals the library's own result, and the --svg picture
// (examples/svg.hpp): its structure, where it puts the joints, and its silhouette.
#include <dirent.h>
#include <doctest/doctest.h>
#include <fcntl.h>
#include <sys/stat.h>
#include <sys/sysmacros.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "examples/bvh_io.hpp"
#include "examples/obj_io.hpp"
#include "examples/svg.hpp"
#include "tests/synth.hpp"
#include "tests/test_util.hpp"

#ifndef SKELFIT_TOOL
#define SKELFIT_TOOL "build/skelfit"
#endif

namespace {

// The names in a folder, sorted, without "." and "..".
std::vector<std::string> folder_names(const std::string& folder) {
	std::vector<std::string> names;
	if (DIR* d = opendir(folder.c_str())) {
		while (dirent* e = readdir(d))
			if (strcmp(e->d_name, ".") != 0 && strcmp(e->d_name, "..") != 0) names.push_back(e->d_name);
		closedir(d);
	}
	std::sort(names.begin(), names.end());
	return names;
}

// A fresh folder under /tmp, removed with everything in it (files, links, FIFOs, empty folders).
struct TempDir {
	std::string path;
	std::vector<std::string> files;
	TempDir() {
		char name[] = "/tmp/skelfit_cli_XXXXXX";
		if (mkdtemp(name)) path = name;
	}
	~TempDir() {
		if (!path.empty()) remove_all(path);
	}
	static void remove_all(const std::string& folder) {
		for (const std::string& n : folder_names(folder)) {
			std::string p = folder + "/" + n;
			struct stat st;
			if (lstat(p.c_str(), &st) == 0 && S_ISDIR(st.st_mode)) remove_all(p);
			else unlink(p.c_str());
		}
		rmdir(folder.c_str());
	}
	std::string file(const std::string& name) {
		std::string p = path + "/" + name;
		files.push_back(p);
		return p;
	}
	std::string write(const std::string& name, const std::string& text) {
		std::string p = file(name);
		FILE* f = fopen(p.c_str(), "wb");
		if (f) {
			fwrite(text.data(), 1, text.size(), f);
			fclose(f);
		}
		return p;
	}
};

std::string read_text(const std::string& path) {
	std::string text;
	FILE* f = fopen(path.c_str(), "rb");
	if (!f) return text;
	char buffer[4096];
	for (size_t n; (n = fread(buffer, 1, sizeof(buffer), f)) > 0;) text.append(buffer, n);
	fclose(f);
	return text;
}

struct Result {
	int status = -1; // exit status, -1 if the tool did not exit normally
	std::string out, err;
	size_t err_lines() const {
		size_t n = 0;
		for (char c : err) n += c == '\n';
		return n;
	}
};

// Runs the tool with the given (already shell-safe) arguments, capturing stdout and stderr; `prefix` goes
// before the command (a "ulimit -f 8;" or a "timeout 20").
Result run(TempDir& dir, const std::string& arguments, const std::string& prefix = "") {
	std::string out = dir.file("stdout.txt"), err = dir.file("stderr.txt");
	std::string command = prefix + " '" + SKELFIT_TOOL + "' " + arguments + " >'" + out + "' 2>'" + err + "'";
	int raw = std::system(command.c_str());
	Result r;
	if (raw != -1 && WIFEXITED(raw)) r.status = WEXITSTATUS(raw);
	r.out = read_text(out);
	r.err = read_text(err);
	return r;
}

// A failure as the contract wants it: a status in [1, 125], one "skelfit: " line, nothing on stdout.
void check_failure(const Result& r, int status) {
	CHECK(r.status == status);
	CHECK(r.out.empty());
	CHECK(r.err_lines() == 1);
	CHECK(r.err.compare(0, 9, "skelfit: ") == 0);
}

// A unit square of two triangles: no human (a single triangle is refused earlier, as sharing no edge).
const char* const square_obj = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nf 1 2 3\nf 2 4 3\n";

// A synthetic human of about 20000 triangles written to `path`, with `rotation` (row-major) applied.
skelfit_synth::Human write_human(const std::string& path, const double* rotation = nullptr) {
	skelfit_synth::Params params;
	params.target_triangles = 20000;
	if (rotation) memcpy(params.rotation, rotation, sizeof(params.rotation));
	skelfit_synth::Human human = skelfit_synth::generate(params);
	(void)skelfit_synth::write_obj(human, path.c_str());
	return human;
}

// The marks of an SVG picture that the tests look at.
struct SvgJoint {
	std::string name;
	double cx = 0, cy = 0;
};

struct ParsedSvg {
	double view_box[4] = {-1, -1, -1, -1};
	std::vector<SvgJoint> joints; // in document order: the front view's, then the side view's
};

// The number in attribute `name` of the element starting at `from`, NaN when absent.
double svg_attribute(const std::string& svg, size_t from, const char* name) {
	size_t end = svg.find('>', from);
	size_t at = svg.find(std::string(" ") + name + "=\"", from);
	if (at == std::string::npos || at > end) return std::nan("");
	return std::strtod(svg.c_str() + at + strlen(name) + 3, nullptr);
}

size_t count(const std::string& text, const std::string& what) {
	size_t n = 0;
	for (size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + what.size())) n++;
	return n;
}

ParsedSvg parse_svg(const std::string& svg) {
	ParsedSvg parsed;
	size_t box = svg.find("viewBox=\"");
	if (box != std::string::npos) {
		const char* p = svg.c_str() + box + 9;
		for (double& v : parsed.view_box) v = std::strtod(p, const_cast<char**>(&p));
	}
	const std::string key = "<circle class=\"joint ";
	for (size_t at = svg.find(key); at != std::string::npos; at = svg.find(key, at + 1)) {
		SvgJoint j;
		j.cx = svg_attribute(svg, at, "cx");
		j.cy = svg_attribute(svg, at, "cy");
		size_t title = svg.find("<title>", at), colon = svg.find(':', title);
		if (title != std::string::npos && colon != std::string::npos) j.name = svg.substr(title + 7, colon - title - 7);
		parsed.joints.push_back(j);
	}
	return parsed;
}

// Upright and oriented: the head 400 units (2/3 of the body height) above the ankles in both views, the
// person's left on the viewer's right in the front view, the toes to the right of the ankle (towards the
// front) in the side view, and each joint at the same height in both.
void check_upright(const ParsedSvg& parsed) {
	REQUIRE(parsed.joints.size() == 2 * SKELFIT_JOINT_COUNT);
	const SvgJoint* front = &parsed.joints[0];
	const SvgJoint* side = &parsed.joints[SKELFIT_JOINT_COUNT];
	for (const SvgJoint* view : {front, side})
		CHECK(view[SKELFIT_JOINT_SKULL_TIP].cy + 400 < view[SKELFIT_JOINT_L_TALOCRURAL].cy);
	CHECK(front[SKELFIT_JOINT_L_HIP].cx > front[SKELFIT_JOINT_R_HIP].cx + 20);
	CHECK(front[SKELFIT_JOINT_L_SHOULDER].cx > front[SKELFIT_JOINT_R_SHOULDER].cx + 40);
	CHECK(side[SKELFIT_JOINT_L_METATARSOPHALANGEAL].cx > side[SKELFIT_JOINT_L_TALOCRURAL].cx + 10);
	for (int32_t i = 0; i < SKELFIT_JOINT_COUNT; i++) CHECK(std::fabs(front[i].cy - side[i].cy) <= 0.051);
}

// A report whose body frame has up = +z, front = -y and so left = up x front = +x, origin at the world origin.
skelfit_report z_up_report() {
	skelfit_report r = {};
	r.struct_size = sizeof(r);
	r.frame.up[2] = 1;
	r.frame.front[1] = -1;
	r.frame.left[0] = 1;
	r.frame.height = 1;
	return r;
}

// The picture's input for a mesh (and optionally joints) with a report.
skelfit_svg::Input svg_input(const std::vector<float>& positions, const std::vector<uint32_t>& indices,
                             const skelfit_report* report, const skelfit_joint* joints = nullptr,
                             uint32_t joint_count = 0) {
	skelfit_svg::Input input;
	input.positions = positions.data();
	input.vertex_count = positions.size() / 3;
	input.indices = indices.data();
	input.index_count = indices.size();
	input.joints = joints;
	input.joint_count = joint_count;
	input.report = report;
	return input;
}

} // namespace

TEST_CASE("cli: a missing mesh file exits 3 with one stderr line naming it and empty stdout") {
	TempDir dir;
	REQUIRE(!dir.path.empty());
	std::string missing = dir.path + "/no_such_mesh.obj";
	Result r = run(dir, "'" + missing + "'");
	check_failure(r, 3);
	CHECK(r.err == "skelfit: " + missing + ": cannot open: No such file or directory\n");
}

TEST_CASE("cli: a malformed OBJ is an input error naming file and line") {
	TempDir dir;
	REQUIRE(!dir.path.empty());
	std::string mesh = dir.write("bad.obj", "# header\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\nf 1 2 7\n");
	Result r = run(dir, "'" + mesh + "'");
	check_failure(r, 3);
	CHECK(r.err == "skelfit: " + mesh + ":6: vertex index 7 out of range (3 vertices)\n");
	std::string junk = dir.write("junk.obj", "v 0 0 0\nv 1 zero 0\n");
	Result j = run(dir, "'" + junk + "'");
	check_failure(j, 3);
	CHECK(j.err.find(junk + ":2: non-numeric vertex coordinate 'zero'") != std::string::npos);
}

TEST_CASE("cli: bad axis arguments and unknown options are usage errors with exit 2") {
	TempDir dir;
	REQUIRE(!dir.path.empty());
	std::string mesh = dir.write("t.obj", square_obj);
	const char* bad[] = {"--up q",       "--up 0,0,0", "--front 1,2",     "--up",      "--up +y --front -y",
	                     "--frobnicate", "",           "'x.obj' 'y.obj'", "--report=1"};
	for (const char* arguments : bad) {
		CAPTURE(arguments);
		std::string args = arguments;
		if (args.find(".obj") == std::string::npos && !args.empty()) args = "'" + mesh + "' " + args;
		Result r = run(dir, args);
		check_failure(r, 2);
	}
	Result axis = run(dir, "'" + mesh + "' --up q");
	CHECK(axis.err.find("--up") != std::string::npos);
}

TEST_CASE("cli: --help prints the usage on stdout and exits 0; --version names the version") {
	TempDir dir;
	REQUIRE(!dir.path.empty());
	Result help = run(dir, "--help");
	CHECK(help.status == 0);
	CHECK(help.out.compare(0, 15, "usage: skelfit ") == 0);
	CHECK(help.out.find("--up") != std::string::npos);
	CHECK(help.err.empty());
	Result h = run(dir, "-h");
	CHECK(h.status == 0);
	CHECK(h.out == help.out);
	Result version = run(dir, "--version");
	CHECK(version.status == 0);
	char expected[64];
	snprintf(expected, sizeof(expected), "skelfit %d.%d.%d", SKELFIT_VERSION_MAJOR, SKELFIT_VERSION_MINOR,
	         SKELFIT_VERSION_PATCH);
	CHECK(version.out.compare(0, strlen(expected), expected) == 0);
}

TEST_CASE("cli: -o OUT.bvh needs a BVH skeleton; a missing or broken BVH is an input error naming the line") {
	TempDir dir;
	REQUIRE(!dir.path.empty());
	std::string mesh = dir.write("t.obj", square_obj);
	std::string joints = dir.write("rig.joints", "l_hip 0 0 0\n");
	Result a = run(dir, "'" + mesh + "' -o out.bvh");
	check_failure(a, 2);
	CHECK(a.err.find("a .bvh output needs a BVH skeleton") != std::string::npos);
	Result b = run(dir, "'" + mesh + "' -s '" + joints + "' -o out.bvh");
	check_failure(b, 2);
	Result c = run(dir, "'" + mesh + "' -s '" + dir.path + "/none.bvh'");
	check_failure(c, 3);
	std::string broken = dir.write("broken.bvh", "HIERARCHY\nROOT Hips\n{\n\tOFFSET 0 0 zero\n}\n");
	Result d = run(dir, "'" + mesh + "' -s '" + broken + "'");
	check_failure(d, 3);
	CHECK(d.err.find(broken + ":4:") != std::string::npos);
}

TEST_CASE("cli data: a mocap BVH adapted to male_average: same hierarchy, channels and frames; rest pose on the fit; "
          "bone directions kept") {
	std::string data = skelfit_test::data_dir();
	if (data.empty()) {
		MESSAGE("skipped: ../shared/data is absent (bvh, makehuman/corpus)");
		return;
	}
	TempDir dir;
	REQUIRE(!dir.path.empty());
	std::string mesh = data + "/makehuman/corpus/male_average.obj";
	std::string error;
	skelfit_io::ObjMesh obj;
	REQUIRE(skelfit_io::read_obj_file(mesh.c_str(), obj, error));
	skelfit_test::Fit direct = skelfit_test::fit(obj.positions, obj.indices);
	REQUIRE(direct.status == SKELFIT_OK);
	std::vector<skelfit_io::NamedJoint> truth;
	REQUIRE(skelfit_io::read_joints_file((data + "/makehuman/corpus/male_average.hanim.joints").c_str(), truth, error));
	for (const char* file : {"01_01.bvh", "Boxing_Toes.bvh"}) {
		CAPTURE(file);
		std::string input = data + "/bvh/" + file, output = dir.file(std::string("out_") + file);
		Result r = run(dir, "'" + mesh + "' -s '" + input + "' -o '" + output + "'");
		REQUIRE(r.status == 0);
		skelfit_bvh::Bvh src, out;
		REQUIRE(skelfit_bvh::read_bvh_file(input.c_str(), src, error));
		REQUIRE_MESSAGE(skelfit_bvh::read_bvh_file(output.c_str(), out, error), error);
		// Same hierarchy, names, channel layout, frame count and frame time.
		REQUIRE(out.joints.size() == src.joints.size());
		for (size_t i = 0; i < src.joints.size(); i++) {
			CHECK(out.joints[i].name == src.joints[i].name);
			CHECK(out.joints[i].parent == src.joints[i].parent);
			CHECK(out.joints[i].channels == src.joints[i].channels);
		}
		CHECK(out.frame_count == src.frame_count);
		CHECK(out.frame_time == doctest::Approx(src.frame_time));
		// The rest pose: the joints with roles at the fitted anatomy (so within the fit's error of the truth).
		std::vector<skelfit_bvh::Vec3> rest;
		skelfit_bvh::rest_positions(out, rest);
		std::map<std::string, int32_t> roles = {
		    {"LeftUpLeg", SKELFIT_JOINT_L_HIP},        {"LeftHip", SKELFIT_JOINT_L_HIP},
		    {"RightLeg", SKELFIT_JOINT_R_KNEE},        {"RightKnee", SKELFIT_JOINT_R_KNEE},
		    {"LeftFoot", SKELFIT_JOINT_L_TALOCRURAL},  {"LeftAnkle", SKELFIT_JOINT_L_TALOCRURAL},
		    {"LeftArm", SKELFIT_JOINT_L_SHOULDER},     {"LeftShoulder", SKELFIT_JOINT_L_SHOULDER},
		    {"RightForeArm", SKELFIT_JOINT_R_ELBOW},   {"RightElbow", SKELFIT_JOINT_R_ELBOW},
		    {"LeftHand", SKELFIT_JOINT_L_RADIOCARPAL}, {"LeftWrist", SKELFIT_JOINT_L_RADIOCARPAL}};
		double sum = 0;
		int n = 0;
		for (size_t i = 0; i < out.joints.size(); i++) {
			auto it = roles.find(out.joints[i].name);
			// CMU's LeftShoulder is the clavicle (it sits above a LeftArm); Biovision's is the shoulder.
			if (it == roles.end() || (out.joints[i].name == "LeftShoulder" && std::string(file) == "01_01.bvh"))
				continue;
			const float* fitted = direct.joints[it->second].position;
			for (int k = 0; k < 3; k++) CHECK(rest[i][size_t(k)] == doctest::Approx(double(fitted[k])).epsilon(1e-6));
			for (const auto& t : truth)
				if (t.name == skelfit_joint_name(it->second)) sum += skelfit_test::distance(fitted, t.position), n++;
		}
		CHECK(n == 6);
		CHECK(sum / n < 0.020);
		// Every bone keeps its world direction, turned into the mesh's frame (here the mesh's frame is the BVH's:
		// both +Y up, facing +Z), in every frame.
		double identity[3][3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
		skelfit_bvh::DirectionErrors de;
		REQUIRE_MESSAGE(skelfit_bvh::direction_errors(src, out, identity, de, error), error);
		CHECK(de.max_bone < 2.0);
		MESSAGE(std::string(file), ": bones' largest direction error over ", src.frame_count, " frames ", de.max_bone,
		        " degrees");
	}
}

TEST_CASE("cli: --svg without a file name is a usage error with exit 2") {
	TempDir dir;
	REQUIRE(!dir.path.empty());
	std::string mesh = dir.write("t.obj", square_obj);
	Result missing = run(dir, "'" + mesh + "' --svg");
	check_failure(missing, 2);
	CHECK(missing.err.find("--svg") != std::string::npos);
	Result empty = run(dir, "'" + mesh + "' --svg=");
	check_failure(empty, 2);
	CHECK(empty.err == "skelfit: --svg needs a file name\n");
}

TEST_CASE("cli: a bad rough skeleton is an input error with exit 3") {
	TempDir dir;
	REQUIRE(!dir.path.empty());
	std::string mesh = dir.write("t.obj", square_obj);
	std::string unknown_parent = dir.write("a.joints", "l_hip 0 0 0 pelvis\n");
	Result a = run(dir, "'" + mesh + "' -s '" + unknown_parent + "'");
	check_failure(a, 3);
	CHECK(a.err == "skelfit: " + unknown_parent + ":1: parent 'pelvis' of joint 'l_hip' is not in the file\n");
	std::string cycle = dir.write("b.joints", "# loop\nl_hip 0 0 0 l_knee\nl_knee 0 -1 0 l_hip\n");
	Result b = run(dir, "'" + mesh + "' -s '" + cycle + "'");
	check_failure(b, 3);
	CHECK(b.err.find("cycle") != std::string::npos);
	Result c = run(dir, "'" + mesh + "' -s '" + dir.path + "/none.joints'");
	check_failure(c, 3);
}

TEST_CASE("cli: a mesh that is no human fails the fit with exit 4 and the status text") {
	TempDir dir;
	REQUIRE(!dir.path.empty());
	std::string mesh = dir.write("t.obj", square_obj);
	Result r = run(dir, "'" + mesh + "' --up +y --front +z");
	check_failure(r, 4);
	// The message carries the status string of whatever the library decided.
	bool has_status = false;
	for (int32_t s = 1; s <= SKELFIT_ERROR_INVALID_ARGUMENT; s++)
		has_status = has_status || r.err.find(skelfit_status_string(s)) != std::string::npos;
	CHECK(has_status);
	std::string no_faces = dir.write("n.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\n");
	check_failure(run(dir, "'" + no_faces + "'"), 3);
}

TEST_CASE("cli: a synthetic human gives 46 joints on stdout equal to the library's result") {
	TempDir dir;
	REQUIRE(!dir.path.empty());
	std::string mesh = dir.file("human.obj");
	skelfit_synth::Params params;
	params.target_triangles = 20000;
	skelfit_synth::Human human = skelfit_synth::generate(params);
	(void)skelfit_synth::write_obj(human, mesh.c_str());
	REQUIRE(skelfit_test::file_exists(mesh));
	Result r = run(dir, "'" + mesh + "'");
	REQUIRE(r.status == 0);
	CHECK(r.err.empty());
	std::vector<skelfit_io::NamedJoint> joints;
	std::string error;
	REQUIRE(skelfit_io::parse_joints(r.out.data(), r.out.size(), "stdout", joints, error));
	REQUIRE(joints.size() == SKELFIT_JOINT_COUNT);
	// The same mesh through the library directly: identical joints, printed exactly.
	skelfit_io::ObjMesh obj;
	REQUIRE(skelfit_io::read_obj_file(mesh.c_str(), obj, error));
	skelfit_test::Fit direct = skelfit_test::fit(obj.positions, obj.indices);
	REQUIRE(direct.status == SKELFIT_OK);
	for (int32_t i = 0; i < SKELFIT_JOINT_COUNT; i++) {
		CAPTURE(i);
		CHECK(joints[size_t(i)].name == skelfit_joint_name(i));
		int32_t parent = skelfit_joint_parent(i);
		CHECK(joints[size_t(i)].parent == (parent < 0 ? std::string() : std::string(skelfit_joint_name(parent))));
		for (int k = 0; k < 3; k++) CHECK(float(joints[size_t(i)].position[k]) == direct.joints[i].position[k]);
	}
	// -o writes the same text to the file and leaves stdout empty.
	std::string out = dir.file("out.joints");
	Result o = run(dir, "'" + mesh + "' -o '" + out + "'");
	CHECK(o.status == 0);
	CHECK(o.out.empty());
	CHECK(read_text(out) == r.out);
	// -o FILE.json: the same joints (exact coordinates), their parents, confidences and how each was placed;
	// the frame and the limbs' slices. Read back field by field; the brackets balance outside strings.
	std::string json_path = dir.file("out.json");
	Result jr = run(dir, "'" + mesh + "' -o '" + json_path + "'");
	CHECK(jr.status == 0);
	CHECK(jr.out.empty());
	std::string json = read_text(json_path);
	int depth = 0, min_depth = 0;
	bool in_string = false;
	for (size_t i = 0; i < json.size(); i++) {
		char c = json[i];
		if (in_string) {
			if (c == '\\') i++;
			else if (c == '"') in_string = false;
		} else if (c == '"') {
			in_string = true;
		} else if (c == '{' || c == '[') {
			depth++;
		} else if (c == '}' || c == ']') {
			min_depth = std::min(min_depth, --depth);
		}
	}
	CHECK(depth == 0);
	CHECK(min_depth == 0);
	CHECK(json.find("nan") == std::string::npos);
	CHECK(json.find("\"up_cue\": \"") != std::string::npos);
	size_t at = json.find("\"joints\": [");
	REQUIRE(at != std::string::npos);
	for (int32_t i = 0; i < SKELFIT_JOINT_COUNT; i++) {
		CAPTURE(i);
		std::string key = std::string("{\"name\": \"") + skelfit_joint_name(i) + "\", \"parent\": ";
		at = json.find(key, at);
		REQUIRE(at != std::string::npos);
		at += key.size();
		int32_t parent = skelfit_joint_parent(i);
		std::string parent_text = parent < 0 ? "null" : std::string("\"") + skelfit_joint_name(parent) + "\"";
		CHECK(json.compare(at, parent_text.size(), parent_text) == 0);
		size_t pos = json.find("\"position\": [", at);
		REQUIRE(pos != std::string::npos);
		float xyz[3], confidence = -1;
		char placed[16] = {};
		REQUIRE(sscanf(json.c_str() + pos, "\"position\": [%f, %f, %f], \"confidence\": %f, \"placed\": \"%15[a-z]\"",
		               &xyz[0], &xyz[1], &xyz[2], &confidence, placed) == 5);
		for (int k = 0; k < 3; k++) CHECK(xyz[k] == direct.joints[i].position[k]);
		CHECK(std::fabs(confidence - direct.joints[i].confidence) < 0.0006);
		uint32_t flags = direct.joints[i].flags;
		std::string expected = (flags & SKELFIT_JOINT_FLAG_FALLBACK)  ? "fallback"
		                       : (flags & SKELFIT_JOINT_FLAG_FEATURE) ? "feature"
		                       : (flags & SKELFIT_JOINT_FLAG_DERIVED) ? "derived"
		                                                              : "prealigned";
		CHECK(std::string(placed) == expected);
	}
	for (int l = 0; l < 4; l++) {
		static const char* const names[4] = {"left leg", "right leg", "left arm", "right arm"};
		std::string key = std::string("{\"name\": \"") + names[l] + "\", \"slice_count\": ";
		size_t p = json.find(key);
		REQUIRE(p != std::string::npos);
		CHECK(strtoul(json.c_str() + p + key.size(), nullptr, 10) == direct.report.limbs[l].slice_count);
	}
	// --report goes to stderr only.
	Result report = run(dir, "'" + mesh + "' --report");
	CHECK(report.status == 0);
	CHECK(report.out == r.out);
	CHECK(report.err.find("frame:") != std::string::npos);
}

TEST_CASE("cli: --svg draws every joint once in each view at the library's positions and keeps stdout") {
	TempDir dir;
	REQUIRE(!dir.path.empty());
	std::string mesh = dir.file("human.obj");
	write_human(mesh);
	REQUIRE(skelfit_test::file_exists(mesh));
	std::string svg_path = dir.file("fit.svg");
	Result plain = run(dir, "'" + mesh + "'");
	Result r = run(dir, "'" + mesh + "' --svg '" + svg_path + "'");
	REQUIRE(r.status == 0);
	CHECK(r.err.empty());
	CHECK(r.out == plain.out);
	std::vector<skelfit_io::NamedJoint> printed;
	std::string error;
	CHECK(skelfit_io::parse_joints(r.out.data(), r.out.size(), "stdout", printed, error));
	CHECK(printed.size() == SKELFIT_JOINT_COUNT);
	// Well-formed enough: one root element, balanced groups and texts, a positive viewBox at the origin.
	std::string svg = read_text(svg_path);
	REQUIRE(svg.size() > 1000);
	CHECK(svg.compare(0, 4, "<svg") == 0);
	CHECK(svg.compare(svg.size() - 7, 7, "</svg>\n") == 0);
	CHECK(count(svg, "<svg") == 1);
	CHECK(count(svg, "<g") == count(svg, "</g>"));
	CHECK(count(svg, "<text") == count(svg, "</text>"));
	CHECK(count(svg, "<title>") == count(svg, "</title>"));
	ParsedSvg parsed = parse_svg(svg);
	CHECK(parsed.view_box[0] == 0);
	CHECK(parsed.view_box[1] == 0);
	REQUIRE(parsed.view_box[2] > 100);
	REQUIRE(parsed.view_box[3] > 100);
	REQUIRE(parsed.joints.size() == 2 * SKELFIT_JOINT_COUNT);
	// The same fit in-process: the circles sit where the picture's views put the library's joints (to the
	// 0.05 units of the one printed decimal), inside the viewBox with their radius of 3.2.
	skelfit_io::ObjMesh obj;
	REQUIRE(skelfit_io::read_obj_file(mesh.c_str(), obj, error));
	skelfit_test::Fit direct = skelfit_test::fit(obj.positions, obj.indices);
	REQUIRE(direct.status == SKELFIT_OK);
	skelfit_svg::Input input = svg_input(obj.positions, obj.indices, &direct.report, direct.joints, direct.count);
	skelfit_svg::Picture picture = skelfit_svg::render(input);
	for (int v = 0; v < 2; v++) {
		const skelfit_svg::View& view = v == 0 ? picture.front : picture.side;
		for (int32_t i = 0; i < SKELFIT_JOINT_COUNT; i++) {
			const SvgJoint& j = parsed.joints[size_t(v * SKELFIT_JOINT_COUNT + i)];
			CAPTURE(v);
			CAPTURE(i);
			CHECK(j.name == skelfit_joint_name(i));
			CHECK(count(svg, std::string("<title>") + skelfit_joint_name(i) + ":") == 2);
			CHECK(std::fabs(j.cx - view.x(direct.joints[i].position)) <= 0.051);
			CHECK(std::fabs(j.cy - view.y(direct.joints[i].position)) <= 0.051);
			CHECK(j.cx >= 3.2);
			CHECK(j.cy >= 3.2);
			CHECK(j.cx <= parsed.view_box[2] - 3.2);
			CHECK(j.cy <= parsed.view_box[3] - 3.2);
		}
	}
	check_upright(parsed);
}

TEST_CASE("cli: --svg of a lying, turned mesh gives the same upright picture as the standing one") {
	TempDir dir;
	REQUIRE(!dir.path.empty());
	std::string standing = dir.file("standing.obj"), lying = dir.file("lying.obj");
	write_human(standing);
	// Up becomes +z (a quarter turn about x), then a turn of 40 degrees about z.
	double a = 40 * 3.14159265358979323846 / 180, c = std::cos(a), s = std::sin(a);
	double rotation[9] = {c, 0, -s, s, 0, c, 0, 1, 0};
	write_human(lying, rotation);
	std::string svg_standing = dir.file("standing.svg"), svg_lying = dir.file("lying.svg");
	Result a_run = run(dir, "'" + standing + "' --svg '" + svg_standing + "'");
	Result b_run = run(dir, "'" + lying + "' --svg '" + svg_lying + "'");
	REQUIRE(a_run.status == 0);
	REQUIRE(b_run.status == 0);
	ParsedSvg p = parse_svg(read_text(svg_standing)), q = parse_svg(read_text(svg_lying));
	REQUIRE(p.joints.size() == 2 * SKELFIT_JOINT_COUNT);
	REQUIRE(q.joints.size() == p.joints.size());
	check_upright(q);
	// The fit itself moves by float rounding under rotation (a few mm); the picture adds nothing to that:
	// within 6 SVG units (1% of the body height) for every joint in both views, and the same viewBox.
	for (size_t i = 0; i < p.joints.size(); i++) {
		CAPTURE(i);
		CHECK(std::fabs(p.joints[i].cx - q.joints[i].cx) <= 6.0);
		CHECK(std::fabs(p.joints[i].cy - q.joints[i].cy) <= 6.0);
	}
	CHECK(std::fabs(p.view_box[3] - q.view_box[3]) <= 1.0);
}

TEST_CASE("cli: --svg to an unwritable path exits 3 with one stderr line and nothing on stdout") {
	TempDir dir;
	REQUIRE(!dir.path.empty());
	std::string mesh = dir.file("human.obj");
	write_human(mesh);
	std::string bad = dir.path + "/no_such_folder/fit.svg";
	Result r = run(dir, "'" + mesh + "' --svg '" + bad + "'");
	check_failure(r, 3);
	CHECK(r.err.find(bad + ": cannot open for writing") != std::string::npos);
	// With -o the joints file is not written either.
	std::string joints = dir.file("fit.joints");
	Result o = run(dir, "'" + mesh + "' -o '" + joints + "' --svg '" + bad + "'");
	check_failure(o, 3);
	CHECK(!skelfit_test::file_exists(joints));
}

TEST_CASE("cli: a refused fit still writes --svg and -o .json with what was found, never -o .joints") {
	TempDir dir;
	REQUIRE(!dir.path.empty());
	std::string mesh = dir.write("t.obj", square_obj);
	std::string svg = dir.file("fit.svg"), json = dir.file("fit.json"), joints = dir.file("fit.joints");
	Result r = run(dir, "'" + mesh + "' --up +y --front +z --svg '" + svg + "' -o '" + json + "'");
	check_failure(r, 4);
	// The message names the stage and the next step.
	CHECK(r.err.find("(stage ") != std::string::npos);
	CHECK(r.err.find("see the picture") != std::string::npos);
	std::string picture = read_text(svg), text = read_text(json);
	CHECK(picture.find("<svg") != std::string::npos);
	CHECK(picture.find("refused (stage ") != std::string::npos);
	CHECK(text.find("\"status\": \"the mesh does not show the structure of a standing human\"") != std::string::npos);
	CHECK(text.find("\"failed_stage\": ") != std::string::npos);
	CHECK(text.find("\"joints\": [\n  ]") != std::string::npos);
	// Without hints the message suggests them; a .joints output is not written at all.
	Result q = run(dir, "'" + mesh + "' -o '" + joints + "'");
	check_failure(q, 4);
	CHECK(q.err.find("try --up and --front") != std::string::npos);
	CHECK(!skelfit_test::file_exists(joints));
}

TEST_CASE("svg: a sphere's silhouette covers pi r^2 in both views to within the grid's cell") {
	std::vector<float> positions;
	std::vector<uint32_t> indices;
	const double radius = 0.5;
	skelfit_test::append_sphere(positions, indices, 0.2, -0.1, 1.0, radius, 32, 64);
	skelfit_report report = z_up_report();
	skelfit_svg::Picture picture = skelfit_svg::render(svg_input(positions, indices, &report));
	const double pi = 3.14159265358979323846;
	for (const skelfit_svg::View* view : {&picture.front, &picture.side}) {
		const skelfit_svg::Grid& g = view->silhouette;
		// The diameter fills the 600-unit content height in 2-unit cells.
		CHECK(g.cell == doctest::Approx(2 * radius / 300).epsilon(0.01));
		double area = double(g.filled()) * g.cell * g.cell;
		// The 64-gon's area is 0.16% under the circle's; the cells along the rim add up to one cell each.
		CHECK(area >= 0.98 * pi * radius * radius);
		CHECK(area <= pi * radius * radius + 2 * pi * radius * 1.5 * g.cell);
		// The centre cell is filled, a corner cell is not.
		CHECK(g.at(g.width / 2, g.height / 2));
		CHECK(!g.at(1, 1));
	}
	CHECK(picture.svg.find("<path class=\"fill\" d=\"M") != std::string::npos);
	CHECK(picture.svg.find("<path class=\"outline\" d=\"M") != std::string::npos);
}

TEST_CASE("svg: a million-triangle mesh gives a picture under 2 MB, as small as a coarse mesh's") {
	skelfit_report report = z_up_report();
	std::vector<size_t> sizes, filled;
	for (int rings : {50, 500}) {
		std::vector<float> positions;
		std::vector<uint32_t> indices;
		skelfit_test::append_sphere(positions, indices, 0, 0, 0.3, 0.3, rings, 2 * rings);
		CAPTURE(indices.size() / 3);
		skelfit_svg::Picture picture = skelfit_svg::render(svg_input(positions, indices, &report));
		sizes.push_back(picture.svg.size());
		filled.push_back(picture.front.silhouette.filled());
	}
	CHECK(sizes[1] < 2000000);
	// Finer tessellation of the same sphere: within 5% in size and 1% in covered cells.
	CHECK(double(sizes[1]) == doctest::Approx(double(sizes[0])).epsilon(0.05));
	CHECK(double(filled[1]) == doctest::Approx(double(filled[0])).epsilon(0.01));
}

TEST_CASE("svg: the views follow the body frame, whatever the mesh axes") {
	// A box 0.4 wide (x = the person's left), 0.2 deep (y = their back), 1.0 high (z = up).
	std::vector<float> positions = {-0.2f, -0.1f, 0, 0.2f, -0.1f, 0, 0.2f, 0.1f, 0, -0.2f, 0.1f, 0,
	                                -0.2f, -0.1f, 1, 0.2f, -0.1f, 1, 0.2f, 0.1f, 1, -0.2f, 0.1f, 1};
	std::vector<uint32_t> indices = {0, 2, 1, 0, 3, 2, 4, 5, 6, 4, 6, 7, 0, 1, 5, 0, 5, 4,
	                                 1, 2, 6, 1, 6, 5, 2, 3, 7, 2, 7, 6, 3, 0, 4, 3, 4, 7};
	skelfit_report report = z_up_report();
	// All joints at the box's centre but three: high on the left, low at the front, and one not valid.
	std::vector<skelfit_joint> joints(SKELFIT_JOINT_COUNT);
	for (int32_t i = 0; i < SKELFIT_JOINT_COUNT; i++) {
		joints[size_t(i)].id = i;
		joints[size_t(i)].parent = skelfit_joint_parent(i);
		joints[size_t(i)].flags = SKELFIT_JOINT_FLAG_VALID | SKELFIT_JOINT_FLAG_FEATURE;
		joints[size_t(i)].position[2] = 0.5f;
	}
	float* high_left = joints[SKELFIT_JOINT_L_SHOULDER].position;
	high_left[0] = 0.15f;
	high_left[2] = 0.9f;
	float* low_front = joints[SKELFIT_JOINT_L_METATARSOPHALANGEAL].position;
	low_front[1] = -0.1f;
	low_front[2] = 0.0f;
	joints[SKELFIT_JOINT_R_ELBOW].flags = 0;
	joints[SKELFIT_JOINT_L_KNEE].flags = SKELFIT_JOINT_FLAG_VALID | SKELFIT_JOINT_FLAG_FALLBACK;
	skelfit_svg::Input input = svg_input(positions, indices, &report, joints.data(), uint32_t(joints.size()));
	input.title = "a<b>&\"c'\xff\x01";
	skelfit_svg::Picture picture = skelfit_svg::render(input);
	const skelfit_svg::View& front = picture.front;
	const skelfit_svg::View& side = picture.side;
	const float* centre = joints[0].position;
	// 600 units for the box's height of 1.0; +x to the right in front, -y to the right in side, +z up.
	CHECK(front.scale == doctest::Approx(600));
	CHECK(front.x(high_left) - front.x(centre) == doctest::Approx(0.15 * 600));
	CHECK(front.y(centre) - front.y(high_left) == doctest::Approx(0.4 * 600));
	CHECK(side.x(high_left) == doctest::Approx(side.x(centre)));
	CHECK(side.x(low_front) - side.x(centre) == doctest::Approx(0.1 * 600));
	CHECK(side.y(low_front) - side.y(centre) == doctest::Approx(0.5 * 600));
	// The box fills the grid: 0.4 x 1.0 in front, 0.2 x 1.0 from the side, in cells of 1/300.
	CHECK(double(front.silhouette.filled()) == doctest::Approx(0.4 * 300 * 300).epsilon(0.02));
	CHECK(double(side.silhouette.filled()) == doctest::Approx(0.2 * 300 * 300).epsilon(0.02));
	// One circle per valid joint and view, at those places, coloured by the flags.
	ParsedSvg parsed = parse_svg(picture.svg);
	REQUIRE(parsed.joints.size() == 2 * (SKELFIT_JOINT_COUNT - 1));
	CHECK(parsed.view_box[2] == doctest::Approx(picture.width).epsilon(0.001));
	CHECK(parsed.view_box[3] == doctest::Approx(picture.height).epsilon(0.001));
	for (const SvgJoint& j : parsed.joints) CHECK(j.name != "r_elbow");
	const SvgJoint& shoulder = parsed.joints[SKELFIT_JOINT_L_SHOULDER];
	CHECK(shoulder.name == "l_shoulder");
	CHECK(std::fabs(shoulder.cx - front.x(high_left)) <= 0.051);
	CHECK(std::fabs(shoulder.cy - front.y(high_left)) <= 0.051);
	CHECK(count(picture.svg, "<circle class=\"joint fallback\"") == 2);
	CHECK(count(picture.svg, "<circle class=\"joint feature\"") == 2 * (SKELFIT_JOINT_COUNT - 2));
	// The title is escaped: markup, a control character and a byte that is not UTF-8.
	CHECK(picture.svg.find("a&lt;b&gt;&amp;&quot;c&apos;?\?</text>") != std::string::npos);
	CHECK(picture.svg.find("<b>") == std::string::npos);
}

// [SECTION] The tool never destroys a file it did not create (issue 14, items 6 and 7)

namespace {

bool is_symlink(const std::string& path) {
	struct stat st;
	return lstat(path.c_str(), &st) == 0 && S_ISLNK(st.st_mode);
}

bool is_char_device(const std::string& path) {
	struct stat st;
	return lstat(path.c_str(), &st) == 0 && S_ISCHR(st.st_mode);
}

// Whether the tests run under AddressSanitizer, which cannot start under `ulimit -v`.
bool under_asan() {
#if defined(__SANITIZE_ADDRESS__)
	return true;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
	return true;
#endif
#endif
	return false;
}

} // namespace

TEST_CASE("cli: an output that is an input, by name, hard link or symbolic link, is refused with exit 2") {
	TempDir dir;
	REQUIRE(!dir.path.empty());
	std::string mesh = dir.file("human.obj");
	write_human(mesh);
	const std::string mesh_text = read_text(mesh);
	REQUIRE(mesh_text.size() > 100000);
	std::string rough_text = "humanoid_root 0 0.9 0\n";
	std::string rough = dir.write("rough.joints", rough_text);
	REQUIRE(link(mesh.c_str(), (dir.path + "/hard.joints").c_str()) == 0);
	REQUIRE(symlink(mesh.c_str(), (dir.path + "/soft.json").c_str()) == 0);
	std::string m = "'" + mesh + "'", d = "'" + dir.path + "/";
	// The arguments after the mesh, D standing for the folder. --svg over the mesh with a failing -o: the old
	// tool wrote the picture over the mesh, then removed it.
	const char* cases[] = {"-o Dhuman.obj'",    "-o Dhard.joints'",
	                       "-o Dsoft.json'",    "--svg Dhuman.obj' -o /nonexistent/fit.joints",
	                       "--svg Dsoft.json'", "-s Drough.joints' -o Drough.joints'"};
	for (const char* c : cases) {
		std::string arguments = m + " ";
		for (const char* p = c; *p; p++) arguments += *p == 'D' ? d : std::string(1, *p);
		CAPTURE(arguments);
		Result r = run(dir, arguments);
		check_failure(r, 2);
		CHECK(r.err.find("is the input") != std::string::npos);
		CHECK(read_text(mesh) == mesh_text);
		CHECK(read_text(rough) == rough_text);
		CHECK(is_symlink(dir.path + "/soft.json"));
	}
	// -o and --svg on one new file.
	Result same = run(dir, m + " -o " + d + "fit.json' --svg " + d + "fit.json'");
	check_failure(same, 2);
	CHECK(same.err.find("the same file") != std::string::npos);
	CHECK(!skelfit_test::file_exists(dir.path + "/fit.json"));
}

TEST_CASE("cli: a write that fails (ulimit -f) leaves the file and its link as they were: exit 3, no temporary") {
	TempDir dir;
	REQUIRE(!dir.path.empty());
	std::string mesh = dir.file("human.obj");
	write_human(mesh);
	std::string json = dir.file("fit.json");
	std::string m = "'" + mesh + "'";
	Result whole = run(dir, m + " -o '" + json + "'");
	REQUIRE(whole.status == 0);
	REQUIRE(read_text(json).size() > 16384); // beyond the limit below in dash's and bash's units alike
	const std::string old_text = "an older result\n";
	dir.write("fit.json", old_text);
	REQUIRE(symlink("fit.json", (dir.path + "/link.json").c_str()) == 0);
	std::vector<std::string> before = folder_names(dir.path);
	// 8 blocks: 4 KiB in dash (/bin/sh on Debian), 8 KiB in bash. The old tool died of SIGXFSZ (exit 153)
	// and left the file cut at the limit.
	const char* targets[] = {"fit.json", "link.json"};
	for (const char* target : targets) {
		CAPTURE(target);
		Result r = run(dir, m + " -o '" + dir.path + "/" + target + "'", "ulimit -f 8;");
		check_failure(r, 3);
		CHECK(r.err == "skelfit: " + dir.path + "/" + target + ": cannot write: File too large\n");
		CHECK(read_text(json) == old_text);
		CHECK(is_symlink(dir.path + "/link.json"));
		CHECK(folder_names(dir.path) == before);
	}
	// A picture that cannot be written leaves the joints file untouched too.
	Result svg = run(dir, m + " -o '" + json + "' --svg '" + dir.path + "/fit.svg'", "ulimit -f 8;");
	check_failure(svg, 3);
	CHECK(read_text(json) == old_text);
	CHECK(folder_names(dir.path) == before);
}

TEST_CASE("cli: a device as -o is written in place and never removed: /dev/null, a link to /dev/full") {
	TempDir dir;
	REQUIRE(!dir.path.empty());
	std::string mesh = dir.file("human.obj");
	write_human(mesh);
	Result null = run(dir, "'" + mesh + "' -o /dev/null");
	CHECK(null.status == 0);
	CHECK(null.out.empty());
	CHECK(is_char_device("/dev/null"));
	// The old tool removed the link after the failed write (the device itself as root, given directly).
	std::string link = dir.path + "/full.joints";
	REQUIRE(symlink("/dev/full", link.c_str()) == 0);
	Result full = run(dir, "'" + mesh + "' -o '" + link + "'");
	check_failure(full, 3);
	CHECK(full.err == "skelfit: " + link + ": cannot write: No space left on device\n");
	CHECK(is_symlink(link));
	CHECK(is_char_device("/dev/full"));
}

TEST_CASE("cli: as root, a failing write to a device node of the test's own leaves the node") {
	TempDir dir;
	REQUIRE(!dir.path.empty());
	std::string node = dir.path + "/full";
	if (geteuid() != 0 || mknod(node.c_str(), S_IFCHR | 0666, makedev(1, 7)) != 0) {
		MESSAGE("skipped: not root (mknod of a /dev/full node is for root)");
		return;
	}
	int fd = open(node.c_str(), O_WRONLY);
	if (fd < 0) {
		MESSAGE("skipped: /tmp does not allow device nodes (nodev)");
		return;
	}
	close(fd);
	std::string mesh = dir.file("human.obj");
	write_human(mesh);
	Result r = run(dir, "'" + mesh + "' -o '" + node + "'");
	check_failure(r, 3);
	CHECK(r.err == "skelfit: " + node + ": cannot write: No space left on device\n");
	CHECK(is_char_device(node));
}

TEST_CASE("cli: -o /dev/stdout writes to stdout, appending where stdout is a file opened to append") {
	TempDir dir;
	REQUIRE(!dir.path.empty());
	std::string mesh = dir.file("human.obj");
	write_human(mesh);
	Result plain = run(dir, "'" + mesh + "'");
	REQUIRE(plain.status == 0);
	std::string log = dir.write("log.txt", "kept\n"), err = dir.file("err.txt");
	std::string command =
	    std::string("'") + SKELFIT_TOOL + "' '" + mesh + "' -o /dev/stdout >>'" + log + "' 2>'" + err + "'";
	int raw = std::system(command.c_str());
	CHECK((raw != -1 && WIFEXITED(raw) && WEXITSTATUS(raw) == 0));
	CHECK(read_text(log) == "kept\n" + plain.out); // the old tool truncated the file
	CHECK(read_text(err).empty());
}

TEST_CASE("cli: -o through a symbolic link replaces what it leads to, keeping the link and the mode") {
	TempDir dir;
	REQUIRE(!dir.path.empty());
	std::string mesh = dir.file("human.obj");
	write_human(mesh);
	Result plain = run(dir, "'" + mesh + "'");
	REQUIRE(plain.status == 0);
	std::string real = dir.write("real.joints", "old\n"), link = dir.path + "/link.joints";
	REQUIRE(chmod(real.c_str(), 0640) == 0);
	REQUIRE(symlink("real.joints", link.c_str()) == 0);
	Result r = run(dir, "'" + mesh + "' -o '" + link + "'");
	CHECK(r.status == 0);
	CHECK(is_symlink(link));
	CHECK(read_text(real) == plain.out);
	struct stat st;
	REQUIRE(stat(real.c_str(), &st) == 0);
	CHECK((st.st_mode & 0777) == 0640);
	// A new file gets 0666 less the umask, as any file the shell creates.
	std::string fresh = dir.path + "/fresh.joints";
	CHECK(run(dir, "'" + mesh + "' -o '" + fresh + "'").status == 0);
	mode_t mask = umask(0);
	umask(mask);
	REQUIRE(stat(fresh.c_str(), &st) == 0);
	CHECK((st.st_mode & 0777) == (0666 & ~mask));
	// A link that leads nowhere is refused; the old tool created the file it names.
	std::string dangling = dir.path + "/dangling.joints";
	REQUIRE(symlink("nowhere.joints", dangling.c_str()) == 0);
	Result d = run(dir, "'" + mesh + "' -o '" + dangling + "'");
	check_failure(d, 3);
	CHECK(d.err.find("a symbolic link that leads nowhere") != std::string::npos);
	CHECK(!skelfit_test::file_exists(dir.path + "/nowhere.joints"));
}

// [SECTION] Meshes the reader refuses (issue 14, item 8)

TEST_CASE("cli: a mesh or skeleton that is not a regular file (/dev/zero, a FIFO, a folder) is refused at once") {
	TempDir dir;
	REQUIRE(!dir.path.empty());
	std::string fifo = dir.path + "/pipe.obj";
	REQUIRE(mkfifo(fifo.c_str(), 0600) == 0);
	std::string mesh = dir.write("t.obj", square_obj);
	// The old tool read /dev/zero until memory ran out and waited for a writer on the FIFO: `timeout` ends it.
	const std::string inputs[] = {"/dev/zero", fifo};
	for (const std::string& input : inputs) {
		CAPTURE(input);
		Result r = run(dir, "'" + input + "'", "timeout 10");
		check_failure(r, 3);
		CHECK(r.err == "skelfit: " + input + ": not a regular file (a device, a FIFO or a socket)\n");
		Result s = run(dir, "'" + mesh + "' -s '" + input + "'", "timeout 10");
		check_failure(s, 3);
		CHECK(s.err == "skelfit: " + input + ": not a regular file (a device, a FIFO or a socket)\n");
	}
	Result folder = run(dir, "'" + dir.path + "'", "timeout 10");
	check_failure(folder, 3);
	CHECK(folder.err == "skelfit: " + dir.path + ": is a directory, not a file\n");
}

TEST_CASE("cli: a mesh file over the size limit is refused without reading it") {
	TempDir dir;
	REQUIRE(!dir.path.empty());
	// A sparse file one byte over the limit: no disk space, and the old tool would have read 8 GiB of zeros.
	std::string big = dir.file("big.obj");
	int fd = open(big.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0600);
	REQUIRE(fd >= 0);
	bool sized = ftruncate(fd, off_t(skelfit_io::max_obj_file_bytes + 1)) == 0;
	close(fd);
	REQUIRE(sized);
	Result r = run(dir, "'" + big + "'", "timeout 10");
	check_failure(r, 3);
	CHECK(r.err == "skelfit: " + big + ": larger than the limit of 8192 MiB\n");
}

TEST_CASE("cli: running out of memory while reading the mesh is reported: 'out of memory reading MESH', exit 3") {
	if (under_asan()) {
		MESSAGE("skipped: AddressSanitizer cannot run under ulimit -v");
		return;
	}
	TempDir dir;
	REQUIRE(!dir.path.empty());
	// 6 million triangles need 72 MB of indices, beyond a 64 MiB address space (the tool itself needs under 8).
	std::string text = "v 0 0 0\nv 1 0 0\nv 0 1 0\n";
	text.reserve(text.size() + 6000000 * 8);
	for (int i = 0; i < 6000000; i++) text += "f 1 2 3\n";
	std::string mesh = dir.write("faces.obj", text);
	text = std::string();
	// The old tool aborted on an uncaught std::bad_alloc (exit 134, no message).
	Result r = run(dir, "'" + mesh + "'", "ulimit -v 65536;");
	check_failure(r, 3);
	CHECK(r.err == "skelfit: out of memory reading " + mesh + "\n");
}

// [SECTION] Smaller edges (issue 14, item 9)

TEST_CASE("cli: -o '' and an -o without .joints or .json are usage errors naming the extensions") {
	TempDir dir;
	REQUIRE(!dir.path.empty());
	std::string mesh = dir.write("t.obj", square_obj);
	// The old tool wrote to stdout for -o "" and .joints text into any other name.
	Result empty = run(dir, "'" + mesh + "' -o ''");
	check_failure(empty, 2);
	CHECK(empty.err == "skelfit: -o needs a file name\n");
	check_failure(run(dir, "'" + mesh + "' --output="), 2);
	const char* names[][2] = {
	    {"fit.txt", "unknown extension '.txt'"}, {"fit", "no extension"}, {"a.b/fit", "no extension"}};
	for (const auto& n : names) {
		std::string out = dir.path + "/" + n[0];
		CAPTURE(out);
		Result r = run(dir, "'" + mesh + "' -o '" + out + "'");
		check_failure(r, 2);
		CHECK(r.err == "skelfit: -o " + out + ": " + n[1] + " (use .joints, .json, or .bvh with -s FILE.bvh)\n");
		CHECK(!skelfit_test::file_exists(out));
	}
}

TEST_CASE("cli: a hint too short to normalise and nearly parallel hints are usage errors, exit 2") {
	TempDir dir;
	REQUIRE(!dir.path.empty());
	std::string mesh = dir.write("t.obj", square_obj);
	// The library refuses these (SKELFIT_ERROR_INVALID_OPTIONS); the old tool let them through to exit 4.
	const char* hints[][2] = {{"--up 1e-30,0,0", "--up is too short"},
	                          {"--front=0,0,-1e-25", "--front is too short"},
	                          {"--up 0,1,0 --front 0.0001,1,0", "parallel"},
	                          {"--up 0,1,0 --front 0.01,-1,0", "parallel"}};
	for (const auto& h : hints) {
		CAPTURE(h[0]);
		Result r = run(dir, "'" + mesh + "' " + h[0]);
		check_failure(r, 2);
		CHECK(r.err.find(h[1]) != std::string::npos);
	}
	// Two degrees apart is a hint like any other: the fit of a triangle fails (exit 4), not the arguments.
	check_failure(run(dir, "'" + mesh + "' --up 0,1,0 --front 0.035,1,0"), 4);
}

TEST_CASE("cli: a file name with a newline or a terminal escape is printed escaped, the message one line") {
	TempDir dir;
	REQUIRE(!dir.path.empty());
	std::string name = dir.path + "/a\nb\x1b[31m.obj";
	Result r = run(dir, "'" + name + "'");
	check_failure(r, 3); // one line on stderr: the old tool printed two
	CHECK(r.err == "skelfit: " + dir.path + "/a\\nb\\x1b[31m.obj: cannot open: No such file or directory\n");
	// In the .joints header comment too, so that the file reads back.
	std::string mesh = dir.file("human\n.obj");
	write_human(mesh);
	Result ok = run(dir, "'" + mesh + "'");
	REQUIRE(ok.status == 0);
	std::vector<skelfit_io::NamedJoint> joints;
	std::string error;
	CHECK(skelfit_io::parse_joints(ok.out.data(), ok.out.size(), "stdout", joints, error));
	CHECK(joints.size() == SKELFIT_JOINT_COUNT);
}

// [SECTION] make test's summary (issue 14, item 18)

TEST_CASE("run_tests.sh: cases that skip themselves count as skipped, not passed, on the line before the last") {
	REQUIRE(skelfit_test::file_exists("tests/run_tests.sh")); // the tests run from the repository root
	TempDir dir;
	REQUIRE(!dir.path.empty());
	// A build folder of two stand-in suites printing doctest's output: three cases skip for want of the data
	// (one of them fails as well, so it stays failed), one skips for another reason. "sanitize" in the name
	// leaves the ctypes test out.
	std::string build = dir.path + "/fake_sanitize";
	REQUIRE(mkdir(build.c_str(), 0700) == 0);
	auto suite = [&](const char* name, const std::string& output) {
		std::string path = build + "/" + name;
		FILE* f = fopen(path.c_str(), "w");
		REQUIRE(f != nullptr);
		fprintf(f, "#!/bin/sh\ncat <<'END'\n%sEND\n", output.c_str());
		fclose(f);
		REQUIRE(chmod(path.c_str(), 0700) == 0);
	};
	auto case_text = [](const char* name, const char* message) {
		return std::string("===============================================================================\n"
		                   "tests/x.cpp:1:\nTEST CASE:  ") +
		       name + "\n\ntests/x.cpp:2: " + message + "\n\n";
	};
	suite(
	    "skelfit_internal_tests",
	    "[doctest] test cases: 5 | 5 passed | 0 failed | 0 skipped\n[doctest] assertions: 9 | 9 passed | 0 failed |\n");
	suite("skelfit_tests", case_text("corpus: a", "MESSAGE: skipped: ../shared/data is absent (corpus)") +
	                           case_text("corpus: b", "MESSAGE: skipped: ../shared/data is absent (corpus)") +
	                           case_text("limbs: c", "MESSAGE: skipped: ../shared/data is absent") +
	                           case_text("limbs: c", "ERROR: CHECK( 1 == 2 ) is NOT correct!") +
	                           case_text("cli: d", "MESSAGE: skipped: not root") +
	                           "[doctest] test cases: 10 | 9 passed | 1 failed | 0 skipped\n"
	                           "[doctest] assertions: 30 | 29 passed | 1 failed |\n");
	std::string log = dir.path + "/log.txt";
	std::string command = "sh tests/run_tests.sh '" + build + "' >'" + log + "' 2>&1";
	int raw = std::system(command.c_str());
	CHECK((raw != -1 && WIFEXITED(raw) && WEXITSTATUS(raw) == 1)); // a case failed
	std::string text = read_text(log);
	size_t last = text.rfind('\n', text.size() - 2), before = text.rfind('\n', last - 1);
	REQUIRE(before != std::string::npos);
	// 5 + 9 passed less the 3 that only skipped; the old script counted them as passed: "14 passed, 1 failed".
	CHECK(text.substr(last + 1) == "11 passed, 1 failed\n");
	CHECK(text.substr(before + 1, last - before) ==
	      "2 skipped (no ../shared/data), 1 skipped otherwise (see their 'skipped:' messages)\n");
}

TEST_CASE(
    "cli: -s SKELETON.joints writes that skeleton adapted: its names, order and parents, the library's positions") {
	TempDir dir;
	REQUIRE(!dir.path.empty());
	std::string mesh = dir.file("human.obj");
	skelfit_synth::Params params;
	params.target_triangles = 12000;
	skelfit_synth::Human human = skelfit_synth::generate(params);
	(void)skelfit_synth::write_obj(human, mesh.c_str());
	// A Mixamo-named rig in centimetres at the origin, parents after children in the file, from the body's joints.
	auto cm = [&](const char* name) {
		const skelfit_synth::Joint* j = human.find(name);
		REQUIRE(j != nullptr);
		char text[96];
		snprintf(text, sizeof(text), "%.4f %.4f %.4f", j->position[0] * 100, j->position[1] * 100 + 50,
		         j->position[2] * 100);
		return std::string(text);
	};
	std::string rig = "# a rig\n"
	                  "mixamorig:LeftHand " +
	                  cm("l_radiocarpal") +
	                  " mixamorig:LeftForeArm\n"
	                  "mixamorig:Hips " +
	                  cm("humanoid_root") +
	                  "\n"
	                  "mixamorig:Spine " +
	                  cm("vl2") +
	                  " mixamorig:Hips\n"
	                  "mixamorig:Neck " +
	                  cm("vc7") +
	                  " mixamorig:Spine\n"
	                  "mixamorig:Head " +
	                  cm("skullbase") +
	                  " mixamorig:Neck\n"
	                  "mixamorig:LeftShoulder " +
	                  cm("l_sternoclavicular") +
	                  " mixamorig:Spine\n"
	                  "mixamorig:LeftArm " +
	                  cm("l_shoulder") +
	                  " mixamorig:LeftShoulder\n"
	                  "mixamorig:LeftForeArm " +
	                  cm("l_elbow") +
	                  " mixamorig:LeftArm\n"
	                  "mixamorig:RightShoulder " +
	                  cm("r_sternoclavicular") +
	                  " mixamorig:Spine\n"
	                  "mixamorig:RightArm " +
	                  cm("r_shoulder") +
	                  " mixamorig:RightShoulder\n"
	                  "mixamorig:LeftUpLeg " +
	                  cm("l_hip") +
	                  " mixamorig:Hips\n"
	                  "mixamorig:LeftLeg " +
	                  cm("l_knee") +
	                  " mixamorig:LeftUpLeg\n"
	                  "mixamorig:RightUpLeg " +
	                  cm("r_hip") +
	                  " mixamorig:Hips\n"
	                  "mixamorig:RightLeg " +
	                  cm("r_knee") +
	                  " mixamorig:RightUpLeg\n"
	                  "prop " +
	                  cm("l_radiocarpal") + " mixamorig:LeftHand\n";
	std::string skeleton = dir.write("rig.joints", rig);
	Result r = run(dir, "'" + mesh + "' -s '" + skeleton + "'");
	REQUIRE(r.status == 0);
	std::vector<skelfit_io::NamedJoint> out, in;
	std::string error;
	REQUIRE(skelfit_io::parse_joints(r.out.data(), r.out.size(), "stdout", out, error));
	REQUIRE(skelfit_io::parse_joints(rig.data(), rig.size(), "rig", in, error));
	REQUIRE(out.size() == in.size());
	skelfit_io::ObjMesh obj;
	REQUIRE(skelfit_io::read_obj_file(mesh.c_str(), obj, error));
	skelfit_test::Fit direct = skelfit_test::fit(obj.positions, obj.indices);
	REQUIRE(direct.status == SKELFIT_OK);
	std::map<std::string, int32_t> role = {{"mixamorig:LeftHand", SKELFIT_JOINT_L_RADIOCARPAL},
	                                       {"mixamorig:Hips", SKELFIT_JOINT_HUMANOID_ROOT},
	                                       {"mixamorig:Neck", SKELFIT_JOINT_VC7},
	                                       {"mixamorig:Head", SKELFIT_JOINT_SKULLBASE},
	                                       {"mixamorig:LeftShoulder", SKELFIT_JOINT_L_STERNOCLAVICULAR},
	                                       {"mixamorig:LeftArm", SKELFIT_JOINT_L_SHOULDER},
	                                       {"mixamorig:LeftForeArm", SKELFIT_JOINT_L_ELBOW},
	                                       {"mixamorig:RightArm", SKELFIT_JOINT_R_SHOULDER},
	                                       {"mixamorig:LeftLeg", SKELFIT_JOINT_L_KNEE}};
	for (size_t i = 0; i < in.size(); i++) {
		CAPTURE(in[i].name);
		CHECK(out[i].name == in[i].name);
		CHECK(out[i].parent == in[i].parent);
		auto it = role.find(in[i].name);
		if (it != role.end())
			for (int k = 0; k < 3; k++) CHECK(float(out[i].position[k]) == direct.joints[it->second].position[k]);
	}
	// The held prop moves with the hand: at the fitted wrist, as it was at the given one.
	for (int k = 0; k < 3; k++)
		CHECK(out.back().position[k] ==
		      doctest::Approx(direct.joints[SKELFIT_JOINT_L_RADIOCARPAL].position[k]).epsilon(1e-5));
	CHECK(r.out.find("(Mixamo names)") != std::string::npos);
	// JSON: the convention, and per joint the role and how it was placed.
	std::string json_path = dir.file("rig.json");
	Result j = run(dir, "'" + mesh + "' -s '" + skeleton + "' -o '" + json_path + "'");
	REQUIRE(j.status == 0);
	std::string json = read_text(json_path);
	CHECK(json.find("\"convention\": \"Mixamo\"") != std::string::npos);
	CHECK(json.find(
	          "{\"name\": \"mixamorig:LeftArm\", \"parent\": \"mixamorig:LeftShoulder\", \"role\": \"l_shoulder\"") !=
	      std::string::npos);
	CHECK(json.find("{\"name\": \"prop\", \"parent\": \"mixamorig:LeftHand\", \"role\": \"none\"") !=
	      std::string::npos);
	CHECK(json.find("\"placed\": \"rigid\"") != std::string::npos);
	// The JSON's positions read back are the .joints output's, joint for joint, exactly (9 significant digits).
	size_t at = json.find("\"joints\": [");
	REQUIRE(at != std::string::npos);
	for (size_t i = 0; i < out.size(); i++) {
		CAPTURE(out[i].name);
		at = json.find("\"position\": [", at);
		REQUIRE(at != std::string::npos);
		at += 13;
		for (int k = 0; k < 3; k++) {
			char* end = nullptr;
			double v = std::strtod(json.c_str() + at, &end);
			CHECK(float(v) == float(out[i].position[k]));
			at = size_t(end - json.c_str()) + 1;
		}
	}
	// --names: the caller's table comes first; its errors name the line.
	std::string table = dir.write("names.txt", "# mine\nprop l_radiocarpal\nmixamorig:LeftHand none\n");
	Result t = run(dir, "'" + mesh + "' -s '" + skeleton + "' --names '" + table + "' -o '" + json_path + "'");
	REQUIRE(t.status == 0);
	CHECK(read_text(json_path).find(
	          "{\"name\": \"prop\", \"parent\": \"mixamorig:LeftHand\", \"role\": \"l_radiocarpal\"") !=
	      std::string::npos);
	std::string bad = dir.write("bad.txt", "prop l_hand\n");
	Result b = run(dir, "'" + mesh + "' -s '" + skeleton + "' --names '" + bad + "'");
	check_failure(b, 3);
	CHECK(b.err ==
	      "skelfit: " + bad + ":1: unknown role 'l_hand' (an H-Anim joint name such as l_hip, spine or none)\n");
	Result alone = run(dir, "'" + mesh + "' --names '" + table + "'");
	check_failure(alone, 2);
	// A skeleton with no joint that has a role cannot be adapted: an input error, with the reason.
	std::string nothing = dir.write("nothing.joints", "a 0 0 0\nb 0 1 0 a\n");
	Result n = run(dir, "'" + mesh + "' -s '" + nothing + "'");
	check_failure(n, 3);
	CHECK(n.err.find("cannot adapt this skeleton") != std::string::npos);
}

TEST_CASE("cli: batch mode (-j N, several meshes, -o FOLDER) writes the same bytes as one run per mesh") {
	TempDir dir;
	REQUIRE(!dir.path.empty());
	std::vector<std::string> meshes;
	for (int k = 0; k < 4; k++) {
		skelfit_synth::Params p;
		p.target_triangles = 6000 + 2000 * k;
		p.girth = 0.9 + 0.1 * k;
		skelfit_synth::Human h = skelfit_synth::generate(p);
		std::string path = dir.file("body" + std::to_string(k) + ".obj");
		(void)skelfit_synth::write_obj(h, path.c_str());
		meshes.push_back(path);
	}
	std::string square = dir.write("square.obj", square_obj);
	std::string all;
	for (const std::string& m : meshes) all += " '" + m + "'";
	REQUIRE(mkdir(dir.file("one").c_str(), 0700) == 0);
	REQUIRE(mkdir(dir.file("two").c_str(), 0700) == 0);
	Result a = run(dir, "-j 1" + all + " -o '" + dir.file("one") + "'");
	Result b = run(dir, "-j 2" + all + " '" + square + "' -o '" + dir.file("two") + "' --format json");
	CHECK(a.status == 0);
	CHECK(a.out.empty());
	CHECK(a.err.empty());
	// The square is no human: its run fails (exit 4, its one line), the others are written.
	CHECK(b.status == 4);
	CHECK(b.err_lines() == 1);
	CHECK(b.err.find("square.obj") != std::string::npos);
	for (int k = 0; k < 4; k++) {
		CAPTURE(k);
		std::string name = "body" + std::to_string(k);
		Result single = run(dir, "'" + meshes[size_t(k)] + "'");
		REQUIRE(single.status == 0);
		CHECK(read_text(dir.file("one/" + name + ".joints")) == single.out);
		std::string json = dir.file("single.json");
		Result sj = run(dir, "'" + meshes[size_t(k)] + "' -o '" + json + "'");
		REQUIRE(sj.status == 0);
		CHECK(read_text(dir.file("two/" + name + ".json")) == read_text(json));
	}
	// A refusal's JSON is written, as in a single run: its status, no joints.
	CHECK(read_text(dir.file("two/square.json")).find("\"failed_stage\"") != std::string::npos);
	// Usage errors: no folder, two meshes with one name, a bad -j or --format.
	check_failure(run(dir, "-j 2" + all), 2);
	check_failure(run(dir, all + " '" + meshes[0] + "' -o '" + dir.file("one") + "'"), 2);
	check_failure(run(dir, "-j 0" + all + " -o '" + dir.file("one") + "'"), 2);
	check_failure(run(dir, "-j 2" + all + " -o '" + dir.file("one") + "' --format obj"), 2);
}

TEST_CASE("cli data: --svg of every character ends (a label a rounded line below another moved forever)") {
	std::string data = skelfit_test::data_dir();
	if (data.empty()) {
		MESSAGE("skipped: ../shared/data is absent (characters)");
		return;
	}
	TempDir dir;
	REQUIRE(!dir.path.empty());
	// umm_adventurer without hints: its occipital label landed 8.99999999999998 px below another, and the label
	// placement set it to that same height again and again.
	std::string mesh = data + "/characters/umm_adventurer.obj", svg = dir.file("a.svg");
	Result r = run(dir, "'" + mesh + "' --svg '" + svg + "' -o /dev/null", "timeout 30");
	CHECK(r.status == 0);
	CHECK(read_text(svg).find("</svg>") != std::string::npos);
}
