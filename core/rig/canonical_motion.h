// Canonical motion: the 21 canonical joints' world positions, metres, Y up, 30 fps, on
// the canonical body (core/rig/proportions.h).
//
// Built from any Clip: FK on the source rig, joint mapping, units/axes normalisation,
// resampling to 30 fps, proportion normalisation. This is the input of core/features.
#pragma once

#include "core/common/error.h"
#include "core/motion/motion.h"
#include "core/rig/joint_mapping.h"
#include "core/rig/proportions.h"
#include "core/rig/units_axes.h"

#include <Eigen/Core>

#include <array>
#include <vector>

namespace fs {

constexpr double kCanonicalFps = 30.0;

struct CanonicalMotion {
    int num_frames = 0;
    double fps = kCanonicalFps;
    std::vector<Eigen::Vector3d> positions;   // num_frames x kCanonicalJoints, row-major, metres, Y up
    JointMapping mapping;                     // how the source rig was read
    UnitsAxes units;                          // how to get back to the source's units/axes
    double source_fps = kCanonicalFps;
    double leg_scale = 1.0;
    // Proportion normalisation (core/rig/proportions.h), so export can undo it: leg_scale is
    // canonical leg length / source leg length (thigh + shin); the canonical positions are
    // the source's scaled by it (1 for the training rig). Every height then had
    // floor_offset (metres) added, and each Foot -> Toes bone was turned by foot_pitch
    // (radians) towards its shin about the ankle's hinge axis (shin x foot): a planted
    // foot pitches down by it. Both 0 for the training rig. Back to the source's body:
    // denormalise_proportions (core/rig/proportions.h), against the source's own joints.
    double floor_offset = 0.0;
    double foot_pitch = 0.0;
    bool proportions_applied = false;         // false: the clip was on the canonical body already

    const Eigen::Vector3d& at(int frame, int joint) const { return positions[static_cast<size_t>(frame) * kCanonicalJoints + joint]; }
};

// A missing Spine (Chest and Neck present) sits kStandInSpineT of the way up Hips -> Chest
// and bows away from the neck's lean: in the frame F (up = Hips -> Chest, across = the upper
// legs' line, core/rig/proportions.h frame_of_up) it is |Chest - Hips| F (kStandInSpineBowAcross
// n.x, kStandInSpineT, kStandInSpineBowForward n.z) from the Hips, n the neck's direction in
// F. Fitted on the Bandai clips' own joints (bench/rig/fit_stand_ins.py): 0.22 mm from their
// Spine on held-out frames, where the straight line was 4.3 mm off and tilted the pelvis
// that the proportion rebuild reads from it.
constexpr double kStandInSpineT = 0.6366;
constexpr double kStandInSpineBowAcross = -0.0864;
constexpr double kStandInSpineBowForward = -0.0936;

// Fails if the mapping is missing joints the model cannot do without (names them), or the
// clip has no frames. Optional joints the rig lacks (JointMapping::synthesized) get
// stand-ins: a Spine bowing as above, else Spine/Chest/Neck interpolated along Hips -> Head
// at the Bandai rig's bone proportions, Shoulder_* behind and inwards of UpperArm_* along the Bandai clavicle's
// mean direction in the thorax frame (Chest -> Neck up, across the upper arms), Toes_*
// ahead of and below the foot, carried by the foot's rotation (stand_in_toe_offsets).
// Positions are those of the source joints, metres, after the up-axis rotation (a clip
// not at 30 fps is resampled, core/motion/resample.h, before FK), then brought to `body`
// (null: the canonical Bandai body, BodyProportions{}) by normalise_proportions; a clip
// already on that body is unchanged.
Result<CanonicalMotion> to_canonical(const Clip& clip, const MappingOverride* override_map = nullptr,
                                     const BodyProportions* body = nullptr);

// The same canonical joints on the source's own body: to_canonical without the proportion
// normalisation (leg_scale 1). For tests and measurements; the model wants to_canonical.
Result<CanonicalMotion> to_source_body(const Clip& clip, const MappingOverride* override_map = nullptr);

// to_source_body's joints for a motion at its own rate (no resampling) read with a given
// mapping and units (e.g. a clip on C's rig read as C was): num_frames x kCanonicalJoints,
// metres, Y up, stand-ins placed as above. The mapping must belong to the skeleton (every
// source index a joint of it; unchecked) and the motion must match its channel count.
std::vector<Eigen::Vector3d> source_joint_positions(const Skeleton& skeleton, const Motion& motion, const JointMapping& mapping,
                                                    const UnitsAxes& units);

// A toeless rig's stand-in toes, [left, right]: each one's offset from its Foot joint in
// that joint's own frame (file axes, metres), so Toes = Foot + R W_foot offset with W_foot
// the joint's world rotation and R units.to_internal. Set on the rig's rest pose (OFFSETs,
// no rotation), ahead of the ankle along the rest hip line's facing direction and below
// it, scaled by the rest leg; a property of the rig, not of a clip's frames, so that the
// export (core/style/rig_export.h) can turn a foot to put its stand-in toe on a generated
// one and a read-back finds it there. Zero for a side whose toe joint is mapped.
std::array<Eigen::Vector3d, 2> stand_in_toe_offsets(const Skeleton& skeleton, const JointMapping& mapping, const UnitsAxes& units);

// Copies like's rig conventions onto m: mapping, units, source frame rate and proportion
// parameters (leg_scale, floor_offset, foot_pitch, proportions_applied), so an export of m
// (core/style/rig_export.h) restores like's rig and body. m's positions, frame count and
// fps stay its own.
void carry_rig_of(CanonicalMotion& m, const CanonicalMotion& like);

// The motion mirrored left to right: every world position's X negated and each _L joint
// swapped with its _R twin (the canonical bones are symmetric, so the result is a motion of
// the same body). A right turn becomes a left turn. Everything else is copied.
CanonicalMotion mirror_left_right(const CanonicalMotion& m);

}  // namespace fs
