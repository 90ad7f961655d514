// Frame-rate conversion of a Motion: positions interpolate linearly, each joint's
// rotation channels by quaternion slerp, re-expressed in that joint's own channel order.
// The clip's duration is kept; 60 -> 30 -> 60 fps returns close to the original.
#pragma once

#include "core/motion/motion.h"

#include <Eigen/Geometry>

namespace fs {

// A frame-rate conversion to target_fps (frames per second, > 0). An empty motion or a
// bad rate returns the input unchanged.
Motion resample(const Skeleton& skeleton, const Motion& motion, double target_fps);

// The frame count of `frames` frames at from_fps resampled to to_fps (rates > 0): the
// duration in frames, frames x nominal ratio, rounded; at least 1. So 30 -> 120 -> 30 fps
// returns the same count.
int resampled_frames(int frames, double from_fps, double to_fps);

// Files print frame times rounded ("0.016667"): a rate within 1e-4 (relative) of a whole
// number is that number (59.9988 -> 60); other rates are returned as they are.
double nominal_fps(double fps);

// Euler angles (degrees) in the given rotation-channel order that reproduce q; used by the
// resampler and by retargeting. `order` lists the 3 rotation axes in channel order.
Eigen::Vector3d quaternion_to_euler_degrees(const Eigen::Quaterniond& q, const int order[3]);

// The Euler angles (degrees, `order`) of q nearest `ref` (degrees): of the two solutions
// and their whole turns, the one closest to ref, so animation curves stay continuous.
Eigen::Vector3d euler_degrees_near(const Eigen::Quaterniond& q, const int order[3], const double ref[3]);

}  // namespace fs
