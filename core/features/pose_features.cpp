// Canonical pose features and their inverse; conventions in pose_features.h.
#include "core/features/pose_features.h"

#include <algorithm>
#include <cmath>

namespace fs {

namespace {

constexpr double kPi = 3.14159265358979323846;

// (-pi, pi]
double wrap_angle(double a) {
    a = std::remainder(a, 2 * kPi);   // [-pi, pi]
    return a <= -kPi ? a + 2 * kPi : a;
}

int complete_frames(const CanonicalMotion& m) {
    const auto have = static_cast<int64_t>(m.positions.size() / kCanonicalJoints);
    return static_cast<int>(std::clamp<int64_t>(m.num_frames, 0, have));
}

double fps_of(double fps) { return fps > 0 && std::isfinite(fps) ? fps : kCanonicalFps; }

}  // namespace

std::vector<RootState> root_trajectory(const CanonicalMotion& motion) {
    const int n = complete_frames(motion);
    std::vector<RootState> roots(static_cast<size_t>(n));
    if (n == 0) return roots;

    // Raw unit forward vectors (x, z); a degenerate frame (both lines vertical) gets weight 0.
    std::vector<Eigen::Vector2d> raw(static_cast<size_t>(n));
    std::vector<double> valid(static_cast<size_t>(n));
    for (int t = 0; t < n; ++t) {
        const Eigen::Vector3d across = 0.5 * ((motion.at(t, kUpperLegL) - motion.at(t, kUpperLegR)) +
                                              (motion.at(t, kUpperArmL) - motion.at(t, kUpperArmR)));
        Eigen::Vector2d f(-across.z(), across.x());   // across x up, as (x, z)
        const double len = f.norm();
        const bool ok = len > 1e-9 && std::isfinite(len);
        raw[t] = ok ? Eigen::Vector2d(f / len) : Eigen::Vector2d::Zero();
        valid[t] = ok ? 1.0 : 0.0;
        const Eigen::Vector3d& hips = motion.at(t, kHips);
        roots[t].position = Eigen::Vector2d(hips.x(), hips.z());
    }

    // Gaussian over time, truncated at 3 sigma, renormalised where it leaves the clip.
    const double sigma = kFacingSigmaFrames * fps_of(motion.fps) / kCanonicalFps;
    const int radius = std::max(1, static_cast<int>(std::ceil(3 * sigma)));
    std::vector<double> kernel(static_cast<size_t>(2 * radius + 1));
    for (int k = -radius; k <= radius; ++k) kernel[k + radius] = std::exp(-0.5 * k * k / (sigma * sigma));

    // The root's floor point is the Hips' floor projection smoothed by the same kernel, so
    // the Hips' own x, z in the facing frame keep the hip sway instead of being constant
    // zeros (a constant channel has zero variance and breaks ActNorm's data init).
    std::vector<Eigen::Vector2d> hips_floor(static_cast<size_t>(n));
    for (int t = 0; t < n; ++t) hips_floor[t] = roots[t].position;
    // Past the clip ends the path is extended by point reflection through the end point,
    // which keeps a straight constant-speed path exactly straight and constant-speed.
    const auto extended = [&](int i) -> Eigen::Vector2d {
        if (i < 0) return 2.0 * hips_floor[0] - hips_floor[std::min(-i, n - 1)];
        if (i >= n) return 2.0 * hips_floor[n - 1] - hips_floor[std::max(2 * (n - 1) - i, 0)];
        return hips_floor[i];
    };
    double kernel_sum = 0;
    for (double w : kernel) kernel_sum += w;
    for (int t = 0; t < n; ++t) {
        Eigen::Vector2d sum = Eigen::Vector2d::Zero();
        for (int k = -radius; k <= radius; ++k) sum += kernel[k + radius] * extended(t + k);
        roots[t].position = sum / kernel_sum;
    }

    Eigen::Vector2d previous(0, 1);   // used only if a whole neighbourhood is degenerate
    for (int t = 0; t < n; ++t) {
        Eigen::Vector2d sum = Eigen::Vector2d::Zero();
        for (int k = std::max(-radius, -t); k <= std::min(radius, n - 1 - t); ++k)
            sum += kernel[k + radius] * valid[t + k] * raw[t + k];
        const double len = sum.norm();
        const Eigen::Vector2d f = len > 1e-12 ? Eigen::Vector2d(sum / len) : previous;
        previous = f;
        roots[t].heading = std::atan2(f.x(), f.y());
    }
    return roots;
}

PoseFeatures compute_features(const CanonicalMotion& motion) {
    PoseFeatures out;
    const int n = complete_frames(motion);
    out.num_frames = n;
    out.fps = fps_of(motion.fps);
    out.poses.resize(static_cast<size_t>(n) * kPoseDim);
    out.controls.assign(static_cast<size_t>(n) * kControlDim, 0.0f);
    if (n == 0) return out;

    const std::vector<RootState> roots = root_trajectory(motion);
    out.start = roots[0];

    for (int t = 0; t < n; ++t) {
        const double c = std::cos(roots[t].heading), s = std::sin(roots[t].heading);
        const Eigen::Vector2d& p = roots[t].position;
        float* pose = out.poses.data() + static_cast<size_t>(t) * kPoseDim;
        for (int j = 0; j < kCanonicalJoints; ++j) {
            const Eigen::Vector3d& w = motion.at(t, j);
            const double dx = w.x() - p.x(), dz = w.z() - p.y();
            pose[3 * j + 0] = static_cast<float>(c * dx - s * dz);   // onto left (cos, -sin)
            pose[3 * j + 1] = static_cast<float>(w.y());
            pose[3 * j + 2] = static_cast<float>(s * dx + c * dz);   // onto forward (sin, cos)
        }
    }
    for (int t = 1; t < n; ++t) {
        const double c = std::cos(roots[t - 1].heading), s = std::sin(roots[t - 1].heading);
        const Eigen::Vector2d d = (roots[t].position - roots[t - 1].position) * out.fps;
        float* control = out.controls.data() + static_cast<size_t>(t) * kControlDim;
        control[0] = static_cast<float>(s * d.x() + c * d.y());
        control[1] = static_cast<float>(c * d.x() - s * d.y());
        control[2] = static_cast<float>(wrap_angle(roots[t].heading - roots[t - 1].heading) * out.fps);
    }
    if (n >= 2) std::copy_n(out.controls.begin() + kControlDim, kControlDim, out.controls.begin());
    return out;
}

std::vector<RootState> integrate_controls(const PoseFeatures& features) {
    const int n = std::clamp<int>(features.num_frames, 0,
                                  static_cast<int>(std::min(features.poses.size() / kPoseDim,
                                                            features.controls.size() / kControlDim)));
    std::vector<RootState> roots(static_cast<size_t>(n));
    if (n == 0) return roots;
    const double dt = 1.0 / fps_of(features.fps);
    roots[0] = features.start;
    for (int t = 1; t < n; ++t) {
        const float* control = features.controls.data() + static_cast<size_t>(t) * kControlDim;
        const RootState& prev = roots[t - 1];
        const double c = std::cos(prev.heading), s = std::sin(prev.heading);
        const double fwd = control[0] * dt, side = control[1] * dt;
        roots[t].position = prev.position + fwd * Eigen::Vector2d(s, c) + side * Eigen::Vector2d(c, -s);
        roots[t].heading = prev.heading + control[2] * dt;
    }
    return roots;
}

std::vector<Eigen::Vector3d> features_to_world(const PoseFeatures& features) {
    const std::vector<RootState> roots = integrate_controls(features);
    const int n = static_cast<int>(roots.size());
    std::vector<Eigen::Vector3d> world(static_cast<size_t>(n) * kCanonicalJoints);
    for (int t = 0; t < n; ++t) {
        const double c = std::cos(roots[t].heading), s = std::sin(roots[t].heading);
        const Eigen::Vector2d& p = roots[t].position;
        const float* pose = features.poses.data() + static_cast<size_t>(t) * kPoseDim;
        for (int j = 0; j < kCanonicalJoints; ++j) {
            const double lx = pose[3 * j], ly = pose[3 * j + 1], lz = pose[3 * j + 2];
            world[static_cast<size_t>(t) * kCanonicalJoints + j] =
                Eigen::Vector3d(p.x() + c * lx + s * lz, ly, p.y() - s * lx + c * lz);
        }
    }
    return world;
}

CanonicalMotion features_to_motion(const PoseFeatures& features, const CanonicalMotion& like) {
    CanonicalMotion m;
    m.num_frames = features.num_frames;
    m.fps = kCanonicalFps;
    m.positions = features_to_world(features);
    // The poses are on the model's body as like's are: export undoes like's normalisation.
    carry_rig_of(m, like);
    return m;
}

}  // namespace fs
