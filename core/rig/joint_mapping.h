// Joint mapping: which joint of a source rig plays each canonical joint.
//
// Automatic by name (Bandai, CMU 31-joint, CMU-derived 21-joint, Mixamo "mixamorig:",
// MotionBuilder/HumanIK) and by topology (left/right limbs, spine chains of any length
// resampled to Spine/Chest). An explicit JSON mapping file overrides:
//   { "Hips": "pelvis", "Spine": "spine_01", ... }   canonical name -> source joint name
// Unmapped source joints (fingers, props) are listed, never dropped from the source clip.
#pragma once

#include "core/common/error.h"
#include "core/motion/skeleton.h"
#include "core/rig/canonical_skeleton.h"

#include <array>
#include <map>
#include <string>
#include <vector>

namespace fs {

struct JointMapping {
    std::string rig;                                // detected family: "bandai", "cmu31", "cmu21", "mixamo", "hik", "custom", "unknown"
    std::array<int, kCanonicalJoints> source{};     // source joint index per canonical joint, -1 if missing
    std::vector<std::string> missing;               // canonical names with no source joint
    std::vector<std::string> unmapped;              // source joint names not used (End Sites excluded)

    bool complete() const { return missing.empty(); }
};

using MappingOverride = std::map<std::string, std::string>;   // canonical name -> source joint name

Result<MappingOverride> read_mapping_file(const std::string& path);

// Never fails: joints it cannot place are reported in `missing`. Overrides naming joints
// that do not exist are an error.
Result<JointMapping> map_joints(const Skeleton& skeleton, const MappingOverride* override_map = nullptr);

}  // namespace fs
