// The real meshes with ground truth under ../shared/data, loaded once per folder for the data tests.
#pragma once
#include <doctest/doctest.h>

#include <algorithm>
#include <map>
#include <string>
#include <vector>

#include "examples/obj_io.hpp"
#include "tests/test_util.hpp"

namespace skelfit_test {

struct TruthMesh {
	std::string name;
	skelfit_io::ObjMesh mesh;
	std::map<std::string, std::vector<double>> truth; // H-Anim name -> xyz
	double height = 0;                                // extent along +Y (the corpus is +Y up)
};

// Every NAME.obj of data_dir()/sub with a NAME.hanim.joints next to it, sorted by name; empty without data.
inline const std::vector<TruthMesh>& truth_meshes(const std::string& sub) {
	static std::map<std::string, std::vector<TruthMesh>> cache;
	auto it = cache.find(sub);
	if (it != cache.end()) return it->second;
	std::vector<TruthMesh>& out = cache[sub];
	std::string dir = data_dir();
	if (dir.empty()) return out;
	dir += "/" + sub;
	for (const std::string& n : meshes_with_truth(dir)) {
		TruthMesh b;
		b.name = n;
		std::string err;
		REQUIRE_MESSAGE(skelfit_io::read_obj_file((dir + "/" + n + ".obj").c_str(), b.mesh, err), err);
		std::vector<skelfit_io::NamedJoint> joints;
		REQUIRE_MESSAGE(skelfit_io::read_joints_file((dir + "/" + n + ".hanim.joints").c_str(), joints, err), err);
		for (const auto& j : joints) b.truth[j.name] = {j.position[0], j.position[1], j.position[2]};
		double lo = 1e30, hi = -1e30;
		for (size_t v = 1; v < b.mesh.positions.size(); v += 3) {
			lo = std::min(lo, double(b.mesh.positions[v]));
			hi = std::max(hi, double(b.mesh.positions[v]));
		}
		b.height = hi - lo;
		out.push_back(std::move(b));
	}
	return out;
}

} // namespace skelfit_test
