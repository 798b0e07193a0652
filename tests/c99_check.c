/* Compile-only check that skelfit.hpp is valid C99 (gcc -std=c99 -pedantic -Wall -Wextra -Werror) and that the
 * public structs keep their layout. The same sizes and offsets are asserted from Python in tests/test_ctypes.py.
 */
#include "skelfit.hpp"

#include <stddef.h>
#include <stdint.h>

/* C99 has no _Static_assert: a negative array size stops the build. One check per line (names use __LINE__). */
#define C99_CHECK_JOIN2(a, b) a##b
#define C99_CHECK_JOIN(a, b) C99_CHECK_JOIN2(a, b)
#define C99_CHECK(condition) typedef char C99_CHECK_JOIN(c99_check_line_, __LINE__)[(condition) ? 1 : -1]
#define C99_CHECK_LAYOUT(type, field, offset) C99_CHECK(offsetof(type, field) == (offset))

/* Version macros and the packed value. */
C99_CHECK(SKELFIT_VERSION == ((SKELFIT_VERSION_MAJOR << 16) | (SKELFIT_VERSION_MINOR << 8) | SKELFIT_VERSION_PATCH));
C99_CHECK(SKELFIT_VERSION_MINOR < 256 && SKELFIT_VERSION_PATCH < 256);

/* Status codes are stable: their values are part of the ABI. */
C99_CHECK(SKELFIT_OK == 0);
C99_CHECK(SKELFIT_ERROR_NULL_ARGUMENT == 1);
C99_CHECK(SKELFIT_ERROR_INVALID_STRIDE == 2);
C99_CHECK(SKELFIT_ERROR_INVALID_INDEX_COUNT == 3);
C99_CHECK(SKELFIT_ERROR_INDEX_OUT_OF_RANGE == 4);
C99_CHECK(SKELFIT_ERROR_NON_FINITE == 5);
C99_CHECK(SKELFIT_ERROR_COORDINATE_RANGE == 6);
C99_CHECK(SKELFIT_ERROR_EMPTY_MESH == 7);
C99_CHECK(SKELFIT_ERROR_MESH_TOO_LARGE == 8);
C99_CHECK(SKELFIT_ERROR_CAPACITY == 9);
C99_CHECK(SKELFIT_ERROR_OUT_OF_MEMORY == 10);
C99_CHECK(SKELFIT_ERROR_STRUCT_SIZE == 11);
C99_CHECK(SKELFIT_ERROR_INVALID_OPTIONS == 12);
C99_CHECK(SKELFIT_ERROR_INVALID_SKELETON == 13);
C99_CHECK(SKELFIT_ERROR_NOT_HUMAN == 14);
C99_CHECK(SKELFIT_ERROR_FRAME == 15);
C99_CHECK(SKELFIT_ERROR_STAGE_FAILED == 16);
C99_CHECK(SKELFIT_ERROR_INVALID_ARGUMENT == 17);

/* Joint ids: the ends of each chain and the count that sizes the output arrays. */
C99_CHECK(SKELFIT_JOINT_UNKNOWN == -1);
C99_CHECK(SKELFIT_JOINT_HUMANOID_ROOT == 0);
C99_CHECK(SKELFIT_JOINT_SACROILIAC == 1);
C99_CHECK(SKELFIT_JOINT_VL5 == 2);
C99_CHECK(SKELFIT_JOINT_VC1 == 25);
C99_CHECK(SKELFIT_JOINT_SKULLBASE == 26);
C99_CHECK(SKELFIT_JOINT_SKULL_TIP == 27);
C99_CHECK(SKELFIT_JOINT_L_HIP == 28);
C99_CHECK(SKELFIT_JOINT_R_METATARSOPHALANGEAL == 35);
C99_CHECK(SKELFIT_JOINT_L_STERNOCLAVICULAR == 36);
C99_CHECK(SKELFIT_JOINT_R_RADIOCARPAL == 45);
C99_CHECK(SKELFIT_JOINT_COUNT == 46);
C99_CHECK(SKELFIT_JOINT_COUNT <= 64); /* prealign_mask has one bit per joint */

/* Stages fit in stages_done, points and spine control points fit their report arrays. */
C99_CHECK(SKELFIT_STAGE_NONE == 0 && SKELFIT_STAGE_MAP == 11 && SKELFIT_STAGE_COUNT == 12);
C99_CHECK(SKELFIT_STAGE_COUNT <= 32);
C99_CHECK(SKELFIT_CUE_NONE == 0 && SKELFIT_CUE_PCA == 7);
C99_CHECK(SKELFIT_POINT_R_ARMPIT < SKELFIT_POINT_COUNT && SKELFIT_POINT_COUNT == 16);
C99_CHECK(SKELFIT_MAX_SPINE_CONTROL_POINTS == 8);

/* skelfit_joint */
C99_CHECK(sizeof(skelfit_joint) == 32);
C99_CHECK_LAYOUT(skelfit_joint, id, 0);
C99_CHECK_LAYOUT(skelfit_joint, parent, 4);
C99_CHECK_LAYOUT(skelfit_joint, position, 8);
C99_CHECK_LAYOUT(skelfit_joint, confidence, 20);
C99_CHECK_LAYOUT(skelfit_joint, flags, 24);
C99_CHECK_LAYOUT(skelfit_joint, reserved, 28);

/* skelfit_input_joint */
C99_CHECK(sizeof(skelfit_input_joint) == 20);
C99_CHECK_LAYOUT(skelfit_input_joint, id, 0);
C99_CHECK_LAYOUT(skelfit_input_joint, parent, 4);
C99_CHECK_LAYOUT(skelfit_input_joint, position, 8);

/* skelfit_point */
C99_CHECK(sizeof(skelfit_point) == 16);
C99_CHECK_LAYOUT(skelfit_point, position, 0);
C99_CHECK_LAYOUT(skelfit_point, valid, 12);

/* skelfit_frame */
C99_CHECK(sizeof(skelfit_frame) == 64);
C99_CHECK_LAYOUT(skelfit_frame, origin, 0);
C99_CHECK_LAYOUT(skelfit_frame, up, 12);
C99_CHECK_LAYOUT(skelfit_frame, front, 24);
C99_CHECK_LAYOUT(skelfit_frame, left, 36);
C99_CHECK_LAYOUT(skelfit_frame, height, 48);
C99_CHECK_LAYOUT(skelfit_frame, up_cue, 52);
C99_CHECK_LAYOUT(skelfit_frame, front_cue, 56);
C99_CHECK_LAYOUT(skelfit_frame, reserved, 60);

/* skelfit_slice */
C99_CHECK(sizeof(skelfit_slice) == 24);
C99_CHECK_LAYOUT(skelfit_slice, centroid, 0);
C99_CHECK_LAYOUT(skelfit_slice, perimeter, 12);
C99_CHECK_LAYOUT(skelfit_slice, diameters, 16);

/* skelfit_limb_report */
C99_CHECK(sizeof(skelfit_limb_report) == 16);
C99_CHECK_LAYOUT(skelfit_limb_report, slice_count, 0);
C99_CHECK_LAYOUT(skelfit_limb_report, length, 4);
C99_CHECK_LAYOUT(skelfit_limb_report, knee_or_elbow_angle_degrees, 8);
C99_CHECK_LAYOUT(skelfit_limb_report, flags, 12);

/* skelfit_report: fixed-width fields only, so the layout is the same on every common ABI. */
C99_CHECK(sizeof(skelfit_report) == 7680);
C99_CHECK_LAYOUT(skelfit_report, struct_size, 0);
C99_CHECK_LAYOUT(skelfit_report, status, 4);
C99_CHECK_LAYOUT(skelfit_report, failed_stage, 8);
C99_CHECK_LAYOUT(skelfit_report, warnings, 12);
C99_CHECK_LAYOUT(skelfit_report, stages_done, 16);
C99_CHECK_LAYOUT(skelfit_report, message, 20);
C99_CHECK_LAYOUT(skelfit_report, input_vertices, 144);
C99_CHECK_LAYOUT(skelfit_report, input_triangles, 148);
C99_CHECK_LAYOUT(skelfit_report, welded_vertices, 152);
C99_CHECK_LAYOUT(skelfit_report, degenerate_triangles, 156);
C99_CHECK_LAYOUT(skelfit_report, component_count, 160);
C99_CHECK_LAYOUT(skelfit_report, body_component_count, 164);
C99_CHECK_LAYOUT(skelfit_report, body_triangles, 168);
C99_CHECK_LAYOUT(skelfit_report, open_edges, 172);
C99_CHECK_LAYOUT(skelfit_report, bbox_min, 176);
C99_CHECK_LAYOUT(skelfit_report, bbox_max, 188);
C99_CHECK_LAYOUT(skelfit_report, frame, 200);
C99_CHECK_LAYOUT(skelfit_report, prealign, 264);
C99_CHECK_LAYOUT(skelfit_report, prealign_mask, 816);
C99_CHECK_LAYOUT(skelfit_report, sweep_slices, 824);
C99_CHECK_LAYOUT(skelfit_report, reserved0, 828);
C99_CHECK_LAYOUT(skelfit_report, head_slice_count, 832);
C99_CHECK_LAYOUT(skelfit_report, head_stop_reason, 836);
C99_CHECK_LAYOUT(skelfit_report, head_max_diameter, 840);
C99_CHECK_LAYOUT(skelfit_report, points, 844);
C99_CHECK_LAYOUT(skelfit_report, spine_control, 1100);
C99_CHECK_LAYOUT(skelfit_report, spine_control_count, 1196);
C99_CHECK_LAYOUT(skelfit_report, limbs, 1200);
C99_CHECK_LAYOUT(skelfit_report, front_votes, 1264);
C99_CHECK_LAYOUT(skelfit_report, limb_slices_stored, 1280);
C99_CHECK_LAYOUT(skelfit_report, limb_slices, 1296);
C99_CHECK_LAYOUT(skelfit_report, reserved, 7440);

/* The structs holding pointers have these layouts on the 64-bit ABIs (LP64) that CI runs. */
#if defined(__x86_64__) || defined(__aarch64__)
C99_CHECK(sizeof(skelfit_allocator) == 24);
C99_CHECK_LAYOUT(skelfit_allocator, allocate, 0);
C99_CHECK_LAYOUT(skelfit_allocator, deallocate, 8);
C99_CHECK_LAYOUT(skelfit_allocator, user_data, 16);

C99_CHECK(sizeof(skelfit_options) == 56);
C99_CHECK_LAYOUT(skelfit_options, struct_size, 0);
C99_CHECK_LAYOUT(skelfit_options, flags, 4);
C99_CHECK_LAYOUT(skelfit_options, up, 8);
C99_CHECK_LAYOUT(skelfit_options, front, 20);
C99_CHECK_LAYOUT(skelfit_options, allocator, 32);

/* Adaption of the caller's skeleton. */
C99_CHECK(sizeof(skelfit_user_joint) == 32);
C99_CHECK_LAYOUT(skelfit_user_joint, role, 8);
C99_CHECK_LAYOUT(skelfit_user_joint, parent, 12);
C99_CHECK_LAYOUT(skelfit_user_joint, position, 16);
C99_CHECK(sizeof(skelfit_name_role) == 16);
C99_CHECK(sizeof(skelfit_adapt_options) == 72);
C99_CHECK_LAYOUT(skelfit_adapt_options, names, 8);
C99_CHECK_LAYOUT(skelfit_adapt_options, name_count, 16);
C99_CHECK_LAYOUT(skelfit_adapt_options, allocator, 24);
C99_CHECK_LAYOUT(skelfit_adapt_options, skeleton_up, 48);
C99_CHECK_LAYOUT(skelfit_adapt_options, mesh_up, 60);
#endif

/* Adaption: output joint and report (no pointers). */
C99_CHECK(sizeof(skelfit_adapted_joint) == 32);
C99_CHECK_LAYOUT(skelfit_adapted_joint, role, 12);
C99_CHECK_LAYOUT(skelfit_adapted_joint, anchor, 24);
C99_CHECK(sizeof(skelfit_adapt_report) == 332);
C99_CHECK_LAYOUT(skelfit_adapt_report, convention, 8);
C99_CHECK_LAYOUT(skelfit_adapt_report, scale, 28);
C99_CHECK_LAYOUT(skelfit_adapt_report, rotation, 32);
C99_CHECK_LAYOUT(skelfit_adapt_report, translation, 68);
C99_CHECK_LAYOUT(skelfit_adapt_report, message, 80);
C99_CHECK_LAYOUT(skelfit_adapt_report, reserved, 204);
C99_CHECK(SKELFIT_ROLE_FROM_NAME == -2 && SKELFIT_ROLE_NONE == -1 && SKELFIT_ROLE_SPINE == 64);
C99_CHECK(SKELFIT_CONVENTION_BIPED == 12 && SKELFIT_CONVENTION_COUNT == 13);

/* Allocator callbacks with the exact signatures of skelfit_allocator. */
static void* c99_allocate(void* user_data, size_t size) {
	(void)user_data;
	(void)size;
	return NULL;
}

static void c99_deallocate(void* user_data, void* pointer) {
	(void)user_data;
	(void)pointer;
}

int c99_check_use_every_type(void);

/* Every type, enum and function of the header used from C: declarations, designated initialisers, calls. */
int c99_check_use_every_type(void) {
	enum skelfit_status_code status = SKELFIT_OK;
	enum skelfit_joint_id joint_id = SKELFIT_JOINT_L_HIP;
	enum skelfit_stage stage = SKELFIT_STAGE_LIMBS;
	enum skelfit_cue cue = SKELFIT_CUE_HINT;
	enum skelfit_point_id point_id = SKELFIT_POINT_CROTCH;
	static const uint32_t indices[3] = {0, 1, 2};
	static const float positions[9] = {0.0f, 0.0f, 0.0f, 1.0f, 0.0f, 0.0f, 0.0f, 1.0f, 0.0f};
	skelfit_joint joints[SKELFIT_JOINT_COUNT];
	skelfit_input_joint rough[1] = {{SKELFIT_JOINT_HUMANOID_ROOT, -1, {0.0f, 0.0f, 0.0f}}};
	skelfit_allocator allocator = {c99_allocate, c99_deallocate, NULL};
	skelfit_options options = {0};
	skelfit_report report;
	skelfit_point point;
	skelfit_frame frame;
	skelfit_limb_report limb;
	uint32_t joint_count = 0;
	uint32_t flags = SKELFIT_JOINT_FLAG_VALID | SKELFIT_JOINT_FLAG_FEATURE | SKELFIT_JOINT_FLAG_FALLBACK |
	                 SKELFIT_JOINT_FLAG_PREALIGNED | SKELFIT_JOINT_FLAG_FROM_ROUGH | SKELFIT_JOINT_FLAG_DERIVED;
	uint32_t warnings = SKELFIT_WARNING_UP_GUESSED | SKELFIT_WARNING_FRONT_GUESSED | SKELFIT_WARNING_OPEN_SECTIONS |
	                    SKELFIT_WARNING_PARTS_DROPPED | SKELFIT_WARNING_FALLBACK_USED |
	                    SKELFIT_WARNING_ROUGH_INCOMPLETE | SKELFIT_WARNING_ASYMMETRIC | SKELFIT_WARNING_LOW_RESOLUTION;
	float limit = SKELFIT_MAX_COORDINATE;
	uint32_t limits = SKELFIT_MAX_VERTICES / 2u + SKELFIT_MAX_TRIANGLES / 4u + SKELFIT_MAX_ROUGH_JOINTS;
	int32_t result;

	/* Options with a hint and the custom allocator, passed to a real call. */
	options.struct_size = (uint32_t)sizeof(skelfit_options);
	options.up[1] = 1.0f;
	options.allocator = allocator;
	report.struct_size = (uint32_t)sizeof(skelfit_report);
	result = skelfit_fit(joints, SKELFIT_JOINT_COUNT, &joint_count, indices, 3, positions, 3, 3 * sizeof(float), rough,
	                     1, &options, &report);

	/* Read the nested report types so that each one is used. */
	point = report.points[point_id];
	frame = report.frame;
	limb = report.limbs[0];
	(void)skelfit_status_string(result);
	(void)skelfit_joint_name(joint_id);
	(void)skelfit_joint_parent(joint_id);
	(void)skelfit_joint_from_name("l_hip");
	(void)skelfit_role_from_name("LeftUpLeg");
	(void)skelfit_convention_name(SKELFIT_CONVENTION_MIXAMO);
	return (int)((uint32_t)status + (uint32_t)stage + (uint32_t)cue + (uint32_t)(skelfit_version() != SKELFIT_VERSION) +
	             (joints[0].flags & flags) + (report.warnings & warnings) + (uint32_t)(limit > 0.0f) +
	             (uint32_t)(limits != 0u) + point.valid + frame.up_cue + limb.slice_count + joint_count);
}
