// skelfit_eval (`make eval`): the evaluation protocols, each fit done with and without up/front hints, every
// distance in millimetres.
//   corpus        every mesh of ../shared/data that has ground-truth joints: errors per mesh and per joint, and
//                 the segment lengths of each re-posed body against the same body at rest.
//   pose          pose independence (the paper's §4 "9 mm" test): segment lengths fitted on synthetic humans
//                 in 20 arm/leg poses, their spread over the poses, for two body shapes.
//   tessellation  the paper's Table 1: each tessellation's result against the ~27k-triangle result of the same
//                 body, for the corpus groups (plus meshes subdivided and decimated here from male_average) and
//                 for synthetic humans at 1.5k..200k triangles.
//     skelfit_eval [--data DIR] [--joint NAME]... [--section corpus|characters|pose|tessellation|adapt|all] [--quiet]
// Exit status 0 also when the data folder is absent (the corpus parts are skipped); 1 when a data file exists
// but cannot be read; 2 for a usage error.
//
// Copyright (c) 2026 the skelfit authors. MIT License, see README.md.
#include <dirent.h>
#include <sys/stat.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <initializer_list>
#include <map>
#include <string>
#include <unordered_map>
#include <vector>

#include "examples/bvh_io.hpp"
#include "examples/decimate.hpp"
#include "examples/obj_io.hpp"
#include "skelfit.hpp"
#include "tests/synth.hpp"

namespace {

// Every data set under ../shared/data and the synthetic humans are in metres.
const double mm_per_unit = 1000.0;
const int hinted = 0, unhinted = 1, modes = 2;
const char* const mode_names[modes] = {"hinted (--up +y --front +z)", "unhinted"};
const char* const mode_short[modes] = {"hint", "auto"};

// The corpus body that gets tessellations made here, and the joints of the "limbs+head" columns.
const char* const own_base = "male_average";
const int32_t key_joints[] = {SKELFIT_JOINT_L_HIP,      SKELFIT_JOINT_L_KNEE,  SKELFIT_JOINT_L_TALOCRURAL,
                              SKELFIT_JOINT_R_HIP,      SKELFIT_JOINT_R_KNEE,  SKELFIT_JOINT_R_TALOCRURAL,
                              SKELFIT_JOINT_L_SHOULDER, SKELFIT_JOINT_L_ELBOW, SKELFIT_JOINT_L_RADIOCARPAL,
                              SKELFIT_JOINT_R_SHOULDER, SKELFIT_JOINT_R_ELBOW, SKELFIT_JOINT_R_RADIOCARPAL,
                              SKELFIT_JOINT_SKULLBASE,  SKELFIT_JOINT_VC7};

// The bars: segment length spread over the poses, mean tessellation difference from 3k triangles up.
const double pose_bar_mm = 9.0;
const double tessellation_bar_mm = 5.0;
const size_t tessellation_bar_triangles = 3000;
const char* const clustering_caveat =
    "vertex clustering can leave non-manifold pieces and holes; the clustered meshes are a stress test";

bool is_directory(const std::string& path) {
	struct stat st;
	return stat(path.c_str(), &st) == 0 && S_ISDIR(st.st_mode);
}

bool is_file(const std::string& path) {
	struct stat st;
	return stat(path.c_str(), &st) == 0 && S_ISREG(st.st_mode);
}

bool ends_with(const std::string& s, const std::string& suffix) {
	return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

// Sorted NAMEs of the NAME.obj files in dir that have a NAME + suffix file beside them for every suffix given.
std::vector<std::string> obj_names_with(const std::string& dir, std::initializer_list<const char*> suffixes) {
	std::vector<std::string> names;
	DIR* d = opendir(dir.c_str());
	if (!d) return names;
	while (dirent* entry = readdir(d)) {
		std::string file = entry->d_name;
		if (!ends_with(file, ".obj")) continue;
		std::string name = file.substr(0, file.size() - 4);
		bool all = true;
		for (const char* suffix : suffixes) all = all && is_file(dir + "/" + name + suffix);
		if (all) names.push_back(name);
	}
	closedir(d);
	std::sort(names.begin(), names.end());
	return names;
}

// Sorted NAMEs of the NAME.obj files in dir that have a NAME.hanim.joints beside them.
std::vector<std::string> meshes_with_truth(const std::string& dir) {
	return obj_names_with(dir, {".hanim.joints"});
}

// One fit of one mesh.
struct Run {
	int32_t status = -1;
	std::string message; // skelfit_status_string and the report's message on failure
	skelfit_joint joints[SKELFIT_JOINT_COUNT] = {};
	double milliseconds = 0;
	bool ok() const {
		return status == SKELFIT_OK;
	}
	bool valid(int32_t j) const {
		return ok() && (joints[j].flags & SKELFIT_JOINT_FLAG_VALID);
	}
};

// A mesh with its ground truth and both fits. `nominal` is the tessellation's name for the bar (the
// requested triangle count of a synthetic human, else the real count).
struct Case {
	std::string name, group, obj, truth_path, note;
	size_t triangles = 0, nominal = 0;
	bool loaded = false;
	bool has_truth[SKELFIT_JOINT_COUNT] = {};
	double truth[SKELFIT_JOINT_COUNT][3] = {};
	Run run[modes];
};

Run fit(const skelfit_io::ObjMesh& mesh, bool hints) {
	Run r;
	skelfit_options options = {};
	options.struct_size = sizeof(options);
	if (hints) {
		options.up[1] = 1;
		options.front[2] = 1;
	}
	skelfit_report report = {};
	report.struct_size = sizeof(report);
	uint32_t count = 0;
	auto start = std::chrono::steady_clock::now();
	r.status =
	    skelfit_fit(r.joints, SKELFIT_JOINT_COUNT, &count, mesh.indices.data(), mesh.indices.size(),
	                mesh.positions.data(), mesh.positions.size() / 3, 3 * sizeof(float), nullptr, 0, &options, &report);
	r.milliseconds = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
	if (!r.ok()) {
		r.message = skelfit_status_string(r.status);
		std::string detail(report.message, strnlen(report.message, sizeof(report.message)));
		if (!detail.empty()) r.message += ": " + detail;
	}
	return r;
}

// Fits the mesh in both modes into c.
// --save-meshes DIR: every mesh made here (not read from the data folder) is also written to DIR as NAME.obj,
// with its truth as NAME.hanim.joints, so that a table row can be reproduced with the command-line tool.
std::string save_dir;

void save_mesh(const Case& c, const skelfit_io::ObjMesh& mesh) {
	std::string obj = "# skelfit_eval: " + c.name + (c.note.empty() ? "" : " (" + c.note + ")") + "\n";
	char line[96];
	for (size_t i = 0; i + 2 < mesh.positions.size(); i += 3) {
		snprintf(line, sizeof(line), "v %.9g %.9g %.9g\n", double(mesh.positions[i]), double(mesh.positions[i + 1]),
		         double(mesh.positions[i + 2]));
		obj += line;
	}
	for (size_t i = 0; i + 2 < mesh.indices.size(); i += 3) {
		snprintf(line, sizeof(line), "f %u %u %u\n", mesh.indices[i] + 1, mesh.indices[i + 1] + 1,
		         mesh.indices[i + 2] + 1);
		obj += line;
	}
	std::string joints = "# name x y z\n";
	for (int32_t j = 0; j < SKELFIT_JOINT_COUNT; j++) {
		if (!c.has_truth[j]) continue;
		snprintf(line, sizeof(line), "%s %.9g %.9g %.9g\n", skelfit_joint_name(j), c.truth[j][0], c.truth[j][1],
		         c.truth[j][2]);
		joints += line;
	}
	for (const auto& file : {std::make_pair(save_dir + "/" + c.name + ".obj", &obj),
	                         std::make_pair(save_dir + "/" + c.name + ".hanim.joints", &joints)}) {
		FILE* f = fopen(file.first.c_str(), "wb");
		bool ok = f && fwrite(file.second->data(), 1, file.second->size(), f) == file.second->size();
		if (f && fclose(f) != 0) ok = false;
		if (!ok) fprintf(stderr, "skelfit_eval: cannot write %s\n", file.first.c_str());
	}
}

void fit_both(Case& c, const skelfit_io::ObjMesh& mesh, bool quiet) {
	if (!save_dir.empty() && c.obj.empty()) save_mesh(c, mesh);
	c.loaded = true;
	c.triangles = mesh.indices.size() / 3;
	if (!c.nominal) c.nominal = c.triangles;
	if (!quiet) {
		fflush(stdout); // the tables on stdout and this progress on stderr stay in order in one terminal or log
		fprintf(stderr, "fitting %-40s %8zu triangles\n", c.name.c_str(), c.triangles);
	}
	c.run[hinted] = fit(mesh, true);
	c.run[unhinted] = fit(mesh, false);
}

double distance_mm(const float* a, const double* b) {
	double dx = a[0] - b[0], dy = a[1] - b[1], dz = a[2] - b[2];
	return std::sqrt(dx * dx + dy * dy + dz * dz) * mm_per_unit;
}

double distance_mm(const float* a, const float* b) {
	double dx = double(a[0]) - b[0], dy = double(a[1]) - b[1], dz = double(a[2]) - b[2];
	return std::sqrt(dx * dx + dy * dy + dz * dz) * mm_per_unit;
}

double distance_mm(const double* a, const double* b) {
	double dx = a[0] - b[0], dy = a[1] - b[1], dz = a[2] - b[2];
	return std::sqrt(dx * dx + dy * dy + dz * dz) * mm_per_unit;
}

// Running mean, minimum and maximum.
struct Stat {
	double sum = 0, min = 0, max = 0;
	size_t n = 0;
	void add(double v) {
		sum += v;
		min = n ? std::min(min, v) : v;
		max = n ? std::max(max, v) : v;
		n++;
	}
	double mean() const {
		return n ? sum / double(n) : 0;
	}
	double spread() const {
		return n ? max - min : 0;
	}
};

// "  12.3  45.6" or the same width of dashes when there is nothing.
std::string mean_max(const Stat& s) {
	char text[64];
	if (s.n) snprintf(text, sizeof(text), "%7.1f %7.1f", s.mean(), s.max);
	else snprintf(text, sizeof(text), "%7s %7s", "-", "-");
	return text;
}

// A number in `width` columns with one decimal, or a dash.
std::string number(double v, bool present, int width = 7) {
	char text[32];
	if (present) snprintf(text, sizeof(text), "%*.1f", width, v);
	else snprintf(text, sizeof(text), "%*s", width, "-");
	return text;
}

// Errors of one run against the truth over the evaluated joints: valid ones into the result, the rest counted.
Stat mesh_error(const Case& c, int mode, const std::vector<int32_t>& evaluated, size_t* missing) {
	Stat s;
	*missing = 0;
	for (int32_t j : evaluated) {
		if (!c.has_truth[j]) continue;
		if (c.run[mode].valid(j)) s.add(distance_mm(c.run[mode].joints[j].position, c.truth[j]));
		else ++*missing;
	}
	return s;
}

// Joint differences between two runs over the given joints that are valid in both.
Stat run_difference(const Run& a, const Run& b, const std::vector<int32_t>& joints) {
	Stat s;
	for (int32_t j : joints)
		if (a.valid(j) && b.valid(j)) s.add(distance_mm(a.joints[j].position, b.joints[j].position));
	return s;
}

// "l_knee,vc7" for the joints of a successful run that carry the FALLBACK flag, and their count.
std::string fallback_names(const Run& r, size_t* count) {
	std::string names;
	*count = 0;
	if (!r.ok()) return names;
	for (int32_t j = 0; j < SKELFIT_JOINT_COUNT; j++) {
		if (!(r.joints[j].flags & SKELFIT_JOINT_FLAG_FALLBACK)) continue;
		if (!names.empty()) names += ",";
		names += skelfit_joint_name(j);
		++*count;
	}
	return names;
}

void set_truth(Case& c, int32_t id, const double* position) {
	c.has_truth[id] = true;
	memcpy(c.truth[id], position, sizeof(c.truth[id]));
}

// [mesh making] Synthetic humans, midpoint subdivision and vertex clustering.

skelfit_io::ObjMesh to_mesh(const skelfit_synth::Human& h) {
	skelfit_io::ObjMesh m;
	m.positions = h.positions;
	m.indices = h.indices;
	m.polygons = h.indices.size() / 3;
	return m;
}

// A case named `name` with the generator's joints as its truth.
Case synth_truth(const std::string& name, const skelfit_synth::Human& h) {
	Case c;
	c.name = name;
	c.group = "synth";
	for (const skelfit_synth::Joint& j : h.joints) {
		int32_t id = skelfit_joint_from_name(j.name.c_str());
		if (id != SKELFIT_JOINT_UNKNOWN) set_truth(c, id, j.position);
	}
	return c;
}

// Generates the human and fits it in both modes; the mesh is not kept.
Case synth_case(const std::string& name, const skelfit_synth::Params& p, bool quiet) {
	skelfit_synth::Human h = skelfit_synth::generate(p);
	Case c = synth_truth(name, h);
	c.nominal = size_t(p.target_triangles);
	fit_both(c, to_mesh(h), quiet);
	return c;
}

// One step of linear midpoint subdivision: every triangle into four, edge midpoints shared between neighbours.
skelfit_io::ObjMesh subdivide(const skelfit_io::ObjMesh& in) {
	skelfit_io::ObjMesh out;
	out.positions = in.positions;
	std::unordered_map<uint64_t, uint32_t> midpoints;
	auto midpoint = [&](uint32_t a, uint32_t b) {
		uint64_t key = (uint64_t(std::min(a, b)) << 32) | std::max(a, b);
		auto found = midpoints.find(key);
		if (found != midpoints.end()) return found->second;
		uint32_t id = uint32_t(out.positions.size() / 3);
		for (int k = 0; k < 3; k++)
			out.positions.push_back(float(0.5 * (double(in.positions[3 * a + k]) + in.positions[3 * b + k])));
		midpoints.emplace(key, id);
		return id;
	};
	out.indices.reserve(4 * in.indices.size());
	for (size_t t = 0; t + 2 < in.indices.size(); t += 3) {
		uint32_t a = in.indices[t], b = in.indices[t + 1], c = in.indices[t + 2];
		uint32_t ab = midpoint(a, b), bc = midpoint(b, c), ca = midpoint(c, a);
		for (uint32_t v : {a, ab, ca, ab, b, bc, ca, bc, c, ab, bc, ca}) out.indices.push_back(v);
	}
	out.polygons = out.indices.size() / 3;
	return out;
}

// Vertex clustering on a uniform grid of cell edge `cell` from the bounding box corner: the referenced vertices
// of each cell are welded at their mean; triangles with two corners in one cell are dropped.
skelfit_io::ObjMesh cluster(const skelfit_io::ObjMesh& in, double cell) {
	size_t vertex_count = in.positions.size() / 3;
	std::vector<char> used(vertex_count, 0);
	for (uint32_t v : in.indices) used[v] = 1;
	double lo[3] = {1e30, 1e30, 1e30};
	for (size_t v = 0; v < vertex_count; v++)
		if (used[v])
			for (int k = 0; k < 3; k++) lo[k] = std::min(lo[k], double(in.positions[3 * v + k]));
	// Cells numbered in order of first appearance, so the output is deterministic.
	std::unordered_map<uint64_t, uint32_t> cell_ids;
	std::vector<uint32_t> vertex_cell(vertex_count, 0);
	std::vector<double> sums;
	std::vector<uint32_t> counts;
	for (size_t v = 0; v < vertex_count; v++) {
		if (!used[v]) continue;
		uint64_t key = 0;
		for (int k = 0; k < 3; k++) key = (key << 21) | (uint64_t((in.positions[3 * v + k] - lo[k]) / cell) & 0x1fffff);
		auto inserted = cell_ids.emplace(key, uint32_t(counts.size()));
		if (inserted.second) {
			counts.push_back(0);
			sums.insert(sums.end(), {0.0, 0.0, 0.0});
		}
		uint32_t id = inserted.first->second;
		vertex_cell[v] = id;
		counts[id]++;
		for (int k = 0; k < 3; k++) sums[3 * id + k] += in.positions[3 * v + k];
	}
	skelfit_io::ObjMesh out;
	out.positions.resize(sums.size());
	for (size_t id = 0; id < counts.size(); id++)
		for (int k = 0; k < 3; k++) out.positions[3 * id + k] = float(sums[3 * id + k] / counts[id]);
	for (size_t t = 0; t + 2 < in.indices.size(); t += 3) {
		uint32_t a = vertex_cell[in.indices[t]], b = vertex_cell[in.indices[t + 1]], c = vertex_cell[in.indices[t + 2]];
		if (a == b || b == c || c == a) continue;
		out.indices.insert(out.indices.end(), {a, b, c});
	}
	out.polygons = out.indices.size() / 3;
	return out;
}

// Clusters to about `target` triangles: bisection on the logarithm of the cell edge (the triangle count falls
// roughly with the square of the cell edge). The cell edge used is stored in *cell.
skelfit_io::ObjMesh cluster_to(const skelfit_io::ObjMesh& in, size_t target, double* cell) {
	double lo[3] = {1e30, 1e30, 1e30}, hi[3] = {-1e30, -1e30, -1e30};
	for (size_t i = 0; i < in.positions.size(); i++) {
		lo[i % 3] = std::min(lo[i % 3], double(in.positions[i]));
		hi[i % 3] = std::max(hi[i % 3], double(in.positions[i]));
	}
	double diagonal = std::sqrt((hi[0] - lo[0]) * (hi[0] - lo[0]) + (hi[1] - lo[1]) * (hi[1] - lo[1]) +
	                            (hi[2] - lo[2]) * (hi[2] - lo[2]));
	double small = std::log(diagonal / 5000), large = std::log(diagonal / 5);
	skelfit_io::ObjMesh best;
	double best_miss = 1e300;
	for (int iteration = 0; iteration < 24; iteration++) {
		double h = std::exp(0.5 * (small + large));
		skelfit_io::ObjMesh m = cluster(in, h);
		size_t n = m.indices.size() / 3;
		double miss = std::fabs(std::log(double(std::max<size_t>(n, 1)) / double(target)));
		if (miss < best_miss) {
			best_miss = miss;
			best = std::move(m);
			*cell = h;
		}
		if (n > target) small = std::log(h);
		else large = std::log(h);
	}
	return best;
}

// Edges used by one triangle (boundary) and by more than two (non-manifold).
void edge_counts(const skelfit_io::ObjMesh& m, size_t* boundary, size_t* non_manifold) {
	std::vector<uint64_t> edges;
	edges.reserve(m.indices.size());
	for (size_t t = 0; t + 2 < m.indices.size(); t += 3)
		for (int k = 0; k < 3; k++) {
			uint32_t a = m.indices[t + k], b = m.indices[t + (k + 1) % 3];
			edges.push_back((uint64_t(std::min(a, b)) << 32) | std::max(a, b));
		}
	std::sort(edges.begin(), edges.end());
	*boundary = *non_manifold = 0;
	for (size_t i = 0; i < edges.size();) {
		size_t j = i;
		while (j < edges.size() && edges[j] == edges[i]) j++;
		if (j - i == 1) ++*boundary;
		else if (j - i > 2) ++*non_manifold;
		i = j;
	}
}

// cluster_to with a one-line description of the result for the notes under a table.
skelfit_io::ObjMesh cluster_described(const skelfit_io::ObjMesh& in, size_t target, std::string* note) {
	double cell = 0;
	skelfit_io::ObjMesh m = cluster_to(in, target, &cell);
	size_t boundary = 0, non_manifold = 0;
	edge_counts(m, &boundary, &non_manifold);
	char text[200];
	snprintf(text, sizeof(text),
	         "vertex clustering to ~%zu triangles, grid cell %.1f mm: %zu boundary and %zu "
	         "non-manifold edges",
	         target, cell * mm_per_unit, boundary, non_manifold);
	*note = text;
	return m;
}

// [corpus] Per mesh and per joint against the ground truth.

void print_corpus(const std::vector<Case>& cases, const std::vector<int32_t>& evaluated, bool quiet) {
	// Per mesh: mean/max error over the evaluated joints that the fit produced and the truth has.
	if (!quiet) {
		printf("\n== corpus: per mesh, error in mm of the joints valid in the fit and present in the ground truth\n");
		printf("(n = joints compared, miss = joints of the truth that the fit did not produce; ms per fit)\n\n");
		printf("%-34s %8s |", "mesh", "tris");
		for (int m = 0; m < modes; m++) printf(" %-38s |", mode_names[m]);
		printf("\n%-34s %8s |", "", "");
		for (int m = 0; m < modes; m++) printf(" %7s %7s %4s %4s %9s    |", "mean", "max", "n", "miss", "ms");
		printf("\n");
		for (const Case& c : cases) {
			if (!c.loaded) {
				printf("%-34s %8s | unreadable\n", c.name.c_str(), "-");
				continue;
			}
			printf("%-34s %8zu |", c.name.c_str(), c.triangles);
			for (int m = 0; m < modes; m++) {
				if (!c.run[m].ok()) {
					printf(" FAILED: %-30.30s |", c.run[m].message.c_str());
					continue;
				}
				size_t missing = 0;
				Stat s = mesh_error(c, m, evaluated, &missing);
				printf(" %s %4zu %4zu %9.1f    |", mean_max(s).c_str(), s.n, missing, c.run[m].milliseconds);
			}
			printf("\n");
		}
		// Full failure messages, which the table cuts.
		for (const Case& c : cases)
			for (int m = 0; m < modes; m++)
				if (c.loaded && !c.run[m].ok())
					printf("  %s, %s: %s\n", c.name.c_str(), mode_names[m], c.run[m].message.c_str());
	}

	// Per joint over all meshes, for each mode; failures are counted, never taken as 0 mm.
	printf("\n== corpus: per joint over all meshes (mm); n = meshes where the joint was compared, miss = fit ok but\n");
	printf("joint not valid, fail = the fit failed\n\n%-24s |", "joint");
	for (int m = 0; m < modes; m++) printf(" %-32s |", mode_names[m]);
	printf("\n%-24s |", "");
	for (int m = 0; m < modes; m++) printf(" %7s %7s %4s %4s %4s   |", "mean", "max", "n", "miss", "fail");
	printf("\n");
	Stat overall[modes];
	for (int32_t j : evaluated) {
		bool any_truth = false;
		for (const Case& c : cases) any_truth = any_truth || (c.loaded && c.has_truth[j]);
		if (!any_truth) continue;
		printf("%-24s |", skelfit_joint_name(j));
		for (int m = 0; m < modes; m++) {
			Stat s;
			size_t missing = 0, failed = 0;
			for (const Case& c : cases) {
				if (!c.loaded || !c.has_truth[j]) continue;
				if (!c.run[m].ok()) failed++;
				else if (!c.run[m].valid(j)) missing++;
				else s.add(distance_mm(c.run[m].joints[j].position, c.truth[j]));
			}
			for (const Case& c : cases)
				if (c.loaded && c.has_truth[j] && c.run[m].valid(j))
					overall[m].add(distance_mm(c.run[m].joints[j].position, c.truth[j]));
			printf(" %s %4zu %4zu %4zu   |", mean_max(s).c_str(), s.n, missing, failed);
		}
		printf("\n");
	}

	// Summary per mode: fits that succeeded, all compared joints pooled, time per fit.
	printf("\n== corpus: summary per mode\n");
	for (int m = 0; m < modes; m++) {
		size_t fitted = 0, ok = 0;
		Stat time;
		for (const Case& c : cases) {
			if (!c.loaded) continue;
			fitted++;
			ok += c.run[m].ok();
			time.add(c.run[m].milliseconds);
		}
		printf("  %s: fits ok %zu/%zu; joint error mean %.1f mm, max %.1f mm over %zu joint positions\n", mode_names[m],
		       ok, fitted, overall[m].mean(), overall[m].max, overall[m].n);
		printf("    time per fit %.1f ms (max %.1f ms)\n", time.mean(), time.max);
	}
}

// [pose] Segment lengths over the poses (paper §4).

struct Segment {
	const char* name;
	int32_t from[2], to[2]; // left, right
};
const Segment segments[] = {
    {"upper arm", {SKELFIT_JOINT_L_SHOULDER, SKELFIT_JOINT_R_SHOULDER}, {SKELFIT_JOINT_L_ELBOW, SKELFIT_JOINT_R_ELBOW}},
    {"forearm",
     {SKELFIT_JOINT_L_ELBOW, SKELFIT_JOINT_R_ELBOW},
     {SKELFIT_JOINT_L_RADIOCARPAL, SKELFIT_JOINT_R_RADIOCARPAL}},
    {"thigh", {SKELFIT_JOINT_L_HIP, SKELFIT_JOINT_R_HIP}, {SKELFIT_JOINT_L_KNEE, SKELFIT_JOINT_R_KNEE}},
    {"shank", {SKELFIT_JOINT_L_KNEE, SKELFIT_JOINT_R_KNEE}, {SKELFIT_JOINT_L_TALOCRURAL, SKELFIT_JOINT_R_TALOCRURAL}},
};
const int segment_count = int(sizeof(segments) / sizeof(segments[0]));

// Mean of the left and right segment lengths in mm; false unless both sides' joints are valid.
bool fitted_length(const Run& r, const Segment& s, double* mm) {
	*mm = 0;
	for (int side = 0; side < 2; side++) {
		if (!r.valid(s.from[side]) || !r.valid(s.to[side])) return false;
		*mm += 0.5 * distance_mm(r.joints[s.from[side]].position, r.joints[s.to[side]].position);
	}
	return true;
}

bool truth_length(const Case& c, const Segment& s, double* mm) {
	*mm = 0;
	for (int side = 0; side < 2; side++) {
		if (!c.has_truth[s.from[side]] || !c.has_truth[s.to[side]]) return false;
		*mm += 0.5 * distance_mm(c.truth[s.from[side]], c.truth[s.to[side]]);
	}
	return true;
}

// [corpus] The same body at rest and re-posed (the posed folder's "<body>__<pose>" against the corpus's
// "<body>"): the change of each fitted segment length between the two poses, the real-mesh counterpart of the
// pose section. The truth's lengths are the same rig's in both poses; their change is printed as a check.
void print_posed_pairs(const std::vector<Case>& cases) {
	bool header = false;
	for (const Case& posed : cases) {
		size_t cut = posed.name.find("__");
		if (posed.group != "posed" || cut == std::string::npos) continue;
		const Case* rest = nullptr;
		for (const Case& c : cases)
			if (c.group == "corpus" && c.name == posed.name.substr(0, cut)) rest = &c;
		if (!rest || !rest->loaded || !posed.loaded) continue;
		if (!header) {
			printf(
			    "\n== corpus: the same body at rest and re-posed; segment lengths in mm (mean of left and right),\n");
			printf("fitted at rest -> fitted posed (change); the truth's change between the two poses in brackets\n\n");
			printf("%-26s %-6s |", "posed mesh", "mode");
			for (const Segment& sg : segments) printf(" %-31s |", sg.name);
			printf("\n");
			header = true;
		}
		for (int m = 0; m < modes; m++) {
			printf("%-26s %-6s |", posed.name.c_str(), m == 0 ? "hint" : "auto");
			for (const Segment& sg : segments) {
				double a = 0, b = 0, ta = 0, tb = 0;
				bool ok = fitted_length(rest->run[m], sg, &a) && fitted_length(posed.run[m], sg, &b) &&
				          truth_length(*rest, sg, &ta) && truth_length(posed, sg, &tb);
				double truth_change = fabs(tb - ta) < 0.05 ? 0.0 : tb - ta; // no "-0.0"
				if (ok) printf(" %6.1f -> %6.1f (%+5.1f) [%+4.1f] |", a, b, b - a, truth_change);
				else printf(" %31s |", "-");
			}
			printf("\n");
		}
	}
}

struct Pose {
	double arms, legs;
	Case c;
};

// The 20 poses of one body shape.
std::vector<Pose> fit_poses(const skelfit_synth::Params& shape, const std::string& label, bool quiet) {
	std::vector<Pose> poses;
	for (double arms : {30.0, 45.0, 60.0, 75.0, 90.0})
		for (double legs : {0.0, 5.0, 10.0, 15.0}) {
			skelfit_synth::Params p = shape;
			p.arm_abduction_deg = arms;
			p.leg_spread_deg = legs;
			char name[96];
			snprintf(name, sizeof(name), "%s arms %.0f legs %.0f", label.c_str(), arms, legs);
			poses.push_back(Pose{arms, legs, synth_case(name, p, quiet)});
		}
	return poses;
}

// Over the poses of one shape and mode: fitted lengths, truth lengths and fitted - truth per segment.
struct PoseSummary {
	Stat fitted[segment_count], truth[segment_count], difference[segment_count];
	size_t ok = 0, fallbacks = 0;
};

PoseSummary summarise(const std::vector<Pose>& poses, int mode) {
	PoseSummary s;
	for (const Pose& p : poses) {
		size_t count = 0;
		fallback_names(p.c.run[mode], &count);
		s.fallbacks += count;
		s.ok += p.c.run[mode].ok();
		for (int k = 0; k < segment_count; k++) {
			double f = 0, t = 0;
			bool has_t = truth_length(p.c, segments[k], &t);
			if (has_t) s.truth[k].add(t);
			if (!fitted_length(p.c.run[mode], segments[k], &f)) continue;
			s.fitted[k].add(f);
			if (has_t) s.difference[k].add(f - t);
		}
	}
	return s;
}

void print_pose_table(const std::vector<Pose>& poses, int mode) {
	printf("\n== pose, %s: segment lengths in mm (mean of left and right) fitted on the synthetic human\n",
	       mode_names[mode]);
	printf("(stature 1.75 m, 30k triangles, elbows straight) per pose, the generator's true lengths, and the\n");
	printf("fallback joints (count: names) of each fit\n\n");
	printf("%4s %4s |", "arms", "legs");
	for (int k = 0; k < segment_count; k++) printf(" %9.9s", segments[k].name);
	printf(" |");
	for (int k = 0; k < segment_count; k++) printf(" %9.9s", segments[k].name);
	printf(" | fallback joints\n%4s %4s | %-39s | %-39s |\n", "deg", "deg", "fitted", "truth");
	for (const Pose& p : poses) {
		const Run& r = p.c.run[mode];
		printf("%4.0f %4.0f |", p.arms, p.legs);
		if (!r.ok()) {
			printf(" FAILED: %-31.31s |", r.message.c_str());
		} else {
			for (int k = 0; k < segment_count; k++) {
				double f = 0;
				bool has = fitted_length(r, segments[k], &f);
				printf(" %s", number(f, has, 9).c_str());
			}
			printf(" |");
		}
		for (int k = 0; k < segment_count; k++) {
			double t = 0;
			bool has = truth_length(p.c, segments[k], &t);
			printf(" %s", number(t, has, 9).c_str());
		}
		size_t count = 0;
		std::string names = fallback_names(r, &count);
		printf(" | %zu%s%s\n", count, count ? ": " : "", names.c_str());
	}
	for (const Pose& p : poses)
		if (!p.c.run[mode].ok()) printf("  arms %.0f legs %.0f: %s\n", p.arms, p.legs, p.c.run[mode].message.c_str());
	// Spread and bias over the poses.
	PoseSummary s = summarise(poses, mode);
	printf("%-9s |", "spread");
	for (int k = 0; k < segment_count; k++) printf(" %s", number(s.fitted[k].spread(), s.fitted[k].n > 0, 9).c_str());
	printf(" |");
	for (int k = 0; k < segment_count; k++) printf(" %s", number(s.truth[k].spread(), s.truth[k].n > 0, 9).c_str());
	printf(" | (max - min over the poses)\n%-9s |", "fit-truth");
	for (int k = 0; k < segment_count; k++)
		printf(" %s", number(s.difference[k].mean(), s.difference[k].n > 0, 9).c_str());
	printf(" | %39s | (mean over the poses)\n", "");
}

void print_pose_summary(const std::vector<Pose>* shapes[], const char* const labels[], int shape_count) {
	printf("\n== pose, summary per body shape, mode and segment over the 20 poses (mm): spread = max - min over the\n");
	printf("poses; fitted - true: mean, largest |fitted - true| and the pose where it is (arms/legs deg). The\n");
	printf("body is the same in every pose (stature 1.75 m with the legs together; a spread lowers the head).\n");
	printf("bar = fitted spread <= %.0f mm with every fit ok; fits = ok fits, fb = fallback joints in all fits\n\n",
	       pose_bar_mm);
	printf("%-34s %4s %5s %4s %-9s | %-15s | %-23s | %-23s |\n", "", "", "", "", "", "mean length", "spread",
	       "fitted - true");
	printf("%-34s %4s %5s %4s %-9s | %7s %7s | %7s %7s %7s | %7s %7s %7s | %4s\n", "shape", "mode", "fits", "fb",
	       "segment", "fitted", "true", "fitted", "true", "f - t", "mean", "|max|", "at", "bar");
	size_t passed = 0, total = 0;
	for (int shape = 0; shape < shape_count; shape++)
		for (int m = 0; m < modes; m++) {
			PoseSummary s = summarise(*shapes[shape], m);
			char fits[16];
			snprintf(fits, sizeof(fits), "%zu/%zu", s.ok, shapes[shape]->size());
			for (int k = 0; k < segment_count; k++) {
				// The spread of fitted - true over the poses, and the largest |fitted - true|.
				Stat error_spread;
				double worst = 0;
				char worst_pose[32] = "-";
				for (const Pose& p : *shapes[shape]) {
					double f = 0, t = 0;
					if (!fitted_length(p.c.run[m], segments[k], &f) || !truth_length(p.c, segments[k], &t)) continue;
					error_spread.add(f - t);
					if (std::fabs(f - t) < worst) continue;
					worst = std::fabs(f - t);
					snprintf(worst_pose, sizeof(worst_pose), "%.0f/%.0f", p.arms, p.legs);
				}
				bool has = s.fitted[k].n > 0;
				bool ok = has && s.fitted[k].n == shapes[shape]->size() && s.fitted[k].spread() <= pose_bar_mm;
				passed += ok;
				total++;
				if (k == 0) printf("%-34s %4s %5s %4zu", labels[shape], mode_short[m], fits, s.fallbacks);
				else printf("%-34s %4s %5s %4s", "", "", "", "");
				printf(" %-9s | %s %s | %s %s %s | %s %s %7s | %4s\n", segments[k].name,
				       number(s.fitted[k].mean(), has).c_str(), number(s.truth[k].mean(), s.truth[k].n > 0).c_str(),
				       number(s.fitted[k].spread(), has).c_str(), number(s.truth[k].spread(), s.truth[k].n > 0).c_str(),
				       number(error_spread.spread(), error_spread.n > 0).c_str(),
				       number(s.difference[k].mean(), s.difference[k].n > 0).c_str(),
				       number(worst, error_spread.n > 0).c_str(), worst_pose, ok ? "ok" : "OVER");
			}
		}
	printf("bar (fitted spread <= %.0f mm over all 20 poses, every fit ok): %zu of %zu shape/mode/segment rows pass\n",
	       pose_bar_mm, passed, total);
}

// [tessellation] Each tessellation's result against the reference result of the same body (paper Table 1).

struct BarCount {
	size_t passed[modes] = {}, total[modes] = {};
};

void print_tessellation_header(const char* title, const char* description) {
	printf("\n== tessellation, %s\n%s\n\n", title, description);
	printf("%-40s %8s %4s | %-20s | %-15s | %7s | %4s\n", "tessellation", "tris", "mode", "all joints", "limbs+head",
	       "truth", "bar");
	printf("%-40s %8s %4s | %7s %7s %4s | %7s %7s | %7s |\n", "", "", "", "mean", "max", "n", "mean", "max", "mean");
}

// One row per mode: the differences against the reference over the evaluated and the key joints, the mean error
// against the truth over the evaluated joints, and the bar for tessellations of 3k triangles and more.
void print_tessellation_rows(const Case& c, const Case& reference, bool is_reference,
                             const std::vector<int32_t>& evaluated, BarCount* bar) {
	const std::vector<int32_t> key(std::begin(key_joints), std::end(key_joints));
	for (int m = 0; m < modes; m++) {
		printf("%-40s %8zu %4s |", m == 0 ? c.name.c_str() : "", c.triangles, mode_short[m]);
		size_t missing = 0;
		Stat truth = mesh_error(c, m, evaluated, &missing);
		std::string truth_text = number(truth.mean(), truth.n > 0);
		if (is_reference) {
			printf(" %-38s | %s |\n", reference.run[m].ok() ? "(reference)" : "(reference FAILED)", truth_text.c_str());
			continue;
		}
		bool applies = c.nominal >= tessellation_bar_triangles;
		if (applies) bar->total[m]++;
		if (!c.run[m].ok() || !reference.run[m].ok()) {
			printf(" %-38s | %s | %4s\n", c.run[m].ok() ? "- (reference failed)" : "FAILED", truth_text.c_str(),
			       applies ? "OVER" : "-");
			continue;
		}
		Stat all = run_difference(c.run[m], reference.run[m], evaluated);
		Stat limbs = run_difference(c.run[m], reference.run[m], key);
		bool ok = applies && all.n && all.mean() <= tessellation_bar_mm;
		if (ok) bar->passed[m]++;
		printf(" %s %4zu | %s | %s | %4s\n", mean_max(all).c_str(), all.n, mean_max(limbs).c_str(), truth_text.c_str(),
		       applies ? (ok ? "ok" : "OVER") : "-");
	}
}

// The meshes made here from the own_base body: subdivided twice, clustered to ~6k and ~12k triangles and
// decimated to 1.5k, 3k, 6k and 12k.
void make_own_tessellations(const Case& base, const skelfit_io::ObjMesh& mesh, std::vector<Case>& own, bool quiet) {
	auto derived = [&](const std::string& suffix, const std::string& note) {
		Case c;
		c.name = base.name + "__" + suffix;
		c.group = "own";
		c.note = note;
		memcpy(c.has_truth, base.has_truth, sizeof(c.has_truth));
		memcpy(c.truth, base.truth, sizeof(c.truth));
		return c;
	};
	{
		Case c = derived("own_sub2", "2x midpoint subdivision of the base (same surface, same truth)");
		fit_both(c, subdivide(subdivide(mesh)), quiet);
		own.push_back(c);
	}
	for (size_t target : {size_t(6000), size_t(12000)}) {
		std::string note;
		skelfit_io::ObjMesh m = cluster_described(mesh, target, &note);
		Case c = derived("own_cluster" + std::to_string(target / 1000) + "k", note);
		fit_both(c, m, quiet);
		own.push_back(c);
	}
	// Decimated as a level-of-detail tool makes them: the same surface at fewer triangles.
	for (size_t target : {size_t(1500), size_t(3000), size_t(6000), size_t(12000)}) {
		Case c = derived("own_qem" + (target == 1500 ? std::string("1.5") : std::to_string(target / 1000)) + "k",
		                 "quadric edge-collapse decimation (Garland & Heckbert 1997) of the base to " +
		                     std::to_string(target) + " triangles");
		fit_both(c, skelfit_io::decimate(mesh, target), quiet);
		own.push_back(c);
	}
}

void print_bar(const BarCount& bar) {
	for (int m = 0; m < modes; m++)
		printf("  bar (mean difference <= %.0f mm from %zu triangles up), %s: %zu of %zu tessellations pass\n",
		       tessellation_bar_mm, tessellation_bar_triangles, mode_names[m], bar.passed[m], bar.total[m]);
}

void print_corpus_tessellations(const std::vector<Case>& cases, const std::vector<Case>& own,
                                const std::vector<int32_t>& evaluated) {
	print_tessellation_header("corpus groups: joint difference in mm of each tessellation's result against the base "
	                          "mesh's (27k)",
	                          "result, over the evaluated joints (all) and the 12 limb joints + skullbase + vc7 valid "
	                          "in both; truth =\nmean error against the ground truth; the '__own_*' meshes are made "
	                          "here from male_average");
	BarCount bar;
	std::map<std::string, size_t> corpus_index;
	for (size_t i = 0; i < cases.size(); i++)
		if (cases[i].group == "corpus" && cases[i].loaded) corpus_index[cases[i].name] = i;
	for (const auto& base : corpus_index) {
		// The variants NAME__* of this base body and the meshes made here from it, by triangle count.
		std::vector<const Case*> variants;
		for (const auto& other : corpus_index)
			if (other.first.compare(0, base.first.size() + 2, base.first + "__") == 0)
				variants.push_back(&cases[other.second]);
		for (const Case& c : own)
			if (c.name.compare(0, base.first.size() + 2, base.first + "__") == 0) variants.push_back(&c);
		if (variants.empty()) continue;
		const Case& reference = cases[base.second];
		variants.push_back(&reference);
		std::stable_sort(variants.begin(), variants.end(),
		                 [](const Case* a, const Case* b) { return a->triangles < b->triangles; });
		for (const Case* c : variants) print_tessellation_rows(*c, reference, c == &reference, evaluated, &bar);
	}
	for (const Case& c : own) printf("  %s: %s\n", c.name.c_str(), c.note.c_str());
	if (!own.empty()) printf("  note: %s\n", clustering_caveat);
	print_bar(bar);
}

void print_synth_tessellations(const std::vector<Case>& synth, size_t reference_index,
                               const std::vector<int32_t>& evaluated) {
	print_tessellation_header("synthetic human (A-pose, default shape): joint difference in mm of each "
	                          "resolution's result",
	                          "against the 27000-triangle result, over the evaluated joints (all) and the 12 limb "
	                          "joints + skullbase +\nvc7 valid in both; truth = mean error against the generator's "
	                          "joints; the bar applies from 3000 requested");
	BarCount bar;
	for (size_t i = 0; i < synth.size(); i++)
		print_tessellation_rows(synth[i], synth[reference_index], i == reference_index, evaluated, &bar);
	for (const Case& c : synth)
		if (!c.note.empty()) printf("  %s: %s\n", c.name.c_str(), c.note.c_str());
	printf("  note: %s\n", clustering_caveat);
	print_bar(bar);
}

// [characters] Artist-made game characters (../shared/data/characters): the fit against the artist's joints,
// which are rig conventions rather than anatomy (see that folder's README), and structural checks that hold
// under any convention.

const int char_modes = 3;
const char* const char_mode_short[char_modes] = {"hint", "auto", "rot"};
const char* const char_mode_names[char_modes] = {"hinted (--up +y --front +z)", "unhinted",
                                                 "turned Z-up facing +X, unhinted"};
// The joints compared with the artist's: knees, ankles, shoulders, elbows, wrists (the hips apart: Mixamo-style
// and Quaternius rigs put them 3..8 cm from the anatomical centre).
const int32_t char_limb_joints[] = {SKELFIT_JOINT_L_KNEE,       SKELFIT_JOINT_R_KNEE,     SKELFIT_JOINT_L_TALOCRURAL,
                                    SKELFIT_JOINT_R_TALOCRURAL, SKELFIT_JOINT_L_SHOULDER, SKELFIT_JOINT_R_SHOULDER,
                                    SKELFIT_JOINT_L_ELBOW,      SKELFIT_JOINT_R_ELBOW,    SKELFIT_JOINT_L_RADIOCARPAL,
                                    SKELFIT_JOINT_R_RADIOCARPAL};

struct Character {
	std::string name;
	size_t triangles = 0;
	bool has_truth[SKELFIT_JOINT_COUNT] = {};
	double truth[SKELFIT_JOINT_COUNT][3] = {};
	Run run[char_modes];
	std::string failed_checks[char_modes]; // structural checks that failed, comma-separated
};

// The rotated mode: (x, y, z) -> (z, x, y) takes +Y up to +Z and the +Z front to +X (a proper rotation).
void rotate_to_z_up(std::vector<float>& p) {
	for (size_t i = 0; i + 2 < p.size(); i += 3) {
		float x = p[i], y = p[i + 1], z = p[i + 2];
		p[i] = z;
		p[i + 1] = x;
		p[i + 2] = y;
	}
}

void rotate_back(float* q) {
	float x = q[0], y = q[1], z = q[2];
	q[0] = y;
	q[1] = z;
	q[2] = x;
}

// Whether a point is enclosed by the mesh: a ray in each of 26 directions (cube faces, edges, corners) hits a
// triangle. Robust to open clothing, overlapping parts and gaps, unlike a parity test; `hits` gets the count.
bool enclosed(const skelfit_io::ObjMesh& m, const float* point, int* hits) {
	double o[3] = {point[0], point[1], point[2]};
	int count = 0;
	for (int dx = -1; dx <= 1; dx++)
		for (int dy = -1; dy <= 1; dy++)
			for (int dz = -1; dz <= 1; dz++) {
				if (!dx && !dy && !dz) continue;
				double n = std::sqrt(double(dx * dx + dy * dy + dz * dz));
				double d[3] = {dx / n, dy / n, dz / n};
				bool hit = false;
				for (size_t t = 0; t + 2 < m.indices.size() && !hit; t += 3) {
					const float* a = &m.positions[3 * size_t(m.indices[t])];
					const float* b = &m.positions[3 * size_t(m.indices[t + 1])];
					const float* c = &m.positions[3 * size_t(m.indices[t + 2])];
					double e1[3], e2[3], s[3];
					for (int k = 0; k < 3; k++) {
						e1[k] = double(b[k]) - a[k];
						e2[k] = double(c[k]) - a[k];
						s[k] = o[k] - a[k];
					}
					double p[3] = {d[1] * e2[2] - d[2] * e2[1], d[2] * e2[0] - d[0] * e2[2],
					               d[0] * e2[1] - d[1] * e2[0]};
					double det = e1[0] * p[0] + e1[1] * p[1] + e1[2] * p[2];
					if (std::fabs(det) < 1e-18) continue;
					double u = (s[0] * p[0] + s[1] * p[1] + s[2] * p[2]) / det;
					if (u < 0 || u > 1) continue;
					double q[3] = {s[1] * e1[2] - s[2] * e1[1], s[2] * e1[0] - s[0] * e1[2],
					               s[0] * e1[1] - s[1] * e1[0]};
					double v = (d[0] * q[0] + d[1] * q[1] + d[2] * q[2]) / det;
					if (v < 0 || u + v > 1) continue;
					double t_hit = (e2[0] * q[0] + e2[1] * q[1] + e2[2] * q[2]) / det;
					if (t_hit > 0) hit = true;
				}
				if (hit) count++;
			}
	*hits = count;
	return count >= 25;
}

// The structural checks of one successful fit (positions in the character's own frame): every joint enclosed
// by the mesh; left joints on the character's left (+X) of their right partners; the skull base below the top
// of the skull and above C7/T1; each limb joint nearer to its own limb of the artist's skeleton than to any
// other limb. Returns the failed checks as "name:joint" items.
std::string structural_checks(const Character& ch, const Run& r, const skelfit_io::ObjMesh& m) {
	std::string failed;
	auto fail = [&](const std::string& what) { failed += (failed.empty() ? "" : ",") + what; };
	for (int32_t j = 0; j < SKELFIT_JOINT_COUNT; j++) {
		if (!r.valid(j)) continue;
		if (j == SKELFIT_JOINT_SKULL_TIP || j == SKELFIT_JOINT_L_METATARSOPHALANGEAL ||
		    j == SKELFIT_JOINT_R_METATARSOPHALANGEAL)
			continue; // on the surface by definition (vertex of the head, ball of the foot near the sole)
		int hits = 0;
		if (!enclosed(m, r.joints[j].position, &hits))
			fail(std::string("outside:") + skelfit_joint_name(j) + "(" + std::to_string(hits) + "/26)");
	}
	const int32_t pairs[][2] = {{SKELFIT_JOINT_L_HIP, SKELFIT_JOINT_R_HIP},
	                            {SKELFIT_JOINT_L_KNEE, SKELFIT_JOINT_R_KNEE},
	                            {SKELFIT_JOINT_L_TALOCRURAL, SKELFIT_JOINT_R_TALOCRURAL},
	                            {SKELFIT_JOINT_L_SHOULDER, SKELFIT_JOINT_R_SHOULDER},
	                            {SKELFIT_JOINT_L_ELBOW, SKELFIT_JOINT_R_ELBOW},
	                            {SKELFIT_JOINT_L_RADIOCARPAL, SKELFIT_JOINT_R_RADIOCARPAL}};
	for (const auto& pair : pairs)
		if (r.valid(pair[0]) && r.valid(pair[1]) && r.joints[pair[0]].position[0] <= r.joints[pair[1]].position[0])
			fail(std::string("side:") + skelfit_joint_name(pair[0]));
	const float* base = r.joints[SKELFIT_JOINT_SKULLBASE].position;
	if (r.joints[SKELFIT_JOINT_SKULL_TIP].position[1] <= base[1] || r.joints[SKELFIT_JOINT_VC7].position[1] >= base[1])
		fail("order:skullbase");
	// Each limb joint against the artist's limb chains (segments between mapped joints).
	struct Chain {
		int32_t a, b;
		int limb; // 0 left arm, 1 right arm, 2 left leg, 3 right leg
	};
	const Chain chains[] = {
	    {SKELFIT_JOINT_L_SHOULDER, SKELFIT_JOINT_L_ELBOW, 0}, {SKELFIT_JOINT_L_ELBOW, SKELFIT_JOINT_L_RADIOCARPAL, 0},
	    {SKELFIT_JOINT_R_SHOULDER, SKELFIT_JOINT_R_ELBOW, 1}, {SKELFIT_JOINT_R_ELBOW, SKELFIT_JOINT_R_RADIOCARPAL, 1},
	    {SKELFIT_JOINT_L_HIP, SKELFIT_JOINT_L_KNEE, 2},       {SKELFIT_JOINT_L_KNEE, SKELFIT_JOINT_L_TALOCRURAL, 2},
	    {SKELFIT_JOINT_R_HIP, SKELFIT_JOINT_R_KNEE, 3},       {SKELFIT_JOINT_R_KNEE, SKELFIT_JOINT_R_TALOCRURAL, 3}};
	auto segment_distance = [](const float* p, const double* a, const double* b) {
		double ab[3], ap[3], len2 = 0, dot = 0;
		for (int k = 0; k < 3; k++) {
			ab[k] = b[k] - a[k];
			ap[k] = p[k] - a[k];
			len2 += ab[k] * ab[k];
			dot += ab[k] * ap[k];
		}
		double t = len2 > 0 ? std::min(1.0, std::max(0.0, dot / len2)) : 0, d2 = 0;
		for (int k = 0; k < 3; k++) d2 += (ap[k] - t * ab[k]) * (ap[k] - t * ab[k]);
		return std::sqrt(d2);
	};
	const int32_t limb_of[][2] = {{SKELFIT_JOINT_L_ELBOW, 0}, {SKELFIT_JOINT_L_RADIOCARPAL, 0},
	                              {SKELFIT_JOINT_R_ELBOW, 1}, {SKELFIT_JOINT_R_RADIOCARPAL, 1},
	                              {SKELFIT_JOINT_L_KNEE, 2},  {SKELFIT_JOINT_L_TALOCRURAL, 2},
	                              {SKELFIT_JOINT_R_KNEE, 3},  {SKELFIT_JOINT_R_TALOCRURAL, 3}};
	for (const auto& jl : limb_of) {
		if (!r.valid(jl[0])) continue;
		double best = 1e30;
		int best_limb = -1;
		for (const Chain& c : chains) {
			if (!ch.has_truth[c.a] || !ch.has_truth[c.b]) continue;
			double d = segment_distance(r.joints[jl[0]].position, ch.truth[c.a], ch.truth[c.b]);
			if (d < best) {
				best = d;
				best_limb = c.limb;
			}
		}
		if (best_limb >= 0 && best_limb != jl[1]) fail(std::string("limb:") + skelfit_joint_name(jl[0]));
	}
	return failed;
}

// The artist's joints of NAME.joints mapped to H-Anim ids by NAME.map.
bool read_character_truth(const std::string& dir, Character& ch, std::string& error) {
	std::vector<skelfit_io::NamedJoint> rig;
	if (!skelfit_io::read_joints_file((dir + "/" + ch.name + ".joints").c_str(), rig, error)) return false;
	std::string map_path = dir + "/" + ch.name + ".map";
	FILE* f = fopen(map_path.c_str(), "rb");
	if (!f) {
		error = "cannot open " + map_path;
		return false;
	}
	char line[512];
	while (fgets(line, sizeof(line), f)) {
		char hanim[128], bone[256];
		if (line[0] == '#' || sscanf(line, "%127s %255s", hanim, bone) != 2) continue;
		int32_t id = skelfit_joint_from_name(hanim);
		if (id == SKELFIT_JOINT_UNKNOWN) continue;
		for (const skelfit_io::NamedJoint& j : rig)
			if (j.name == bone) {
				ch.has_truth[id] = true;
				memcpy(ch.truth[id], j.position, sizeof(ch.truth[id]));
			}
	}
	fclose(f);
	return true;
}

// Sorted NAMEs of the NAME.obj files in dir that have NAME.joints and NAME.map beside them.
std::vector<std::string> characters_in(const std::string& dir) {
	return obj_names_with(dir, {".joints", ".map"});
}

// Fits every character in the three modes and prints the table; returns the number of unreadable files.
size_t evaluate_characters(const std::string& dir, bool quiet) {
	std::vector<Character> characters;
	size_t unreadable = 0;
	for (const std::string& name : characters_in(dir)) {
		Character ch;
		ch.name = name;
		std::string error;
		skelfit_io::ObjMesh mesh;
		if (!skelfit_io::read_obj_file((dir + "/" + name + ".obj").c_str(), mesh, error) ||
		    !read_character_truth(dir, ch, error)) {
			fprintf(stderr, "skelfit_eval: %s\n", error.c_str());
			unreadable++;
			continue;
		}
		ch.triangles = mesh.indices.size() / 3;
		if (!quiet) {
			fflush(stdout);
			fprintf(stderr, "fitting %-40s %8zu triangles\n", name.c_str(), ch.triangles);
		}
		ch.run[0] = fit(mesh, true);
		ch.run[1] = fit(mesh, false);
		skelfit_io::ObjMesh turned = mesh;
		rotate_to_z_up(turned.positions);
		ch.run[2] = fit(turned, false);
		for (int32_t j = 0; j < SKELFIT_JOINT_COUNT; j++) rotate_back(ch.run[2].joints[j].position);
		for (int m = 0; m < char_modes; m++)
			if (ch.run[m].ok()) ch.failed_checks[m] = structural_checks(ch, ch.run[m], mesh);
		characters.push_back(ch);
	}
	if (characters.empty()) return unreadable;

	printf("\n== characters: artist-made game characters (%s), error in mm against the artist's joints\n", dir.c_str());
	printf("(limbs = knees, ankles, shoulders, elbows, wrists that the rig maps; hips apart; checks = structural:\n"
	       " every joint enclosed by the mesh, left joints left, skull base under the skull top, limb joints on\n"
	       " their own limb; modes: %s / %s / %s)\n\n",
	       char_mode_names[0], char_mode_names[1], char_mode_names[2]);
	printf("%-18s %6s | %-4s %7s %7s %7s %7s %7s | checks\n", "character", "tris", "mode", "limbs", "max", "hips",
	       "skull", "vc7");
	Stat all_limbs[char_modes];
	int fitted[char_modes] = {}, checked[char_modes] = {};
	for (const Character& ch : characters) {
		for (int m = 0; m < char_modes; m++) {
			const Run& r = ch.run[m];
			printf("%-18s %6s | %-4s ", m == 0 ? ch.name.c_str() : "",
			       m == 0 ? std::to_string(ch.triangles).c_str() : "", char_mode_short[m]);
			if (!r.ok()) {
				printf("refused: %s\n", r.message.c_str());
				continue;
			}
			fitted[m]++;
			Stat limbs, hips;
			for (int32_t j : char_limb_joints)
				if (ch.has_truth[j] && r.valid(j)) {
					double e = distance_mm(r.joints[j].position, ch.truth[j]);
					limbs.add(e);
					all_limbs[m].add(e);
				}
			for (int32_t j : {SKELFIT_JOINT_L_HIP, SKELFIT_JOINT_R_HIP})
				if (ch.has_truth[j] && r.valid(j)) hips.add(distance_mm(r.joints[j].position, ch.truth[j]));
			bool skull = ch.has_truth[SKELFIT_JOINT_SKULLBASE], vc7 = ch.has_truth[SKELFIT_JOINT_VC7];
			printf("%7s %7s %7s %s %s | %s\n", number(limbs.mean(), limbs.n > 0).c_str(),
			       number(limbs.max, limbs.n > 0).c_str(), number(hips.mean(), hips.n > 0).c_str(),
			       number(skull ? distance_mm(r.joints[SKELFIT_JOINT_SKULLBASE].position,
			                                  ch.truth[SKELFIT_JOINT_SKULLBASE])
			                    : 0,
			              skull)
			           .c_str(),
			       number(vc7 ? distance_mm(r.joints[SKELFIT_JOINT_VC7].position, ch.truth[SKELFIT_JOINT_VC7]) : 0, vc7)
			           .c_str(),
			       ch.failed_checks[m].empty() ? "ok" : ch.failed_checks[m].c_str());
			if (ch.failed_checks[m].empty()) checked[m]++;
		}
	}
	printf("\n");
	for (int m = 0; m < char_modes; m++)
		printf("%-8s fitted %2d of %zu, checks passed %2d; limb joints %s mm (mean, max)\n", char_mode_short[m],
		       fitted[m], characters.size(), checked[m], mean_max(all_limbs[m]).c_str());
	return unreadable;
}

const char* const usage_text =
    "usage: skelfit_eval [--data DIR] [--joint NAME]... [--section corpus|characters|pose|tessellation|adapt|all] "
    "[--quiet] [--save-meshes DIR]\n";

int usage_error(const std::string& message) {
	fprintf(stderr, "skelfit_eval: %s\n%s", message.c_str(), usage_text);
	return 2;
}

// [SECTION] adapt: the caller's own skeleton adapted to a mesh (issue 16)

struct AdaptRun {
	int32_t status = -1;
	std::vector<skelfit_adapted_joint> out;
	skelfit_adapt_report report = {};
	skelfit_report fit = {};
	skelfit_joint fitted[SKELFIT_JOINT_COUNT] = {};
};

// A .joints skeleton as skelfit_adapt's input: roles from the names, no parents (the data's files have none).
std::vector<skelfit_user_joint> user_joints_of(const std::vector<skelfit_io::NamedJoint>& rig) {
	std::vector<skelfit_user_joint> user(rig.size());
	for (size_t i = 0; i < rig.size(); i++) {
		user[i].name = rig[i].name.c_str();
		user[i].role = SKELFIT_ROLE_FROM_NAME;
		user[i].parent = -1;
		for (int k = 0; k < 3; k++) user[i].position[k] = float(rig[i].position[k]);
	}
	return user;
}

AdaptRun adapt_to(const skelfit_io::ObjMesh& mesh, const std::vector<skelfit_user_joint>& skeleton) {
	AdaptRun r;
	r.out.resize(skeleton.size());
	r.status = skelfit_fit_adapt(r.out.data(), skeleton.data(), skeleton.size(), r.fitted, mesh.indices.data(),
	                             mesh.indices.size(), mesh.positions.data(), mesh.positions.size() / 3, 12, nullptr,
	                             nullptr, &r.fit, &r.report);
	return r;
}

// The BVH skeletons of DIR/bvh onto DIR/makehuman/corpus/male_average: rest-pose limb joints against the truth,
// every bone's world direction in every frame against the original motion's; MakeHuman's skeletons of the other
// corpus bodies onto male_average; the characters' rigs' roles against their .map files. Returns unreadable files.
size_t evaluate_adaption(const std::string& data, bool quiet) {
	size_t unreadable = 0;
	std::string corpus = data + "/makehuman/corpus/";
	skelfit_io::ObjMesh mesh;
	std::vector<skelfit_io::NamedJoint> truth_joints;
	std::string error;
	if (!skelfit_io::read_obj_file((corpus + "male_average.obj").c_str(), mesh, error) ||
	    !skelfit_io::read_joints_file((corpus + "male_average.hanim.joints").c_str(), truth_joints, error)) {
		fprintf(stderr, "skelfit_eval: %s\n", error.c_str());
		return 1;
	}
	std::map<std::string, std::vector<double>> truth;
	for (const auto& t : truth_joints) truth[t.name] = {t.position[0], t.position[1], t.position[2]};
	static const int32_t limbs[] = {SKELFIT_JOINT_L_HIP,      SKELFIT_JOINT_R_HIP,         SKELFIT_JOINT_L_KNEE,
	                                SKELFIT_JOINT_R_KNEE,     SKELFIT_JOINT_L_TALOCRURAL,  SKELFIT_JOINT_R_TALOCRURAL,
	                                SKELFIT_JOINT_L_SHOULDER, SKELFIT_JOINT_R_SHOULDER,    SKELFIT_JOINT_L_ELBOW,
	                                SKELFIT_JOINT_R_ELBOW,    SKELFIT_JOINT_L_RADIOCARPAL, SKELFIT_JOINT_R_RADIOCARPAL};
	printf("\nAdaption of your own skeleton (skelfit_fit_adapt) onto male_average\n");
	printf("(limbs: hips, knees, ankles, shoulders, elbows, wrists of the written BVH's rest pose against the truth:\n"
	       " mean and max with the root placed on the truth's, and the mean as written, which is the fit's own;\n"
	       " directions: the largest angle over all frames between a bone's world direction and the original\n"
	       " motion's turned into the mesh's frame: bones = joint to the mean of its children, as Blender draws\n"
	       " them; segments = parent to each child; branched = segments from joints with several children)\n\n");
	printf("%-18s %-14s %6s %5s %5s %5s | %6s %6s %7s | %8s %8s %8s | %s\n", "skeleton", "convention", "joints", "role",
	       "spine", "rigid", "limbs", "max", "written", "bones", "segments", "branched", "frames");
	std::vector<std::string> files;
	for (const char* f : {"01_01.bvh", "Boxing_Toes.bvh"}) files.push_back(f);
	for (const std::string& f : files) {
		skelfit_bvh::Bvh motion;
		if (!skelfit_bvh::read_bvh_file((data + "/bvh/" + f).c_str(), motion, error)) {
			fprintf(stderr, "skelfit_eval: %s\n", error.c_str());
			unreadable++;
			continue;
		}
		std::vector<skelfit_bvh::Vec3> rest;
		skelfit_bvh::rest_positions(motion, rest);
		std::vector<skelfit_user_joint> user(motion.joints.size());
		for (size_t i = 0; i < motion.joints.size(); i++) {
			user[i].name = motion.joints[i].name.c_str();
			user[i].role = SKELFIT_ROLE_FROM_NAME;
			user[i].parent = motion.joints[i].parent;
			for (int k = 0; k < 3; k++) user[i].position[k] = float(rest[i][size_t(k)]);
		}
		AdaptRun a = adapt_to(mesh, user);
		if (a.status != SKELFIT_OK) {
			printf("%-18s adaption failed: %s (%s)\n", f.c_str(), skelfit_status_string(a.status), a.report.message);
			continue;
		}
		// The motion retargeted as the CLI does it, then its rest pose read off the written file.
		skelfit_bvh::Bvh out, back;
		std::string text;
		if (skelfit_bvh::retarget_adapted(motion, a.out, a.report, a.fit.frame, out, error))
			text = skelfit_bvh::format_bvh(out);
		if (text.empty() || !skelfit_bvh::parse_bvh(text.c_str(), text.size(), f.c_str(), back, error)) {
			printf("%-18s retargeting failed: %s\n", f.c_str(), error.c_str());
			continue;
		}
		double rotation[3][3];
		for (int r = 0; r < 3; r++)
			for (int k = 0; k < 3; k++) rotation[r][k] = double(a.report.rotation[r][k]);
		std::vector<skelfit_bvh::Vec3> written;
		skelfit_bvh::rest_positions(back, written);
		// Root placed: the written rest pose moved so that its root is the truth's humanoid_root.
		const std::vector<double>& root = truth["humanoid_root"];
		double shift[3] = {root[0] - written[0][0], root[1] - written[0][1], root[2] - written[0][2]};
		double sum = 0, worst = 0, sum_written = 0;
		int n = 0;
		for (int32_t id : limbs)
			for (size_t i = 0; i < a.out.size(); i++)
				if (a.out[i].role == id) {
					const std::vector<double>& t = truth[skelfit_joint_name(id)];
					double d = 0, w = 0;
					for (int k = 0; k < 3; k++) {
						double e = written[i][size_t(k)] + shift[k] - t[size_t(k)];
						double g = written[i][size_t(k)] - t[size_t(k)];
						d += e * e, w += g * g;
					}
					d = std::sqrt(d) * 1000;
					sum += d, worst = std::max(worst, d), n++;
					sum_written += std::sqrt(w) * 1000;
				}
		skelfit_bvh::DirectionErrors de;
		if (!skelfit_bvh::direction_errors(motion, back, rotation, de, error)) de.max_bone = -1;
		printf("%-18s %-14s %6zu %5u %5u %5u | %6.1f %6.1f %7.1f | %8.3f %8.3f %8.3f | %zu\n", f.c_str(),
		       skelfit_convention_name(a.report.convention), user.size(), a.report.role_count, a.report.spine_count,
		       a.report.rigid_count + a.report.global_count, n ? sum / n : -1.0, worst, n ? sum_written / n : -1.0,
		       de.max_bone, de.max_segment, de.max_branched_segment, motion.frame_count);
	}
	// MakeHuman's default rig of every other corpus body (no parents), onto male_average, against its own truth.
	std::vector<skelfit_io::NamedJoint> own;
	if (!skelfit_io::read_joints_file((corpus + "male_average.joints").c_str(), own, error)) return unreadable + 1;
	std::map<std::string, const skelfit_io::NamedJoint*> own_of;
	for (const auto& j : own) own_of[j.name] = &j;
	double sums[3] = {}, counts[3] = {}, worst_role = 0;
	int bodies = 0;
	for (const std::string& name : meshes_with_truth(corpus.substr(0, corpus.size() - 1))) {
		if (name == "male_average" || name.find("__") != std::string::npos) continue;
		std::vector<skelfit_io::NamedJoint> rig;
		if (!skelfit_io::read_joints_file((corpus + name + ".joints").c_str(), rig, error)) continue;
		std::vector<skelfit_user_joint> user = user_joints_of(rig);
		AdaptRun a = adapt_to(mesh, user);
		if (a.status != SKELFIT_OK) continue;
		++bodies;
		for (size_t i = 0; i < rig.size(); i++) {
			auto it = own_of.find(rig[i].name);
			if (it == own_of.end()) continue;
			double d = 0;
			for (int k = 0; k < 3; k++) {
				double e = double(a.out[i].position[k]) - it->second->position[k];
				d += e * e;
			}
			d = std::sqrt(d) * 1000;
			int c = (a.out[i].flags & SKELFIT_ADAPT_FLAG_ROLE)    ? 0
			        : (a.out[i].flags & SKELFIT_ADAPT_FLAG_SPINE) ? 1
			                                                      : 2;
			sums[c] += d, counts[c] += 1;
			if (c == 0) worst_role = std::max(worst_role, d);
		}
	}
	if (bodies)
		printf("\nMakeHuman rigs of %d other corpus bodies onto male_average, against its own joints (mm): by role "
		       "%.1f mean (%.0f joints, max %.1f); spine %.1f (%.0f); rigid: fingers, toes, face, twist %.1f (%.0f)\n",
		       bodies, sums[0] / counts[0], counts[0], worst_role, sums[1] / counts[1], counts[1], sums[2] / counts[2],
		       counts[2]);
	// The characters' rigs: the role each mapped bone gets.
	skelfit_joint anatomy[SKELFIT_JOINT_COUNT];
	uint32_t anatomy_count = 0;
	skelfit_report anatomy_report;
	bool fitted = skelfit_fit(anatomy, SKELFIT_JOINT_COUNT, &anatomy_count, mesh.indices.data(), mesh.indices.size(),
	                          mesh.positions.data(), mesh.positions.size() / 3, 12, nullptr, 0, nullptr,
	                          &anatomy_report) == SKELFIT_OK;
	int rigs = 0, agree = 0, total = 0;
	std::string dir = data + "/characters/";
	for (const std::string& name : characters_in(data + "/characters")) {
		std::vector<skelfit_io::NamedJoint> rig;
		if (!fitted || !skelfit_io::read_joints_file((dir + name + ".joints").c_str(), rig, error)) continue;
		std::vector<skelfit_user_joint> user = user_joints_of(rig);
		// Onto male_average's fitted anatomy (any would do: the roles do not depend on it).
		std::vector<skelfit_adapted_joint> out(user.size());
		skelfit_adapt_report ar;
		if (skelfit_adapt(out.data(), user.data(), user.size(), anatomy, SKELFIT_JOINT_COUNT, nullptr, &ar) !=
		    SKELFIT_OK)
			continue;
		++rigs;
		FILE* f = fopen((dir + name + ".map").c_str(), "rb");
		if (!f) continue;
		char line[512], hanim[128], bone[256];
		std::string wrong;
		while (fgets(line, sizeof(line), f)) {
			if (line[0] == '#' || sscanf(line, "%127s %255s", hanim, bone) != 2) continue;
			int32_t want = skelfit_joint_from_name(hanim);
			if (want == SKELFIT_JOINT_SACROILIAC) want = SKELFIT_JOINT_HUMANOID_ROOT; // the rig's pelvis
			for (size_t i = 0; i < rig.size(); i++)
				if (rig[i].name == bone) {
					++total;
					if (out[i].role == want) ++agree;
					else wrong += std::string(" ") + bone;
				}
		}
		fclose(f);
		if (!quiet || !wrong.empty())
			printf("  %-18s %-22s %3zu joints: %u by role, %u spine, %u rigid%s%s\n", name.c_str(),
			       skelfit_convention_name(ar.convention), rig.size(), ar.role_count, ar.spine_count,
			       ar.rigid_count + ar.global_count, wrong.empty() ? "" : "; wrong:", wrong.c_str());
	}
	if (rigs) printf("character rigs: %d, mapped bones given the map's role %d of %d\n", rigs, agree, total);
	return unreadable;
}
} // namespace

int main(int argc, char** argv) {
	auto start = std::chrono::steady_clock::now();
	// Arguments.
	const char* env = getenv("SKELFIT_DATA");
	std::string data = env && *env ? env : "../shared/data";
	std::string section = "all";
	std::vector<int32_t> evaluated;
	bool quiet = false;
	for (int i = 1; i < argc; i++) {
		std::string arg = argv[i];
		if (arg == "-h" || arg == "--help") {
			printf("%s", usage_text);
			printf(
			    "Evaluates the fit, with and without up/front hints, in mm:\n"
			    "  corpus        errors against the ground truth of the meshes of DIR (default ../shared/data or\n"
			    "                $SKELFIT_DATA), per mesh and per joint; re-posed bodies' segment lengths\n"
			    "                against the same body at rest\n"
			    "  characters    artist-made game characters (DIR/characters): errors against the artist's\n"
			    "                joints and structural checks, hinted, unhinted and turned Z-up facing +X\n"
			    "  pose          segment lengths of synthetic humans over 20 arm/leg poses (paper §4)\n"
			    "  tessellation  each tessellation's result against the 27k-triangle result (paper Table 1), for\n"
			    "                the corpus groups and for synthetic humans\n"
			    "  adapt         your own skeleton adapted: the BVH files onto male_average (rest pose, bone\n"
			    "                directions over the motion), MakeHuman rigs of other bodies, the characters' rigs\n"
			    "--joint limits the per-mesh, per-joint and 'all joints' columns to the named H-Anim joints;\n"
			    "--quiet leaves out the progress lines, the per-mesh table and the per-pose tables;\n"
			    "--save-meshes writes every mesh made here (decimated, clustered, synthetic) with its truth to DIR.\n");
			return 0;
		} else if (arg == "--quiet") {
			quiet = true;
		} else if (arg == "--data" || arg == "--joint" || arg == "--section" || arg == "--save-meshes") {
			if (i + 1 >= argc) return usage_error(arg + " needs a value");
			std::string value = argv[++i];
			if (arg == "--data") {
				data = value;
			} else if (arg == "--save-meshes") {
				if (!is_directory(value)) return usage_error("--save-meshes: no folder '" + value + "'");
				save_dir = value;
			} else if (arg == "--section") {
				if (value != "corpus" && value != "characters" && value != "pose" && value != "tessellation" &&
				    value != "adapt" && value != "all")
					return usage_error("unknown section '" + value + "'");
				section = value;
			} else {
				int32_t id = skelfit_joint_from_name(value.c_str());
				if (id == SKELFIT_JOINT_UNKNOWN) return usage_error("unknown joint name '" + value + "'");
				if (std::find(evaluated.begin(), evaluated.end(), id) == evaluated.end()) evaluated.push_back(id);
			}
		} else {
			return usage_error("unknown argument '" + arg + "'");
		}
	}
	if (evaluated.empty())
		for (int32_t j = 0; j < SKELFIT_JOINT_COUNT; j++) evaluated.push_back(j);
	std::sort(evaluated.begin(), evaluated.end());
	bool do_corpus = section == "all" || section == "corpus";
	bool do_characters = section == "all" || section == "characters";
	bool do_pose = section == "all" || section == "pose";
	bool do_tessellation = section == "all" || section == "tessellation";
	bool do_adapt = section == "all" || section == "adapt";

	// The meshes with ground truth: the rest-pose corpus, and for the corpus section the posed bodies and the
	// assimp human.
	std::vector<Case> cases, own;
	bool have_data = is_directory(data);
	if ((do_corpus || do_characters || do_tessellation) && !have_data)
		printf("skelfit_eval: the data folder %s is absent; the corpus parts are skipped.\n", data.c_str());
	auto add_folder = [&](const std::string& dir, const std::string& group) {
		for (const std::string& name : meshes_with_truth(dir)) {
			Case c;
			c.name = name;
			c.group = group;
			c.obj = dir + "/" + name + ".obj";
			c.truth_path = dir + "/" + name + ".hanim.joints";
			cases.push_back(c);
		}
	};
	if (have_data && (do_corpus || do_tessellation)) add_folder(data + "/makehuman/corpus", "corpus");
	if (have_data && do_corpus) {
		add_folder(data + "/makehuman/posed", "posed");
		std::string zae = data + "/assimp/human_zae";
		if (is_file(zae + ".obj") && is_file(zae + ".hanim.joints")) {
			Case c;
			c.name = "human_zae";
			c.group = "assimp";
			c.obj = zae + ".obj";
			c.truth_path = zae + ".hanim.joints";
			cases.push_back(c);
		}
	}
	if (have_data && (do_corpus || do_tessellation) && cases.empty())
		printf("skelfit_eval: no meshes with ground truth under %s; the corpus parts are skipped.\n", data.c_str());

	// Fit each mesh twice; the mesh is freed before the next one is read. The own tessellations are made from
	// the base mesh while it is in memory.
	size_t unreadable = 0;
	for (Case& c : cases) {
		std::string error;
		skelfit_io::ObjMesh mesh;
		std::vector<skelfit_io::NamedJoint> truth;
		if (!skelfit_io::read_obj_file(c.obj.c_str(), mesh, error) ||
		    !skelfit_io::read_joints_file(c.truth_path.c_str(), truth, error)) {
			fprintf(stderr, "skelfit_eval: %s\n", error.c_str());
			unreadable++;
			continue;
		}
		for (const skelfit_io::NamedJoint& t : truth) {
			int32_t id = skelfit_joint_from_name(t.name.c_str());
			if (id != SKELFIT_JOINT_UNKNOWN) set_truth(c, id, t.position);
		}
		fit_both(c, mesh, quiet);
		if (do_tessellation && c.group == "corpus" && c.name == own_base) make_own_tessellations(c, mesh, own, quiet);
	}
	if (do_corpus && !cases.empty()) {
		print_corpus(cases, evaluated, quiet);
		print_posed_pairs(cases);
	}

	if (do_characters && have_data) unreadable += evaluate_characters(data + "/characters", quiet);
	if (do_adapt && have_data) unreadable += evaluate_adaption(data, quiet);

	// Pose independence: the default shape in full, a heavy broad-shouldered shape in the summary.
	if (do_pose) {
		skelfit_synth::Params average;
		average.height = 1.75;
		average.height_is_stature = true; // one body in every pose: spreading the legs lowers the head
		average.target_triangles = 30000;
		average.elbow_flexion_deg = 0;
		skelfit_synth::Params heavy = average;
		heavy.girth = 1.3;
		heavy.shoulder_width = 1.1;
		std::vector<Pose> average_poses = fit_poses(average, "average", quiet);
		std::vector<Pose> heavy_poses = fit_poses(heavy, "heavy", quiet);
		for (int m = 0; m < modes && !quiet; m++) print_pose_table(average_poses, m);
		const std::vector<Pose>* shapes[] = {&average_poses, &heavy_poses};
		const char* const labels[] = {"average (girth 1, shoulders 1)", "heavy (girth 1.3, shoulders 1.1)"};
		print_pose_summary(shapes, labels, 2);
	}

	// Tessellation: the corpus groups, then the synthetic human at its resolutions (27000 is the reference).
	if (do_tessellation) {
		if (!cases.empty()) print_corpus_tessellations(cases, own, evaluated);
		std::vector<Case> synth;
		for (int target : {1500, 3000, 6000, 12000, 27000, 50000, 107000, 200000}) {
			skelfit_synth::Params p;
			p.target_triangles = target;
			synth.push_back(synth_case("synth_" + std::to_string(target), p, quiet));
			if (target < 2000)
				synth.back().note = "requested " + std::to_string(target) +
				                    " triangles; the generator's minimum is 2000 (it clamps the request)";
		}
		// A real ~1500-triangle mesh of the same body, which the generator cannot make: the 27000 one clustered;
		// and the 27000 one decimated to 1500 and 3000.
		{
			skelfit_synth::Params p;
			p.target_triangles = 27000;
			skelfit_synth::Human h = skelfit_synth::generate(p);
			Case c = synth_truth("synth_27000__cluster1500", h);
			skelfit_io::ObjMesh m = cluster_described(to_mesh(h), 1500, &c.note);
			fit_both(c, m, quiet);
			synth.push_back(c);
			for (size_t target : {size_t(1500), size_t(3000)}) {
				Case d = synth_truth("synth_27000__qem" + std::to_string(target), h);
				d.note = "quadric edge-collapse decimation (Garland & Heckbert 1997) to " + std::to_string(target) +
				         " triangles";
				fit_both(d, skelfit_io::decimate(to_mesh(h), target), quiet);
				synth.push_back(d);
			}
		}
		std::stable_sort(synth.begin(), synth.end(),
		                 [](const Case& a, const Case& b) { return a.triangles < b.triangles; });
		size_t reference_index = 0;
		for (size_t i = 0; i < synth.size(); i++)
			if (synth[i].name == "synth_27000") reference_index = i;
		print_synth_tessellations(synth, reference_index, evaluated);
	}

	double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
	printf("\ntotal time %.1f s\n", seconds);
	if (unreadable) {
		fprintf(stderr, "skelfit_eval: %zu data file(s) could not be read\n", unreadable);
		return 1;
	}
	return 0;
}
