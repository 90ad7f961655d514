// Frame-rate conversion of a Motion: positions interpolate linearly, each joint's
// rotation channels by quaternion slerp, re-expressed in that joint's own channel order.
// The clip's duration is kept; 60 -> 30 -> 60 fps returns close to the original.
#pragma once

#include "core/motion/motion.h"

namespace fs {

Motion resample(const Skeleton& skeleton, const Motion& motion, double target_fps);

// Euler angles (degrees) in the given rotation-channel order that reproduce q; used by the
// resampler and by retargeting. `order` lists the 3 rotation axes in channel order.
Eigen::Vector3d quaternion_to_euler_degrees(const Eigen::Quaterniond& q, const int order[3]);

}  // namespace fs
