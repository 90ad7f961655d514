// Canonical pose features (the paper's motion representation) and their inverse.
//
// Per frame t:
//   pose_t    (63): the 21 canonical joints' positions (metres) relative to the root's
//                   floor projection (Hips x,z at y = 0), turned into the character's
//                   facing frame: +Z forward, +Y up, +X to the character's left.
//                   Facing comes from the hip and shoulder lines, smoothed over time.
//   control_t (3):  root forward velocity, sideways velocity (m/s, in the facing frame of
//                   frame t-1 -> t) and angular (yaw) velocity (rad/s).
// Unstandardized here; the dataset holds the standardization statistics.
#pragma once

#include "core/rig/canonical_motion.h"

#include <Eigen/Core>

#include <vector>

namespace fs {

constexpr int kPoseDim = 63;
constexpr int kControlDim = 3;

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

PoseFeatures compute_features(const CanonicalMotion& motion);

// Integrates the controls from `features.start` and places each pose in the world.
// Returns positions num_frames x 21 (metres, Y up).
std::vector<Eigen::Vector3d> features_to_world(const PoseFeatures& features);

}  // namespace fs
