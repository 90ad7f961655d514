// Forward kinematics: world positions and orientations of every joint, every frame.
//
// Conventions: column vectors, a joint's local transform is T(offset, with position
// channels replacing components) * R, where R is the product of its rotation channels in
// file order (e.g. "Zrotation Xrotation Yrotation" -> R = Rz * Rx * Ry), angles in degrees.
// world = parent_world * local. Output in file units and file axes.
#pragma once

#include "core/motion/motion.h"

#include <Eigen/Geometry>

#include <vector>

namespace fs {

struct WorldPose {
    std::vector<Eigen::Vector3d> positions;       // one per skeleton joint (End Sites included)
    std::vector<Eigen::Quaterniond> rotations;    // world orientation of each joint
};

// Local rotation of a joint from its channel values (degrees) in channel order.
Eigen::Quaterniond joint_local_rotation(const Joint& joint, const double* frame_values);

// One frame. `frame_values` points at num_channels values.
void forward_kinematics(const Skeleton& skeleton, const double* frame_values, WorldPose& out);

// The rest pose: each joint's world position from the OFFSETs alone (no rotation, position
// channels at the offsets they replace), file units and axes, End Sites included.
std::vector<Eigen::Vector3d> rest_positions(const Skeleton& skeleton);

// Every frame: positions row-major (num_frames x num_joints), End Sites included.
std::vector<Eigen::Vector3d> forward_kinematics_positions(const Skeleton& skeleton, const Motion& motion);

}  // namespace fs
