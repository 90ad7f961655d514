// Canonical pose features (the paper's motion representation) and their inverse.
//
// Frames. World: metres, +Y up, right-handed (the CanonicalMotion frame). The character's
// facing frame at frame t: origin on the floor under the root (the Hips' floor projection
// smoothed over time with the heading's Gaussian; y = 0), +Y up,
// +Z forward (the facing direction), +X to the character's left (so X x Y = Z).
// Heading theta_t: yaw about +Y, radians; 0 faces world +Z, positive turns +Z towards +X
// (a counter-clockwise turn seen from above, i.e. a turn to the character's left).
// World forward = (sin theta, 0, cos theta), world left = (cos theta, 0, -sin theta).
//
// Facing: per frame, across = ((UpperLeg_L - UpperLeg_R) + (UpperArm_L - UpperArm_R)) / 2
// projected on the floor; forward = across x up = (-across.z, 0, across.x), normalised.
// The unit forward vectors are smoothed over time with a Gaussian of sigma
// kFacingSigmaFrames frames (at 30 fps; scaled with fps), truncated at 3 sigma and
// renormalised at the clip ends, then normalised again; theta_t = atan2(f.x, f.z).
//
// Per frame t:
//   pose_t    (63): joint j at [3j, 3j+3): the joint's world position minus the root's
//                   floor point (smoothed Hips x, 0, z), in frame t's facing frame (metres).
//                   Hips' own x and z carry the hip sway around the smoothed path (an
//                   unsmoothed root would make them constant zeros, which a flow's
//                   ActNorm cannot standardize).
//   control_t (3):  [0] forward velocity, [1] sideways velocity (positive = to the left),
//                   both m/s: (root floor point t - root floor point t-1) * fps, expressed in
//                   frame t-1's facing frame; [2] yaw velocity (rad/s, positive = turning
//                   left): wrap(theta_t - theta_{t-1}) * fps, wrap to (-pi, pi].
//                   Frame 0 has no predecessor: control_0 = control_1 (zeros for a one-frame
//                   clip). features_to_world ignores control_0 and starts from `start`.
// With this discretisation features_to_world inverts compute_features exactly up to float
// rounding (tested to < 1 mm on long real clips). Unstandardized here; the dataset holds
// the standardization statistics.
#pragma once

#include "core/common/feature_layout.h"
#include "core/rig/canonical_motion.h"

#include <Eigen/Core>

#include <vector>

namespace fs {

// kPoseDim, kControlDim: core/common/feature_layout.h
constexpr double kFacingSigmaFrames = 4.0;   // Gaussian sigma of the heading filter, frames at 30 fps

struct RootState {
    Eigen::Vector2d position{0, 0};   // floor (x, z), metres
    double heading = 0;               // yaw, radians, about +Y; 0 faces +Z
};

struct PoseFeatures {
    int num_frames = 0;
    double fps = kCanonicalFps;
    std::vector<float> poses;         // num_frames x 63, row-major
    std::vector<float> controls;      // num_frames x 3
    RootState start;                  // root state of frame 0, to put the motion back in the world
};

// Per-frame root floor point and smoothed heading (in (-pi, pi]) of a motion, as used by
// compute_features. A motion whose positions hold fewer than num_frames x 21 entries is
// read only as far as it is complete.
std::vector<RootState> root_trajectory(const CanonicalMotion& motion);

PoseFeatures compute_features(const CanonicalMotion& motion);

// Integrates the controls from `features.start`: the root state of every frame (headings
// accumulate, not wrapped).
std::vector<RootState> integrate_controls(const PoseFeatures& features);

// Integrates the controls from `features.start` and places each pose in the world.
// Returns positions num_frames x 21 (metres, Y up), row-major like CanonicalMotion.
std::vector<Eigen::Vector3d> features_to_world(const PoseFeatures& features);

// features_to_world as a canonical motion (30 fps) carrying `like`'s mapping, units,
// source frame rate and proportion parameters (leg_scale, floor_offset, foot_pitch,
// proportions_applied: the features are on the model's body, as like's positions are), so
// an export of it restores that clip's rig conventions and body (core/style/rig_export.h).
CanonicalMotion features_to_motion(const PoseFeatures& features, const CanonicalMotion& like);

}  // namespace fs
