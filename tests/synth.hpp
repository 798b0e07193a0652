// Synthetic standing humans with exact ground truth, for the tests, the benchmark and `make run`.
// A smooth implicit body (capsules, ellipsoids, rounded cones and a lofted torso, blended by a smooth minimum)
// is built around a known H-Anim skeleton and polygonised into one closed, consistently outward, welded
// triangle mesh. Plain C++17, independent of the library.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

namespace skelfit_synth {

// Body shape, pose, placement and tessellation. All lengths in metres.
// Construction frame (before the transform): +Y up, soles at y = 0, the body faces +Z, +X is the person's own
// left, x = 0 is the sagittal plane.
struct Params {
	double height = 1.75;            // sole to top of head, metres, before `scale` (exact for every pose)
	bool height_is_stature = false;  // true: `height` is the stature with the legs together, so a leg spread
	                                 // lowers the head and the body stays the same in every pose
	double girth = 1.0;              // 1 = average; 0.8 slim .. 1.5 heavy (torso/limb radii)
	double shoulder_width = 1.0;     // relative
	double hip_width = 1.0;          // relative
	double leg_length = 1.0;         // relative leg/torso proportion (0.9..1.1)
	double arm_abduction_deg = 45.0; // upper arm angle from straight down, in the frontal plane; 90 = T-pose
	double elbow_flexion_deg = 0.0;  // forearm bent forward (towards +Z) at the elbow
	double leg_spread_deg = 4.0;     // each thigh's angle from vertical in the frontal plane
	double rotation[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1}; // row-major 3x3, applied after building (p' = R p)
	double translation[3] = {0, 0, 0};                // applied after rotation and scale
	double scale = 1.0;                               // uniform, applied before translation (p' = scale * R p + t)
	int target_triangles = 30000; // approximate triangle count of the output (within a factor ~1.5), 2000..1000000
};

// One ground-truth joint; `parent` is "" for the root.
struct Joint {
	std::string name;
	double position[3];
	std::string parent;
};

struct Human {
	std::vector<float> positions;              // xyz per vertex
	std::vector<uint32_t> indices;             // 3 per triangle, outward (counter-clockwise seen from outside)
	std::vector<Joint> joints;                 // ground truth, after the same transform as the mesh
	double height = 0;                         // sole to top of head after scale (= Params.height * scale)
	double cell_size = 0;                      // polygonisation cell edge, in construction units (before scale)
	const Joint* find(const char* name) const; // nullptr if absent
};

// Builds the body for `p`. Deterministic: the same parameters give the same bits.
// Out-of-range parameters are clamped to sane limits (height >= 0.1, girth 0.5..2, angles -30..180 deg, ...).
Human generate(const Params& p);

// "v x y z" / "f a b c" (1-based); returns false on I/O error.
bool write_obj(const Human& h, const char* path);

// "name x y z parent" per line (parent omitted for the root), after a '#' header comment; false on I/O error.
bool write_joints(const Human& h, const char* path);

} // namespace skelfit_synth
