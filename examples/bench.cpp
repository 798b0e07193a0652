// skelfit_bench (`make bench`): times skelfit_fit on synthetic humans of 3k..1M triangles (A-pose) and on the
// MakeHuman corpus meshes male_average (27k) and male_average__sub1 (107k) when ../shared/data is present.
//     skelfit_bench [--quick] [--adversarial] [--sizes N,N,...] [--data DIR]
// Per mesh: median and min wall time of skelfit_fit over R repetitions (R chosen for about one second of
// fitting per mesh, at least 3; --quick: R = 3 and synthetic sizes up to 100k), the peak bytes the library held
// through its allocator and its number of allocations (counted by a skelfit_allocator passed in the options),
// the time of one plain pass over the mesh (each triangle's area plus the bounding box: the least work any
// method must do) and the ratio fit / pass.
// Adversarial rows (skipped with --sizes; alone with --adversarial): meshes built to make a careless algorithm
// quadratic (tests/adversarial.hpp). Each must cost at most kAdversarialLimit plain passes over its own mesh
// (most are refused as not human, and the refusal is what is timed); the human with a spike fan on its head is
// fitted, and its spikes may add at most that many passes to the fit of the same human without them. A row
// over its limit counts as a failure.
// BVH rows (with the corpus meshes, when ../shared/data/bvh is present): reading each motion file, retargeting it
// onto a changed rest pose (segments scaled, turned by 90 degrees, root translation scaled; examples/bvh_io.hpp),
// writing the result and the sum, median of R runs; a file whose sum exceeds kBvhLimit counts as a failure.
// Only the whole fit is timed ("fit" column). Time per stage cannot be measured honestly from outside the
// library: it needs a field in skelfit_report (e.g. per-stage milliseconds) filled by skelfit_fit.
// Exit status 0 when every fit returns SKELFIT_OK, 1 when one fails, 2 for a usage error.
//
// Copyright (c) 2026 the skelfit authors. MIT License, see README.md.
#include <sys/stat.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "examples/bvh_io.hpp"
#include "examples/obj_io.hpp"
#include "skelfit.hpp"
#include "tests/adversarial.hpp"
#include "tests/synth.hpp"

namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point start) {
	return std::chrono::duration<double>(Clock::now() - start).count();
}

// [SECTION] Counting allocator: a 16-byte size header in front of every block keeps the payload 16-aligned.
struct AllocationCounter {
	size_t current = 0;
	size_t peak = 0;
	size_t allocations = 0;
	size_t deallocations = 0;
};

const size_t header_size = 16;

void* counting_allocate(void* user_data, size_t size) {
	AllocationCounter* counter = static_cast<AllocationCounter*>(user_data);
	if (size > SIZE_MAX - header_size) return nullptr;
	unsigned char* block = static_cast<unsigned char*>(malloc(size + header_size));
	if (!block) return nullptr;
	memcpy(block, &size, sizeof(size));
	counter->current += size;
	counter->peak = std::max(counter->peak, counter->current);
	counter->allocations++;
	return block + header_size;
}

void counting_deallocate(void* user_data, void* pointer) {
	if (!pointer) return;
	AllocationCounter* counter = static_cast<AllocationCounter*>(user_data);
	unsigned char* block = static_cast<unsigned char*>(pointer) - header_size;
	size_t size = 0;
	memcpy(&size, block, sizeof(size));
	counter->current -= size;
	counter->deallocations++;
	free(block);
}

// [SECTION] Meshes and measurements

struct Mesh {
	std::string name;
	std::vector<float> positions;
	std::vector<uint32_t> indices;
	size_t triangles() const {
		return indices.size() / 3;
	}
	size_t vertices() const {
		return positions.size() / 3;
	}
};

struct Result {
	int32_t status = -1;
	std::string message;
	int repetitions = 0;
	double fit_median = 0, fit_min = 0; // seconds
	double pass_median = 0;             // seconds
	size_t peak_bytes = 0;
	size_t allocations = 0;
	size_t leaked_bytes = 0; // still held after skelfit_fit returned (must be 0)
};

double median(std::vector<double> v) {
	std::sort(v.begin(), v.end());
	size_t n = v.size();
	return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// One plain pass: every triangle's area (summed) and the bounding box of the corners. Returns a value that
// depends on all of it so that the compiler cannot drop the loop.
double plain_pass(const Mesh& m) {
	const float* p = m.positions.data();
	const uint32_t* idx = m.indices.data();
	size_t n = m.indices.size();
	float lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY};
	double area = 0;
	for (size_t t = 0; t + 2 < n; t += 3) {
		const float* a = p + 3 * size_t(idx[t]);
		const float* b = p + 3 * size_t(idx[t + 1]);
		const float* c = p + 3 * size_t(idx[t + 2]);
		float u[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]};
		float v[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
		float x = u[1] * v[2] - u[2] * v[1], y = u[2] * v[0] - u[0] * v[2], z = u[0] * v[1] - u[1] * v[0];
		area += 0.5 * std::sqrt(double(x * x + y * y + z * z));
		for (int k = 0; k < 3; k++) {
			lo[k] = std::min(lo[k], std::min(a[k], std::min(b[k], c[k])));
			hi[k] = std::max(hi[k], std::max(a[k], std::max(b[k], c[k])));
		}
	}
	return area + double(hi[0] - lo[0]) + double(hi[1] - lo[1]) + double(hi[2] - lo[2]);
}

// One fit with the counting allocator; the status, and the counter's figures through `counter`.
int32_t fit_once(const Mesh& m, AllocationCounter& counter, skelfit_report& report) {
	skelfit_options options;
	memset(&options, 0, sizeof(options));
	options.struct_size = sizeof(options);
	options.allocator.allocate = counting_allocate;
	options.allocator.deallocate = counting_deallocate;
	options.allocator.user_data = &counter;
	skelfit_joint joints[SKELFIT_JOINT_COUNT];
	uint32_t joint_count = 0;
	memset(&report, 0, sizeof(report));
	report.struct_size = sizeof(report);
	return skelfit_fit(joints, SKELFIT_JOINT_COUNT, &joint_count, m.indices.data(), m.indices.size(),
	                   m.positions.data(), m.vertices(), 3 * sizeof(float), nullptr, 0, &options, &report);
}

// Fits `m` R times (adaptive unless fixed_repetitions > 0) and times the plain pass. A failed fit ends the
// repetitions unless `any_status` (adversarial meshes are refused, and that refusal is what is timed).
Result measure(const Mesh& m, int fixed_repetitions, bool any_status = false) {
	Result r;
	std::vector<double> fits;
	skelfit_report report;
	// The first fit decides R: enough for about one second, at least 3, at most 200.
	for (int i = 0; fixed_repetitions <= 0 || i < fixed_repetitions; i++) {
		AllocationCounter counter;
		Clock::time_point start = Clock::now();
		int32_t status = fit_once(m, counter, report);
		fits.push_back(seconds_since(start));
		r.peak_bytes = std::max(r.peak_bytes, counter.peak);
		r.allocations = std::max(r.allocations, counter.allocations);
		r.leaked_bytes = std::max(r.leaked_bytes, counter.current);
		r.status = status;
		if (status != SKELFIT_OK) {
			r.message = std::string(skelfit_status_string(status)) + ": " + report.message;
			if (!any_status) break;
		}
		if (fixed_repetitions <= 0 && i == 0) {
			double want = std::ceil(1.0 / std::max(fits[0], 1e-6));
			fixed_repetitions = int(std::min(200.0, std::max(3.0, want)));
		}
	}
	r.repetitions = int(fits.size());
	r.fit_median = median(fits);
	r.fit_min = *std::min_element(fits.begin(), fits.end());
	// The plain pass: repeated for about 0.2 s (at least 5 times), median.
	std::vector<double> passes;
	volatile double sink = 0;
	Clock::time_point all = Clock::now();
	while (passes.size() < 5 || (seconds_since(all) < 0.2 && passes.size() < 100000)) {
		Clock::time_point start = Clock::now();
		sink = sink + plain_pass(m);
		passes.push_back(seconds_since(start));
	}
	r.pass_median = median(passes);
	return r;
}

// [SECTION] Command line

bool parse_sizes(const char* text, std::vector<int>& out) {
	out.clear();
	const char* p = text;
	while (*p) {
		char* end = nullptr;
		long v = strtol(p, &end, 10);
		if (end == p || v < 2000 || v > 1000000) return false;
		out.push_back(int(v));
		p = end;
		if (*p == ',') p++;
		else if (*p) return false;
	}
	return !out.empty();
}

int usage(const char* message) {
	fprintf(stderr, "skelfit_bench: %s\n", message);
	fprintf(stderr, "usage: skelfit_bench [--quick] [--adversarial] [--sizes N,N,...] [--data DIR]\n"
	                "  --quick   synthetic sizes up to 100k triangles, 3 repetitions each\n"
	                "  --adversarial  only the adversarial rows\n"
	                "  --sizes   synthetic triangle counts (2000..1000000), comma-separated; no corpus meshes\n"
	                "  --data    data folder (default ../shared/data)\n");
	return 2;
}

bool is_file(const std::string& path) {
	struct stat st;
	return stat(path.c_str(), &st) == 0 && S_ISREG(st.st_mode);
}

void print_row(const Mesh& m, const Result& r) {
	double ratio = r.pass_median > 0 ? r.fit_median / r.pass_median : 0;
	printf("%-26s %9zu %9zu %4d %10.2f %10.2f %9.3f %9.0f %10.2f %8zu  %s\n", m.name.c_str(), m.triangles(),
	       m.vertices(), r.repetitions, 1e3 * r.fit_median, 1e3 * r.fit_min, 1e3 * r.pass_median, ratio,
	       double(r.peak_bytes) / (1024.0 * 1024.0), r.allocations,
	       r.status == SKELFIT_OK ? "SKELFIT_OK" : r.message.c_str());
	if (r.leaked_bytes) printf("  warning: %zu bytes still allocated after skelfit_fit returned\n", r.leaked_bytes);
	fflush(stdout);
}

// [SECTION] Adversarial rows

const double kAdversarialLimit = 50; // plain passes over the mesh

Mesh from_soup(const char* name, skelfit_adversarial::Soup&& s) {
	Mesh m;
	m.name = name;
	m.positions = std::move(s.positions);
	m.indices = std::move(s.indices);
	return m;
}

void print_adversarial(const Mesh& m, const Result& r, double passes, bool over) {
	printf("%-26s %9zu %9zu %4d %10.2f %10.3f %9.1f %6.0f %-4s %s\n", m.name.c_str(), m.triangles(), m.vertices(),
	       r.repetitions, 1e3 * r.fit_median, 1e3 * r.pass_median, passes, kAdversarialLimit, over ? "OVER" : "ok",
	       r.status == SKELFIT_OK ? "SKELFIT_OK" : r.message.c_str());
	fflush(stdout);
}

// Times the adversarial meshes; returns the number of rows over their limit.
int adversarial_rows(bool quick) {
	namespace adv = skelfit_adversarial;
	int repetitions = quick ? 3 : 0, over_count = 0;
	printf(
	    "\nadversarial rows: at most %.0f plain passes over the mesh each (spikes: their extra cost over the human)\n",
	    kAdversarialLimit);
	printf("%-26s %9s %9s %4s %10s %10s %9s %6s %-4s %s\n", "mesh", "triangles", "vertices", "R", "fit med", "pass",
	       "passes", "limit", "", "status");
	auto row = [&](Mesh m) {
		Result r = measure(m, repetitions, true);
		double passes = r.pass_median > 0 ? r.fit_median / r.pass_median : 0;
		bool over = passes > kAdversarialLimit;
		over_count += over ? 1 : 0;
		print_adversarial(m, r, passes, over);
	};
	row(from_soup("fan 100k", adv::fan(100000)));
	row(from_soup("fan 200k", adv::fan(200000)));
	row(from_soup("nested shells 24k", adv::nested_shells(24, 32, 16)));
	row(from_soup("nested shells 96k", adv::nested_shells(48, 64, 16)));
	row(from_soup("nested shells 192k", adv::nested_shells(96, 64, 16)));
	row(from_soup("thin tube 100k", adv::thin_tube(6250)));
	row(from_soup("separate triangles 100k", adv::separate_triangles(100000)));
	row(from_soup("pillars 10k", adv::pillars(10000)));
	// The spike head: the spikes' cost over the plain human's fit, in passes over the spiked mesh.
	Mesh plain = from_soup("human 30k", adv::from_human([] {
		                       skelfit_synth::Params p;
		                       p.target_triangles = 30000;
		                       return skelfit_synth::generate(p);
	                       }()));
	Mesh spiked = from_soup("human 30k + 50k spikes", adv::spike_head_human(30000, 50000));
	Result rp = measure(plain, repetitions), rs = measure(spiked, repetitions, true);
	double extra = rs.pass_median > 0 ? (rs.fit_median - rp.fit_median) / rs.pass_median : 0;
	bool over = extra > kAdversarialLimit || rs.status != SKELFIT_OK;
	over_count += over ? 1 : 0;
	print_adversarial(plain, rp, rp.pass_median > 0 ? rp.fit_median / rp.pass_median : 0, false);
	print_adversarial(spiked, rs, extra, over);
	// Spikes 0.3 m long on a hand (the fuzzer's slow unit): lone triangles (dropped), and pairs sharing an edge.
	auto extra_row = [&](Mesh m) {
		Result r = measure(m, repetitions, true);
		double passes = r.pass_median > 0 ? (r.fit_median - rp.fit_median) / r.pass_median : 0;
		bool row_over = passes > kAdversarialLimit;
		over_count += row_over ? 1 : 0;
		print_adversarial(m, r, passes, row_over);
	};
	extra_row(from_soup("human 30k + 20k long spikes", adv::long_spike_human(30000, 20000, 0.3, false)));
	extra_row(from_soup("human 30k + 5k long pairs", adv::long_spike_human(30000, 5000, 0.3, true)));
	return over_count;
}

// [SECTION] BVH rows

const double kBvhLimit = 1.0; // seconds to read, retarget and write one motion file

// Times the BVH files of data/bvh; returns the number of files that failed or were over the limit.
int bvh_rows(const std::string& data, bool quick) {
	using namespace skelfit_bvh;
	printf("\nbvh rows: read, retarget onto a changed rest pose, write (median of R runs, ms); limit %.0f ms\n",
	       1e3 * kBvhLimit);
	printf("%-26s %7s %7s %4s %9s %9s %9s %9s %-4s\n", "file", "frames", "joints", "R", "read", "retarget", "write",
	       "sum", "");
	int failures = 0;
	for (const char* name : {"01_01.bvh", "Boxing_Toes.bvh"}) {
		std::string path = data + "/bvh/" + name;
		if (!is_file(path)) {
			printf("%-26s (absent: %s)\n", name, path.c_str());
			continue;
		}
		int repetitions = quick ? 3 : 7;
		std::vector<double> read, move, write, sum;
		Bvh b;
		std::string error;
		for (int r = 0; r < repetitions; r++) {
			Clock::time_point start = Clock::now();
			if (!read_bvh_file(path.c_str(), b, error)) break;
			double t_read = seconds_since(start);
			// The rest pose turned by 90 degrees about x, each segment scaled by 0.8 + 0.1 * (index % 6).
			std::vector<Vec3> rest;
			rest_positions(b, rest);
			Retarget how;
			how.rotation[1][1] = how.rotation[2][2] = 0;
			how.rotation[2][1] = 1;
			how.rotation[1][2] = -1;
			how.root_scale = 2;
			std::vector<Vec3> new_rest(rest.size());
			for (size_t j = 0; j < rest.size(); j++) {
				Vec3 turned = {rest[j][0], -rest[j][2], rest[j][1]};
				if (j == 0) {
					new_rest[j] = turned;
					continue;
				}
				const Vec3& p = rest[size_t(b.joints[j].parent)];
				Vec3 segment = {rest[j][0] - p[0], -(rest[j][2] - p[2]), rest[j][1] - p[1]};
				double f = 0.8 + 0.1 * double(j % 6);
				const Vec3& q = new_rest[size_t(b.joints[j].parent)];
				new_rest[j] = {q[0] + f * segment[0], q[1] + f * segment[1], q[2] + f * segment[2]};
			}
			start = Clock::now();
			Bvh out;
			if (!retarget(b, new_rest, how, out, error)) break;
			double t_move = seconds_since(start);
			start = Clock::now();
			std::string text = format_bvh(out);
			double t_write = seconds_since(start);
			if (text.empty()) {
				error = "format_bvh wrote nothing";
				break;
			}
			read.push_back(t_read);
			move.push_back(t_move);
			write.push_back(t_write);
			sum.push_back(t_read + t_move + t_write);
		}
		if (int(sum.size()) < repetitions) {
			printf("%-26s failed: %s\n", name, error.c_str());
			failures++;
			continue;
		}
		bool over = median(sum) > kBvhLimit;
		failures += over ? 1 : 0;
		printf("%-26s %7zu %7zu %4d %9.1f %9.1f %9.1f %9.1f %-4s\n", name, b.frame_count, b.joints.size(), repetitions,
		       1e3 * median(read), 1e3 * median(move), 1e3 * median(write), 1e3 * median(sum), over ? "OVER" : "ok");
		fflush(stdout);
	}
	return failures;
}

} // namespace

int main(int argc, char** argv) {
	bool quick = false, sizes_given = false, adversarial_only = false;
	std::vector<int> sizes = {3000, 10000, 30000, 100000, 300000, 1000000};
	std::string data = "../shared/data";
	for (int i = 1; i < argc; i++) {
		std::string a = argv[i];
		if (a == "--quick") {
			quick = true;
		} else if (a == "--sizes") {
			if (i + 1 >= argc) return usage("missing value after --sizes");
			if (!parse_sizes(argv[++i], sizes))
				return usage("--sizes wants triangle counts 2000..1000000, e.g. 3000,30000");
			sizes_given = true;
		} else if (a == "--adversarial") {
			adversarial_only = true;
		} else if (a == "--data") {
			if (i + 1 >= argc) return usage("missing value after --data");
			data = argv[++i];
		} else if (a == "-h" || a == "--help") {
			usage("benchmark of skelfit_fit");
			return 0;
		} else {
			return usage(("unknown argument " + a).c_str());
		}
	}
	if (quick && !sizes_given)
		sizes.erase(std::remove_if(sizes.begin(), sizes.end(), [](int n) { return n > 100000; }), sizes.end());
	int repetitions = quick ? 3 : 0;

	printf("skelfit_bench: skelfit %u.%u.%u, %s repetitions; times in ms (wall clock), memory through the "
	       "caller's allocator\n",
	       skelfit_version() >> 16, (skelfit_version() >> 8) & 255u, skelfit_version() & 255u,
	       quick ? "3" : "adaptive (~1 s per mesh, >= 3)");
	printf("%-26s %9s %9s %4s %10s %10s %9s %9s %10s %8s  %s\n", "mesh", "triangles", "vertices", "R", "fit med",
	       "fit min", "pass", "fit/pass", "peak MiB", "allocs", "status");
	fflush(stdout);

	int failures = 0;
	double worst_under_81k = -1; // slowest median fit of a mesh with at most 81,000 triangles
	auto run = [&](const Mesh& m) {
		Result r = measure(m, repetitions);
		print_row(m, r);
		if (r.status != SKELFIT_OK) failures++;
		else if (m.triangles() <= 81000) worst_under_81k = std::max(worst_under_81k, r.fit_median);
	};

	// Synthetic humans, A-pose defaults.
	for (int n : sizes) {
		skelfit_synth::Params p;
		p.target_triangles = n;
		skelfit_synth::Human h = skelfit_synth::generate(p);
		Mesh m;
		m.name = "synthetic " + std::to_string(n / 1000) + "k";
		m.positions = std::move(h.positions);
		m.indices = std::move(h.indices);
		run(m);
	}

	if (adversarial_only) sizes.clear();

	// MakeHuman corpus meshes when present (skipped with --sizes).
	const char* const corpus[] = {"male_average", "male_average__sub1"};
	if (!sizes_given && !adversarial_only) {
		for (const char* name : corpus) {
			std::string path = data + "/makehuman/corpus/" + name + ".obj";
			if (!is_file(path)) {
				printf("%-26s (absent: %s)\n", name, path.c_str());
				continue;
			}
			skelfit_io::ObjMesh obj;
			std::string error;
			if (!skelfit_io::read_obj_file(path.c_str(), obj, error)) {
				printf("%-26s cannot read: %s\n", name, error.c_str());
				failures++;
				continue;
			}
			Mesh m;
			m.name = name;
			m.positions = std::move(obj.positions);
			m.indices = std::move(obj.indices);
			run(m);
		}
	}

	if (!sizes_given && !adversarial_only) failures += bvh_rows(data, quick);
	if (!sizes_given) failures += adversarial_rows(quick);

	printf("\npass = one loop over all triangles computing each area and the bounding box (median of >= 5).\n");
	printf("Reference (Rau & Brunnett 2010): \"not longer than half a second for up to 81,000 triangles on a "
	       "Pentium 4\".\n");
	if (worst_under_81k >= 0)
		printf("Here: slowest median fit up to 81,000 triangles: %.1f ms.\n", 1e3 * worst_under_81k);
	if (failures) printf("%d mesh(es) failed.\n", failures);
	return failures ? 1 : 0;
}
