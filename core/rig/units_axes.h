// Units and axes of a source clip, and the transform to the internal frame
// (metres, Y up, right-handed), remembered so export can restore them.
//
// Only the up axis is normalised (a proper rotation taking the file's up to +Y: Z-up
// files turn by -90 degrees about X, so Blender's -Y forward becomes +Z). The horizontal
// heading is left as it is: the features measure facing from the hips and shoulders.
// The floor stays where the file has it (y = 0 for every exporter we know).
#pragma once

#include "core/motion/motion.h"
#include "core/rig/joint_mapping.h"

#include <Eigen/Geometry>

#include <string>

namespace fs {

enum class UpAxis { Y, Z, X };

struct UnitsAxes {
    UpAxis up = UpAxis::Y;
    double metres_per_unit = 0.01;      // detected from body height: cm -> 0.01, m -> 1, inch -> 0.0254, ...
    Eigen::Matrix3d to_internal = Eigen::Matrix3d::Identity();   // file axes -> Y-up axes (a rotation)
    int up_sign = +1;                   // -1 when the file's up is -Y / -Z / -X
    std::string unit = "cm";            // "mm", "cm", "inch", "cmu" (1/0.45 inch), "m", or "custom" (scale fitted to a 1.7 m person)
    double height_m = 0;                // estimated standing height of the character, metres

    // file-space point -> internal metres Y-up, and back
    Eigen::Vector3d to_metres_y_up(const Eigen::Vector3d& p) const { return metres_per_unit * (to_internal * p); }
    Eigen::Vector3d from_metres_y_up(const Eigen::Vector3d& p) const { return to_internal.transpose() * p / metres_per_unit; }
};

// From the rest pose and the first frames: up axis from the head-above-feet direction,
// scale from body height (head to feet, ~1.4-2.0 m for a person).
UnitsAxes detect_units_axes(const Skeleton& skeleton, const Motion& motion, const JointMapping& mapping);

// The UnitsAxes of a file with the given up axis and scale (for tests and explicit settings).
UnitsAxes make_units_axes(UpAxis up, int up_sign, double metres_per_unit);

// "Y", "Z", "-Z", ... as stored in info output.
std::string up_axis_name(const UnitsAxes& units);

}  // namespace fs
