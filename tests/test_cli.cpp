// The command-line tool build/skelfit (SKELFIT_TOOL): exit statuses, the one-line error contract, empty stdout
// on failure, and .joints output that reads back and equals the library's own result.
#include <doctest/doctest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "examples/obj_io.hpp"
#include "tests/synth.hpp"
#include "tests/test_util.hpp"

#ifndef SKELFIT_TOOL
#define SKELFIT_TOOL "build/skelfit"
#endif

namespace {

// A fresh folder under /tmp, removed with the files written through it.
struct TempDir {
	std::string path;
	std::vector<std::string> files;
	TempDir() {
		char name[] = "/tmp/skelfit_cli_XXXXXX";
		if (mkdtemp(name)) path = name;
	}
	~TempDir() {
		for (const std::string& f : files) remove(f.c_str());
		if (!path.empty()) rmdir(path.c_str());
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

// Runs the tool with the given (already shell-safe) arguments, capturing stdout and stderr.
Result run(TempDir& dir, const std::string& arguments) {
	std::string out = dir.file("stdout.txt"), err = dir.file("stderr.txt");
	std::string command = std::string("'") + SKELFIT_TOOL + "' " + arguments + " >'" + out + "' 2>'" + err + "'";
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

const char* const triangle_obj = "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";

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
	std::string mesh = dir.write("t.obj", triangle_obj);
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

TEST_CASE("cli: .bvh and .json files and --svg are refused as not supported yet, exit 2") {
	TempDir dir;
	REQUIRE(!dir.path.empty());
	std::string mesh = dir.write("t.obj", triangle_obj);
	const char* arguments[] = {"-s rough.bvh", "-o out.bvh", "-o out.json", "--svg out.svg"};
	for (const char* a : arguments) {
		CAPTURE(a);
		Result r = run(dir, "'" + mesh + "' " + a);
		check_failure(r, 2);
		CHECK(r.err.find("not supported yet") != std::string::npos);
	}
}

TEST_CASE("cli: a bad rough skeleton is an input error with exit 3") {
	TempDir dir;
	REQUIRE(!dir.path.empty());
	std::string mesh = dir.write("t.obj", triangle_obj);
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
	std::string mesh = dir.write("t.obj", triangle_obj);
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
	// --report goes to stderr only.
	Result report = run(dir, "'" + mesh + "' --report");
	CHECK(report.status == 0);
	CHECK(report.out == r.out);
	CHECK(report.err.find("frame:") != std::string::npos);
}
