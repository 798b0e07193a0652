// The file formats of the tools (examples/obj_io.hpp): OBJ meshes, .joints skeletons, axis arguments.
#include <doctest/doctest.h>
#include <unistd.h>

#include <algorithm>
#include <clocale>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "examples/decimate.hpp"
#include "examples/obj_io.hpp"
#include "examples/svg.hpp"
#include "tests/test_util.hpp"

namespace {

struct Parsed {
	bool ok = false;
	skelfit_io::ObjMesh mesh;
	std::string error;
};

Parsed parse(const std::string& text, const char* name = "t.obj") {
	Parsed p;
	p.ok = skelfit_io::parse_obj(text.data(), text.size(), name, p.mesh, p.error);
	return p;
}

std::vector<uint32_t> ids(std::initializer_list<uint32_t> list) {
	return std::vector<uint32_t>(list);
}

const char* const unit_square = "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\n";

} // namespace

TEST_CASE("obj: plain v and f lines give positions and 0-based triangle indices") {
	Parsed p = parse("v 0 0 0\nv 1.5 -2 3.25\nv -0.5 0.125 1e2\nf 1 2 3\n");
	REQUIRE(p.ok);
	REQUIRE(p.mesh.positions.size() == 9);
	CHECK(p.mesh.positions[3] == 1.5f);
	CHECK(p.mesh.positions[4] == -2.0f);
	CHECK(p.mesh.positions[5] == 3.25f);
	CHECK(p.mesh.positions[6] == -0.5f);
	CHECK(p.mesh.positions[7] == 0.125f);
	CHECK(p.mesh.positions[8] == 100.0f);
	CHECK(p.mesh.indices == ids({0, 1, 2}));
	CHECK(p.mesh.polygons == 1);
}

TEST_CASE("obj: v/t, v//n and v/t/n references all give the vertex index") {
	std::string faces = "f 1/1 2/2 3/3\nf 1//1 3//1 4//1\nf 4/3/1 3/2/1 2/1/1\nf 2/1/ 3/2/ 4/3/\n";
	std::string text = std::string(unit_square) + "vt 0 0\nvt 1 0\nvt 1 1\nvn 0 0 1\n" + faces;
	Parsed p = parse(text);
	REQUIRE(p.ok);
	CHECK(p.mesh.indices == ids({0, 1, 2, 0, 2, 3, 3, 2, 1, 1, 2, 3}));
	CHECK(p.mesh.polygons == 4);
}

TEST_CASE("obj: negative indices refer back from the last vertex read so far") {
	// -1 is the newest vertex at the time of the face, not at the end of the file.
	Parsed p = parse("v 0 0 0\nv 1 0 0\nv 1 1 0\nf -3 -2 -1\nv 0 1 0\nf -4 -2 -1\nf -1/1/1 -2//1 1\n");
	REQUIRE(p.ok);
	CHECK(p.mesh.indices == ids({0, 1, 2, 0, 2, 3, 3, 2, 0}));
}

TEST_CASE("obj: polygons with more than three vertices are fanned from their first vertex") {
	std::string text = std::string(unit_square) + "v 0.5 1.5 0\nf 1 2 3 4\nf 1 2 3 5 4\n";
	Parsed p = parse(text);
	REQUIRE(p.ok);
	CHECK(p.mesh.polygons == 2);
	REQUIRE(p.mesh.indices.size() == 3 * (2 + 3));
	CHECK(p.mesh.indices == ids({0, 1, 2, 0, 2, 3, 0, 1, 2, 0, 2, 4, 0, 4, 3}));
}

TEST_CASE("obj: CRLF line ends, tabs, blank lines and a missing final newline are accepted") {
	Parsed p = parse("v\t0 0 0\r\n\r\n   \r\nv 1\t0\t0\r\n\t v 0 1 0  \r\n\r\nf 1 2 3\t\r\nf 3 2 1");
	REQUIRE(p.ok);
	REQUIRE(p.mesh.positions.size() == 9);
	CHECK(p.mesh.positions[3] == 1.0f);
	CHECK(p.mesh.positions[7] == 1.0f);
	CHECK(p.mesh.indices == ids({0, 1, 2, 2, 1, 0}));
}

TEST_CASE("obj: comments and the keywords o g s usemtl mtllib vt vn vp l p and unknown ones are ignored") {
	std::string text = "# a comment\nmtllib body.mtl\no body\ng skin\ns 1\nusemtl skin\n" + std::string(unit_square) +
	                   "vt 0.5 0.5\nvn 0 0 1\nvp 0.2 0.3\nl 1 2\np 3\ncstype bezier\ns off\n"
	                   "# f 9 9 9\nf 1 2 3 # trailing comment\n";
	Parsed p = parse(text);
	REQUIRE(p.ok);
	CHECK(p.mesh.positions.size() == 12);
	CHECK(p.mesh.indices == ids({0, 1, 2}));
	CHECK(p.mesh.polygons == 1);
}

TEST_CASE("obj: components after x y z (w, vertex colours) are ignored") {
	Parsed p = parse("v 1 2 3 1.0\nv 4 5 6 0.9 0.1 0.2\nv 7 8 9 0.5 0.5 0.5 1\nf 1 2 3\n");
	REQUIRE(p.ok);
	REQUIRE(p.mesh.positions.size() == 9);
	for (int i = 0; i < 9; i++) CHECK(p.mesh.positions[size_t(i)] == float(i + 1));
}

TEST_CASE("obj: a positive index may refer to a vertex defined further down") {
	Parsed p = parse("f 1 2 3\nv 0 0 0\nv 1 0 0\nv 0 1 0\n");
	REQUIRE(p.ok);
	CHECK(p.mesh.indices == ids({0, 1, 2}));
}

TEST_CASE("obj: a face with fewer than 3 vertices is an error naming file and line") {
	Parsed p = parse(std::string(unit_square) + "f 1 2 3\n\nf 1 2\n", "body.obj");
	CHECK_FALSE(p.ok);
	CHECK(p.error == "body.obj:7: face has 2 vertices, needs at least 3");
	Parsed empty = parse(std::string(unit_square) + "f\n", "body.obj");
	CHECK_FALSE(empty.ok);
	CHECK(empty.error.find("body.obj:5: face has 0 vertices") == 0);
}

TEST_CASE("obj: index 0 is an error with its line number") {
	Parsed p = parse(std::string(unit_square) + "# comment\nf 0 1 2\n", "m.obj");
	CHECK_FALSE(p.ok);
	CHECK(p.error.find("m.obj:6: vertex index 0") == 0);
	Parsed q = parse(std::string(unit_square) + "f 1/1 0/2 2/3\n", "m.obj");
	CHECK_FALSE(q.ok);
	CHECK(q.error.find("m.obj:5: vertex index 0") == 0);
}

TEST_CASE("obj: indices out of range are errors at the face's line, negatives resolved first") {
	// Positive: checked once the whole file is read, reported at the face.
	Parsed p = parse(std::string(unit_square) + "f 1 2 3\nf 1 2 5\nv 9 9 9\nf 1 2 9\n", "m.obj");
	CHECK_FALSE(p.ok);
	CHECK(p.error == "m.obj:8: vertex index 9 out of range (5 vertices)");
	// Negative: -5 with 4 vertices so far reaches before the first vertex.
	Parsed q = parse(std::string(unit_square) + "f -1 -2 -5\n", "m.obj");
	CHECK_FALSE(q.ok);
	CHECK(q.error == "m.obj:5: vertex index -5 out of range (4 vertices so far)");
	// The largest valid relative index is accepted.
	Parsed r = parse(std::string(unit_square) + "f -1 -2 -4\n", "m.obj");
	CHECK(r.ok);
	CHECK(r.mesh.indices == ids({3, 2, 0}));
}

TEST_CASE("obj: non-numeric and non-finite coordinates are errors with their line") {
	const char* bad[] = {"v 1 2 x\n",    "v 1 nan 2\n",  "v inf 0 0\n", "v 1e999 0 0\n", "v 1 2 3e\n",
	                     "v 1..0 2 3\n", "v 0x10 2 3\n", "v - 2 3\n",   "v 1,5 2 3\n"};
	for (const char* line : bad) {
		Parsed p = parse(std::string("v 0 0 0\n") + line, "c.obj");
		CAPTURE(line);
		CHECK_FALSE(p.ok);
		CHECK(p.error.find("c.obj:2: non-") == 0);
	}
	Parsed huge = parse("v 1e39 0 0\n", "c.obj");
	CHECK_FALSE(huge.ok);
	CHECK(huge.error == "c.obj:1: non-finite vertex coordinate '1e39'");
}

TEST_CASE("obj: a vertex with fewer than three coordinates is an error") {
	Parsed p = parse("v 0 0 0\nv 1 2\n", "c.obj");
	CHECK_FALSE(p.ok);
	CHECK(p.error == "c.obj:2: vertex has 2 coordinates, needs 3");
}

TEST_CASE("obj: unparseable v and f line starts and bad references are errors") {
	Parsed glued = parse("v 0 0 0\nv1.0 2 3\n", "g.obj");
	CHECK_FALSE(glued.ok);
	CHECK(glued.error == "g.obj:2: cannot parse line start 'v1.0'");
	Parsed face = parse(std::string(unit_square) + "f1 2 3\n", "g.obj");
	CHECK_FALSE(face.ok);
	CHECK(face.error == "g.obj:5: cannot parse line start 'f1'");
	const char* refs[] = {"f 1 2a 3\n", "f 1 x 3\n", "f 1 /2 3\n", "f 1 2/a 3\n", "f 1 - 3\n"};
	for (const char* line : refs) {
		Parsed p = parse(std::string(unit_square) + line, "g.obj");
		CAPTURE(line);
		CHECK_FALSE(p.ok);
		CHECK(p.error.find("g.obj:5: bad vertex reference") == 0);
	}
}

TEST_CASE("obj: coordinates are the nearest float to the decimal text") {
	const char* numbers[] = {"0.1",
	                         "-0.0328000002",
	                         "1.55719995",
	                         "+3.5",
	                         ".5",
	                         "5.",
	                         "1e-3",
	                         "-2.5E+2",
	                         "123456789.123",
	                         "0.000000000000000001234",
	                         "3.4028e38",
	                         "1.17549435e-38",
	                         "7e-46",
	                         "12345678901234567890123",
	                         "0.99999999999999999999"};
	for (const char* number : numbers) {
		std::string text = std::string("v ") + number + " 0 0\n";
		Parsed p = parse(text);
		CAPTURE(number);
		REQUIRE(p.ok);
		float expected = strtof(number, nullptr);
		float got = p.mesh.positions[0];
		// Through a correctly rounded double: at most one float step from strtof's direct rounding.
		CHECK((got == expected || std::nextafter(got, expected) == expected));
	}
}

TEST_CASE("obj: read_obj_file reads a file and names a missing one in its error") {
	char dir[] = "/tmp/skelfit_obj_XXXXXX";
	REQUIRE(mkdtemp(dir) != nullptr);
	std::string path = std::string(dir) + "/q.obj";
	FILE* f = fopen(path.c_str(), "wb");
	REQUIRE(f != nullptr);
	fputs("v 0 0 0\nv 2 0 0\nv 0 2 0\nv 2 2 0\nf 1 2 4 3\n", f);
	fclose(f);
	skelfit_io::ObjMesh mesh;
	std::string error;
	CHECK(skelfit_io::read_obj_file(path.c_str(), mesh, error));
	CHECK(mesh.indices == ids({0, 1, 3, 0, 3, 2}));
	CHECK(mesh.positions[3] == 2.0f);
	std::string missing = std::string(dir) + "/none.obj";
	CHECK_FALSE(skelfit_io::read_obj_file(missing.c_str(), mesh, error));
	CHECK(error == missing + ": cannot open: No such file or directory");
	remove(path.c_str());
	rmdir(dir);
}

TEST_CASE("obj: parse_joints reads names, coordinates and optional parents, skipping comments") {
	const char* text = "# a skeleton\n\nroot 0 1 0\n  # indented comment\nhip\t0.1 0.9 -0.02 root\r\n"
	                   "knee 0.1 0.5 1e-2 hip\nlonely -1.5 2.25 3";
	std::vector<skelfit_io::NamedJoint> joints;
	std::string error;
	REQUIRE(skelfit_io::parse_joints(text, strlen(text), "s.joints", joints, error));
	REQUIRE(joints.size() == 4);
	CHECK(joints[0].name == "root");
	CHECK(joints[0].parent.empty());
	CHECK(joints[0].position[1] == 1.0);
	CHECK(joints[1].name == "hip");
	CHECK(joints[1].parent == "root");
	CHECK(joints[1].position[0] == 0.1);
	CHECK(joints[1].position[2] == -0.02);
	CHECK(joints[2].parent == "hip");
	CHECK(joints[2].position[2] == 0.01);
	CHECK(joints[3].name == "lonely");
	CHECK(joints[3].parent.empty());
	CHECK(joints[3].position[0] == -1.5);
	CHECK(joints[3].position[1] == 2.25);
	CHECK(joints[3].position[2] == 3.0);
}

TEST_CASE("obj: parse_joints rejects bad lines, repeated names and unknown parents with the line") {
	struct Bad {
		const char* text;
		const char* error;
	};
	const Bad bad[] = {
	    {"a 0 0 0\nb 1 2\n", "s.joints:2: expected 'name x y z [parent]', found 3 fields"},
	    {"a 0 0 0 b c\n", "s.joints:1: expected 'name x y z [parent]', found 6 fields"},
	    {"# c\na 0 zero 0\n", "s.joints:2: bad coordinate 'zero'"},
	    {"a 0 0 nan\n", "s.joints:1: bad coordinate 'nan'"},
	    {"a 0 0 0\n\na 1 1 1\n", "s.joints:3: joint 'a' repeated (first on line 1)"},
	    {"a 0 0 0\nb 1 1 1 c\n", "s.joints:2: parent 'c' of joint 'b' is not in the file"},
	    {"a 0 0 0 a\n", "s.joints:1: joint 'a' is its own parent"},
	};
	for (const Bad& b : bad) {
		std::vector<skelfit_io::NamedJoint> joints;
		std::string error;
		CAPTURE(b.text);
		CHECK_FALSE(skelfit_io::parse_joints(b.text, strlen(b.text), "s.joints", joints, error));
		CHECK(error == b.error);
	}
	// A parent may be defined after its child.
	const char* later = "child 0 0 0 parent\nparent 1 1 1\n";
	std::vector<skelfit_io::NamedJoint> joints;
	std::string error;
	CHECK(skelfit_io::parse_joints(later, strlen(later), "s.joints", joints, error));
	CHECK(joints.size() == 2);
}

TEST_CASE("obj: parse_axis accepts signed axis letters in either case") {
	struct Case {
		const char* text;
		float v[3];
	};
	const Case cases[] = {{"+x", {1, 0, 0}},  {"-x", {-1, 0, 0}}, {"x", {1, 0, 0}},   {"+y", {0, 1, 0}},
	                      {"-y", {0, -1, 0}}, {"y", {0, 1, 0}},   {"+z", {0, 0, 1}},  {"-z", {0, 0, -1}},
	                      {"Z", {0, 0, 1}},   {"+Z", {0, 0, 1}},  {"-X", {-1, 0, 0}}, {"+Y", {0, 1, 0}}};
	for (const Case& c : cases) {
		float v[3] = {7, 7, 7};
		CAPTURE(c.text);
		REQUIRE(skelfit_io::parse_axis(c.text, v));
		CHECK(v[0] == c.v[0]);
		CHECK(v[1] == c.v[1]);
		CHECK(v[2] == c.v[2]);
	}
}

TEST_CASE("obj: parse_axis accepts three numbers and rejects junk and the zero vector") {
	float v[3] = {0, 0, 0};
	REQUIRE(skelfit_io::parse_axis("0.1,0.9,0", v));
	CHECK(v[0] == 0.1f);
	CHECK(v[1] == 0.9f);
	CHECK(v[2] == 0.0f);
	REQUIRE(skelfit_io::parse_axis("-1e-3, 2 ,+3.5", v));
	CHECK(v[0] == -1e-3f);
	CHECK(v[1] == 2.0f);
	CHECK(v[2] == 3.5f);
	const char* junk[] = {"",         "w",     "+",     "xy",     "++x",   "x+",      "1,2",
	                      "1,2,3,4",  "1,,2",  "0,0,0", "0,-0,0", "a,b,c", "1,2,nan", "1,2,inf",
	                      "1,2,1e39", "1 2 3", "1;2;3", "+x,0,0", ",1,2",  "1,2,"};
	for (const char* text : junk) {
		float w[3] = {5, 5, 5};
		CAPTURE(text);
		CHECK_FALSE(skelfit_io::parse_axis(text, w));
	}
	CHECK_FALSE(skelfit_io::parse_axis(nullptr, v));
}

TEST_CASE("obj: format_joints output reads back through parse_joints exactly") {
	// Every joint id, awkward coordinates, the tree of the output skeleton.
	std::vector<skelfit_joint> joints(SKELFIT_JOINT_COUNT);
	for (int32_t i = 0; i < SKELFIT_JOINT_COUNT; i++) {
		joints[size_t(i)] = skelfit_joint();
		joints[size_t(i)].id = i;
		joints[size_t(i)].parent = skelfit_joint_parent(i);
		joints[size_t(i)].position[0] = 0.1234567f * float(i) - 1.0f / 3.0f;
		joints[size_t(i)].position[1] = -1.0e-7f * float(i * i) + 1.7f;
		joints[size_t(i)].position[2] = float(i % 5) * 123.456789f;
		joints[size_t(i)].flags = SKELFIT_JOINT_FLAG_VALID;
	}
	std::string text = skelfit_io::format_joints(joints.data(), uint32_t(joints.size()));
	std::vector<skelfit_io::NamedJoint> back;
	std::string error;
	REQUIRE(skelfit_io::parse_joints(text.data(), text.size(), "round.joints", back, error));
	REQUIRE(back.size() == joints.size());
	for (int32_t i = 0; i < SKELFIT_JOINT_COUNT; i++) {
		const skelfit_io::NamedJoint& b = back[size_t(i)];
		CAPTURE(i);
		CHECK(b.name == skelfit_joint_name(i));
		int32_t parent = skelfit_joint_parent(i);
		CHECK(b.parent == (parent < 0 ? std::string() : std::string(skelfit_joint_name(parent))));
		for (int k = 0; k < 3; k++) {
			CHECK(std::fabs(b.position[k] - double(joints[size_t(i)].position[k])) <= 1e-6);
			CHECK(float(b.position[k]) == joints[size_t(i)].position[k]);
		}
	}
	CHECK(back[0].parent.empty());
}

TEST_CASE("decimate: a closed sphere keeps its shape, stays closed and 2-manifold at the triangle count asked") {
	skelfit_io::ObjMesh m;
	skelfit_test::append_sphere(m.positions, m.indices, 0.5, -1, 2, 1.0, 48, 96);
	const size_t before = m.indices.size() / 3;
	for (size_t target : {size_t(2000), size_t(500), size_t(100)}) {
		CAPTURE(target);
		skelfit_io::ObjMesh d = skelfit_io::decimate(m, target);
		size_t n = d.indices.size() / 3;
		CHECK(n < before);
		CHECK(n <= target + 1);
		CHECK(n + 2 >= target);
		CHECK(d.polygons == n);
		// Every edge in exactly two triangles (closed and manifold), every vertex used.
		std::map<std::pair<uint32_t, uint32_t>, int> edges;
		std::vector<int> used(d.positions.size() / 3, 0);
		for (size_t t = 0; t < n; ++t)
			for (int k = 0; k < 3; ++k) {
				uint32_t a = d.indices[3 * t + size_t(k)], b = d.indices[3 * t + size_t((k + 1) % 3)];
				++edges[std::make_pair(std::min(a, b), std::max(a, b))];
				used[a] = 1;
			}
		for (const auto& e : edges) CHECK(e.second == 2);
		for (int u : used) CHECK(u == 1);
		// Euler characteristic of a sphere; vertices near the surface.
		CHECK(int(used.size()) - int(edges.size()) + int(n) == 2);
		double worst = 0;
		for (size_t v = 0; v < used.size(); ++v) {
			double dx = d.positions[3 * v] - 0.5, dy = d.positions[3 * v + 1] + 1, dz = d.positions[3 * v + 2] - 2;
			worst = std::max(worst, std::fabs(std::sqrt(dx * dx + dy * dy + dz * dz) - 1));
		}
		// An edge e of n equal triangles on the unit sphere: e^2 = 16 pi / (n sqrt 3); its chord's sagitta e^2 / 8.
		// Vertices off the sphere by at most twice that.
		CHECK(worst < 2 * (16 * 3.14159265 / (double(target) * std::sqrt(3.0))) / 8);
	}
	// The same input gives the same output.
	skelfit_io::ObjMesh a = skelfit_io::decimate(m, 700), b = skelfit_io::decimate(m, 700);
	CHECK(a.indices == b.indices);
	CHECK(a.positions == b.positions);
}

// [SECTION] Issue 14: the byte order mark, streaming, the locale

namespace {

// A file in a fresh folder under /tmp, removed with it.
struct TempFile {
	std::string folder, path;
	explicit TempFile(const std::string& text, const char* name = "f.obj") {
		char templ[] = "/tmp/skelfit_obj_XXXXXX";
		if (!mkdtemp(templ)) return;
		folder = templ;
		path = folder + "/" + name;
		if (FILE* f = fopen(path.c_str(), "wb")) {
			fwrite(text.data(), 1, text.size(), f);
			fclose(f);
		}
	}
	~TempFile() {
		remove(path.c_str());
		rmdir(folder.c_str());
	}
};

} // namespace

TEST_CASE("obj: a UTF-8 byte order mark is skipped in OBJ and .joints text and files") {
	const std::string bom = "\xEF\xBB\xBF";
	// The old reader took "\xEF\xBB\xBFv" for an unknown keyword and dropped the first vertex.
	Parsed p = parse(bom + "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
	REQUIRE(p.ok);
	CHECK(p.mesh.positions.size() == 9);
	CHECK(p.mesh.indices == ids({0, 1, 2}));
	std::vector<skelfit_io::NamedJoint> joints;
	std::string error;
	std::string rough = bom + "root 0 1 0\nhip 0 0.9 0 root\n";
	REQUIRE(skelfit_io::parse_joints(rough.data(), rough.size(), "r.joints", joints, error));
	REQUIRE(joints.size() == 2);
	CHECK(joints[0].name == "root");
	TempFile obj(bom + "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
	skelfit_io::ObjMesh mesh;
	REQUIRE(skelfit_io::read_obj_file(obj.path.c_str(), mesh, error));
	CHECK(mesh.positions.size() == 9);
	TempFile joints_file(rough, "r.joints");
	REQUIRE(skelfit_io::read_joints_file(joints_file.path.c_str(), joints, error));
	CHECK(joints.size() == 2);
	// Only at the start: a mark inside the text is what it was before.
	Parsed inside = parse("v 0 0 0\n" + bom + "v 1 0 0\n");
	REQUIRE(inside.ok);
	CHECK(inside.mesh.positions.size() == 3);
}

TEST_CASE("obj: read_obj_file streams the file and reads what parse_obj reads, across block boundaries") {
	// Over 3 MiB: lines that straddle the reader's 1 MiB blocks, a CRLF split between two of them, a comment
	// line longer than a block, a last line without its newline, and the line numbers in errors.
	std::string text = "\xEF\xBB\xBF# start\r\n";
	for (int i = 0; text.size() < (size_t(1) << 20) - 3; i++)
		text += "v " + std::to_string(i % 97) + ".25 " + std::to_string(i % 13) + " -" + std::to_string(i % 7) + "\r\n";
	text += "# " + std::string(size_t(3) << 20, 'x') + "\n";
	for (int i = 1; i + 2 < 60000; i++)
		text += "f " + std::to_string(i) + " " + std::to_string(i + 1) + " " + std::to_string(i + 2) + "\n";
	text += "v 1 2 3";
	Parsed whole = parse(text, "s.obj");
	REQUIRE(whole.ok);
	TempFile file(text, "s.obj");
	skelfit_io::ObjMesh streamed;
	std::string error;
	REQUIRE(skelfit_io::read_obj_file(file.path.c_str(), streamed, error));
	CHECK(streamed.positions == whole.mesh.positions);
	CHECK(streamed.indices == whole.mesh.indices);
	CHECK(streamed.polygons == whole.mesh.polygons);
	CHECK(streamed.positions.back() == 3.0f);
	// An error after the long line names the same line either way.
	std::string bad = text + "\nv 1 x 3\n";
	Parsed bad_whole = parse(bad, "s.obj");
	TempFile bad_file(bad, "s.obj");
	CHECK_FALSE(bad_whole.ok);
	CHECK_FALSE(skelfit_io::read_obj_file(bad_file.path.c_str(), streamed, error));
	CHECK(error == bad_file.path + bad_whole.error.substr(strlen("s.obj")));
}

namespace {

// Switches LC_ALL to a locale whose decimal point is a comma for the test's lifetime, back to "C" after. The
// locale is made by localedef (glibc's libc-bin) from an LC_NUMERIC and an ASCII character map written here,
// into a temporary folder named by LOCPATH: no locale package, no root. Else an installed locale; `name` is
// empty when neither is available.
struct CommaLocale {
	std::string name, folder;
	CommaLocale() {
		char templ[] = "/tmp/skelfit_locale_XXXXXX";
		if (mkdtemp(templ)) {
			folder = templ;
			std::string source = folder + "/comma.src", charmap = folder + "/ascii.cm";
			if (FILE* f = fopen(source.c_str(), "w")) {
				fputs("LC_NUMERIC\ndecimal_point \",\"\nthousands_sep \".\"\ngrouping 3;3\nEND LC_NUMERIC\n", f);
				fclose(f);
			}
			if (FILE* f = fopen(charmap.c_str(), "w")) {
				fputs("<code_set_name> SKELFIT_ASCII\n<escape_char> /\n<mb_cur_max> 1\n<mb_cur_min> 1\nCHARMAP\n", f);
				for (int c = 0; c < 128; c++) fprintf(f, "<U%04X> /x%02x\n", c, c);
				fputs("END CHARMAP\n", f);
				fclose(f);
			}
			// localedef warns about the categories left out, and exits 1 for the warnings: its output decides.
			std::string command =
			    "localedef -c -f '" + charmap + "' -i '" + source + "' '" + folder + "/comma' >/dev/null 2>&1";
			if (std::system(command.c_str()) != -1) {
				setenv("LOCPATH", folder.c_str(), 1);
				if (use("comma")) return;
				unsetenv("LOCPATH");
			}
		}
		for (const char* installed : {"de_DE.UTF-8", "de_DE.utf8", "fr_FR.UTF-8", "fr_FR.utf8", "nl_NL.UTF-8"})
			if (use(installed)) return;
	}
	bool use(const char* candidate) {
		if (!setlocale(LC_ALL, candidate)) return false;
		if (strcmp(localeconv()->decimal_point, ",") == 0) {
			name = candidate;
			return true;
		}
		setlocale(LC_ALL, "C");
		return false;
	}
	~CommaLocale() {
		setlocale(LC_ALL, "C");
		unsetenv("LOCPATH");
		if (folder.empty()) return;
		std::string command = "rm -rf '" + folder + "'";
		int removed = std::system(command.c_str());
		(void)removed;
	}
};

} // namespace

TEST_CASE("obj: the readers and writers give the same numbers under a locale with a decimal comma") {
	// Under the C locale first: the texts to compare with.
	std::string obj = "v 1.5e30 0.5 -2.25e-3\nv 0.1 12345678901234567890123 7e-46\nv 1 0 0\nf 1 2 3\n";
	Parsed c_parsed = parse(obj);
	REQUIRE(c_parsed.ok);
	std::vector<skelfit_joint> joints(SKELFIT_JOINT_COUNT);
	for (int32_t i = 0; i < SKELFIT_JOINT_COUNT; i++) {
		joints[size_t(i)].id = i;
		joints[size_t(i)].parent = skelfit_joint_parent(i);
		joints[size_t(i)].flags = SKELFIT_JOINT_FLAG_VALID | SKELFIT_JOINT_FLAG_FEATURE;
		joints[size_t(i)].confidence = 0.75f;
		for (int k = 0; k < 3; k++) joints[size_t(i)].position[k] = 0.5f + 0.01f * float(i) - 0.3f * float(k);
	}
	std::string c_joints = skelfit_io::format_joints(joints.data(), SKELFIT_JOINT_COUNT);
	std::vector<float> positions = {-0.2f, 0, 0, 0.2f, 0, 0, 0, 0, 1.5f, 0, 0.1f, 0.75f};
	std::vector<uint32_t> indices = {0, 1, 2, 0, 2, 3, 1, 3, 2, 0, 3, 1};
	skelfit_report report = {};
	report.struct_size = sizeof(report);
	report.frame.up[2] = 1;
	report.frame.front[1] = -1;
	report.frame.left[0] = 1;
	report.frame.height = 1.5f;
	skelfit_svg::Input input;
	input.positions = positions.data();
	input.vertex_count = positions.size() / 3;
	input.indices = indices.data();
	input.index_count = indices.size();
	input.joints = joints.data();
	input.joint_count = SKELFIT_JOINT_COUNT;
	input.report = &report;
	std::string c_svg = skelfit_svg::render(input).svg;
	REQUIRE(c_svg.find("cx=\"") != std::string::npos);
	float axis[3] = {};
	REQUIRE(skelfit_io::parse_axis("0.25,0.5,-1.5", axis));

	CommaLocale comma;
	if (comma.name.empty()) {
		MESSAGE("skipped: no locale with a decimal comma (localedef failed and none is installed)");
		return;
	}
	CAPTURE(comma.name);
	char printed[32];
	snprintf(printed, sizeof(printed), "%.1f", 0.5);
	REQUIRE(std::string(printed) == "0,5"); // the C library does follow the locale now
	// The old reader read "1.5e30" as 1 here (strtod stops at the '.'), the old writers printed "0,5".
	Parsed p = parse(obj);
	REQUIRE(p.ok);
	CHECK(p.mesh.positions == c_parsed.mesh.positions);
	CHECK(p.mesh.positions[0] == 1.5e30f);
	CHECK(skelfit_io::format_joints(joints.data(), SKELFIT_JOINT_COUNT) == c_joints);
	CHECK(skelfit_svg::render(input).svg == c_svg);
	std::vector<skelfit_io::NamedJoint> named;
	std::string error;
	REQUIRE(skelfit_io::parse_joints(c_joints.data(), c_joints.size(), "j", named, error));
	for (int32_t i = 0; i < SKELFIT_JOINT_COUNT; i++)
		for (int k = 0; k < 3; k++) CHECK(float(named[size_t(i)].position[k]) == joints[size_t(i)].position[k]);
	float comma_axis[3] = {};
	REQUIRE(skelfit_io::parse_axis("0.25,0.5,-1.5", comma_axis));
	CHECK(comma_axis[2] == axis[2]);
	CHECK(skelfit_io::number_text(0.5, 1, true) == "0.5");
}
