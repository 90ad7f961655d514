// Joint mapping and units/axes on the hand-made rig fixtures (tests/data/rigs, written by
// make_fixtures.py): rigs not in ../shared/data.
#include "core/rig/canonical_motion.h"
#include "rig_test_util.h"

#include "core/common/atomic_file.h"

#include <unistd.h>

#include <algorithm>

using namespace fs;
using rigtest::mapped;

namespace {

bool contains(const std::vector<std::string>& v, const std::string& s) { return std::find(v.begin(), v.end(), s) != v.end(); }

void check_all(const Skeleton& sk, const JointMapping& m, const std::array<const char*, kCanonicalJoints>& want) {
    for (int c = 0; c < kCanonicalJoints; ++c) {
        INFO(kCanonicalJointNames[static_cast<size_t>(c)]);
        CHECK(mapped(sk, m, c) == want[static_cast<size_t>(c)]);
    }
}

// Each of these source joints is among the mapping's unmapped ones (helpers, twist bones).
void check_unmapped(const JointMapping& m, std::initializer_list<const char*> names) {
    for (const char* n : names) {
        INFO(n);
        CHECK(std::find(m.unmapped.begin(), m.unmapped.end(), n) != m.unmapped.end());
    }
}

// A fixture rig that maps completely: the clip, its mapping, and its units and axes.
struct MappedFixture {
    Clip clip;
    JointMapping mapping;
    UnitsAxes units;
};
MappedFixture map_fixture(const char* name) {
    MappedFixture f{rigtest::load(rigtest::fixture(name)), {}, {}};
    auto m = map_joints(f.clip.skeleton);
    REQUIRE(m.ok());
    CHECK(m->complete());
    f.mapping = std::move(m).value();
    f.units = detect_units_axes(f.clip.skeleton, f.clip.motion, f.mapping);
    return f;
}

}  // namespace

TEST_CASE("Mixamo: namespace stripped, fingers and HeadTop_End unmapped but kept", "[rig]") {
    const Clip clip = rigtest::load(rigtest::fixture("mixamo_fingers.bvh"));
    auto m = map_joints(clip.skeleton);
    REQUIRE(m.ok());
    CHECK(m->rig == "mixamo");
    CHECK(m->complete());
    check_all(clip.skeleton, *m, {"mixamorig:Hips", "mixamorig:Spine", "mixamorig:Spine2", "mixamorig:Neck", "mixamorig:Head",
                                  "mixamorig:LeftShoulder", "mixamorig:LeftArm", "mixamorig:LeftForeArm", "mixamorig:LeftHand",
                                  "mixamorig:RightShoulder", "mixamorig:RightArm", "mixamorig:RightForeArm", "mixamorig:RightHand",
                                  "mixamorig:LeftUpLeg", "mixamorig:LeftLeg", "mixamorig:LeftFoot", "mixamorig:LeftToeBase",
                                  "mixamorig:RightUpLeg", "mixamorig:RightLeg", "mixamorig:RightFoot", "mixamorig:RightToeBase"});
    CHECK(contains(m->unmapped, "mixamorig:HeadTop_End"));
    CHECK(contains(m->unmapped, "mixamorig:Spine1"));
    CHECK(contains(m->unmapped, "mixamorig:LeftHandThumb1"));
    CHECK(contains(m->unmapped, "mixamorig:RightHandPinky3"));
    CHECK(contains(m->unmapped, "mixamorig:LeftToe_End"));
    // 5 fingers x 3 x 2 hands + Spine1 + HeadTop_End + 2 toe ends.
    CHECK(m->unmapped.size() == 34);
    // Nothing is dropped: mapped + unmapped = every non-End-Site joint.
    CHECK(m->unmapped.size() + kCanonicalJoints == static_cast<size_t>(clip.skeleton.num_joints_without_end_sites()));
    const UnitsAxes u = detect_units_axes(clip.skeleton, clip.motion, *m);
    CHECK(u.up == UpAxis::Y);
    CHECK(u.metres_per_unit == Approx(0.01));
}

TEST_CASE("CMU 31-joint at 120 fps: hip links, LowerBack and Neck1 unmapped, CMU units", "[rig]") {
    const Clip clip = rigtest::load(rigtest::fixture("cmu31_120fps.bvh"));
    auto m = map_joints(clip.skeleton);
    REQUIRE(m.ok());
    CHECK(m->rig == "cmu31");
    CHECK(m->complete());
    check_all(clip.skeleton, *m, {"Hips", "Spine", "Spine1", "Neck", "Head",
                                  "LeftShoulder", "LeftArm", "LeftForeArm", "LeftHand",
                                  "RightShoulder", "RightArm", "RightForeArm", "RightHand",
                                  "LeftUpLeg", "LeftLeg", "LeftFoot", "LeftToeBase",
                                  "RightUpLeg", "RightLeg", "RightFoot", "RightToeBase"});
    for (const char* n : {"LHipJoint", "RHipJoint", "LowerBack", "Neck1", "LeftFingerBase", "LeftHandIndex1", "LThumb", "RThumb"})
        CHECK(contains(m->unmapped, n));
    CHECK(m->unmapped.size() == 10);
    const UnitsAxes u = detect_units_axes(clip.skeleton, clip.motion, *m);
    CHECK(u.up == UpAxis::Y);
    CHECK(u.unit == "cmu");
    CHECK(u.metres_per_unit == Approx(0.0254 / 0.45));

    auto cm = to_canonical(clip);
    REQUIRE(cm.ok());
    CHECK(cm->source_fps == Approx(120.0).epsilon(1e-4));
    CHECK(cm->num_frames == 30);   // 121 frames of 1/120 s -> round(121 / 4)
}

TEST_CASE("MotionBuilder/HumanIK, 4 spine joints, inches, 24 fps: Chest is where the clavicles branch", "[rig]") {
    const Clip clip = rigtest::load(rigtest::fixture("hik_4spine_inches_24fps.bvh"));
    auto m = map_joints(clip.skeleton);
    REQUIRE(m.ok());
    CHECK(m->rig == "hik");
    CHECK(m->complete());
    CHECK(mapped(clip.skeleton, *m, kSpine) == "Spine");
    CHECK(mapped(clip.skeleton, *m, kChest) == "Spine3");
    CHECK(mapped(clip.skeleton, *m, kNeck) == "Neck");
    CHECK(mapped(clip.skeleton, *m, kUpperArmL) == "LeftArm");
    CHECK(mapped(clip.skeleton, *m, kShoulderR) == "RightShoulder");
    CHECK(contains(m->unmapped, "Spine1"));
    CHECK(contains(m->unmapped, "Spine2"));
    CHECK(contains(m->unmapped, "RightHandProp"));
    const UnitsAxes u = detect_units_axes(clip.skeleton, clip.motion, *m);
    CHECK(u.up == UpAxis::Y);
    CHECK(u.unit == "inch");
    CHECK(u.metres_per_unit == Approx(0.0254));
    CHECK(u.height_m > 1.5);
    CHECK(u.height_m < 1.95);

    auto cm = to_canonical(clip);
    REQUIRE(cm.ok());
    CHECK(cm->num_frames == 38);   // 30 frames at 24 fps = 1.25 s -> 37.5 -> 38 at 30 fps
}

TEST_CASE("Blender-style Z-up file in metres, 60 fps: Z up, scale 1, lands Y up", "[rig]") {
    const Clip clip = rigtest::load(rigtest::fixture("blender_zup_metres_60fps.bvh"));
    auto m = map_joints(clip.skeleton);
    REQUIRE(m.ok());
    CHECK(m->rig == "custom");
    CHECK(m->complete());
    check_all(clip.skeleton, *m, {"pelvis", "spine", "spine.001", "neck", "head",
                                  "clavicle.L", "upperarm.L", "forearm.L", "hand.L",
                                  "clavicle.R", "upperarm.R", "forearm.R", "hand.R",
                                  "thigh.L", "calf.L", "foot.L", "toe.L", "thigh.R", "calf.R", "foot.R", "toe.R"});
    const UnitsAxes u = detect_units_axes(clip.skeleton, clip.motion, *m);
    CHECK(u.up == UpAxis::Z);
    CHECK(u.up_sign == 1);
    CHECK(up_axis_name(u) == "Z");
    CHECK(u.metres_per_unit == 1.0);
    // File +Z (up) -> internal +Y; file -Y (Blender forward) -> internal +Z.
    CHECK((u.to_internal * Eigen::Vector3d::UnitZ() - Eigen::Vector3d::UnitY()).norm() < 1e-12);
    CHECK((u.to_internal * -Eigen::Vector3d::UnitY() - Eigen::Vector3d::UnitZ()).norm() < 1e-12);
    CHECK(std::abs(u.to_internal.determinant() - 1.0) < 1e-12);
    const Eigen::Vector3d p(0.3, -0.2, 1.1);
    CHECK((u.from_metres_y_up(u.to_metres_y_up(p)) - p).norm() < 1e-12);

    auto cm = to_canonical(clip);
    REQUIRE(cm.ok());
    CHECK(cm->num_frames == 30);
    for (int f = 0; f < cm->num_frames; ++f) {
        CHECK(cm->at(f, kHead).y() > 1.3);                    // head up in +Y, metres
        CHECK(cm->at(f, kFootL).y() < 0.35);   // the fixture walk lifts the foot up to ~0.3 m
        CHECK(cm->at(f, kToesL).y() > -0.02);
    }
    // The walk is horizontal: the hips keep their height.
    CHECK(std::abs(cm->at(cm->num_frames - 1, kHips).y() - cm->at(0, kHips).y()) < 0.05);
}

TEST_CASE("Unreal mannequin: a root bone above the pelvis stays unmapped, ball_l is the toe", "[rig]") {
    const MappedFixture f = map_fixture("ue4_mannequin_cm.bvh");
    CHECK(f.mapping.rig == "unreal");
    check_all(f.clip.skeleton, f.mapping, {"pelvis", "spine_01", "spine_03", "neck_01", "head",
                                  "clavicle_l", "upperarm_l", "lowerarm_l", "hand_l",
                                  "clavicle_r", "upperarm_r", "lowerarm_r", "hand_r",
                                  "thigh_l", "calf_l", "foot_l", "ball_l", "thigh_r", "calf_r", "foot_r", "ball_r"});
    CHECK(f.mapping.unmapped == std::vector<std::string>{"root", "spine_02"});
    CHECK(f.units.up == UpAxis::Y);
    CHECK(f.units.metres_per_unit == Approx(0.01));
}

TEST_CASE("Unreal 5 mannequin: five spine bones, two neck bones, twist and IK helper bones stay unmapped", "[rig]") {
    const MappedFixture f = map_fixture("ue5_manny_ik_bones.bvh");
    CHECK(f.mapping.rig == "unreal");
    check_all(f.clip.skeleton, f.mapping, {"pelvis", "spine_01", "spine_05", "neck_01", "head",
                                  "clavicle_l", "upperarm_l", "lowerarm_l", "hand_l",
                                  "clavicle_r", "upperarm_r", "lowerarm_r", "hand_r",
                                  "thigh_l", "calf_l", "foot_l", "ball_l", "thigh_r", "calf_r", "foot_r", "ball_r"});
    // ik_foot_l and ik_hand_l are named like a foot and a hand, but hang from the root.
    check_unmapped(f.mapping, {"ik_foot_root", "ik_foot_l", "ik_foot_r", "ik_hand_root", "ik_hand_gun", "ik_hand_l", "ik_hand_r",
                               "upperarm_twist_01_l", "lowerarm_twist_02_r", "thigh_twist_01_l", "calf_twist_01_r", "neck_02"});
    CHECK(f.mapping.complete());
    CHECK(f.units.metres_per_unit == Approx(0.01));
}

TEST_CASE("Character Creator 4: the neck is where it sits, whatever it is called (NeckTwist01), helpers unmapped", "[rig]") {
    const MappedFixture f = map_fixture("character_creator_neck_twist.bvh");
    CHECK(f.mapping.rig == "character_creator");
    check_all(f.clip.skeleton, f.mapping, {"CC_Base_Hip", "CC_Base_Waist", "CC_Base_Spine02", "CC_Base_NeckTwist01", "CC_Base_Head",
                                  "CC_Base_L_Clavicle", "CC_Base_L_Upperarm", "CC_Base_L_Forearm", "CC_Base_L_Hand",
                                  "CC_Base_R_Clavicle", "CC_Base_R_Upperarm", "CC_Base_R_Forearm", "CC_Base_R_Hand",
                                  "CC_Base_L_Thigh", "CC_Base_L_Calf", "CC_Base_L_Foot", "CC_Base_L_ToeBase",
                                  "CC_Base_R_Thigh", "CC_Base_R_Calf", "CC_Base_R_Foot", "CC_Base_R_ToeBase"});
    CHECK(f.mapping.complete());
    CHECK(f.mapping.notes == std::vector<std::string>{"Neck: CC_Base_NeckTwist01, the lowest joint between the arms and the head"});
    check_unmapped(f.mapping, {"CC_Base_BoneRoot", "CC_Base_Pelvis", "CC_Base_NeckTwist02", "CC_Base_L_UpperarmTwist01", "CC_Base_R_ForearmTwist02",
                               "CC_Base_L_KneeShareBone", "CC_Base_R_ToeBaseShareBone", "CC_Base_L_RibsTwist", "CC_Base_FacialBone"});
}

TEST_CASE("Xsens MVN: vertebra names (L5 ... T8) are the spine, the clavicles branch at T8", "[rig]") {
    const MappedFixture f = map_fixture("xsens_mvn_vertebrae_60fps.bvh");
    CHECK(f.mapping.rig == "xsens");
    check_all(f.clip.skeleton, f.mapping, {"Pelvis", "L5", "T8", "Neck", "Head",
                                  "LeftShoulder", "LeftUpperArm", "LeftForeArm", "LeftHand",
                                  "RightShoulder", "RightUpperArm", "RightForeArm", "RightHand",
                                  "LeftUpperLeg", "LeftLowerLeg", "LeftFoot", "LeftToe",
                                  "RightUpperLeg", "RightLowerLeg", "RightFoot", "RightToe"});
    CHECK(f.mapping.unmapped == std::vector<std::string>{"L3", "T12"});
}

TEST_CASE("Rigify deform bones: an unnamed neck and head found by place, split limb bones", "[rig]") {
    const MappedFixture f = map_fixture("rigify_def_24fps.bvh");
    CHECK(f.mapping.rig == "rigify");
    check_all(f.clip.skeleton, f.mapping, {"DEF-spine", "DEF-spine.001", "DEF-spine.003", "DEF-spine.004", "DEF-spine.006",
                                  "DEF-shoulder.L", "DEF-upper_arm.L", "DEF-forearm.L", "DEF-hand.L",
                                  "DEF-shoulder.R", "DEF-upper_arm.R", "DEF-forearm.R", "DEF-hand.R",
                                  "DEF-thigh.L", "DEF-shin.L", "DEF-foot.L", "DEF-toe.L",
                                  "DEF-thigh.R", "DEF-shin.R", "DEF-foot.R", "DEF-toe.R"});
    CHECK(f.mapping.complete());
    CHECK(f.mapping.notes == std::vector<std::string>{"Head: DEF-spine.006, the top of the chain above the arms",
                                                      "Neck: DEF-spine.004, the lowest joint between the arms and the head"});
    CHECK(f.mapping.unmapped == std::vector<std::string>{"DEF-thigh.L.001", "DEF-shin.L.001", "DEF-thigh.R.001", "DEF-shin.R.001",
                                                         "DEF-spine.002", "DEF-spine.005", "DEF-upper_arm.L.001", "DEF-forearm.L.001",
                                                         "DEF-upper_arm.R.001", "DEF-forearm.R.001"});
}

TEST_CASE("A rig's head is never an arm or a breast: the farthest chain above the arms", "[rig]") {
    // Rigify with breasts on the chest and the head renamed past recognition.
    Clip clip = rigtest::load(rigtest::fixture("rigify_def_24fps.bvh"));
    const int chest = clip.skeleton.find("DEF-spine.003");
    REQUIRE(chest >= 0);
    for (const char* side : {"L", "R"}) {
        Joint breast;
        breast.name = std::string("DEF-breast.") + side;
        breast.parent = chest;
        breast.offset = Eigen::Vector3d(side[0] == 'L' ? 6.0 : -6.0, -3.0, 8.0);
        clip.skeleton.joints.push_back(breast);
    }
    auto m = map_joints(clip.skeleton);
    REQUIRE(m.ok());
    CHECK(rigtest::mapped(clip.skeleton, *m, kHead) == "DEF-spine.006");
    CHECK(rigtest::mapped(clip.skeleton, *m, kNeck) == "DEF-spine.004");
    // With no arms there is no branch to climb from: the rig is refused, naming the head.
    for (auto& j : clip.skeleton.joints)
        if (j.name.find("arm") != std::string::npos || j.name.find("hand") != std::string::npos || j.name.find("shoulder") != std::string::npos)
            j.name = "prop_" + std::to_string(&j - clip.skeleton.joints.data());
    auto armless = map_joints(clip.skeleton);
    REQUIRE(armless.ok());
    CHECK_FALSE(armless->usable());
    CHECK(std::find(armless->required_missing.begin(), armless->required_missing.end(), "Head") != armless->required_missing.end());
}

TEST_CASE("3ds Max Biped: joint names with spaces, inches, Bip01 above the pelvis", "[rig]") {
    const MappedFixture f = map_fixture("max_biped_spaces_inches.bvh");
    CHECK(f.mapping.rig == "max_biped");
    check_all(f.clip.skeleton, f.mapping, {"Bip01 Pelvis", "Bip01 Spine", "Bip01 Spine2", "Bip01 Neck", "Bip01 Head",
                                  "Bip01 L Clavicle", "Bip01 L UpperArm", "Bip01 L Forearm", "Bip01 L Hand",
                                  "Bip01 R Clavicle", "Bip01 R UpperArm", "Bip01 R Forearm", "Bip01 R Hand",
                                  "Bip01 L Thigh", "Bip01 L Calf", "Bip01 L Foot", "Bip01 L Toe0",
                                  "Bip01 R Thigh", "Bip01 R Calf", "Bip01 R Foot", "Bip01 R Toe0"});
    CHECK(f.mapping.unmapped == std::vector<std::string>{"Bip01", "Bip01 Spine1"});
    CHECK(f.units.unit == "inch");
    CHECK(f.units.metres_per_unit == Approx(0.0254));
}

TEST_CASE("Rokoko-style names at 60 fps: Thigh/Shin legs, Chest is Spine4 where the clavicles branch", "[rig]") {
    const MappedFixture f = map_fixture("rokoko_4spine_60fps.bvh");
    check_all(f.clip.skeleton, f.mapping, {"Hips", "Spine1", "Spine4", "Neck", "Head",
                                  "LeftShoulder", "LeftArm", "LeftForeArm", "LeftHand",
                                  "RightShoulder", "RightArm", "RightForeArm", "RightHand",
                                  "LeftThigh", "LeftShin", "LeftFoot", "LeftToe", "RightThigh", "RightShin", "RightFoot", "RightToe"});
    CHECK(f.mapping.unmapped == std::vector<std::string>{"Spine2", "Spine3"});
    auto cm = to_canonical(f.clip);
    REQUIRE(cm.ok());
    CHECK(cm->num_frames == 60);   // 120 frames at 60 fps = 2 s
}

TEST_CASE("DAZ Genesis 8: legs under a pelvis below the hip, Bend and Twist bones, split torso parts", "[rig]") {
    const MappedFixture f = map_fixture("daz_genesis8_twist.bvh");
    CHECK(f.mapping.rig == "daz");
    // The hip, not the pelvis: the spine hangs from the hip, so only it is above both.
    check_all(f.clip.skeleton, f.mapping, {"hip", "abdomenLower", "chestUpper", "neckLower", "head",
                                  "lCollar", "lShldrBend", "lForearmBend", "lHand",
                                  "rCollar", "rShldrBend", "rForearmBend", "rHand",
                                  "lThighBend", "lShin", "lFoot", "lToe", "rThighBend", "rShin", "rFoot", "rToe"});
    for (const char* kept : {"pelvis", "lShldrTwist", "lForearmTwist", "rThighTwist", "lMetatarsals", "abdomenUpper",
                             "chestLower", "neckUpper", "lEye", "lCarpal1", "rSmallToe1"})
        CHECK(contains(f.mapping.unmapped, kept));
    CHECK(f.units.up == UpAxis::Y);
    CHECK(f.units.metres_per_unit == Approx(0.01));
    auto cm = to_canonical(f.clip);
    REQUIRE(cm.ok());
    // Upright: the head above the hips above the feet, every frame.
    for (int t = 0; t < cm->num_frames; ++t) {
        CHECK(cm->at(t, kHead).y() > cm->at(t, kHips).y() + 0.4);
        CHECK(cm->at(t, kHips).y() > cm->at(t, kFootL).y() + 0.6);
    }
}

TEST_CASE("Poser / DAZ Genesis 1-2 names: lShldr is the upper arm, lButtock a hip link, no toes", "[rig]") {
    const Clip clip = rigtest::load(rigtest::fixture("poser_classic_zxy.bvh"));
    auto m = map_joints(clip.skeleton);
    REQUIRE(m.ok());
    CHECK(m->rig == "poser");
    CHECK(m->usable());
    check_all(clip.skeleton, *m, {"hip", "abdomen", "chest", "neck", "head",
                                  "lCollar", "lShldr", "lForeArm", "lHand", "rCollar", "rShldr", "rForeArm", "rHand",
                                  "lThigh", "lShin", "lFoot", "", "rThigh", "rShin", "rFoot", ""});
    CHECK(m->synthesized == std::vector<std::string>{"Toes_L", "Toes_R"});
    CHECK(m->unmapped == std::vector<std::string>{"lButtock", "rButtock"});
}

TEST_CASE("One spine joint, no clavicles, no toes (Kinect names): stand-ins synthesized", "[rig]") {
    const Clip clip = rigtest::load(rigtest::fixture("kinect_one_spine.bvh"));
    auto m = map_joints(clip.skeleton);
    REQUIRE(m.ok());
    CHECK(m->rig == "custom");
    CHECK(m->usable());
    CHECK_FALSE(m->complete());
    CHECK(mapped(clip.skeleton, *m, kHips) == "SpineBase");
    CHECK(mapped(clip.skeleton, *m, kChest) == "SpineMid");
    CHECK(mapped(clip.skeleton, *m, kUpperArmL) == "ShoulderLeft");   // a Kinect "shoulder" is the upper arm
    CHECK(mapped(clip.skeleton, *m, kLowerArmR) == "ElbowRight");
    CHECK(mapped(clip.skeleton, *m, kHandL) == "WristLeft");
    CHECK(mapped(clip.skeleton, *m, kUpperLegL) == "HipLeft");         // a sided hip with no thigh below is the thigh
    CHECK(mapped(clip.skeleton, *m, kFootR) == "AnkleRight");
    const std::vector<std::string> want_missing = {"Spine", "Shoulder_L", "Shoulder_R", "Toes_L", "Toes_R"};
    CHECK(m->missing == want_missing);
    CHECK(m->synthesized == want_missing);
    CHECK(m->required_missing.empty());
    CHECK(m->notes.size() == 5);

    // The stand-ins as placed on the source's body (to_canonical then brings them, like
    // every joint, to the canonical body: proportions_test.cpp).
    auto cm = to_source_body(clip);
    REQUIRE(cm.ok());
    for (int f = 0; f < cm->num_frames; ++f) {
        // Spine between hips and chest, near the line (it bows away from the neck's lean:
        // canonical_motion_test.cpp); shoulders between chest and upper arms.
        const Eigen::Vector3d hips = cm->at(f, kHips), chest = cm->at(f, kChest), spine = cm->at(f, kSpine);
        const Eigen::Vector3d up = (chest - hips).normalized();
        CHECK((spine - hips).dot(up) == Approx(kStandInSpineT * (chest - hips).norm()).epsilon(1e-9));
        CHECK(((spine - hips) - (spine - hips).dot(up) * up).norm() < 0.05 * (chest - hips).norm());
        CHECK(spine.y() > hips.y());
        CHECK(spine.y() < chest.y());
        CHECK((cm->at(f, kShoulderL) - chest).norm() < (cm->at(f, kUpperArmL) - chest).norm());
        // Toes: ahead of the foot (the walk goes +Z), below it, a toe's length away.
        for (auto [toe, foot] : {std::pair{kToesL, kFootL}, std::pair{kToesR, kFootR}}) {
            const Eigen::Vector3d d = cm->at(f, toe) - cm->at(f, foot);
            CHECK(d.norm() > 0.08);
            CHECK(d.norm() < 0.2);
            CHECK(d.z() > 0.03);   // ahead, tilted with the foot
        }
    }
}

TEST_CASE("A rig without arms is refused, naming what is missing", "[rig]") {
    Clip clip = rigtest::load(rigtest::fixture("kinect_one_spine.bvh"));
    // Rename the arm joints to something unrecognisable.
    for (auto& j : clip.skeleton.joints)
        if (j.name.find("Elbow") != std::string::npos || j.name.find("Wrist") != std::string::npos ||
            j.name.find("Shoulder") != std::string::npos)
            j.name = "prop_" + std::to_string(&j - clip.skeleton.joints.data());
    clip.source = "armless.bvh";
    auto m = map_joints(clip.skeleton);
    REQUIRE(m.ok());
    CHECK_FALSE(m->usable());
    CHECK(m->rig == "unknown");
    CHECK(contains(m->required_missing, "UpperArm_L"));
    CHECK(contains(m->required_missing, "Hand_R"));
    auto cm = to_canonical(clip);
    REQUIRE_FALSE(cm.ok());
    const std::string msg = cm.error().str();
    CHECK(msg.find("armless.bvh") != std::string::npos);
    CHECK(msg.find("UpperArm_L") != std::string::npos);
    CHECK(msg.find("LowerArm_R") != std::string::npos);
    CHECK(msg.find("Hand_L") != std::string::npos);
}

TEST_CASE("Name matching: separators, case, sides and synonyms", "[rig]") {
    // A chain built in code with unusual but common spellings.
    Skeleton sk;
    auto add = [&](const std::string& name, int parent, Eigen::Vector3d off) {
        Joint j;
        j.name = name;
        j.parent = parent;
        j.offset = off;
        sk.joints.push_back(j);
        return static_cast<int>(sk.joints.size()) - 1;
    };
    const int root = add("Reference", -1, {0, 0, 0});
    const int pelvis = add("Bip01_Pelvis", root, {0, 95, 0});
    const int thl = add("Bip01_L_Thigh", pelvis, {9, -5, 0});
    const int cal = add("Bip01_L_Calf", thl, {0, -42, 0});
    const int ftl = add("Bip01_L_Foot", cal, {0, -41, 0});
    add("Bip01_L_Toe0", ftl, {0, -4, 12});
    const int thr = add("r_upperleg", pelvis, {-9, -5, 0});
    const int shr = add("r_shin", thr, {0, -42, 0});
    const int ankr = add("r_ankle", shr, {0, -41, 0});
    add("R_Ball", ankr, {0, -4, 12});
    const int sp = add("SPINE_LOWER", pelvis, {0, 10, 0});
    const int ch = add("upper-chest", sp, {0, 20, 0});
    const int nk = add("neck_01", ch, {0, 15, 0});
    add("HEAD", nk, {0, 10, 0});
    const int cl = add("LeftCollar", ch, {5, 12, 0});
    const int ua = add("Left_UpperArm", cl, {12, 0, 0});
    const int la = add("left_lower_arm", ua, {27, 0, 0});
    add("LeftForeArmTwist", la, {10, 0, 0});
    add("leftWrist", la, {25, 0, 0});
    const int clr = add("RClavicle", ch, {-5, 12, 0});
    const int uar = add("RHumerus", clr, {-12, 0, 0});
    const int elr = add("RElbow", uar, {-27, 0, 0});
    add("RHand", elr, {-25, 0, 0});
    auto m = map_joints(sk);
    REQUIRE(m.ok());
    INFO("missing: " << m->missing.size());
    CHECK(m->complete());
    check_all(sk, *m, {"Bip01_Pelvis", "SPINE_LOWER", "upper-chest", "neck_01", "HEAD",
                       "LeftCollar", "Left_UpperArm", "left_lower_arm", "leftWrist",
                       "RClavicle", "RHumerus", "RElbow", "RHand",
                       "Bip01_L_Thigh", "Bip01_L_Calf", "Bip01_L_Foot", "Bip01_L_Toe0",
                       "r_upperleg", "r_shin", "r_ankle", "R_Ball"});
    CHECK(m->unmapped == std::vector<std::string>{"Reference", "LeftForeArmTwist"});
}

TEST_CASE("Mapping file overrides the automatic mapping", "[rig]") {
    const Clip clip = rigtest::load(rigtest::fixture("hik_4spine_inches_24fps.bvh"));
    MappingOverride o{{"Chest", "Spine2"}, {"Spine", "Spine1"}, {"Toes_L", ""}};
    auto m = map_joints(clip.skeleton, &o);
    REQUIRE(m.ok());
    CHECK(m->rig == "custom");
    CHECK(mapped(clip.skeleton, *m, kChest) == "Spine2");
    CHECK(mapped(clip.skeleton, *m, kSpine) == "Spine1");
    CHECK(mapped(clip.skeleton, *m, kToesL) == "");
    CHECK(m->missing == std::vector<std::string>{"Toes_L"});
    CHECK(m->synthesized == std::vector<std::string>{"Toes_L"});
    CHECK(contains(m->unmapped, "Spine3"));
    CHECK(contains(m->unmapped, "LeftToeBase"));

    MappingOverride bad{{"Chest", "NoSuchJoint"}};
    auto e = map_joints(clip.skeleton, &bad);
    REQUIRE_FALSE(e.ok());
    CHECK(e.error().str().find("NoSuchJoint") != std::string::npos);
    MappingOverride bad2{{"Torso", "Spine"}};
    REQUIRE_FALSE(map_joints(clip.skeleton, &bad2).ok());
}

TEST_CASE("read_mapping_file: plain object, nested under mapping, errors", "[rig]") {
    const auto dir = std::filesystem::temp_directory_path() / ("fs_rig_map_" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir);
    auto put = [&](const std::string& name, const std::string& text) {
        const std::string p = (dir / name).string();
        REQUIRE(fs::write_file_atomic(p, text).ok());
        return p;
    };
    auto a = read_mapping_file(put("a.json", R"({"Hips": "pelvis", "Toes_L": null})"));
    REQUIRE(a.ok());
    CHECK(a->at("Hips") == "pelvis");
    CHECK(a->at("Toes_L").empty());
    auto b = read_mapping_file(put("b.json", R"({"rig": "mine", "mapping": {"Head": "skull"}})"));
    REQUIRE(b.ok());
    CHECK(b->size() == 1);
    CHECK(b->at("Head") == "skull");
    auto c = read_mapping_file(put("c.json", R"({"Hips": 3})"));
    REQUIRE_FALSE(c.ok());
    CHECK(c.error().str().find("c.json") != std::string::npos);
    auto d = read_mapping_file(put("d.json", R"({"Hips": "x",)"));
    REQUIRE_FALSE(d.ok());
    CHECK(d.error().str().find("not valid JSON") != std::string::npos);
    auto e = read_mapping_file(put("e.json", R"({"Elbow": "x"})"));
    REQUIRE_FALSE(e.ok());
    CHECK(e.error().str().find("Elbow") != std::string::npos);
    REQUIRE_FALSE(read_mapping_file((dir / "absent.json").string()).ok());
    std::filesystem::remove_all(dir);
}

TEST_CASE("HumanIK names with a Character1_ prefix map the same", "[rig]") {
    Clip clip = rigtest::load(rigtest::fixture("hik_4spine_inches_24fps.bvh"));
    auto plain = map_joints(clip.skeleton);
    REQUIRE(plain.ok());
    for (auto& j : clip.skeleton.joints) j.name = "Character1_" + j.name;
    auto m = map_joints(clip.skeleton);
    REQUIRE(m.ok());
    CHECK(m->rig == "hik");
    CHECK(m->complete());
    CHECK(m->source == plain->source);
    CHECK(mapped(clip.skeleton, *m, kChest) == "Character1_Spine3");
}
