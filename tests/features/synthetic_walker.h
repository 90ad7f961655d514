// A synthetic walker for the features tests: a rigid torso (so its facing is known
// exactly), swinging legs and arms, a bobbing root, moving along a given root trajectory.
#pragma once

#include "core/features/pose_features.h"

#include <cmath>
#include <functional>

namespace fs::test {

// Body in the facing frame (+X left, +Y up, +Z forward), metres, relative to the root's
// floor point, at gait phase `phase` (radians).
inline Eigen::Vector3d body_joint(int j, double phase) {
    const double swing = 0.25 * std::sin(phase), bob = 0.02 * std::cos(2 * phase);
    switch (j) {
        case kHips: return {0, 0.95 + bob, 0};
        case kSpine: return {-0.003, 1.05 + bob, -0.01};
        case kChest: return {0.004, 1.25 + bob, 0.01};
        case kNeck: return {0.002, 1.45 + bob, 0.02};
        case kHead: return {0.001, 1.60 + bob, 0.04};
        case kShoulderL: return {0.05, 1.40 + bob, 0};
        case kUpperArmL: return {0.18, 1.40 + bob, 0};
        case kLowerArmL: return {0.20, 1.12 + bob, -0.5 * swing};
        case kHandL: return {0.21, 0.88 + bob, -swing};
        case kShoulderR: return {-0.05, 1.40 + bob, 0};
        case kUpperArmR: return {-0.18, 1.40 + bob, 0};
        case kLowerArmR: return {-0.20, 1.12 + bob, 0.5 * swing};
        case kHandR: return {-0.21, 0.88 + bob, swing};
        case kUpperLegL: return {0.09, 0.90 + bob, 0};
        case kLowerLegL: return {0.10, 0.50 + bob, swing};
        case kFootL: return {0.10, 0.08, 1.5 * swing};
        case kToesL: return {0.10, 0.02, 1.5 * swing + 0.12};
        case kUpperLegR: return {-0.09, 0.90 + bob, 0};
        case kLowerLegR: return {-0.10, 0.50 + bob, -swing};
        case kFootR: return {-0.10, 0.08, -1.5 * swing};
        default: return {-0.10, 0.02, -1.5 * swing + 0.12};   // kToesR
    }
}

// `root(t)` gives the root state at time t (seconds).
inline CanonicalMotion make_walker(int frames, const std::function<RootState(double)>& root, double fps = 30.0) {
    CanonicalMotion m;
    m.num_frames = frames;
    m.fps = fps;
    m.positions.resize(static_cast<size_t>(frames) * kCanonicalJoints);
    for (int f = 0; f < frames; ++f) {
        const double t = f / fps;
        const RootState r = root(t);
        const double c = std::cos(r.heading), s = std::sin(r.heading);
        for (int j = 0; j < kCanonicalJoints; ++j) {
            const Eigen::Vector3d l = body_joint(j, 2 * 3.14159265358979 * 1.8 * t);
            m.positions[static_cast<size_t>(f) * kCanonicalJoints + j] =
                Eigen::Vector3d(r.position.x() + c * l.x() + s * l.z(), l.y(), r.position.y() - s * l.x() + c * l.z());
        }
    }
    return m;
}

// Straight line from `origin` along heading `heading` at `speed` m/s.
inline CanonicalMotion straight_walker(int frames, double speed, double heading, Eigen::Vector2d origin = {0.3, -1.0}) {
    return make_walker(frames, [=](double t) {
        return RootState{origin + speed * t * Eigen::Vector2d(std::sin(heading), std::cos(heading)), heading};
    });
}

// Circle at `speed` m/s, turning at `rate` rad/s (positive = to the left).
inline CanonicalMotion turning_walker(int frames, double speed, double rate, double heading0 = 0.4) {
    return make_walker(frames, [=](double t) {
        const double h = heading0 + rate * t, k = speed / rate;
        return RootState{Eigen::Vector2d(1.0 + k * (std::cos(heading0) - std::cos(h)), 2.0 + k * (std::sin(h) - std::sin(heading0))), h};
    });
}

}  // namespace fs::test
