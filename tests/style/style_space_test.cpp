#include "core/style/style_space.h"

#include "core/features/pose_features.h"
#include "core/style/style_code.h"
#include "style/style_util.h"

#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <vector>

namespace {

using fs::style::RootMotion;
constexpr int D = fs::style::kStyleCodeDim;

// Frame 0's pose of a real walk held still and carried along `velocity` (m/s, world) while
// turning at `yaw_rate` (rad/s) about its hips, for `frames` frames at 30 fps.
fs::CanonicalMotion carried_pose(const Eigen::Vector3d& velocity, double yaw_rate, int frames) {
    const fs::CanonicalMotion walk = style_test::load_canonical("dataset-2_walk_normal_001.bvh");
    fs::CanonicalMotion m = style_test::head_of(walk, 1);
    m.num_frames = frames;
    m.positions.resize(static_cast<size_t>(frames) * fs::kCanonicalJoints);
    const Eigen::Vector3d hips = walk.at(0, fs::kHips);
    for (int f = 0; f < frames; ++f) {
        const double t = f / fs::kCanonicalFps;
        const Eigen::Matrix3d R = Eigen::AngleAxisd(yaw_rate * t, Eigen::Vector3d::UnitY()).toRotationMatrix();
        for (int j = 0; j < fs::kCanonicalJoints; ++j)
            m.positions[static_cast<size_t>(f) * fs::kCanonicalJoints + j] = hips + R * (walk.at(0, j) - hips) + t * velocity;
    }
    return m;
}

std::vector<float> codes_of(const std::vector<std::vector<float>>& rows) {
    std::vector<float> out;
    for (const auto& r : rows) out.insert(out.end(), r.begin(), r.end());
    return out;
}

}  // namespace

TEST_CASE("root_motion: the mean forward speed and turning rate of the clip's controls", "[style][style_space]") {
    // A still pose carried along its own facing direction at 1.2 m/s: 1.2 forward, no turn.
    // Turning in place at 0.8 rad/s: the facing filter's renormalised ends (3 sigma, 12
    // frames each) turn slower, about 4 % over 150 frames.
    const fs::CanonicalMotion still = carried_pose(Eigen::Vector3d::Zero(), 0, 150);
    const double heading = fs::root_trajectory(still)[0].heading;
    const Eigen::Vector3d forward(std::sin(heading), 0, std::cos(heading));
    const RootMotion straight = fs::style::root_motion(carried_pose(1.2 * forward, 0, 150));
    CHECK(straight.forward_mps == Approx(1.2).epsilon(0.02));
    CHECK(std::abs(straight.turning_radps) < 1e-6);
    const RootMotion spin = fs::style::root_motion(carried_pose(Eigen::Vector3d::Zero(), 0.8, 150));
    CHECK(spin.turning_radps == Approx(0.8).epsilon(0.06));
    CHECK(spin.turning_radps < 0.8);
    CHECK(std::abs(spin.forward_mps) < 0.02);

    // Real clips: a run is faster than a walk; a left turn turns left, its mirror image right.
    const RootMotion walk = fs::style::root_motion(style_test::load_canonical("dataset-2_walk_normal_001.bvh"));
    const RootMotion run = fs::style::root_motion(style_test::load_canonical("dataset-2_run_normal_003.bvh"));
    CHECK(walk.forward_mps > 0.5);
    CHECK(run.forward_mps > 1.5 * walk.forward_mps);
    const fs::CanonicalMotion left = style_test::load_canonical("dataset-2_walk-turn-left_feminine_024.bvh");
    const RootMotion l = fs::style::root_motion(left);
    const RootMotion r = fs::style::root_motion(fs::mirror_left_right(left));
    CHECK(l.turning_radps > 0.2);
    CHECK(r.turning_radps == Approx(-l.turning_radps).margin(1e-6));
    CHECK(r.forward_mps == Approx(l.forward_mps).margin(1e-6));
    CHECK(fs::style::root_motion(style_test::load_canonical("dataset-2_walk-turn-right_masculine_019.bvh")).turning_radps < -0.2);

    // One frame has no velocity.
    const RootMotion none = fs::style::root_motion(style_test::head_of(still, 1));
    CHECK(none.forward_mps == 0);
    CHECK(none.turning_radps == 0);
}

TEST_CASE("remove_root_motion takes out exactly the part linear in forward speed and turning, and keeps the mean",
          "[style][style_space]") {
    // Eight clips: codes = base + slopes * root motion + a style pattern orthogonal to both.
    const double fwd[8] = {1, 1, 2, 2, 1, 1, 2, 2}, turn[8] = {0, 1, 0, 1, 0, 1, 0, 1};
    const double style[8] = {1, -1, -1, 1, -1, 1, 1, -1};
    std::vector<RootMotion> roots;
    std::vector<std::vector<float>> rows, want;
    for (int i = 0; i < 8; ++i) {
        roots.push_back({fwd[i], turn[i]});
        std::vector<float> c(D), w(D);
        for (int d = 0; d < D; ++d) {
            const double base = 0.1 * d, amp = 0.01 * (d % 7 + 1);
            c[static_cast<size_t>(d)] = static_cast<float>(base + 0.3 * (d % 5) * fwd[i] - 0.2 * (d % 3) * turn[i] + amp * style[i]);
            // the fit's part at the library mean (fwd 1.5, turn 0.5) stays
            w[static_cast<size_t>(d)] = static_cast<float>(base + 0.3 * (d % 5) * 1.5 - 0.2 * (d % 3) * 0.5 + amp * style[i]);
        }
        rows.push_back(c);
        want.push_back(w);
    }
    auto out = fs::style::remove_root_motion(codes_of(rows), roots);
    REQUIRE(out.ok());
    const std::vector<float> expect = codes_of(want);
    REQUIRE(out->size() == expect.size());
    double worst = 0;
    for (size_t k = 0; k < expect.size(); ++k) worst = std::max(worst, std::abs(static_cast<double>((*out)[k] - expect[k])));
    CHECK(worst < 1e-5);

    // Collinear regressors (turning = 2 x forward): the fit still takes the linear part out.
    for (auto& r : roots) r.turning_radps = 2 * r.forward_mps;
    std::vector<float> line(8 * D);
    for (int i = 0; i < 8; ++i)
        for (int d = 0; d < D; ++d) line[static_cast<size_t>(i) * D + d] = static_cast<float>(d + (d % 4) * fwd[i] + 0.5 * style[i]);
    auto flat = fs::style::remove_root_motion(line, roots);
    REQUIRE(flat.ok());
    for (int i = 0; i < 8; ++i)
        for (int d = 0; d < D; d += 25)
            CHECK((*flat)[static_cast<size_t>(i) * D + d] == Approx(d + (d % 4) * 1.5 + 0.5 * style[i]).margin(1e-4));

    // Every clip moving alike: nothing to take out.
    std::vector<RootMotion> same(8, RootMotion{1.3, 0.1});
    auto kept = fs::style::remove_root_motion(codes_of(rows), same);
    REQUIRE(kept.ok());
    CHECK(*kept == codes_of(rows));
}

TEST_CASE("library_style_space: the codes as they are below 4 clips, remove_root_motion from 4", "[style][style_space]") {
    const std::vector<RootMotion> roots = {{1, 0}, {2, 0.5}, {1.5, 1}, {2.5, -0.5}};
    std::vector<float> codes(4 * D);
    for (size_t k = 0; k < codes.size(); ++k) codes[k] = static_cast<float>(std::sin(0.37 * static_cast<double>(k)));
    const std::vector<float> three(codes.begin(), codes.begin() + 3 * D);
    auto small = fs::style::library_style_space(three, {roots.begin(), roots.begin() + 3});
    REQUIRE(small.ok());
    CHECK(*small == three);
    auto four = fs::style::library_style_space(codes, roots);
    auto removed = fs::style::remove_root_motion(codes, roots);
    REQUIRE((four.ok() && removed.ok()));
    CHECK(*four == *removed);
    CHECK(*four != codes);
    CHECK_FALSE(fs::style::library_style_space(std::vector<float>(3 * D - 1), {roots.begin(), roots.begin() + 3}).ok());
}

TEST_CASE("remove_root_motion refuses too few clips, mismatched sizes and non-finite values", "[style][style_space][errors]") {
    const std::vector<RootMotion> four = {{1, 0}, {2, 0}, {1, 1}, {2, 1}};
    const std::vector<float> codes(4 * D, 0.5f);
    CHECK(fs::style::remove_root_motion(codes, four).ok());

    auto few = fs::style::remove_root_motion(std::vector<float>(3 * D, 0.5f), {four.begin(), four.begin() + 3});
    REQUIRE_FALSE(few.ok());
    CHECK(few.error().message.find("at least 4") != std::string::npos);
    auto sizes = fs::style::remove_root_motion(std::vector<float>(4 * D - 1, 0.5f), four);
    REQUIRE_FALSE(sizes.ok());
    CHECK(sizes.error().message.find("code values for 4 clips") != std::string::npos);
    std::vector<float> nan = codes;
    nan[7] = std::numeric_limits<float>::quiet_NaN();
    CHECK_FALSE(fs::style::remove_root_motion(nan, four).ok());
    std::vector<RootMotion> inf = four;
    inf[2].turning_radps = std::numeric_limits<double>::infinity();
    auto bad_root = fs::style::remove_root_motion(codes, inf);
    REQUIRE_FALSE(bad_root.ok());
    CHECK(bad_root.error().message.find("root motion") != std::string::npos);
}

TEST_CASE("the root-motion fit applies to clips outside its library as it does inside", "[style][style_space]") {
    // Codes linear in the root motion plus a pattern: the fit over six clips, applied to the
    // six and to two new clips, takes out the same slopes (the library mean stays).
    const double fwd[8] = {1, 1, 2, 2, 1.5, 3, 0.5, 2.5}, turn[8] = {0, 1, 0, 1, 0.5, 0, -0.5, 2};
    std::vector<RootMotion> roots;
    std::vector<float> codes;
    for (int i = 0; i < 8; ++i) {
        roots.push_back({fwd[i], turn[i]});
        for (int d = 0; d < D; ++d) codes.push_back(static_cast<float>(0.1 * d + 0.3 * (d % 5) * fwd[i] - 0.2 * (d % 3) * turn[i]));
    }
    const std::vector<float> lib(codes.begin(), codes.begin() + 6 * D);
    const std::vector<RootMotion> lib_roots(roots.begin(), roots.begin() + 6);
    auto fit = fs::style::fit_root_motion(lib, lib_roots);
    REQUIRE(fit.ok());
    CHECK(fit->mean[0] == Approx(1.75));   // the six clips' mean forward speed
    CHECK(fit->scale[0] > 0);
    auto removed = fs::style::remove_root_motion(lib, lib_roots);
    REQUIRE(removed.ok());
    CHECK(fs::style::apply_root_motion(*fit, lib, lib_roots) == *removed);
    const std::vector<float> out = fs::style::apply_root_motion(*fit, codes, roots);
    for (int i = 0; i < 8; ++i)
        for (int d = 0; d < D; d += 17)
            CHECK(out[static_cast<size_t>(i) * D + d] ==
                  Approx(0.1 * d + 0.3 * (d % 5) * fit->mean[0] - 0.2 * (d % 3) * fit->mean[1]).margin(1e-4));
    // A column without spread is not used.
    std::vector<RootMotion> still(6, RootMotion{1.0, 0.2});
    auto flat = fs::style::fit_root_motion(lib, still);
    REQUIRE(flat.ok());
    CHECK(flat->scale[0] == 0);
    CHECK(fs::style::apply_root_motion(*flat, codes, roots) == codes);
    CHECK_FALSE(fs::style::fit_root_motion(lib, std::vector<RootMotion>(roots.begin(), roots.begin() + 3)));
}
