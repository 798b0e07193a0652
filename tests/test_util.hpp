// Small helpers shared by the test files: where the shared data lives, distances, fitting a mesh.
#pragma once
#include <sys/stat.h>

#include <cmath>
#include <cstdlib>
#include <string>
#include <vector>

#include "skelfit.hpp"

namespace skelfit_test {

// ../shared/data relative to the repository root (tests run from there), or $SKELFIT_DATA.
// Returns "" when the folder does not exist; callers then skip their case and say so.
inline std::string data_dir() {
	const char* env = std::getenv("SKELFIT_DATA");
	std::string dir = env && *env ? env : "../shared/data";
	struct stat st;
	if (stat(dir.c_str(), &st) != 0 || !S_ISDIR(st.st_mode)) return "";
	return dir;
}

inline bool file_exists(const std::string& path) {
	struct stat st;
	return stat(path.c_str(), &st) == 0 && S_ISREG(st.st_mode);
}

inline double distance(const float* a, const double* b) {
	double dx = a[0] - b[0], dy = a[1] - b[1], dz = a[2] - b[2];
	return std::sqrt(dx * dx + dy * dy + dz * dz);
}

inline double distance(const float* a, const float* b) {
	double dx = double(a[0]) - b[0], dy = double(a[1]) - b[1], dz = double(a[2]) - b[2];
	return std::sqrt(dx * dx + dy * dy + dz * dz);
}

// Result of one skelfit_fit call with defaults for everything not given.
struct Fit {
	int32_t status = -1;
	uint32_t count = 0;
	skelfit_joint joints[SKELFIT_JOINT_COUNT] = {};
	skelfit_report report = {};
};

inline Fit fit(const std::vector<float>& positions, const std::vector<uint32_t>& indices,
               const skelfit_options* options = nullptr, const skelfit_input_joint* rough = nullptr,
               size_t rough_count = 0) {
	Fit f;
	f.report.struct_size = sizeof(skelfit_report);
	f.status = skelfit_fit(f.joints, SKELFIT_JOINT_COUNT, &f.count, indices.data(), indices.size(), positions.data(),
	                       positions.size() / 3, 3 * sizeof(float), rough, rough_count, options, &f.report);
	return f;
}

} // namespace skelfit_test
