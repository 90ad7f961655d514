// Joint mapping: which joint of a source rig plays each canonical joint.
//
// Automatic by name (Bandai, CMU 31-joint, CMU-derived 21-joint, Mixamo "mixamorig:",
// MotionBuilder/HumanIK) and by topology (left/right limbs, spine chains of any length
// resampled to Spine/Chest). An explicit JSON mapping file overrides:
//   { "Hips": "pelvis", "Spine": "spine_01", ... }   canonical name -> source joint name
// (or the same object under a top-level "mapping" key; a null value marks a canonical
// joint as absent, so it is synthesized or reported missing). Overrides apply on top of
// the automatic mapping.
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
    // Detected family, for display: "bandai", "cmu31", "cmu21", "mixamo", "hik", "daz", "poser",
    // "unreal", "rigify", "character_creator", "xsens", "max_biped", "custom", "unknown".
    std::string rig;
    std::array<int, kCanonicalJoints> source{};     // source joint index per canonical joint, -1 if missing
    std::vector<std::string> missing;               // canonical names with no source joint
    std::vector<std::string> unmapped;              // source joint names not used (End Sites excluded)
    // Missing joints to_canonical places from their neighbours instead (Spine, Chest, Neck:
    // along the chain, a Spine bowing as Bandai's, core/rig/canonical_motion.h; Shoulder_*:
    // a clavicle in from the upper arm; Toes_*: ahead of the foot).
    std::vector<std::string> synthesized;
    // Missing joints the model cannot do without (Hips, Head, arms, legs); to_canonical
    // refuses a clip while this is not empty.
    std::vector<std::string> required_missing;
    std::vector<std::string> notes;                 // human-readable report: overrides, synthesized joints, guesses

    bool complete() const { return missing.empty(); }
    bool usable() const { return required_missing.empty(); }
};

// Canonical joints that cannot be synthesized from their neighbours.
bool canonical_joint_required(int canonical_joint);
// Index of a canonical joint name ("Hips", "UpperArm_L", ...) or -1.
int canonical_joint_index(const std::string& name);

using MappingOverride = std::map<std::string, std::string>;   // canonical name -> source joint name

Result<MappingOverride> read_mapping_file(const std::string& path);

// Never fails: joints it cannot place are reported in `missing`. Overrides naming joints
// that do not exist are an error.
Result<JointMapping> map_joints(const Skeleton& skeleton, const MappingOverride* override_map = nullptr);

}  // namespace fs
