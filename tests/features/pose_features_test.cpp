// Pose features: conventions on synthetic walkers, invariance, and forward -> inverse
// round trips on synthetic and real clips.
#include "core/features/pose_features.h"
#include "core/motion/bvh.h"
#include "features/synthetic_walker.h"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <random>

using namespace fs;

namespace {

struct Err { double max_mm = 0, mean_mm = 0; };

Err world_error(const CanonicalMotion& m, const std::vector<Eigen::Vector3d>& back) {
    Err e;
    REQUIRE(back.size() == m.positions.size());
    for (size_t i = 0; i < back.size(); ++i) {
        const double d = (back[i] - m.positions[i]).norm() * 1000.0;
        e.max_mm = std::max(e.max_mm, d);
        e.mean_mm += d;
    }
    if (!back.empty()) e.mean_mm /= static_cast<double>(back.size());
    return e;
}

float control(const PoseFeatures& f, int t, int k) { return f.controls[static_cast<size_t>(t) * kControlDim + k]; }
float pose(const PoseFeatures& f, int t, int j, int k) { return f.poses[static_cast<size_t>(t) * kPoseDim + 3 * j + k]; }

}  // namespace

TEST_CASE("straight walker: forward 1.2 m/s, no sideways, no yaw, body in the facing frame") {
    const double heading = 0.7;
    const CanonicalMotion m = test::straight_walker(150, 1.2, heading);
    const PoseFeatures f = compute_features(m);
    REQUIRE(f.num_frames == 150);
    REQUIRE(f.poses.size() == 150u * kPoseDim);
    REQUIRE(f.controls.size() == 150u * kControlDim);
    CHECK(f.start.heading == Approx(heading).margin(1e-9));
    CHECK(f.start.position.x() == Approx(0.3));
    CHECK(f.start.position.y() == Approx(-1.0));
    for (int t = 0; t < f.num_frames; ++t) {
        CHECK(control(f, t, 0) == Approx(1.2).margin(1e-4));
        CHECK(control(f, t, 1) == Approx(0.0).margin(1e-4));
        CHECK(control(f, t, 2) == Approx(0.0).margin(1e-5));
    }
    // Root-relative, facing frame: +X is the character's left, +Z forward.
    const int t = 37;
    const double phase = 2 * 3.14159265358979 * 1.8 * t / 30.0;
    // The root is the smoothed Hips path, so the body sits in the facing frame up to the
    // hips' own sway around it: compare joints relative to the hips.
    const Eigen::Vector3d hips_want = test::body_joint(kHips, phase);
    for (int j = 0; j < kCanonicalJoints; ++j) {
        const Eigen::Vector3d want = test::body_joint(j, phase) - hips_want;
        CHECK(pose(f, t, j, 0) - pose(f, t, kHips, 0) == Approx(want.x()).margin(1e-5));
        CHECK(pose(f, t, j, 1) == Approx(test::body_joint(j, phase).y()).margin(1e-5));
        CHECK(pose(f, t, j, 2) - pose(f, t, kHips, 2) == Approx(want.z()).margin(1e-5));
    }
    // The sway left in Hips x, z is small (centimetres) but present where the body sways.
    CHECK(std::abs(pose(f, t, kHips, 0)) < 0.1f);
    CHECK(std::abs(pose(f, t, kHips, 2)) < 0.1f);
    CHECK(pose(f, t, kUpperLegL, 0) > 0.05f);
    CHECK(pose(f, t, kToesL, 2) > pose(f, t, kFootL, 2));   // toes point forward
}

TEST_CASE("turning walker: yaw rate has the turn's sign and size") {
    for (double rate : {0.8, -0.8}) {
        const CanonicalMotion m = test::turning_walker(300, 1.0, rate);
        const PoseFeatures f = compute_features(m);
        const double dt = 1.0 / 30.0;
        // Interior frames: the symmetric Gaussian leaves a constant-rate turn unbiased.
        for (int t = 20; t < f.num_frames - 20; ++t) {
            CHECK(control(f, t, 2) == Approx(rate).margin(1e-4));
            // The chord from t-1 to t in frame t-1's facing frame: length 2 r sin(w dt/2),
            // turned by w dt/2 towards the turn.
            // The root path is the hips' circle smoothed by the Gaussian, a concentric circle
            // whose radius shrinks by g = sum_k w_k cos(k w dt) / sum_k w_k.
            double wsum = 0, wcos = 0;
            for (int k = -12; k <= 12; ++k) {
                const double w = std::exp(-0.5 * k * k / (kFacingSigmaFrames * kFacingSigmaFrames));
                wsum += w;
                wcos += w * std::cos(k * rate * dt);
            }
            const double radius = (1.0 / std::abs(rate)) * wcos / wsum;
            const double chord = 2 * radius * std::sin(std::abs(rate) * dt / 2) / dt;
            CHECK(control(f, t, 0) == Approx(chord * std::cos(rate * dt / 2)).margin(1e-4));
            CHECK(control(f, t, 1) == Approx(chord * std::sin(rate * dt / 2)).margin(1e-4));
        }
        // Even at the clip ends the sign is right.
        for (int t = 0; t < f.num_frames; ++t) CHECK(control(f, t, 2) * rate > 0);
    }
}

TEST_CASE("features do not depend on where the motion is in the world or which way it faces") {
    const CanonicalMotion a = test::turning_walker(120, 1.1, 0.5, 0.2);
    CanonicalMotion b = a;
    const double yaw = 2.5, c = std::cos(yaw), s = std::sin(yaw);
    for (auto& p : b.positions) p = Eigen::Vector3d(c * p.x() + s * p.z() + 4.0, p.y(), -s * p.x() + c * p.z() - 7.0);
    const PoseFeatures fa = compute_features(a), fb = compute_features(b);
    for (size_t i = 0; i < fa.poses.size(); ++i) CHECK(fa.poses[i] == Approx(fb.poses[i]).margin(2e-5));
    for (size_t i = 0; i < fa.controls.size(); ++i) CHECK(fa.controls[i] == Approx(fb.controls[i]).margin(1e-4));
}

TEST_CASE("forward -> inverse reproduces a synthetic wandering walker, through many full turns") {
    // Random smooth speed and turn rate, 3000 frames (100 s), including fast spins that
    // take the heading across +-pi many times.
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> u(-1, 1);
    const double a1 = u(rng), a2 = u(rng), p1 = u(rng) * 3, p2 = u(rng) * 3;
    const int frames = 3000;
    std::vector<RootState> path(frames + 1);
    path[0] = {Eigen::Vector2d(2, -3), 3.0};
    for (int f = 1; f <= frames; ++f) {
        const double t = f / 30.0;
        const double speed = 1.2 + 0.6 * std::sin(0.3 * t + p1) + 0.2 * a1 * std::sin(1.7 * t);
        const double rate = 2.5 * std::sin(0.11 * t + p2) + a2 * std::sin(0.9 * t);
        path[f].heading = path[f - 1].heading + rate / 30.0;
        path[f].position = path[f - 1].position + speed / 30.0 * Eigen::Vector2d(std::sin(path[f].heading), std::cos(path[f].heading));
    }
    const CanonicalMotion m = test::make_walker(frames, [&](double t) {
        return path[std::min<size_t>(static_cast<size_t>(std::lround(t * 30.0)), frames)];
    });
    const PoseFeatures f = compute_features(m);
    const Err e = world_error(m, features_to_world(f));
    WARN("synthetic 3000-frame round trip: max " << e.max_mm << " mm, mean " << e.mean_mm << " mm");
    CHECK(e.max_mm < 0.1);
    CHECK(e.mean_mm < 0.05);
}

TEST_CASE("degenerate inputs do not crash") {
    CanonicalMotion empty;
    const PoseFeatures f0 = compute_features(empty);
    CHECK(f0.num_frames == 0);
    CHECK(features_to_world(f0).empty());

    const CanonicalMotion one = test::straight_walker(1, 1.0, 0.0);
    const PoseFeatures f1 = compute_features(one);
    REQUIRE(f1.num_frames == 1);
    for (float v : f1.controls) CHECK(v == 0.0f);
    CHECK(world_error(one, features_to_world(f1)).max_mm < 0.01);

    CanonicalMotion short_positions = test::straight_walker(10, 1.0, 0.0);
    short_positions.num_frames = 50;   // claims more frames than it holds
    CHECK(compute_features(short_positions).num_frames == 10);

    CanonicalMotion collapsed = test::straight_walker(20, 1.0, 0.0);   // hip and shoulder lines of zero length
    for (int t = 0; t < 20; ++t)
        for (int j : {kUpperLegL, kUpperLegR, kUpperArmL, kUpperArmR})
            collapsed.positions[static_cast<size_t>(t) * kCanonicalJoints + j] = Eigen::Vector3d(0, 1, 0);
    const PoseFeatures fc = compute_features(collapsed);
    for (float v : fc.poses) CHECK(std::isfinite(v));
    for (float v : fc.controls) CHECK(std::isfinite(v));
}

TEST_CASE("forward -> inverse on real Bandai clips is exact to float rounding") {
    const std::filesystem::path dir = std::filesystem::path(FLOWSTYLE_SHARED_DIR) / "data" / "bandai";
    if (!std::filesystem::exists(dir)) {
        WARN("no " << dir.string() << ": skipping the real-data round trip");
        return;
    }
    // The longest clip here (a 1901-frame dance: lots of yaw), the longest of dataset-2, a
    // turn and a run.
    const char* names[] = {"dataset-1/dataset-1_dance-short_normal_001.bvh", "dataset-2/dataset-2_walk_elderly_004.bvh",
                           "dataset-2/dataset-2_walk-turn-left_elderly_001.bvh", "dataset-2/dataset-2_run_active_001.bvh"};
    int tested = 0;
    for (const char* name : names) {
        const std::string path = (dir / name).string();
        if (!std::filesystem::exists(path)) continue;
        auto clip = read_bvh(path);
        REQUIRE(clip.ok());
        auto motion = to_canonical(*clip);
        REQUIRE(motion.ok());
        const PoseFeatures f = compute_features(*motion);
        REQUIRE(f.num_frames == motion->num_frames);
        const Err e = world_error(*motion, features_to_world(f));
        WARN(name << ": " << f.num_frames << " frames, round trip max " << e.max_mm << " mm, mean " << e.mean_mm << " mm");
        // Float rounding of 2 m-sized numbers is ~0.2 um; measured ~0.08 um max.
        CHECK(e.max_mm < 0.01);
        CHECK(e.mean_mm < 0.001);
        ++tested;
    }
    CHECK(tested > 0);
}

TEST_CASE("features_to_motion is features_to_world carrying the reference clip's rig conventions") {
    CanonicalMotion like = test::straight_walker(40, 1.3, 0.0);
    like.mapping.rig = "mixamo";
    like.units.unit = "inch";
    like.units.metres_per_unit = 0.0254;
    like.source_fps = 24.0;
    const PoseFeatures f = compute_features(like);
    const CanonicalMotion m = features_to_motion(f, like);
    CHECK(m.num_frames == f.num_frames);
    CHECK(m.fps == kCanonicalFps);
    CHECK(m.positions == features_to_world(f));
    CHECK(m.mapping.rig == "mixamo");
    CHECK(m.units.unit == "inch");
    CHECK(m.units.metres_per_unit == 0.0254);
    CHECK(m.source_fps == 24.0);
}
