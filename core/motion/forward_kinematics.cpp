#include "core/motion/forward_kinematics.h"

#include <cmath>

namespace fs {

namespace {

constexpr double kDegToRad = 3.14159265358979323846 / 180.0;

Eigen::Quaterniond axis_rotation(int axis, double degrees) {
    const double half = 0.5 * degrees * kDegToRad;
    const double s = std::sin(half);
    Eigen::Quaterniond q(std::cos(half), 0, 0, 0);
    q.vec()[axis] = s;
    return q;
}

}  // namespace

Eigen::Quaterniond joint_local_rotation(const Joint& joint, const double* frame_values) {
    Eigen::Quaterniond r = Eigen::Quaterniond::Identity();
    for (size_t k = 0; k < joint.channels.size(); ++k) {
        ChannelType c = joint.channels[k];
        if (!is_position(c)) r = r * axis_rotation(channel_axis(c), frame_values[joint.first_channel + k]);
    }
    return r;
}

void forward_kinematics(const Skeleton& skeleton, const double* frame_values, WorldPose& out) {
    const size_t n = skeleton.joints.size();
    out.positions.resize(n);
    out.rotations.resize(n);
    for (size_t i = 0; i < n; ++i) {
        const Joint& j = skeleton.joints[i];
        Eigen::Vector3d t = j.offset;
        Eigen::Quaterniond r = Eigen::Quaterniond::Identity();
        for (size_t k = 0; k < j.channels.size(); ++k) {
            const ChannelType c = j.channels[k];
            const double v = frame_values[j.first_channel + k];
            if (is_position(c))
                t[channel_axis(c)] = v;   // a position channel replaces that offset component
            else
                r = r * axis_rotation(channel_axis(c), v);
        }
        if (j.parent < 0) {
            out.positions[i] = t;
            out.rotations[i] = r;
        } else {
            const auto p = static_cast<size_t>(j.parent);
            out.positions[i] = out.positions[p] + out.rotations[p] * t;
            out.rotations[i] = (out.rotations[p] * r).normalized();
        }
    }
}

std::vector<Eigen::Vector3d> rest_positions(const Skeleton& skeleton) {
    std::vector<Eigen::Vector3d> out(skeleton.joints.size(), Eigen::Vector3d::Zero());
    for (size_t j = 0; j < skeleton.joints.size(); ++j) {   // parents come first
        const int p = skeleton.joints[j].parent;
        out[j] = (p >= 0 ? out[static_cast<size_t>(p)] : Eigen::Vector3d::Zero()) + skeleton.joints[j].offset;
    }
    return out;
}

std::vector<Eigen::Vector3d> forward_kinematics_positions(const Skeleton& skeleton, const Motion& motion) {
    const size_t nj = skeleton.joints.size();
    std::vector<Eigen::Vector3d> out(static_cast<size_t>(motion.num_frames) * nj);
    WorldPose pose;
    for (int f = 0; f < motion.num_frames; ++f) {
        forward_kinematics(skeleton, motion.frame(f), pose);
        for (size_t i = 0; i < nj; ++i) out[static_cast<size_t>(f) * nj + i] = pose.positions[i];
    }
    return out;
}

}  // namespace fs
