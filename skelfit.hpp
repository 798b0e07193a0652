/* skelfit - anatomically correct kinematic skeletons fitted to human meshes.
 *
 * Implements C. Rau and G. Brunnett, "Anatomically correct adaption of kinematic skeletons to
 * virtual humans" (GRAPP 2010). Plain C ABI: this header compiles as C99 and as C++17.
 *
 * Usage:
 *     skelfit_joint joints[SKELFIT_JOINT_COUNT];
 *     uint32_t joint_count = 0;
 *     skelfit_report report;
 *     int32_t status = skelfit_fit(joints, SKELFIT_JOINT_COUNT, &joint_count,
 *                                  indices, index_count, positions, vertex_count, 3 * sizeof(float),
 *                                  NULL, 0, NULL, &report);
 *     if (status != SKELFIT_OK)
 *         fprintf(stderr, "skelfit: %s\n", skelfit_status_string(status));
 *
 * skelfit_impl.cpp refuses to compile under -ffast-math, -ffinite-math-only or MSVC /fp:fast (#error): its NaN
 * checks and the fit's float ordering need IEEE semantics. In an engine built with -ffast-math, compile that one
 * file with -fno-fast-math (/fp:precise); this header and the code that calls it are not affected.
 *
 * Copyright (c) 2026 the skelfit authors. MIT License, see README.md.
 */
#ifndef SKELFIT_HPP
#define SKELFIT_HPP

#include <stddef.h>
#include <stdint.h>

#define SKELFIT_VERSION_MAJOR 0
#define SKELFIT_VERSION_MINOR 1
#define SKELFIT_VERSION_PATCH 0
/* Packed as (major << 16) | (minor << 8) | patch; skelfit_version() returns the library's own. */
#define SKELFIT_VERSION ((SKELFIT_VERSION_MAJOR << 16) | (SKELFIT_VERSION_MINOR << 8) | SKELFIT_VERSION_PATCH)

#ifndef SKELFIT_API
#if defined(_WIN32) && defined(SKELFIT_SHARED_BUILD)
#define SKELFIT_API __declspec(dllexport)
#elif defined(__GNUC__) && defined(SKELFIT_SHARED_BUILD)
#define SKELFIT_API __attribute__((visibility("default")))
#else
#define SKELFIT_API
#endif
#endif

#ifdef __cplusplus
extern "C" {
#endif

/* [SECTION] Status codes. Values are stable; new codes are only appended. */
enum skelfit_status_code {
	SKELFIT_OK = 0,
	SKELFIT_ERROR_NULL_ARGUMENT = 1,       /* a required pointer is NULL */
	SKELFIT_ERROR_INVALID_STRIDE = 2,      /* vertex stride < 12 bytes or not a multiple of 4, or the vertex array
	                                          it spans, (vertex_count - 1) x stride + 12 bytes, overflows */
	SKELFIT_ERROR_INVALID_INDEX_COUNT = 3, /* index_count is 0 or not a multiple of 3 */
	SKELFIT_ERROR_INDEX_OUT_OF_RANGE = 4,  /* an index >= vertex_count */
	SKELFIT_ERROR_NON_FINITE = 5,          /* a NaN or infinite coordinate (mesh, rough skeleton, hints) */
	SKELFIT_ERROR_COORDINATE_RANGE = 6,    /* |coordinate| > SKELFIT_MAX_COORDINATE, or the body is so far from
	                                          the origin that float precision cannot resolve it (> 2e4 x its size) */
	SKELFIT_ERROR_EMPTY_MESH = 7,          /* no non-degenerate triangle, or the body has no extent */
	SKELFIT_ERROR_MESH_TOO_LARGE = 8,      /* more than SKELFIT_MAX_VERTICES vertices or SKELFIT_MAX_TRIANGLES */
	SKELFIT_ERROR_CAPACITY = 9,            /* joint_capacity < SKELFIT_JOINT_COUNT */
	SKELFIT_ERROR_OUT_OF_MEMORY = 10,      /* the allocator returned NULL */
	SKELFIT_ERROR_STRUCT_SIZE = 11,        /* options.struct_size is not one skelfit_options accepts */
	SKELFIT_ERROR_INVALID_OPTIONS = 12,    /* a hint is too short to normalise, up is parallel to front, flags are
	                                          not 0, or only one of the two allocator callbacks is set */
	SKELFIT_ERROR_INVALID_SKELETON = 13,   /* rough skeleton: bad parent index, cycle, unknown or repeated id */
	SKELFIT_ERROR_NOT_HUMAN = 14,          /* the mesh does not show the structure of a standing human */
	SKELFIT_ERROR_FRAME = 15,              /* the body frame could not be determined (give up/front hints) */
	SKELFIT_ERROR_STAGE_FAILED = 16,       /* a fitting stage failed; report.failed_stage says which */
	SKELFIT_ERROR_INVALID_ARGUMENT = 17    /* another argument out of its documented range: vertex_positions,
	                                          indices or rough_joints not 4-byte aligned */
};

/* Limits checked at the boundary. Coordinates are in the mesh's own unit. */
#define SKELFIT_MAX_COORDINATE 1.0e7f
#define SKELFIT_MAX_VERTICES 50000000u
#define SKELFIT_MAX_TRIANGLES 100000000u
#define SKELFIT_MAX_ROUGH_JOINTS 4096u

/* [SECTION] Joints. H-Anim (ISO/IEC 19774) names; l_ is the person's own left. vXn is the joint below
 * vertebra Xn: vc7 = C7/T1, vt6 = T6/T7, vl3 = L3/L4, vl5 = L5/sacrum, vc1 = C1/C2. Values are stable. */
enum skelfit_joint_id {
	SKELFIT_JOINT_UNKNOWN = -1,
	SKELFIT_JOINT_HUMANOID_ROOT = 0,
	SKELFIT_JOINT_SACROILIAC = 1,
	SKELFIT_JOINT_VL5 = 2,
	SKELFIT_JOINT_VL4 = 3,
	SKELFIT_JOINT_VL3 = 4,
	SKELFIT_JOINT_VL2 = 5,
	SKELFIT_JOINT_VL1 = 6,
	SKELFIT_JOINT_VT12 = 7,
	SKELFIT_JOINT_VT11 = 8,
	SKELFIT_JOINT_VT10 = 9,
	SKELFIT_JOINT_VT9 = 10,
	SKELFIT_JOINT_VT8 = 11,
	SKELFIT_JOINT_VT7 = 12,
	SKELFIT_JOINT_VT6 = 13,
	SKELFIT_JOINT_VT5 = 14,
	SKELFIT_JOINT_VT4 = 15,
	SKELFIT_JOINT_VT3 = 16,
	SKELFIT_JOINT_VT2 = 17,
	SKELFIT_JOINT_VT1 = 18,
	SKELFIT_JOINT_VC7 = 19,
	SKELFIT_JOINT_VC6 = 20,
	SKELFIT_JOINT_VC5 = 21,
	SKELFIT_JOINT_VC4 = 22,
	SKELFIT_JOINT_VC3 = 23,
	SKELFIT_JOINT_VC2 = 24,
	SKELFIT_JOINT_VC1 = 25,
	SKELFIT_JOINT_SKULLBASE = 26,
	SKELFIT_JOINT_SKULL_TIP = 27,
	SKELFIT_JOINT_L_HIP = 28,
	SKELFIT_JOINT_L_KNEE = 29,
	SKELFIT_JOINT_L_TALOCRURAL = 30,
	SKELFIT_JOINT_L_METATARSOPHALANGEAL = 31,
	SKELFIT_JOINT_R_HIP = 32,
	SKELFIT_JOINT_R_KNEE = 33,
	SKELFIT_JOINT_R_TALOCRURAL = 34,
	SKELFIT_JOINT_R_METATARSOPHALANGEAL = 35,
	SKELFIT_JOINT_L_STERNOCLAVICULAR = 36,
	SKELFIT_JOINT_L_ACROMIOCLAVICULAR = 37,
	SKELFIT_JOINT_L_SHOULDER = 38,
	SKELFIT_JOINT_L_ELBOW = 39,
	SKELFIT_JOINT_L_RADIOCARPAL = 40,
	SKELFIT_JOINT_R_STERNOCLAVICULAR = 41,
	SKELFIT_JOINT_R_ACROMIOCLAVICULAR = 42,
	SKELFIT_JOINT_R_SHOULDER = 43,
	SKELFIT_JOINT_R_ELBOW = 44,
	SKELFIT_JOINT_R_RADIOCARPAL = 45,
	SKELFIT_JOINT_COUNT = 46
};

/* Flags of an output joint. */
#define SKELFIT_JOINT_FLAG_VALID 1u   /* the position is meaningful */
#define SKELFIT_JOINT_FLAG_FEATURE 2u /* placed by the anatomical feature its stage looks for */
/* SKELFIT_JOINT_FLAG_FALLBACK: the feature was not found; a documented fallback placed the joint. Knees and
   elbows: their bend is over 150 degrees (nearly straight), and from 140 to 160 degrees their position and
   confidence blend the bend's point and the fallback's. */
#define SKELFIT_JOINT_FLAG_FALLBACK 4u
#define SKELFIT_JOINT_FLAG_PREALIGNED 8u  /* position from the rough pre-alignment only (no refining stage yet) */
#define SKELFIT_JOINT_FLAG_FROM_ROUGH 16u /* position taken from the caller's rough skeleton */
#define SKELFIT_JOINT_FLAG_DERIVED 32u    /* interpolated from other joints (e.g. spine curve, root) */

/* One joint of the fitted skeleton. joints[i].id == i for the skelfit_fit output. */
typedef struct skelfit_joint {
	int32_t id;        /* skelfit_joint_id */
	int32_t parent;    /* skelfit_joint_id of the parent, SKELFIT_JOINT_UNKNOWN for the root */
	float position[3]; /* in the mesh's units and frame */
	float confidence;  /* 0 (guess) .. 1 (found by its feature, all checks passed) */
	uint32_t flags;    /* SKELFIT_JOINT_FLAG_* */
	uint32_t reserved; /* zero */
} skelfit_joint;

/* One joint of an optional rough skeleton (e.g. a game rig or a BVH skeleton already near the mesh). */
typedef struct skelfit_input_joint {
	int32_t id;        /* skelfit_joint_id of the joint's role, or SKELFIT_JOINT_UNKNOWN (fingers, props) */
	int32_t parent;    /* index into the same array, -1 for the root; parents come before children */
	float position[3]; /* in the mesh's units and frame */
} skelfit_input_joint;

/* [SECTION] Options. A zeroed struct (or NULL) means defaults.
 * struct_size versions the struct: 0 or sizeof(skelfit_options) of this header; a smaller size that ends at a
 * field boundary (an older caller: the fields past it take their defaults); or a larger size, at most 4096 and a
 * multiple of the struct's alignment, whose bytes past this version's fields are all zero (a newer caller that
 * uses nothing this library lacks). Anything else is SKELFIT_ERROR_STRUCT_SIZE. */
typedef struct skelfit_allocator {
	/* allocate must return memory aligned to 16 bytes or NULL; deallocate accepts what allocate returned. */
	void* (*allocate)(void* user_data, size_t size);
	void (*deallocate)(void* user_data, void* pointer);
	void* user_data;
} skelfit_allocator;

typedef struct skelfit_options {
	uint32_t struct_size;        /* sizeof(skelfit_options) or 0, see above */
	uint32_t flags;              /* reserved: must be 0 (else SKELFIT_ERROR_INVALID_OPTIONS) */
	float up[3];                 /* body up axis hint (towards the head); (0,0,0) = detect */
	float front[3];              /* direction the body faces; (0,0,0) = detect. Made orthogonal to up. */
	skelfit_allocator allocator; /* both callbacks NULL = malloc/free; only one set = SKELFIT_ERROR_INVALID_OPTIONS */
} skelfit_options;

/* [SECTION] Report: what every stage found. */
enum skelfit_stage {
	SKELFIT_STAGE_NONE = 0,
	SKELFIT_STAGE_VALIDATE = 1,
	SKELFIT_STAGE_PREPARE = 2,
	SKELFIT_STAGE_PREALIGN = 3,
	SKELFIT_STAGE_FRAME = 4,
	SKELFIT_STAGE_HEAD = 5,
	SKELFIT_STAGE_TORSO = 6,
	SKELFIT_STAGE_SPINE = 7,
	SKELFIT_STAGE_HIPS = 8,
	SKELFIT_STAGE_LIMBS = 9,
	SKELFIT_STAGE_JOINTS = 10,
	SKELFIT_STAGE_MAP = 11,
	SKELFIT_STAGE_COUNT = 12
};

/* How an axis of the body frame was decided. */
enum skelfit_cue {
	SKELFIT_CUE_NONE = 0,
	SKELFIT_CUE_HINT = 1,           /* the caller's up/front hint */
	SKELFIT_CUE_ROUGH_SKELETON = 2, /* ankle->hip vectors of the rough skeleton (paper §3.1) */
	SKELFIT_CUE_LOOP_STRUCTURE = 3, /* loop counts (two legs low, one head high) on the principal axes; the tilt
	                                   from the plane the feet rest on (or the soles' plane, or none) */
	SKELFIT_CUE_FACE = 4,           /* the face's forward protrusion (nose) on the head slices */
	SKELFIT_CUE_FEET = 5,           /* the feet point forward from the ankles */
	SKELFIT_CUE_ARMS = 6,           /* bent elbows/hands in front of the body */
	SKELFIT_CUE_PCA = 7             /* principal axes alone (weakest) */
};

/* Warning bits: the fit succeeded but something was guessed. */
#define SKELFIT_WARNING_UP_GUESSED 1u        /* no up hint and weak evidence for the detected one */
#define SKELFIT_WARNING_FRONT_GUESSED 2u     /* no front hint and the front cues disagreed */
#define SKELFIT_WARNING_OPEN_SECTIONS 4u     /* the mesh has holes: some section curves stayed open */
#define SKELFIT_WARNING_PARTS_DROPPED 8u     /* small or enclosed parts (eyes, teeth, debris) were left out */
#define SKELFIT_WARNING_FALLBACK_USED 16u    /* at least one joint has SKELFIT_JOINT_FLAG_FALLBACK */
#define SKELFIT_WARNING_ROUGH_INCOMPLETE 32u /* the rough skeleton lacked roles; the pre-alignment filled in */
#define SKELFIT_WARNING_ASYMMETRIC 64u       /* left and right limbs differ more than expected */
#define SKELFIT_WARNING_LOW_RESOLUTION 128u  /* fewer triangles than the sections need for full accuracy */

/* Characteristic points of the torso silhouette and the limbs (paper §3.2, §3.3). */
enum skelfit_point_id {
	SKELFIT_POINT_HEAD_CENTROID = 0,
	SKELFIT_POINT_HEAD_TOP = 1,
	SKELFIT_POINT_OCCIPITAL_CENTER = 2, /* centre of the circle fitted to the back of the head */
	SKELFIT_POINT_NECK = 3,
	SKELFIT_POINT_BACK = 4,
	SKELFIT_POINT_LUMBAR = 5,
	SKELFIT_POINT_SACROILIAC = 6,
	SKELFIT_POINT_THROAT = 7,
	SKELFIT_POINT_CROTCH = 8,
	SKELFIT_POINT_L_ARMPIT = 9,
	SKELFIT_POINT_R_ARMPIT = 10,
	SKELFIT_POINT_COUNT = 16
};

typedef struct skelfit_point {
	float position[3];
	uint32_t valid; /* 1 if found */
} skelfit_point;

typedef struct skelfit_frame {
	float origin[3]; /* on the sagittal plane, at the lowest point of the body along up */
	float up[3];     /* normal of the transverse plane, towards the head */
	float front[3];  /* normal of the frontal plane, the direction the body faces */
	float left[3];   /* normal of the sagittal plane, towards the person's left = up x front */
	float height;    /* extent of the body along up, in mesh units */
	uint32_t up_cue; /* skelfit_cue */
	uint32_t front_cue;
	uint32_t reserved;
} skelfit_frame;

/* Per limb (0 = left leg, 1 = right leg, 2 = left arm, 3 = right arm). */
typedef struct skelfit_limb_report {
	uint32_t slice_count;              /* Plumber sphere slices taken */
	float length;                      /* arc length of the centroid curve */
	float knee_or_elbow_angle_degrees; /* smallest angle found on the middle part; 180 = straight */
	uint32_t flags;                    /* reserved */
} skelfit_limb_report;

#define SKELFIT_MAX_SPINE_CONTROL_POINTS 8
#define SKELFIT_MAX_LIMB_SLICES 64

/* One Plumber slice of a limb (§3.3): the section curve where a sphere around the limb's axis cuts it. */
typedef struct skelfit_slice {
	float centroid[3];  /* barycentre of the section curve */
	float perimeter;    /* its length */
	float diameters[2]; /* its extents along its two principal axes: [0] the width >= [1] the thickness */
} skelfit_slice;

/* The report is an output only: skelfit_fit writes all of it and never reads what it held, so an uninitialised
 * skelfit_report is fine. Its layout is fixed within a major version (new fields take words of reserved[]). */
typedef struct skelfit_report {
	uint32_t struct_size; /* written by the library: sizeof(skelfit_report) */
	int32_t status;       /* same as the return value */
	int32_t failed_stage; /* skelfit_stage that failed, SKELFIT_STAGE_NONE on success */
	uint32_t warnings;    /* SKELFIT_WARNING_* */
	uint32_t stages_done; /* bit (1 << stage) for every stage that completed */
	char message[124];    /* a one-line description of the failure or of the main warning */

	/* prepare */
	uint32_t input_vertices;
	uint32_t input_triangles;
	uint32_t welded_vertices;      /* distinct positions */
	uint32_t degenerate_triangles; /* dropped: repeated or collinear corners, the corners of an earlier
	                                  triangle again (double-sided copies), or no edge shared with another
	                                  triangle (a lone triangle bounds no surface) */
	uint32_t component_count;      /* connected components after welding */
	uint32_t body_component_count; /* components that make up the body */
	uint32_t body_triangles;       /* triangles of those components */
	uint32_t open_edges;           /* boundary edges of the body */
	float bbox_min[3];
	float bbox_max[3];

	skelfit_frame frame;

	/* prealign: the seeds, in joint order; valid bits in prealign_mask (bit i = joint i) */
	float prealign[SKELFIT_JOINT_COUNT][3];
	uint64_t prealign_mask;
	uint32_t sweep_slices; /* transverse sections of the pre-alignment sweep */
	uint32_t reserved0;

	/* head (§3.1) */
	uint32_t head_slice_count;
	uint32_t head_stop_reason; /* 0 none, 1 chin->throat diameter shrink, 2 axes turned, 3 sweep limit,
	                              4 widened again below a thick neck */
	float head_max_diameter;

	/* torso and spine (§3.2) */
	skelfit_point points[SKELFIT_POINT_COUNT];
	float spine_control[SKELFIT_MAX_SPINE_CONTROL_POINTS][3];
	uint32_t spine_control_count;

	/* limbs (§3.3) */
	skelfit_limb_report limbs[4];

	/* the cues for the front's sign (§3.1), > 0 votes for the chosen front's head axis: [0] face (sharpest
	 * protrusion, the nose), [1] feet (pointing forward from the ankles), [2] neck (behind the head), [3] unused */
	float front_votes[4];

	/* the Plumber slices of each limb (order as limbs[]), proximal to distal: limb_slices_stored[i] of them,
	 * all limbs[i].slice_count when that is at most SKELFIT_MAX_LIMB_SLICES, else an evenly spaced subset
	 * that keeps the first and the last */
	uint32_t limb_slices_stored[4];
	skelfit_slice limb_slices[4][SKELFIT_MAX_LIMB_SLICES];

	uint32_t reserved[60];
} skelfit_report;

/* [SECTION] Functions */

/* Static English text for a status code; "unknown status" for values this version does not know. */
SKELFIT_API const char* skelfit_status_string(int32_t status);

/* SKELFIT_VERSION of the library that is linked. */
SKELFIT_API uint32_t skelfit_version(void);

/* H-Anim name of a joint ("l_hip"), or NULL if id is out of range. */
SKELFIT_API const char* skelfit_joint_name(int32_t id);

/* Parent of a joint in the output skeleton, SKELFIT_JOINT_UNKNOWN for humanoid_root and bad ids. */
SKELFIT_API int32_t skelfit_joint_parent(int32_t id);

/* Identifier of an H-Anim joint name (exact, lower case), SKELFIT_JOINT_UNKNOWN if not known.
 * name can be NULL (gives SKELFIT_JOINT_UNKNOWN). */
SKELFIT_API int32_t skelfit_joint_from_name(const char* name);

/* Fits the anatomical skeleton to a mesh of a standing human.
 *
 * joints must hold joint_capacity >= SKELFIT_JOINT_COUNT entries; on success joints[i] is joint i
 * (skelfit_joint_id order) and *joint_count is SKELFIT_JOINT_COUNT. On failure *joint_count and the first
 * min(joint_capacity, SKELFIT_JOINT_COUNT) joints are zeroed; nothing past SKELFIT_JOINT_COUNT entries is written.
 * indices must hold index_count entries (a multiple of 3), each < vertex_count, 4-byte aligned (uint32_t).
 * vertex_positions holds vertex_count positions of 3 floats, vertex_positions_stride bytes apart
 * (>= 12, a multiple of 4); it must be 4-byte aligned (float), else SKELFIT_ERROR_INVALID_ARGUMENT.
 * rough_joints can be NULL (rough_joint_count 0): the library then pre-aligns automatically. Joints
 * with known roles (hips, knees, ankles, shoulders, elbows, wrists, head) guide the fit.
 * options can be NULL. report can be NULL; if given it is written on success and on failure, whatever it held.
 * Thread safety: no global state; concurrent calls are safe.
 * Stack: a fit needs under 16 KB of the calling thread's stack (8 KB measured on x86-64 with gcc 12 -O2, the
 * held-object retry included; no recursion), so it runs on 32 KB job or fiber stacks; everything else comes from
 * the allocator. Sanitizer builds (ASan) need several times more.
 */
SKELFIT_API int32_t skelfit_fit(skelfit_joint* joints, uint32_t joint_capacity, uint32_t* joint_count,
                                const uint32_t* indices, size_t index_count, const float* vertex_positions,
                                size_t vertex_count, size_t vertex_positions_stride,
                                const skelfit_input_joint* rough_joints, size_t rough_joint_count,
                                const skelfit_options* options, skelfit_report* report);

/* [SECTION] Adaption of the caller's own skeleton (paper §1: "the adaption of a given kinematic skeleton").
 *
 * The caller gives a skeleton of any topology and naming (a Mixamo, Unreal, Unity, Godot, VRM, Rigify or
 * MakeHuman rig, a CMU or Biovision mocap skeleton, H-Anim), in any frame and unit (a mocap skeleton at the
 * origin in centimetres is fine). skelfit_adapt returns the same joints, in the same order, placed in the fitted
 * mesh:
 * - a joint with an anatomical role (from its name, the caller's table, or given) takes the fitted position of
 *   that role. Roles are the skelfit_joint_id values; the pelvis/hips joint of a rig is humanoid_root, a head
 *   joint the skull base, a neck joint C7/T1, a clavicle the sternoclavicular joint, a toe base the ball;
 * - a joint of the spinal column whose level its name does not give (spine_01, Spine1, Chest, Ab, neck_02) is
 *   placed on the fitted column (humanoid_root, vl5 ... vc1, skullbase) at the same fraction between the
 *   nearest joints of known level above and below as it has in the given skeleton;
 * - every other joint (fingers, toes, twist and helper bones, end sites, props, a root at the floor) moves
 *   rigidly with the nearest placed joint above it in the hierarchy: it keeps its offset from that joint,
 *   turned and scaled with the segment it hangs on (or, mid-segment, the segment it lies on). Without
 *   parents the nearest placed joint in the given rest pose is used; above every placed joint, the whole
 *   skeleton's similarity transform (rotation from the two skeletons' body frames, scale from the legs). */

/* Roles of a user joint, besides the skelfit_joint_id values 0 .. SKELFIT_JOINT_COUNT - 1. */
#define SKELFIT_ROLE_FROM_NAME (-2) /* decide from the name (and the hierarchy), the caller's table first */
#define SKELFIT_ROLE_NONE (-1)      /* no role: moves rigidly with its nearest placed ancestor */
#define SKELFIT_ROLE_SPINE 64       /* a joint of the spinal column or the neck, level unknown */
#define SKELFIT_MAX_ADAPT_JOINTS 4096u

/* Naming conventions skelfit_adapt recognises (skelfit_convention_name gives the text). */
enum skelfit_convention {
	SKELFIT_CONVENTION_NONE = 0,      /* no joint's role came from its name (roles given, or a table) */
	SKELFIT_CONVENTION_GENERIC = 1,   /* names with anatomical words, no known convention's marks */
	SKELFIT_CONVENTION_HANIM = 2,     /* H-Anim 2.0 (l_talocrural, vl5) and 200x (HumanoidRoot, l_ankle) */
	SKELFIT_CONVENTION_CMU = 3,       /* CMU / cgspeed BVH: LHipJoint, LeftUpLeg, LowerBack, LeftShoulder = clavicle */
	SKELFIT_CONVENTION_BIOVISION = 4, /* Biovision / MotionBuilder BVH: LeftCollar, LeftShoulder, LeftElbow */
	SKELFIT_CONVENTION_MIXAMO = 5,    /* Mixamo (mixamorig:, mixamorig1: ...): LeftUpLeg, LeftArm, HeadTop_End */
	SKELFIT_CONVENTION_UNREAL = 6,    /* Unreal UE4/UE5 and MakeHuman's game-engine rig: pelvis, thigh_l, calf_l */
	SKELFIT_CONVENTION_UNITY = 7,     /* Unity Humanoid and Godot's humanoid profile: LeftUpperLeg, UpperChest */
	SKELFIT_CONVENTION_VRM = 8,       /* VRM humanoid bones: leftUpperLeg, upperChest (lower camel case) */
	SKELFIT_CONVENTION_MAKEHUMAN = 9, /* MakeHuman default rig: spine05, upperleg01.L, lowerarm01.L, wrist.L */
	SKELFIT_CONVENTION_RIGIFY = 10,   /* Blender metarig / Rigify: spine.001, upper_arm.L, forearm.L, shin.L */
	SKELFIT_CONVENTION_QUATERNIUS = 11, /* Quaternius: UpperArm.L, LowerArm.L, UpperLeg.L, Abdomen, Torso */
	SKELFIT_CONVENTION_BIPED = 12,    /* 3ds Max Biped: Bip01 L Thigh, Bip01 L Calf, Bip01 L UpperArm */
	SKELFIT_CONVENTION_COUNT = 13
};

/* One joint of the caller's skeleton. */
typedef struct skelfit_user_joint {
	const char* name;  /* UTF-8, NUL-terminated; may be NULL when role is not SKELFIT_ROLE_FROM_NAME */
	int32_t role;      /* SKELFIT_ROLE_FROM_NAME, SKELFIT_ROLE_NONE, SKELFIT_ROLE_SPINE or a skelfit_joint_id */
	int32_t parent;    /* index into the same array, -1 for a root; any order, no cycles. All -1: no hierarchy */
	float position[3]; /* rest pose, in the skeleton's own frame and unit */
} skelfit_user_joint;

/* An entry of the caller's name -> role table (consulted before the built-in conventions; exact, case-sensitive
 * match of the whole name). role: as skelfit_user_joint.role, not SKELFIT_ROLE_FROM_NAME. */
typedef struct skelfit_name_role {
	const char* name;
	int32_t role;
} skelfit_name_role;

/* How an adapted joint was placed. */
#define SKELFIT_ADAPT_FLAG_ROLE 1u   /* at the fitted position of its role */
#define SKELFIT_ADAPT_FLAG_SPINE 2u  /* on the fitted spinal column, at its level */
#define SKELFIT_ADAPT_FLAG_RIGID 4u  /* moved rigidly with the placed joint `anchor` */
#define SKELFIT_ADAPT_FLAG_GLOBAL 8u /* no placed joint above it: the skeleton's similarity transform */

typedef struct skelfit_adapted_joint {
	float position[3]; /* in the mesh's frame and unit */
	int32_t role;      /* the role it was given (a skelfit_joint_id, SKELFIT_ROLE_SPINE or SKELFIT_ROLE_NONE) */
	float confidence;  /* the fitted joint's confidence for a role; that of the anchor (spine: of the neighbours) */
	uint32_t flags;    /* SKELFIT_ADAPT_FLAG_* */
	int32_t anchor;    /* index of the joint it moved with (RIGID), else -1 */
	uint32_t reserved; /* zero */
} skelfit_adapted_joint;

#define SKELFIT_ADAPT_SEED_FIT 1u /* skelfit_fit_adapt: the skeleton is already placed roughly on the mesh (its frame and
                                     unit): its joints with roles also seed the fit, as skelfit_fit's rough skeleton */

/* A zeroed struct (or NULL) means defaults; struct_size as for skelfit_options. */
typedef struct skelfit_adapt_options {
	uint32_t struct_size;           /* sizeof(skelfit_adapt_options) or 0 */
	uint32_t flags;                 /* SKELFIT_ADAPT_* */
	const skelfit_name_role* names; /* the caller's name -> role table, or NULL */
	size_t name_count;
	skelfit_allocator allocator; /* as in skelfit_options */
	/* The skeleton's up axis in its own frame; (0,0,0) = the coordinate axis nearest its own up (from its feet to
	 * its head) when within 25 degrees of it (skeletons are authored with an axis up: +Y in BVH), else that up. */
	float skeleton_up[3];
	/* The mesh's up; (0,0,0) = skelfit_fit_adapt: the fit's (report.frame.up); skelfit_adapt: the fitted joints'. */
	float mesh_up[3];
} skelfit_adapt_options;

/* Written on success and on failure, whatever it held. rotation turns the skeleton's up onto the mesh's and its
 * left (from its hips and shoulders), kept horizontal, onto the mesh's left. */
typedef struct skelfit_adapt_report {
	uint32_t struct_size; /* written by the library: sizeof(skelfit_adapt_report) */
	int32_t status;
	int32_t convention;      /* skelfit_convention detected from the names */
	uint32_t role_count;     /* joints placed at their role's fitted position */
	uint32_t spine_count;    /* joints placed on the column by level */
	uint32_t rigid_count;    /* joints moved with an anchor */
	uint32_t global_count;   /* joints placed by the similarity transform */
	float scale;             /* mesh units per skeleton unit (ratio of the leg lengths, else of the statures) */
	float rotation[3][3];    /* skeleton frame -> mesh frame: mesh = rotation * skeleton (row-major) */
	float translation[3];    /* the similarity transform: mesh = scale * rotation * skeleton + translation */
	char message[124];       /* what failed, or which roles were missing */
	uint32_t reserved[32];
} skelfit_adapt_report;

/* Text of a skelfit_convention ("CMU BVH"), "unknown" for values this version does not know. */
SKELFIT_API const char* skelfit_convention_name(int32_t convention);

/* The role a name gives on its own (no hierarchy: "LeftShoulder" is the shoulder here, the clavicle in a skeleton
 * that also has a LeftArm), SKELFIT_ROLE_NONE for names without one, SKELFIT_ROLE_SPINE for spine joints. */
SKELFIT_API int32_t skelfit_role_from_name(const char* name);

/* Adapts the caller's skeleton (count joints) to a fitted skeleton (the skelfit_fit output: fitted_count ==
 * SKELFIT_JOINT_COUNT joints in id order). out receives count joints. Needs roles for at least both hips or both
 * shoulders (the skeleton's left) and one joint above and one below them (its up); else
 * SKELFIT_ERROR_INVALID_SKELETON with the reason in report.message. Also SKELFIT_ERROR_INVALID_SKELETON: count 0 or
 * over SKELFIT_MAX_ADAPT_JOINTS, a parent out of range or a cycle, a role out of range or given to two joints.
 * SKELFIT_ERROR_NON_FINITE: a NaN or infinite position. */
SKELFIT_API int32_t skelfit_adapt(skelfit_adapted_joint* out, const skelfit_user_joint* skeleton, size_t count,
                                  const skelfit_joint* fitted, uint32_t fitted_count,
                                  const skelfit_adapt_options* options, skelfit_adapt_report* report);

/* skelfit_fit, then skelfit_adapt on its result: one call. fitted receives the anatomical skeleton
 * (SKELFIT_JOINT_COUNT joints) as skelfit_fit's joints; fit_report and adapt_report can be NULL. With
 * SKELFIT_ADAPT_SEED_FIT the skeleton's joints with roles seed the fit. */
SKELFIT_API int32_t skelfit_fit_adapt(skelfit_adapted_joint* out, const skelfit_user_joint* skeleton, size_t count,
                                      skelfit_joint* fitted, const uint32_t* indices, size_t index_count,
                                      const float* vertex_positions, size_t vertex_count,
                                      size_t vertex_positions_stride, const skelfit_options* options,
                                      const skelfit_adapt_options* adapt_options, skelfit_report* fit_report,
                                      skelfit_adapt_report* adapt_report);

#ifdef __cplusplus
} /* extern "C" */
#endif

#endif /* SKELFIT_HPP */
