// skelfit_eval (`make eval`): fits every mesh of ../shared/data that has ground-truth joints, with and without
// up/front hints, and prints the joint errors in millimetres: per mesh, per joint, and between tessellations of
// the same body (the paper's Table 1 protocol: each tessellation's result against the base mesh's result).
//     skelfit_eval [--data DIR] [--joint NAME]... [--quiet]
// Exit status 0 also when the data folder is absent (nothing to evaluate); 1 when a data file exists but
// cannot be read; 2 for a usage error.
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
#include <map>
#include <string>
#include <vector>

#include "examples/obj_io.hpp"
#include "skelfit.hpp"

namespace {

// Every data set under ../shared/data is in metres.
const double mm_per_unit = 1000.0;
const int hinted = 0, unhinted = 1, modes = 2;
const char* const mode_names[modes] = {"hinted (--up +y --front +z)", "unhinted"};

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

// Sorted NAMEs of the NAME.obj files in dir that have a NAME.hanim.joints beside them.
std::vector<std::string> meshes_with_truth(const std::string& dir) {
	std::vector<std::string> names;
	DIR* d = opendir(dir.c_str());
	if (!d) return names;
	while (dirent* entry = readdir(d)) {
		std::string file = entry->d_name;
		if (!ends_with(file, ".obj")) continue;
		std::string name = file.substr(0, file.size() - 4);
		if (is_file(dir + "/" + name + ".hanim.joints")) names.push_back(name);
	}
	closedir(d);
	std::sort(names.begin(), names.end());
	return names;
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

// A mesh with its ground truth and both fits.
struct Case {
	std::string name, group, obj, truth_path;
	size_t triangles = 0;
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

double distance_mm(const float* a, const double* b) {
	double dx = a[0] - b[0], dy = a[1] - b[1], dz = a[2] - b[2];
	return std::sqrt(dx * dx + dy * dy + dz * dz) * mm_per_unit;
}

double distance_mm(const float* a, const float* b) {
	double dx = double(a[0]) - b[0], dy = double(a[1]) - b[1], dz = double(a[2]) - b[2];
	return std::sqrt(dx * dx + dy * dy + dz * dz) * mm_per_unit;
}

// Running mean and maximum.
struct Stat {
	double sum = 0, max = 0;
	size_t n = 0;
	void add(double v) {
		sum += v;
		max = std::max(max, v);
		n++;
	}
	double mean() const {
		return n ? sum / double(n) : 0;
	}
};

// "  12.3  45.6" or the same width of dashes when there is nothing.
std::string mean_max(const Stat& s) {
	char text[64];
	if (s.n) snprintf(text, sizeof(text), "%7.1f %7.1f", s.mean(), s.max);
	else snprintf(text, sizeof(text), "%7s %7s", "-", "-");
	return text;
}

// Errors of one run against the truth over the evaluated joints: valid ones into `errors`, the rest counted.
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

int usage_error(const std::string& message) {
	fprintf(stderr, "skelfit_eval: %s\nusage: skelfit_eval [--data DIR] [--joint NAME]... [--quiet]\n",
	        message.c_str());
	return 2;
}

} // namespace

int main(int argc, char** argv) {
	// Arguments.
	const char* env = getenv("SKELFIT_DATA");
	std::string data = env && *env ? env : "../shared/data";
	std::vector<int32_t> evaluated;
	bool quiet = false;
	for (int i = 1; i < argc; i++) {
		std::string arg = argv[i];
		if (arg == "-h" || arg == "--help") {
			printf("usage: skelfit_eval [--data DIR] [--joint NAME]... [--quiet]\n"
			       "Fits the meshes of DIR (default ../shared/data or $SKELFIT_DATA) that have ground truth and\n"
			       "prints joint errors in mm; --joint limits the evaluation to the named H-Anim joints.\n");
			return 0;
		} else if (arg == "--quiet") {
			quiet = true;
		} else if (arg == "--data" || arg == "--joint") {
			if (i + 1 >= argc) return usage_error(arg + " needs a value");
			std::string value = argv[++i];
			if (arg == "--data") {
				data = value;
				continue;
			}
			int32_t id = skelfit_joint_from_name(value.c_str());
			if (id == SKELFIT_JOINT_UNKNOWN) return usage_error("unknown joint name '" + value + "'");
			if (std::find(evaluated.begin(), evaluated.end(), id) == evaluated.end()) evaluated.push_back(id);
		} else {
			return usage_error("unknown argument '" + arg + "'");
		}
	}
	if (evaluated.empty())
		for (int32_t j = 0; j < SKELFIT_JOINT_COUNT; j++) evaluated.push_back(j);
	std::sort(evaluated.begin(), evaluated.end());
	if (!is_directory(data)) {
		printf("skelfit_eval: the data folder %s is absent; nothing to evaluate.\n", data.c_str());
		return 0;
	}

	// The meshes: the rest-pose corpus, the posed bodies, the assimp human.
	std::vector<Case> cases;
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
	add_folder(data + "/makehuman/corpus", "corpus");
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
	if (cases.empty()) {
		printf("skelfit_eval: no meshes with ground truth under %s; nothing to evaluate.\n", data.c_str());
		return 0;
	}

	// Fit each mesh twice; the mesh is freed before the next one is read.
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
			if (id == SKELFIT_JOINT_UNKNOWN) continue;
			c.has_truth[id] = true;
			memcpy(c.truth[id], t.position, sizeof(t.position));
		}
		c.loaded = true;
		c.triangles = mesh.indices.size() / 3;
		if (!quiet) fprintf(stderr, "fitting %-34s %8zu triangles\n", c.name.c_str(), c.triangles);
		c.run[hinted] = fit(mesh, true);
		c.run[unhinted] = fit(mesh, false);
	}

	// (a) Per mesh: mean/max error over the evaluated joints that the fit produced and the truth has.
	if (!quiet) {
		printf("\nPer mesh: error in mm of the joints that are valid in the fit and present in the ground truth\n");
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

	// (b, c) Per joint over all meshes, for each mode; failures are counted, never taken as 0 mm.
	printf("\nPer joint over all meshes (mm): n = meshes where the joint was compared, miss = fit ok but joint\n");
	printf("not valid, fail = the fit failed\n\n%-24s |", "joint");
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
	printf("\nSummary\n");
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

	// (d) Tessellations of one body: each one's result against the base (27k triangles) result.
	printf("\nTessellation comparison (paper Table 1): joint difference in mm of each tessellation's result\n");
	printf("against the base mesh's result, over the evaluated joints valid in both; 'truth' = the mean error\n");
	printf("of that tessellation's fit against the ground truth, for comparison\n\n");
	printf("%-34s %8s |", "tessellation", "tris");
	for (int m = 0; m < modes; m++) printf(" %-38s |", mode_names[m]);
	printf("\n%-34s %8s |", "", "");
	for (int m = 0; m < modes; m++) printf(" %7s %7s %4s   %7s         |", "mean", "max", "n", "truth");
	printf("\n");
	std::map<std::string, size_t> corpus_index;
	for (size_t i = 0; i < cases.size(); i++)
		if (cases[i].group == "corpus" && cases[i].loaded) corpus_index[cases[i].name] = i;
	for (const auto& base : corpus_index) {
		// The variants NAME__* of this base body, by triangle count.
		std::vector<size_t> variants;
		for (const auto& other : corpus_index)
			if (other.first.compare(0, base.first.size() + 2, base.first + "__") == 0) variants.push_back(other.second);
		if (variants.empty()) continue;
		variants.push_back(base.second);
		std::sort(variants.begin(), variants.end(),
		          [&](size_t a, size_t b) { return cases[a].triangles < cases[b].triangles; });
		const Case& reference = cases[base.second];
		for (size_t v : variants) {
			const Case& c = cases[v];
			printf("%-34s %8zu |", c.name.c_str(), c.triangles);
			for (int m = 0; m < modes; m++) {
				size_t missing = 0;
				Stat truth = mesh_error(c, m, evaluated, &missing);
				char truth_text[16] = "-";
				if (truth.n) snprintf(truth_text, sizeof(truth_text), "%.1f", truth.mean());
				if (v == base.second) {
					printf(" %-22s %7s         |", reference.run[m].ok() ? "(reference)" : "(reference failed)",
					       truth_text);
					continue;
				}
				if (!c.run[m].ok() || !reference.run[m].ok()) {
					printf(" %-22s %7s         |", c.run[m].ok() ? "- (reference failed)" : "FAILED", truth_text);
					continue;
				}
				Stat s;
				for (int32_t j : evaluated)
					if (c.run[m].valid(j) && reference.run[m].valid(j))
						s.add(distance_mm(c.run[m].joints[j].position, reference.run[m].joints[j].position));
				printf(" %s %4zu   %7s         |", mean_max(s).c_str(), s.n, truth_text);
			}
			printf("\n");
		}
	}

	if (unreadable) {
		fprintf(stderr, "skelfit_eval: %zu data file(s) could not be read\n", unreadable);
		return 1;
	}
	return 0;
}
