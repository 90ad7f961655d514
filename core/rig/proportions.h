// Body proportions: bringing a clip on any rig to the canonical skeleton's body.
//
// The model has seen one body only (core/rig/canonical_skeleton.h, kCanonicalOffsets:
// every Bandai clip has the same bone lengths), and it learned that body's rigid
// relations as sharply as the motion: a clip on a rig with other proportions scored
// thousands of nats per dimension. normalise_proportions rebuilds each frame on the
// canonical body while keeping what the clip does:
//   - Hips and its children (Spine, UpperLeg_L/R) and Chest and its children (Neck,
//     Shoulder_L/R) are rigid bodies in the canonical rig: each is placed whole, turned
//     to the source's orientation of that body (across = left minus right child, up =
//     towards the spine child), so where a rig puts its hip or shoulder joints (CMU:
//     hips 10 cm above the legs, shoulders on the chest) does not leak into the pose;
//   - every other bone keeps the source bone's direction, with the canonical length;
//   - the root: the midpoint of the upper legs follows the source's, scaled by
//     leg_scale = canonical leg length / source leg length (thigh + shin, both sides),
//     so the root trajectory and with it the control signal scale by the same ratio;
//   - the feet: rigs put the ankle and toe joints in different places (Bandai's ankle
//     sits 11.7 cm above the floor with the toe joint 4.2 cm up, CMU's at 3 and 0 cm).
//     The Foot -> Toes bone is turned towards the shin about the ankle's hinge axis by
//     a constant per clip so that, planted (the lowest quarter of each ankle's heights),
//     it has the canonical pitch below the horizontal, and the whole
//     figure is raised so that the clip's lowest ankle and toes reach, and never go
//     below, the canonical floor (kCanonicalFloorAnkle / Toes; CanonicalMotion::floor_offset).
// A clip already on the canonical body (every bone within kSameBodyTolerance of the
// canonical length, no stand-in joints: every Bandai clip) passes bit for bit unchanged,
// with leg_scale 1 and floor_offset 0.
#pragma once

#include "core/rig/canonical_skeleton.h"

#include <Eigen/Core>

#include <array>
#include <string>
#include <vector>

namespace fs {

struct CanonicalMotion;

struct BodyProportions {
    std::string rig = kCanonicalRig;                        // the rig family the body comes from
    std::array<Eigen::Vector3d, kCanonicalJoints> offsets;  // per joint: offset from its parent in the parent's rest frame, metres (Hips: 0)

    BodyProportions();                                      // the canonical (Bandai) body
    double bone_length(int joint) const { return offsets[static_cast<size_t>(joint)].norm(); }
    double leg_length() const;                              // thigh + shin, mean of both sides, metres
};

// The thorax's frame (and any "up first" frame): columns [across', up, across' x up] with
// up normalised and across made orthogonal to it; false when up is zero or along across.
bool frame_of_up(const Eigen::Vector3d& up, const Eigen::Vector3d& across, Eigen::Matrix3d& f);

// Thigh + shin, mean of both sides (metres), from per-joint bone lengths (index j: the bone
// ending at joint j). The one definition of the leg that leg_scale divides.
double leg_length(const std::array<double, kCanonicalJoints>& bone_lengths);
// The same for one frame's 21 canonical joints.
double leg_length(const Eigen::Vector3d* joints);

// A bone counts as the canonical one within this (metres, or the same fraction of its length).
constexpr double kSameBodyTolerance = 0.002;

// The canonical body's floor, metres: the lowest the ankle (Foot) and toe joints go in
// the Bandai data (1st percentile over all 1,591 clips; planted feet sit exactly there,
// the data never goes below, and the model punishes a foot a few mm under it by tens of
// nats). A planted canonical foot has Foot -> Toes pitched down by
// asin((ankle - toes) / toe bone) = 39.6 degrees.
constexpr double kCanonicalFloorAnkle = 0.1174;
constexpr double kCanonicalFloorToes = 0.0425;

struct ProportionReport {
    bool applied = false;          // false: the clip is on the canonical body, unchanged
    double leg_scale = 1.0;        // canonical leg length / source leg length
    double floor_offset = 0.0;     // metres added to every height after scaling (and pitching)
    double foot_pitch = 0.0;       // radians the Foot -> Toes bones were turned towards the shin (a planted foot: pitched down)
    double max_bone_error = 0.0;   // largest |source bone length - canonical| before, metres
};

// In place on motion.positions (metres, Y up); records leg_scale, floor_offset,
// foot_pitch and proportions_applied in `motion`. A clip with stand-in joints
// (has_stand_ins: JointMapping::synthesized is not empty) is never taken as canonical.
ProportionReport normalise_proportions(CanonicalMotion& motion, const BodyProportions& body, bool has_stand_ins);

// The same rebuild with given parameters (those normalise_proportions found for the clip
// the motion is a version of: C's, when `motion` is an export read back on C's rig), so a
// motion on C's body lands where the model's motions are. Sets proportions_applied.
void apply_proportions(CanonicalMotion& motion, const BodyProportions& body, double leg_scale, double foot_pitch, double floor_offset);

// The inverse: `generated` (on `body`, carrying C's leg_scale, floor_offset and foot_pitch,
// proportions_applied) back onto C's own body, in place. `source_body` is C's
// to_source_body at the same rate and frames (a generated frame past its end uses its
// last). Heights lose floor_offset, the feet turn back by foot_pitch, every chain bone
// keeps the generated direction at C's length that frame, and each rigid group (pelvis,
// thorax) is C's own group that frame, turned by the rotation taking C's orientation of
// it to the generated one (the canonical group fitted to the generated joints, Kabsch),
// its pelvis centre (the upper legs' midpoint) at the generated one / leg_scale. On
// normalise_proportions' own output it gives `source_body` back (to rounding). After:
// leg_scale 1, floor_offset 0, foot_pitch 0, proportions_applied false. No-op when
// proportions_applied is false.
void denormalise_proportions(CanonicalMotion& generated, const CanonicalMotion& source_body, const BodyProportions& body);

}  // namespace fs
