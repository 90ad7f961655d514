// Units and axes of a source clip, and the transform to the internal frame
// (metres, Y up, right-handed), remembered so export can restore them.
#pragma once

#include "core/motion/motion.h"
#include "core/rig/joint_mapping.h"

#include <Eigen/Geometry>

namespace fs {

enum class UpAxis { Y, Z };

struct UnitsAxes {
    UpAxis up = UpAxis::Y;
    double metres_per_unit = 0.01;      // detected from body height: cm -> 0.01, m -> 1, inch -> 0.0254, ...
    Eigen::Matrix3d to_internal = Eigen::Matrix3d::Identity();   // file axes -> Y-up axes (a rotation)

    // file-space point -> internal metres Y-up, and back
    Eigen::Vector3d to_metres_y_up(const Eigen::Vector3d& p) const { return metres_per_unit * (to_internal * p); }
    Eigen::Vector3d from_metres_y_up(const Eigen::Vector3d& p) const { return to_internal.transpose() * p / metres_per_unit; }
};

// From the rest pose and the first frames: up axis from the head-above-feet direction,
// scale from body height (head to feet, ~1.4-2.0 m for a person).
UnitsAxes detect_units_axes(const Skeleton& skeleton, const Motion& motion, const JointMapping& mapping);

}  // namespace fs
