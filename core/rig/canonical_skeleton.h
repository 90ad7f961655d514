// The canonical 21-joint skeleton the model works on: the layout of the Bandai rig
// (without its joint_Root), in that file's order. Parents come before children.
#pragma once

#include <array>

namespace fs {

constexpr int kCanonicalJoints = 21;

enum CanonicalJoint : int {
    kHips, kSpine, kChest, kNeck, kHead,
    kShoulderL, kUpperArmL, kLowerArmL, kHandL,
    kShoulderR, kUpperArmR, kLowerArmR, kHandR,
    kUpperLegL, kLowerLegL, kFootL, kToesL,
    kUpperLegR, kLowerLegR, kFootR, kToesR,
};

constexpr std::array<const char*, kCanonicalJoints> kCanonicalJointNames = {
    "Hips", "Spine", "Chest", "Neck", "Head",
    "Shoulder_L", "UpperArm_L", "LowerArm_L", "Hand_L",
    "Shoulder_R", "UpperArm_R", "LowerArm_R", "Hand_R",
    "UpperLeg_L", "LowerLeg_L", "Foot_L", "Toes_L",
    "UpperLeg_R", "LowerLeg_R", "Foot_R", "Toes_R",
};

constexpr std::array<int, kCanonicalJoints> kCanonicalParents = {
    -1, kHips, kSpine, kChest, kNeck,
    kChest, kShoulderL, kUpperArmL, kLowerArmL,
    kChest, kShoulderR, kUpperArmR, kLowerArmR,
    kHips, kUpperLegL, kLowerLegL, kFootL,
    kHips, kUpperLegR, kLowerLegR, kFootR,
};

}  // namespace fs
