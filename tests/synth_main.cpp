// skelfit_synth: writes a synthetic human (OBJ) and optionally its ground-truth joints.
// skelfit_synth -o OUT.obj [--joints OUT.joints] [--height M] [--arms DEG] [--elbows DEG] [--legs DEG]
//               [--triangles N] [--yaw DEG]
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#include "synth.hpp"

static int usage(const char* msg) {
	std::fprintf(stderr, "skelfit_synth: %s\n", msg);
	std::fprintf(stderr, "usage: skelfit_synth -o OUT.obj [--joints OUT.joints] [--height M] [--arms DEG] "
	                     "[--elbows DEG] [--legs DEG] [--triangles N] [--yaw DEG]\n");
	return 1;
}

// Parses a finite number; false on junk.
static bool number(const char* s, double& v) {
	char* end = nullptr;
	v = std::strtod(s, &end);
	return end != s && *end == '\0' && std::isfinite(v);
}

int main(int argc, char** argv) {
	skelfit_synth::Params p;
	std::string obj, joints;
	for (int i = 1; i < argc; ++i) {
		std::string a = argv[i];
		if (i + 1 >= argc) return usage(("missing value after " + a).c_str());
		const char* val = argv[++i];
		double v = 0;
		if (a == "-o") obj = val;
		else if (a == "--joints") joints = val;
		else if (!number(val, v)) return usage(("bad number for " + a + ": " + val).c_str());
		else if (a == "--height") {
			if (!(v >= 0.1 && v <= 1e4)) return usage("--height must be in 0.1..10000 metres");
			p.height = v;
		} else if (a == "--arms") p.arm_abduction_deg = v;
		else if (a == "--elbows") p.elbow_flexion_deg = v;
		else if (a == "--legs") p.leg_spread_deg = v;
		else if (a == "--triangles") {
			if (!(v >= 2000 && v <= 1000000)) return usage("--triangles must be in 2000..1000000");
			p.target_triangles = int(v);
		} else if (a == "--yaw") {
			double r = v * 3.14159265358979323846 / 180, c = std::cos(r), s = std::sin(r);
			double R[9] = {c, 0, s, 0, 1, 0, -s, 0, c};
			std::memcpy(p.rotation, R, sizeof R);
		} else return usage(("unknown option " + a).c_str());
	}
	if (obj.empty()) return usage("missing -o OUT.obj");
	skelfit_synth::Human h = skelfit_synth::generate(p);
	if (!skelfit_synth::write_obj(h, obj.c_str())) {
		std::fprintf(stderr, "skelfit_synth: cannot write %s\n", obj.c_str());
		return 1;
	}
	if (!joints.empty() && !skelfit_synth::write_joints(h, joints.c_str())) {
		std::fprintf(stderr, "skelfit_synth: cannot write %s\n", joints.c_str());
		return 1;
	}
	return 0;
}
