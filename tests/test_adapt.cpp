// Adapting the caller's own skeleton (skelfit_adapt, skelfit_fit_adapt): roles from the names of every supported
// convention, spine chains of any length, rigid joints, the similarity for skeletons in any frame and unit, the
// error codes; and on the data (skipped, saying so, without it): a MakeHuman skeleton of another body, the
// artists' rigs of the characters.
#include <doctest/doctest.h>

#include <cmath>
#include <cstdio>
#include <map>
#include <string>
#include <vector>

#include "examples/obj_io.hpp"
#include "skelfit.hpp"
#include "tests/synth.hpp"
#include "tests/test_util.hpp"

namespace {

// A fitted anatomy to adapt to: the synthetic average body (A-pose), fitted once.
const skelfit_test::Fit& target_fit() {
	static skelfit_test::Fit f;
	static bool done = false;
	if (!done) {
		skelfit_synth::Params p;
		p.target_triangles = 12000;
		skelfit_synth::Human h = skelfit_synth::generate(p);
		f = skelfit_test::fit(h.positions, h.indices);
		done = true;
	}
	REQUIRE(f.status == SKELFIT_OK);
	return f;
}

struct V3 {
	double x, y, z;
};
V3 at(const skelfit_joint* j, int32_t id) {
	return {j[id].position[0], j[id].position[1], j[id].position[2]};
}
V3 lerp(V3 a, V3 b, double t) {
	return {a.x + (b.x - a.x) * t, a.y + (b.y - a.y) * t, a.z + (b.z - a.z) * t};
}
double dist(V3 a, V3 b) {
	return std::sqrt((a.x - b.x) * (a.x - b.x) + (a.y - b.y) * (a.y - b.y) + (a.z - b.z) * (a.z - b.z));
}
V3 of(const float* p) {
	return {p[0], p[1], p[2]};
}

// The test rig: one topology that every convention can name. Keys and parents; positions from a source anatomy
// (a T-posed, differently proportioned body: the synthetic one with the arms raised, in centimetres at the origin).
enum Key {
	HIPS,
	SPINE1,
	SPINE2,
	SPINE3,
	NECK,
	HEAD,
	HEADTOP,
	L_CLAV,
	L_UPARM,
	L_FOREARM,
	L_HAND,
	L_FINGER,
	L_FINGER_END,
	L_THIGH,
	L_CALF,
	L_FOOT,
	L_TOE,
	L_TOE_END,
	R_CLAV,
	R_UPARM,
	R_FOREARM,
	R_HAND,
	R_FINGER,
	R_FINGER_END,
	R_THIGH,
	R_CALF,
	R_FOOT,
	R_TOE,
	R_TOE_END,
	KEY_COUNT
};
const int kParent[KEY_COUNT] = {-1,     HIPS,    SPINE1,    SPINE2, SPINE3,   NECK,      HEAD,    SPINE3,
                                L_CLAV, L_UPARM, L_FOREARM, L_HAND, L_FINGER, HIPS,      L_THIGH, L_CALF,
                                L_FOOT, L_TOE,   SPINE3,    R_CLAV, R_UPARM,  R_FOREARM, R_HAND,  R_FINGER,
                                HIPS,   R_THIGH, R_CALF,    R_FOOT, R_TOE};
// The role each key must get (spine joints of unknown level: SKELFIT_ROLE_SPINE; fingers and ends: none).
const int32_t kRole[KEY_COUNT] = {SKELFIT_JOINT_HUMANOID_ROOT,
                                  SKELFIT_ROLE_SPINE,
                                  SKELFIT_ROLE_SPINE,
                                  SKELFIT_ROLE_SPINE,
                                  SKELFIT_JOINT_VC7,
                                  SKELFIT_JOINT_SKULLBASE,
                                  SKELFIT_JOINT_SKULL_TIP,
                                  SKELFIT_JOINT_L_STERNOCLAVICULAR,
                                  SKELFIT_JOINT_L_SHOULDER,
                                  SKELFIT_JOINT_L_ELBOW,
                                  SKELFIT_JOINT_L_RADIOCARPAL,
                                  SKELFIT_ROLE_NONE,
                                  SKELFIT_ROLE_NONE,
                                  SKELFIT_JOINT_L_HIP,
                                  SKELFIT_JOINT_L_KNEE,
                                  SKELFIT_JOINT_L_TALOCRURAL,
                                  SKELFIT_JOINT_L_METATARSOPHALANGEAL,
                                  SKELFIT_ROLE_NONE,
                                  SKELFIT_JOINT_R_STERNOCLAVICULAR,
                                  SKELFIT_JOINT_R_SHOULDER,
                                  SKELFIT_JOINT_R_ELBOW,
                                  SKELFIT_JOINT_R_RADIOCARPAL,
                                  SKELFIT_ROLE_NONE,
                                  SKELFIT_ROLE_NONE,
                                  SKELFIT_JOINT_R_HIP,
                                  SKELFIT_JOINT_R_KNEE,
                                  SKELFIT_JOINT_R_TALOCRURAL,
                                  SKELFIT_JOINT_R_METATARSOPHALANGEAL,
                                  SKELFIT_ROLE_NONE};

struct Convention {
	const char* label;
	int32_t expected; // skelfit_convention
	const char* names[KEY_COUNT];
};
// Left names; the right ones follow by the convention's own rule (spelled out here, not derived).
const Convention kConventions[] = {
    {"Mixamo",
     SKELFIT_CONVENTION_MIXAMO,
     {"mixamorig:Hips",           "mixamorig:Spine",       "mixamorig:Spine1",          "mixamorig:Spine2",
      "mixamorig:Neck",           "mixamorig:Head",        "mixamorig:HeadTop_End",     "mixamorig:LeftShoulder",
      "mixamorig:LeftArm",        "mixamorig:LeftForeArm", "mixamorig:LeftHand",        "mixamorig:LeftHandIndex1",
      "mixamorig:LeftHandIndex4", "mixamorig:LeftUpLeg",   "mixamorig:LeftLeg",         "mixamorig:LeftFoot",
      "mixamorig:LeftToeBase",    "mixamorig:LeftToe_End", "mixamorig:RightShoulder",   "mixamorig:RightArm",
      "mixamorig:RightForeArm",   "mixamorig:RightHand",   "mixamorig:RightHandIndex1", "mixamorig:RightHandIndex4",
      "mixamorig:RightUpLeg",     "mixamorig:RightLeg",    "mixamorig:RightFoot",       "mixamorig:RightToeBase",
      "mixamorig:RightToe_End"}},
    {"Mixamo (mixamorig1:, export counters)",
     SKELFIT_CONVENTION_MIXAMO,
     {"mixamorig1:Hips_01",
      "mixamorig1:Spine_02",
      "mixamorig1:Spine1_03",
      "mixamorig1:Spine2_04",
      "mixamorig1:Neck_05",
      "mixamorig1:Head_06",
      "mixamorig1:HeadTop_End_07",
      "mixamorig1:LeftShoulder_08",
      "mixamorig1:LeftArm_09",
      "mixamorig1:LeftForeArm_010",
      "mixamorig1:LeftHand_011",
      "mixamorig1:LeftHandIndex1_012",
      "mixamorig1:LeftHandIndex4_013",
      "mixamorig1:LeftUpLeg_014",
      "mixamorig1:LeftLeg_015",
      "mixamorig1:LeftFoot_016",
      "mixamorig1:LeftToeBase_017",
      "mixamorig1:LeftToe_End_018",
      "mixamorig1:RightShoulder_019",
      "mixamorig1:RightArm_020",
      "mixamorig1:RightForeArm_021",
      "mixamorig1:RightHand_022",
      "mixamorig1:RightHandIndex1_023",
      "mixamorig1:RightHandIndex4_024",
      "mixamorig1:RightUpLeg_025",
      "mixamorig1:RightLeg_026",
      "mixamorig1:RightFoot_027",
      "mixamorig1:RightToeBase_028",
      "mixamorig1:RightToe_End_029"}},
    {"CMU",
     SKELFIT_CONVENTION_CMU,
     {"Hips",         "LowerBack",      "Spine",           "Spine1",          "Neck",
      "Head",         "Head_End",       "LeftShoulder",    "LeftArm",         "LeftForeArm",
      "LeftHand",     "LeftFingerBase", "LFingers",        "LeftUpLeg",       "LeftLeg",
      "LeftFoot",     "LeftToeBase",    "LeftToeBase_End", "RightShoulder",   "RightArm",
      "RightForeArm", "RightHand",      "RightFingerBase", "RFingers",        "RightUpLeg",
      "RightLeg",     "RightFoot",      "RightToeBase",    "RightToeBase_End"}},
    {"Biovision", SKELFIT_CONVENTION_BIOVISION, {"Hips",          "Ab",           "Chest",           "Chest2",
                                                 "Neck",          "Head",         "Head_End",        "LeftCollar",
                                                 "LeftShoulder",  "LeftElbow",    "LeftWrist",       "LeftFingerBase",
                                                 "LeftWrist_End", "LeftHip",      "LeftKnee",        "LeftAnkle",
                                                 "LeftToes",      "LeftToes_End", "RightCollar",     "RightShoulder",
                                                 "RightElbow",    "RightWrist",   "RightFingerBase", "RightWrist_End",
                                                 "RightHip",      "RightKnee",    "RightAnkle",      "RightToes",
                                                 "RightToes_End"}},
    {"Unreal UE4 / MakeHuman game engine",
     SKELFIT_CONVENTION_UNREAL,
     {"pelvis",     "spine_01",   "spine_02",   "spine_03",   "neck_01",    "head",    "head_end",   "clavicle_l",
      "upperarm_l", "lowerarm_l", "hand_l",     "index_01_l", "index_03_l", "thigh_l", "calf_l",     "foot_l",
      "ball_l",     "ball_end_l", "clavicle_r", "upperarm_r", "lowerarm_r", "hand_r",  "index_01_r", "index_03_r",
      "thigh_r",    "calf_r",     "foot_r",     "ball_r",     "ball_end_r"}},
    {"Unreal UE5",
     SKELFIT_CONVENTION_UNREAL,
     {"pelvis",
      "spine_01",
      "spine_03",
      "spine_05",
      "neck_01",
      "head",
      "head_end",
      "clavicle_l",
      "upperarm_l",
      "lowerarm_l",
      "hand_l",
      "index_metacarpal_l",
      "index_03_l",
      "thigh_l",
      "calf_l",
      "foot_l",
      "ball_l",
      "ball_end_l",
      "clavicle_r",
      "upperarm_r",
      "lowerarm_r",
      "hand_r",
      "index_metacarpal_r",
      "index_03_r",
      "thigh_r",
      "calf_r",
      "foot_r",
      "ball_r",
      "ball_end_r"}},
    {"Unity Humanoid",
     SKELFIT_CONVENTION_UNITY,
     {"Hips",
      "Spine",
      "Chest",
      "UpperChest",
      "Neck",
      "Head",
      "Head_End",
      "LeftShoulder",
      "LeftUpperArm",
      "LeftLowerArm",
      "LeftHand",
      "LeftIndexProximal",
      "LeftIndexDistal",
      "LeftUpperLeg",
      "LeftLowerLeg",
      "LeftFoot",
      "LeftToes",
      "LeftToes_End",
      "RightShoulder",
      "RightUpperArm",
      "RightLowerArm",
      "RightHand",
      "RightIndexProximal",
      "RightIndexDistal",
      "RightUpperLeg",
      "RightLowerLeg",
      "RightFoot",
      "RightToes",
      "RightToes_End"}},
    {"Godot humanoid profile",
     SKELFIT_CONVENTION_UNITY,
     {"Hips",
      "Spine",
      "Chest",
      "UpperChest",
      "Neck",
      "Head",
      "HeadTop",
      "LeftShoulder",
      "LeftUpperArm",
      "LeftLowerArm",
      "LeftHand",
      "LeftIndexProximal",
      "LeftIndexDistal",
      "LeftUpperLeg",
      "LeftLowerLeg",
      "LeftFoot",
      "LeftToes",
      "LeftToesEnd",
      "RightShoulder",
      "RightUpperArm",
      "RightLowerArm",
      "RightHand",
      "RightIndexProximal",
      "RightIndexDistal",
      "RightUpperLeg",
      "RightLowerLeg",
      "RightFoot",
      "RightToes",
      "RightToesEnd"}},
    {"VRM",
     SKELFIT_CONVENTION_VRM,
     {"hips",
      "spine",
      "chest",
      "upperChest",
      "neck",
      "head",
      "head_end",
      "leftShoulder",
      "leftUpperArm",
      "leftLowerArm",
      "leftHand",
      "leftIndexProximal",
      "leftIndexDistal",
      "leftUpperLeg",
      "leftLowerLeg",
      "leftFoot",
      "leftToes",
      "leftToes_end",
      "rightShoulder",
      "rightUpperArm",
      "rightLowerArm",
      "rightHand",
      "rightIndexProximal",
      "rightIndexDistal",
      "rightUpperLeg",
      "rightLowerLeg",
      "rightFoot",
      "rightToes",
      "rightToes_end"}},
    {"Rigify", SKELFIT_CONVENTION_RIGIFY, {"spine",     "spine.001",    "spine.002",    "spine.003",    "neck",
                                           "head",      "head_end",     "shoulder.L",   "upper_arm.L",  "forearm.L",
                                           "hand.L",    "f_index.01.L", "f_index.03.L", "thigh.L",      "shin.L",
                                           "foot.L",    "toe.L",        "toe_end.L",    "shoulder.R",   "upper_arm.R",
                                           "forearm.R", "hand.R",       "f_index.01.R", "f_index.03.R", "thigh.R",
                                           "shin.R",    "foot.R",       "toe.R",        "toe_end.R"}},
    {"Quaternius",
     SKELFIT_CONVENTION_QUATERNIUS,
     {"Hips",       "Abdomen",    "Torso",      "Chest",      "Neck",       "Head",       "HeadTop",    "Shoulder.L",
      "UpperArm.L", "LowerArm.L", "Wrist.L",    "Index1.L",   "Index4.L",   "UpperLeg.L", "LowerLeg.L", "Foot.L",
      "Toes.L",     "Toes_End.L", "Shoulder.R", "UpperArm.R", "LowerArm.R", "Wrist.R",    "Index1.R",   "Index4.R",
      "UpperLeg.R", "LowerLeg.R", "Foot.R",     "Toes.R",     "Toes_End.R"}},
    {"3ds Max Biped",
     SKELFIT_CONVENTION_BIPED,
     {"Bip01 Pelvis",    "Bip01 Spine",     "Bip01 Spine1",       "Bip01 Spine2",       "Bip01 Neck",
      "Bip01 Head",      "Bip01 HeadNub",   "Bip01 L Clavicle",   "Bip01 L UpperArm",   "Bip01 L Forearm",
      "Bip01 L Hand",    "Bip01 L Finger1", "Bip01 L Finger1Nub", "Bip01 L Thigh",      "Bip01 L Calf",
      "Bip01 L Foot",    "Bip01 L Toe0",    "Bip01 L Toe0Nub",    "Bip01 R Clavicle",   "Bip01 R UpperArm",
      "Bip01 R Forearm", "Bip01 R Hand",    "Bip01 R Finger1",    "Bip01 R Finger1Nub", "Bip01 R Thigh",
      "Bip01 R Calf",    "Bip01 R Foot",    "Bip01 R Toe0",       "Bip01 R Toe0Nub"}},
    {"MakeHuman default (toes as toe1-1: no ball role)",
     SKELFIT_CONVENTION_MAKEHUMAN,
     {"spine05",      "spine04",      "spine03",      "spine01",      "neck01",      "head",
      "head_end",     "clavicle.L",   "upperarm01.L", "lowerarm01.L", "wrist.L",     "finger2-1.L",
      "finger2-3.L",  "upperleg01.L", "lowerleg01.L", "foot.L",       "toe3-1.L",    "toe3-3.L",
      "clavicle.R",   "upperarm01.R", "lowerarm01.R", "wrist.R",      "finger2-1.R", "finger2-3.R",
      "upperleg01.R", "lowerleg01.R", "foot.R",       "toe3-1.R",     "toe3-3.R"}},
    {"H-Anim 2.0 (spine without levels)",
     SKELFIT_CONVENTION_HANIM,
     {"humanoid_root",
      "spine_a",
      "spine_b",
      "spine_c",
      "vc7",
      "skullbase",
      "skull_tip",
      "l_sternoclavicular",
      "l_shoulder",
      "l_elbow",
      "l_radiocarpal",
      "l_carpometacarpal_2",
      "l_carpal_distal_interphalangeal_2",
      "l_hip",
      "l_knee",
      "l_talocrural",
      "l_metatarsophalangeal",
      "l_tarsal_distal_interphalangeal_2",
      "r_sternoclavicular",
      "r_shoulder",
      "r_elbow",
      "r_radiocarpal",
      "r_carpometacarpal_2",
      "r_carpal_distal_interphalangeal_2",
      "r_hip",
      "r_knee",
      "r_talocrural",
      "r_metatarsophalangeal",
      "r_tarsal_distal_interphalangeal_2"}},
    {"H-Anim 200x",
     SKELFIT_CONVENTION_HANIM,
     {"HumanoidRoot",
      "spine_a",
      "spine_b",
      "spine_c",
      "vc7",
      "skullbase",
      "skull_tip",
      "l_sternoclavicular",
      "l_shoulder",
      "l_elbow",
      "l_wrist",
      "l_index1",
      "l_index3",
      "l_hip",
      "l_knee",
      "l_ankle",
      "l_metatarsal",
      "l_toe_end",
      "r_sternoclavicular",
      "r_shoulder",
      "r_elbow",
      "r_wrist",
      "r_index1",
      "r_index3",
      "r_hip",
      "r_knee",
      "r_ankle",
      "r_metatarsal",
      "r_toe_end"}},
};

// Source positions of the test rig: a T-posed synthetic body, 1.6 m, in centimetres, its feet at the origin.
std::vector<V3> rig_positions() {
	skelfit_synth::Params p;
	p.height = 1.6;
	p.arm_abduction_deg = 90;
	p.leg_length = 1.08;
	p.target_triangles = 2000;
	skelfit_synth::Human h = skelfit_synth::generate(p);
	auto j = [&](const char* name) {
		const skelfit_synth::Joint* q = h.find(name);
		REQUIRE_MESSAGE(q != nullptr, name);
		return V3{q->position[0] * 100, q->position[1] * 100, q->position[2] * 100};
	};
	std::vector<V3> r(KEY_COUNT);
	r[HIPS] = j("humanoid_root");
	r[SPINE1] = j("vl3");
	r[SPINE2] = j("vt10");
	r[SPINE3] = j("vt3");
	r[NECK] = j("vc7");
	r[HEAD] = j("skullbase");
	r[HEADTOP] = j("skull_tip");
	const char* sides[2][7] = {
	    {"l_sternoclavicular", "l_shoulder", "l_elbow", "l_radiocarpal", "l_hip", "l_knee", "l_talocrural"},
	    {"r_sternoclavicular", "r_shoulder", "r_elbow", "r_radiocarpal", "r_hip", "r_knee", "r_talocrural"}};
	for (int s = 0; s < 2; ++s) {
		int o = s ? R_CLAV - L_CLAV : 0;
		r[L_CLAV + o] = j(sides[s][0]);
		r[L_UPARM + o] = j(sides[s][1]);
		r[L_FOREARM + o] = j(sides[s][2]);
		r[L_HAND + o] = j(sides[s][3]);
		V3 e = r[L_FOREARM + o], w = r[L_HAND + o];
		r[L_FINGER + o] = lerp(e, w, 1.35);
		r[L_FINGER_END + o] = lerp(e, w, 1.7);
		r[L_THIGH + o] = j(sides[s][4]);
		r[L_CALF + o] = j(sides[s][5]);
		r[L_FOOT + o] = j(sides[s][6]);
		V3 a = r[L_FOOT + o];
		r[L_TOE + o] = {a.x, a.y - 5, a.z + 14};
		r[L_TOE_END + o] = {a.x, a.y - 6, a.z + 20};
	}
	return r;
}

struct Adapted {
	int32_t status = -1;
	std::vector<skelfit_adapted_joint> joints;
	skelfit_adapt_report report = {};
};

Adapted adapt(const std::vector<skelfit_user_joint>& skeleton, const skelfit_adapt_options* options = nullptr) {
	Adapted a;
	a.joints.resize(skeleton.size());
	a.status = skelfit_adapt(a.joints.data(), skeleton.data(), skeleton.size(), target_fit().joints,
	                         SKELFIT_JOINT_COUNT, options, &a.report);
	return a;
}

std::vector<skelfit_user_joint> named_rig(const Convention& c, const std::vector<V3>& p) {
	std::vector<skelfit_user_joint> s(KEY_COUNT);
	for (int k = 0; k < KEY_COUNT; ++k) {
		s[size_t(k)].name = c.names[k];
		s[size_t(k)].role = SKELFIT_ROLE_FROM_NAME;
		s[size_t(k)].parent = kParent[k];
		s[size_t(k)].position[0] = float(p[size_t(k)].x);
		s[size_t(k)].position[1] = float(p[size_t(k)].y);
		s[size_t(k)].position[2] = float(p[size_t(k)].z);
	}
	return s;
}

// A .joints file's joints as a skeleton without parents (the data's files have none), roles from the names.
std::vector<skelfit_user_joint> without_parents(const std::vector<skelfit_io::NamedJoint>& joints) {
	std::vector<skelfit_user_joint> s;
	for (const auto& j : joints) {
		skelfit_user_joint u = {};
		u.name = j.name.c_str();
		u.role = SKELFIT_ROLE_FROM_NAME;
		u.parent = -1;
		for (int c = 0; c < 3; ++c) u.position[c] = float(j.position[c]);
		s.push_back(u);
	}
	return s;
}

bool is_makehuman(const Convention& c) {
	return c.expected == SKELFIT_CONVENTION_MAKEHUMAN;
}

} // namespace

TEST_CASE("adapt: the same rig under every naming convention gets the same roles and the same positions") {
	std::vector<V3> p = rig_positions();
	// The reference: roles given explicitly.
	std::vector<skelfit_user_joint> given = named_rig(kConventions[0], p);
	for (int k = 0; k < KEY_COUNT; ++k) given[size_t(k)].role = kRole[k];
	Adapted ref = adapt(given);
	REQUIRE(ref.status == SKELFIT_OK);
	CHECK(ref.report.convention == SKELFIT_CONVENTION_NONE);
	for (const Convention& c : kConventions) {
		std::string label = c.label;
		CAPTURE(label);
		Adapted a = adapt(named_rig(c, p));
		REQUIRE(a.status == SKELFIT_OK);
		CHECK(a.report.convention == c.expected);
		for (int k = 0; k < KEY_COUNT; ++k) {
			std::string joint = c.names[k];
			CAPTURE(joint);
			bool toe = k == L_TOE || k == R_TOE || k == L_TOE_END || k == R_TOE_END;
			if (is_makehuman(c) && toe) {
				// MakeHuman names single toes (toe3-1), not the ball: roleless, moved with the ankle.
				CHECK(a.joints[size_t(k)].role == SKELFIT_ROLE_NONE);
				continue;
			}
			CHECK(a.joints[size_t(k)].role == kRole[k]);
			CHECK(dist(of(a.joints[size_t(k)].position), of(ref.joints[size_t(k)].position)) < 1e-6);
		}
	}
}

TEST_CASE(
    "adapt: joints with roles land on the fitted anatomy; the hierarchy tells CMU's from Biovision's LeftShoulder") {
	std::vector<V3> p = rig_positions();
	const skelfit_joint* f = target_fit().joints;
	for (const Convention& c : kConventions) {
		std::string label = c.label;
		CAPTURE(label);
		Adapted a = adapt(named_rig(c, p));
		REQUIRE(a.status == SKELFIT_OK);
		for (int k = 0; k < KEY_COUNT; ++k)
			if (kRole[k] >= 0 && kRole[k] < SKELFIT_JOINT_COUNT && a.joints[size_t(k)].role == kRole[k]) {
				CHECK(a.joints[size_t(k)].flags == SKELFIT_ADAPT_FLAG_ROLE);
				CHECK(dist(of(a.joints[size_t(k)].position), at(f, kRole[k])) < 1e-6);
			}
	}
	// "LeftShoulder" alone names the shoulder; above a LeftArm (CMU, Unity) the clavicle.
	CHECK(skelfit_role_from_name("LeftShoulder") == SKELFIT_JOINT_L_SHOULDER);
	CHECK(skelfit_role_from_name("mixamorig:RightArm") == SKELFIT_JOINT_R_SHOULDER);
	CHECK(skelfit_role_from_name("thigh_r") == SKELFIT_JOINT_R_HIP);
	CHECK(skelfit_role_from_name("LThumb") == SKELFIT_ROLE_NONE);
	CHECK(skelfit_role_from_name("Chest") == SKELFIT_ROLE_SPINE);
	CHECK(skelfit_role_from_name("T12") == SKELFIT_JOINT_VT12);
	CHECK(skelfit_role_from_name("L3") == SKELFIT_JOINT_VL3);
	CHECK(skelfit_role_from_name("C7") == SKELFIT_JOINT_VC7);
	CHECK(skelfit_role_from_name("l_ankle") == SKELFIT_JOINT_L_TALOCRURAL);
	CHECK(skelfit_role_from_name("LegIK.L") == SKELFIT_ROLE_NONE);
	CHECK(skelfit_role_from_name(nullptr) == SKELFIT_ROLE_NONE);
	CHECK(strcmp(skelfit_convention_name(SKELFIT_CONVENTION_CMU), "CMU BVH") == 0);
	CHECK(strcmp(skelfit_convention_name(99), "unknown") == 0);
}

TEST_CASE("adapt: fingers and end sites keep their length relative to the segment they hang on") {
	std::vector<V3> p = rig_positions();
	Adapted a = adapt(named_rig(kConventions[0], p));
	REQUIRE(a.status == SKELFIT_OK);
	for (int s = 0; s < 2; ++s) {
		int o = s ? R_CLAV - L_CLAV : 0;
		double forearm_src = dist(p[size_t(L_FOREARM + o)], p[size_t(L_HAND + o)]);
		double forearm_dst =
		    dist(of(a.joints[size_t(L_FOREARM + o)].position), of(a.joints[size_t(L_HAND + o)].position));
		double finger_src = dist(p[size_t(L_FINGER + o)], p[size_t(L_FINGER_END + o)]);
		double finger_dst =
		    dist(of(a.joints[size_t(L_FINGER + o)].position), of(a.joints[size_t(L_FINGER_END + o)].position));
		CHECK(finger_dst / forearm_dst == doctest::Approx(finger_src / forearm_src).epsilon(1e-5));
		CHECK(a.joints[size_t(L_FINGER_END + o)].flags == SKELFIT_ADAPT_FLAG_RIGID);
		CHECK(a.joints[size_t(L_FINGER_END + o)].anchor == L_HAND + o);
		// The finger continues the fitted forearm's line, as it continued the given one.
		V3 e = of(a.joints[size_t(L_FOREARM + o)].position), w = of(a.joints[size_t(L_HAND + o)].position);
		V3 expected = lerp(e, w, 1.7);
		CHECK(dist(of(a.joints[size_t(L_FINGER_END + o)].position), expected) < 1e-5);
	}
}

TEST_CASE(
    "adapt: a spine chain of 3, 6 or 24 joints lands on the fitted column, ordered, at the levels its names give") {
	const skelfit_joint* f = target_fit().joints;
	std::vector<V3> p = rig_positions();
	// The fitted column: humanoid_root, vl5 .. vc1, skullbase.
	std::vector<V3> column = {at(f, SKELFIT_JOINT_HUMANOID_ROOT)};
	for (int32_t id = SKELFIT_JOINT_VL5; id <= SKELFIT_JOINT_SKULLBASE; ++id) column.push_back(at(f, id));
	auto on_column = [&](V3 q, double& arc) {
		double best = 1e30, s = 0;
		for (size_t i = 1; i < column.size(); ++i) {
			V3 a = column[i - 1], b = column[i];
			double len = dist(a, b);
			double t = len > 0 ? ((q.x - a.x) * (b.x - a.x) + (q.y - a.y) * (b.y - a.y) + (q.z - a.z) * (b.z - a.z)) /
			                         (len * len)
			                   : 0;
			t = std::max(0.0, std::min(1.0, t));
			double d = dist(q, lerp(a, b, t));
			if (d < best) best = d, arc = s + t * len;
			s += len;
		}
		return best;
	};
	for (int n : {3, 6, 24}) {
		CAPTURE(n);
		// hips, n spine joints spread from the pelvis to the neck of the source, neck, head, and the legs for a frame.
		std::vector<skelfit_user_joint> s;
		std::vector<std::string> names;
		names.reserve(size_t(n) + 8);
		auto add = [&](const std::string& name, int parent, V3 q) {
			names.push_back(name);
			skelfit_user_joint j = {};
			j.role = SKELFIT_ROLE_FROM_NAME;
			j.parent = parent;
			j.position[0] = float(q.x), j.position[1] = float(q.y), j.position[2] = float(q.z);
			s.push_back(j);
			return int(s.size()) - 1;
		};
		int hips = add("Hips", -1, p[HIPS]);
		int prev = hips;
		// With 24 joints, the vertebral levels by name: L5 .. L1, T12 .. T1, C7 .. C2 (the joint below each).
		static const char* const levels[24] = {"L5", "L4", "L3", "L2", "L1", "T12", "T11", "T10",
		                                       "T9", "T8", "T7", "T6", "T5", "T4",  "T3",  "T2",
		                                       "T1", "C7", "C6", "C5", "C4", "C3",  "C2",  "C1"};
		for (int k = 0; k < n; ++k) {
			double t = double(k + 1) / double(n + 1);
			prev = add(n == 24 ? levels[k] : "spine_" + std::to_string(k + 1), prev, lerp(p[HIPS], p[HEAD], t));
		}
		int head = add("Head", prev, p[HEAD]);
		(void)head;
		int lh = add("LeftUpLeg", hips, p[L_THIGH]);
		add("LeftLeg", lh, p[L_CALF]);
		int rh = add("RightUpLeg", hips, p[R_THIGH]);
		add("RightLeg", rh, p[R_CALF]);
		for (size_t i = 0; i < s.size(); ++i) s[i].name = names[i].c_str();
		Adapted a = adapt(s);
		REQUIRE(a.status == SKELFIT_OK);
		double last_arc = -1;
		for (int k = 0; k < n; ++k) {
			const skelfit_adapted_joint& q = a.joints[size_t(1 + k)];
			CAPTURE(names[size_t(1 + k)]);
			double arc = 0;
			CHECK(on_column(of(q.position), arc) < 1e-5);
			CHECK(arc > last_arc); // ordered from the pelvis up
			last_arc = arc;
			if (n == 24) {
				int32_t level = SKELFIT_JOINT_VL5 + k;
				CHECK(q.role == level);
				CHECK(dist(of(q.position), at(f, level)) < 1e-6);
			} else {
				CHECK(q.role == SKELFIT_ROLE_SPINE);
				CHECK(q.flags == SKELFIT_ADAPT_FLAG_SPINE);
			}
		}
		// Spread as in the source: evenly along the chain, so evenly between the pelvis and the skull base on the
		// column, within the difference of the two chains' shapes.
		if (n != 24) {
			double total = 0, first = 0;
			on_column(at(f, SKELFIT_JOINT_SKULLBASE), total);
			on_column(of(a.joints[1].position), first);
			CHECK(first / total == doctest::Approx(1.0 / (n + 1)).epsilon(0.05));
		}
	}
}

TEST_CASE("adapt: a skeleton in another frame and unit (turned, in centimetres, elsewhere) adapts to the same joints") {
	std::vector<V3> p = rig_positions();
	Adapted ref = adapt(named_rig(kConventions[0], p));
	REQUIRE(ref.status == SKELFIT_OK);
	// Z up, facing +X, metres * 0.01 / 2.54 (inches), moved by (3, -2, 7).
	double R[9];
	skelfit_test::rotation_matrix(1, 1, 1, 2.0943951, R); // 120 degrees about (1,1,1): y->z, z->x, x->y
	std::vector<V3> q(p.size());
	for (size_t i = 0; i < p.size(); ++i) {
		double in[3] = {p[i].x / 2.54, p[i].y / 2.54, p[i].z / 2.54}, out[3];
		double t[3] = {3, -2, 7};
		skelfit_test::apply(R, 1.0, t, in, out);
		q[i] = {out[0], out[1], out[2]};
	}
	Adapted a = adapt(named_rig(kConventions[0], q));
	REQUIRE(a.status == SKELFIT_OK);
	CHECK(a.report.scale == doctest::Approx(ref.report.scale * 2.54).epsilon(1e-4));
	for (int k = 0; k < KEY_COUNT; ++k) {
		CAPTURE(k);
		CHECK(dist(of(a.joints[size_t(k)].position), of(ref.joints[size_t(k)].position)) < 2e-5);
	}
}

TEST_CASE("adapt: the skeleton's up is an axis when it leans a little; the caller can give both ups") {
	std::vector<V3> p = rig_positions();
	// The rig leaning 8 degrees forward (about +X): its up still +Y, so the similarity keeps +Y on the mesh's up.
	double R[9];
	skelfit_test::rotation_matrix(1, 0, 0, 8 * 3.14159265358979 / 180, R);
	std::vector<V3> q(p.size());
	for (size_t i = 0; i < p.size(); ++i) {
		double in[3] = {p[i].x, p[i].y, p[i].z}, out[3], t[3] = {0, 0, 0};
		skelfit_test::apply(R, 1.0, t, in, out);
		q[i] = {out[0], out[1], out[2]};
	}
	skelfit_adapt_options o = {};
	const float* up = target_fit().report.frame.up;
	memcpy(o.mesh_up, up, sizeof(o.mesh_up));
	Adapted a = adapt(named_rig(kConventions[0], q), &o);
	REQUIRE(a.status == SKELFIT_OK);
	// rotation * (0,1,0) is the mesh's up.
	CHECK(a.report.rotation[0][1] == doctest::Approx(up[0]).epsilon(1e-5));
	CHECK(a.report.rotation[1][1] == doctest::Approx(up[1]).epsilon(1e-5));
	CHECK(a.report.rotation[2][1] == doctest::Approx(up[2]).epsilon(1e-5));
	// Given as the skeleton's up, the lean itself is taken out: its up (R * +Y) goes onto the mesh's.
	o.skeleton_up[0] = float(R[1]), o.skeleton_up[1] = float(R[4]), o.skeleton_up[2] = float(R[7]);
	Adapted b = adapt(named_rig(kConventions[0], q), &o);
	REQUIRE(b.status == SKELFIT_OK);
	double mapped[3];
	for (int i = 0; i < 3; ++i)
		mapped[i] = b.report.rotation[i][0] * o.skeleton_up[0] + b.report.rotation[i][1] * o.skeleton_up[1] +
		            b.report.rotation[i][2] * o.skeleton_up[2];
	for (int i = 0; i < 3; ++i) CHECK(mapped[i] == doctest::Approx(up[i]).epsilon(1e-5));
	o.skeleton_up[0] = std::nanf("");
	CHECK(adapt(named_rig(kConventions[0], q), &o).status == SKELFIT_ERROR_NON_FINITE);
}

TEST_CASE("adapt: a skeleton without parents is adapted by its names and positions alone") {
	std::vector<V3> p = rig_positions();
	std::vector<skelfit_user_joint> with = named_rig(kConventions[2], p); // CMU names: the LeftShoulder ambiguity
	Adapted ref = adapt(with);
	REQUIRE(ref.status == SKELFIT_OK);
	std::vector<skelfit_user_joint> without = with;
	for (skelfit_user_joint& j : without) j.parent = -1;
	Adapted a = adapt(without);
	REQUIRE(a.status == SKELFIT_OK);
	for (int k = 0; k < KEY_COUNT; ++k) {
		std::string joint = kConventions[2].names[k];
		CAPTURE(joint);
		CHECK(a.joints[size_t(k)].role == ref.joints[size_t(k)].role);
		if (kRole[k] >= 0 && kRole[k] < SKELFIT_JOINT_COUNT)
			CHECK(dist(of(a.joints[size_t(k)].position), of(ref.joints[size_t(k)].position)) < 1e-6);
	}
	// Spine joints by height between the pelvis and the neck, close to the chain rule's.
	for (int k = SPINE1; k <= SPINE3; ++k)
		CHECK(dist(of(a.joints[size_t(k)].position), of(ref.joints[size_t(k)].position)) <
		      0.02 * target_fit().report.frame.height);
}

TEST_CASE("adapt: the caller's name table comes first; roles given directly need no name") {
	std::vector<V3> p = rig_positions();
	std::vector<skelfit_user_joint> s = named_rig(kConventions[0], p);
	// Rename two joints to words no convention knows, and say in the table what they are.
	s[L_HAND].name = "hand_of_the_left";
	s[L_FOREARM].name = "Unterarm_L";
	skelfit_name_role table[] = {{"hand_of_the_left", SKELFIT_JOINT_L_RADIOCARPAL},
	                             {"Unterarm_L", SKELFIT_JOINT_L_ELBOW}};
	skelfit_adapt_options o = {};
	o.struct_size = sizeof(o);
	o.names = table;
	o.name_count = 2;
	Adapted a = adapt(s, &o);
	REQUIRE(a.status == SKELFIT_OK);
	CHECK(a.joints[L_HAND].role == SKELFIT_JOINT_L_RADIOCARPAL);
	CHECK(a.joints[L_FOREARM].role == SKELFIT_JOINT_L_ELBOW);
	Adapted without = adapt(s);
	CHECK(without.joints[L_FOREARM].role == SKELFIT_ROLE_NONE);
	// A role given directly: no name needed.
	s[L_HAND].name = nullptr;
	s[L_HAND].role = SKELFIT_JOINT_L_RADIOCARPAL;
	CHECK(adapt(s, &o).status == SKELFIT_OK);
}

TEST_CASE("adapt: bad input gets its own status and a message") {
	std::vector<V3> p = rig_positions();
	std::vector<skelfit_user_joint> s = named_rig(kConventions[0], p);
	const skelfit_joint* f = target_fit().joints;
	std::vector<skelfit_adapted_joint> out(s.size());
	skelfit_adapt_report r;
	CHECK(skelfit_adapt(nullptr, s.data(), s.size(), f, SKELFIT_JOINT_COUNT, nullptr, &r) ==
	      SKELFIT_ERROR_NULL_ARGUMENT);
	CHECK(r.status == SKELFIT_ERROR_NULL_ARGUMENT);
	CHECK(skelfit_adapt(out.data(), s.data(), 0, f, SKELFIT_JOINT_COUNT, nullptr, &r) ==
	      SKELFIT_ERROR_INVALID_SKELETON);
	CHECK(skelfit_adapt(out.data(), s.data(), SKELFIT_MAX_ADAPT_JOINTS + 1, f, SKELFIT_JOINT_COUNT, nullptr, &r) ==
	      SKELFIT_ERROR_INVALID_SKELETON);
	CHECK(skelfit_adapt(out.data(), s.data(), s.size(), f, 10, nullptr, &r) == SKELFIT_ERROR_CAPACITY);
	auto status = [&](std::vector<skelfit_user_joint> bad, const skelfit_adapt_options* o = nullptr) {
		int32_t st = skelfit_adapt(out.data(), bad.data(), bad.size(), f, SKELFIT_JOINT_COUNT, o, &r);
		CHECK(r.status == st);
		CHECK(r.struct_size == sizeof(skelfit_adapt_report));
		if (st != SKELFIT_OK) CHECK(r.message[0] != 0);
		return st;
	};
	std::vector<skelfit_user_joint> b = s;
	b[3].parent = int32_t(s.size());
	CHECK(status(b) == SKELFIT_ERROR_INVALID_SKELETON);
	b = s;
	b[HIPS].parent = HEAD; // a cycle through the spine
	CHECK(status(b) == SKELFIT_ERROR_INVALID_SKELETON);
	b = s;
	b[5].position[1] = std::nanf("");
	CHECK(status(b) == SKELFIT_ERROR_NON_FINITE);
	b = s;
	b[5].position[1] = 3e7f;
	CHECK(status(b) == SKELFIT_ERROR_COORDINATE_RANGE);
	b = s;
	b[L_HAND].role = SKELFIT_JOINT_L_RADIOCARPAL;
	b[L_FINGER].role = SKELFIT_JOINT_L_RADIOCARPAL; // two joints given the same role
	CHECK(status(b) == SKELFIT_ERROR_INVALID_SKELETON);
	b = s;
	b[L_HAND].role = 77;
	CHECK(status(b) == SKELFIT_ERROR_INVALID_SKELETON);
	b = s;
	b[L_HAND].name = nullptr; // role from the name, but no name
	CHECK(status(b) == SKELFIT_ERROR_NULL_ARGUMENT);
	// Nothing tells left from right: no sided roles.
	b = s;
	for (skelfit_user_joint& j : b) j.name = "bone";
	CHECK(status(b) == SKELFIT_ERROR_INVALID_SKELETON);
	skelfit_adapt_options o = {};
	o.struct_size = 7;
	CHECK(status(s, &o) == SKELFIT_ERROR_STRUCT_SIZE);
	o.struct_size = sizeof(o);
	o.flags = 0x80;
	CHECK(status(s, &o) == SKELFIT_ERROR_INVALID_OPTIONS);
	// A fitted array that is not a skelfit_fit result.
	skelfit_joint broken[SKELFIT_JOINT_COUNT];
	memcpy(broken, f, sizeof(broken));
	broken[3].id = 4;
	CHECK(skelfit_adapt(out.data(), s.data(), s.size(), broken, SKELFIT_JOINT_COUNT, nullptr, &r) ==
	      SKELFIT_ERROR_INVALID_ARGUMENT);
}

TEST_CASE("adapt: skelfit_fit_adapt is skelfit_fit then skelfit_adapt; a skeleton on the mesh also seeds it") {
	skelfit_synth::Params p;
	p.target_triangles = 12000;
	skelfit_synth::Human h = skelfit_synth::generate(p);
	std::vector<V3> rig = rig_positions();
	std::vector<skelfit_user_joint> s = named_rig(kConventions[4], rig);
	std::vector<skelfit_adapted_joint> out(s.size());
	skelfit_joint fitted[SKELFIT_JOINT_COUNT];
	skelfit_report fr;
	skelfit_adapt_report ar;
	int32_t st = skelfit_fit_adapt(out.data(), s.data(), s.size(), fitted, h.indices.data(), h.indices.size(),
	                               h.positions.data(), h.positions.size() / 3, 12, nullptr, nullptr, &fr, &ar);
	REQUIRE(st == SKELFIT_OK);
	// The same as skelfit_adapt given the fit's up (which skelfit_fit_adapt takes from its report).
	skelfit_adapt_options with_up = {};
	memcpy(with_up.mesh_up, fr.frame.up, sizeof(with_up.mesh_up));
	Adapted two = adapt(s, &with_up);
	for (size_t i = 0; i < s.size(); ++i) CHECK(dist(of(out[i].position), of(two.joints[i].position)) < 1e-7);
	CHECK(ar.convention == SKELFIT_CONVENTION_UNREAL);
	// Seeded with the truth placed on the mesh (the synthetic body's own joints, H-Anim names): the fit reports
	// the rough skeleton as its up cue.
	std::vector<skelfit_user_joint> on_mesh;
	for (const skelfit_synth::Joint& j : h.joints) {
		skelfit_user_joint u = {};
		u.name = j.name.c_str();
		u.role = SKELFIT_ROLE_FROM_NAME;
		u.parent = -1;
		for (int c = 0; c < 3; ++c) u.position[c] = float(j.position[c]);
		on_mesh.push_back(u);
	}
	std::vector<skelfit_adapted_joint> out2(on_mesh.size());
	skelfit_adapt_options o = {};
	o.flags = SKELFIT_ADAPT_SEED_FIT;
	st = skelfit_fit_adapt(out2.data(), on_mesh.data(), on_mesh.size(), fitted, h.indices.data(), h.indices.size(),
	                       h.positions.data(), h.positions.size() / 3, 12, nullptr, &o, &fr, &ar);
	REQUIRE(st == SKELFIT_OK);
	CHECK(fr.frame.up_cue == SKELFIT_CUE_ROUGH_SKELETON);
	// A mesh that fails the fit: its status, the adapted joints zeroed.
	std::vector<float> tri = {0, 0, 0, 1, 0, 0, 0, 1, 0};
	std::vector<uint32_t> idx = {0, 1, 2};
	st = skelfit_fit_adapt(out.data(), s.data(), s.size(), fitted, idx.data(), 3, tri.data(), 3, 12, nullptr, nullptr,
	                       &fr, &ar);
	CHECK(st != SKELFIT_OK);
	CHECK(ar.status == st);
	CHECK(out[0].flags == 0u);
}

// ---- on the data ----

TEST_CASE("adapt data: MakeHuman's skeleton of another body (female_average, 163 joints, no parents) on male_average") {
	std::string dir = skelfit_test::data_dir();
	if (dir.empty()) {
		MESSAGE("skipped: ../shared/data is absent (makehuman/corpus)");
		return;
	}
	dir += "/makehuman/corpus/";
	skelfit_io::ObjMesh mesh;
	std::string error;
	REQUIRE_MESSAGE(skelfit_io::read_obj_file((dir + "male_average.obj").c_str(), mesh, error), error);
	std::vector<skelfit_io::NamedJoint> source, truth;
	REQUIRE_MESSAGE(skelfit_io::read_joints_file((dir + "female_average.joints").c_str(), source, error), error);
	REQUIRE_MESSAGE(skelfit_io::read_joints_file((dir + "male_average.joints").c_str(), truth, error), error);
	std::map<std::string, const skelfit_io::NamedJoint*> truth_of;
	for (const auto& j : truth) truth_of[j.name] = &j;
	std::vector<skelfit_user_joint> s = without_parents(source);
	std::vector<skelfit_adapted_joint> out(s.size());
	skelfit_joint fitted[SKELFIT_JOINT_COUNT];
	skelfit_adapt_report ar;
	int32_t st =
	    skelfit_fit_adapt(out.data(), s.data(), s.size(), fitted, mesh.indices.data(), mesh.indices.size(),
	                      mesh.positions.data(), mesh.positions.size() / 3, 12, nullptr, nullptr, nullptr, &ar);
	REQUIRE(st == SKELFIT_OK);
	CHECK(ar.convention == SKELFIT_CONVENTION_MAKEHUMAN);
	double sum[3] = {}, n[3] = {};
	for (size_t i = 0; i < s.size(); ++i) {
		auto it = truth_of.find(source[i].name);
		REQUIRE(it != truth_of.end());
		double e = skelfit_test::distance(out[i].position, it->second->position) * 1000;
		int k = (out[i].flags & SKELFIT_ADAPT_FLAG_ROLE) ? 0 : (out[i].flags & SKELFIT_ADAPT_FLAG_SPINE) ? 1 : 2;
		sum[k] += e, n[k] += 1;
	}
	MESSAGE("female_average's skeleton on male_average: ", n[0], " joints by role ", sum[0] / n[0], " mm, ", n[1],
	        " spine ", sum[1] / n[1], " mm, ", n[2], " rigid (fingers, toes, face, twist) ", sum[2] / n[2], " mm");
	CHECK(n[0] >= 19);
	CHECK(sum[0] / n[0] < 12.0); // measured 9.5 mm: the fit's own error on these joints
	CHECK(sum[2] / n[2] < 18.0); // measured 13.5 mm
	CHECK(sum[1] / n[1] < 45.0); // measured 36 mm: MakeHuman's spine joints lie 3-5 cm behind the vertebral bodies
}

TEST_CASE("adapt data: the artists' rigs of the characters get the roles their .map gives") {
	std::string dir = skelfit_test::data_dir();
	if (dir.empty()) {
		MESSAGE("skipped: ../shared/data is absent (characters)");
		return;
	}
	dir += "/characters/";
	int rigs = 0, checked = 0;
	for (const std::string& name : skelfit_test::meshes_with_truth(dir)) (void)name;
	static const char* const characters[] = {
	    "am_male_casual", "aw_female_dress",  "boqsc_male_base", "lhp_male_basemesh", "ts_human",
	    "ts_knight",      "ual2_mannequin_f", "umm_adventurer",  "umm_spacesuit",     "umm_swat",
	    "umw_formal",     "umw_medieval",     "umw_witch"};
	for (const char* name : characters) {
		std::string character = name;
		CAPTURE(character);
		std::vector<skelfit_io::NamedJoint> rig;
		std::string error;
		if (!skelfit_io::read_joints_file((dir + name + ".joints").c_str(), rig, error)) {
			MESSAGE("skipped: ", error);
			continue;
		}
		std::vector<skelfit_user_joint> s = without_parents(rig);
		Adapted a = adapt(s);
		REQUIRE(a.status == SKELFIT_OK);
		++rigs;
		FILE* f = fopen((dir + name + ".map").c_str(), "rb");
		REQUIRE(f != nullptr);
		char line[512], hanim[128], bone[256];
		while (fgets(line, sizeof(line), f)) {
			if (line[0] == '#' || sscanf(line, "%127s %255s", hanim, bone) != 2) continue;
			int32_t want = skelfit_joint_from_name(hanim);
			// The maps give the rig's pelvis joint as sacroiliac; a rig's pelvis is humanoid_root here.
			if (want == SKELFIT_JOINT_SACROILIAC) want = SKELFIT_JOINT_HUMANOID_ROOT;
			for (size_t i = 0; i < rig.size(); ++i)
				if (rig[i].name == bone) {
					std::string rig_bone = bone;
					CAPTURE(rig_bone);
					CHECK(a.joints[i].role == want);
					++checked;
				}
		}
		fclose(f);
	}
	MESSAGE(rigs, " rigs, ", checked, " mapped joints checked");
	if (rigs) CHECK(checked >= 12 * rigs);
}

TEST_CASE(
    "adapt data: a rig standing on its mesh seeds the fit without turning it around (lhp_male_basemesh, Mixamo)") {
	std::string dir = skelfit_test::data_dir();
	if (dir.empty()) {
		MESSAGE("skipped: ../shared/data is absent (characters)");
		return;
	}
	dir += "/characters/";
	skelfit_io::ObjMesh mesh;
	std::vector<skelfit_io::NamedJoint> rig;
	std::string error;
	REQUIRE_MESSAGE(skelfit_io::read_obj_file((dir + "lhp_male_basemesh.obj").c_str(), mesh, error), error);
	REQUIRE_MESSAGE(skelfit_io::read_joints_file((dir + "lhp_male_basemesh.joints").c_str(), rig, error), error);
	std::vector<skelfit_user_joint> s = without_parents(rig);
	std::vector<skelfit_adapted_joint> out(s.size());
	skelfit_joint fitted[SKELFIT_JOINT_COUNT];
	skelfit_report fr;
	skelfit_adapt_options o = {};
	o.flags = SKELFIT_ADAPT_SEED_FIT;
	// Its toe joints voted the front backwards: refused, "left and right limbs on the wrong sides". The rig's own
	// left (its hips) now gives the front's sign.
	int32_t st = skelfit_fit_adapt(out.data(), s.data(), s.size(), fitted, mesh.indices.data(), mesh.indices.size(),
	                               mesh.positions.data(), mesh.positions.size() / 3, 12, nullptr, &o, &fr, nullptr);
	REQUIRE(st == SKELFIT_OK);
	CHECK(fr.frame.front[2] > 0.99f);
	CHECK(fitted[SKELFIT_JOINT_L_SHOULDER].position[0] > 0.1f);
	CHECK(fitted[SKELFIT_JOINT_R_HIP].position[0] < -0.05f);
}
