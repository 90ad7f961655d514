#include "core/features/clip_statistics.h"

#include <catch2/catch.hpp>

#include <cmath>

TEST_CASE("clip statistics: mean, spread and mean absolute change per dimension", "[features][stats]") {
    // Dimension d of frame t: d + t * (d % 3 == 0 ? 1 : -2); 4 frames.
    const int n = 4;
    std::vector<float> poses(static_cast<size_t>(n) * fs::kPoseDim);
    for (int t = 0; t < n; ++t)
        for (int d = 0; d < fs::kPoseDim; ++d)
            poses[static_cast<size_t>(t) * fs::kPoseDim + d] = static_cast<float>(d + t * (d % 3 == 0 ? 1 : -2));
    auto s = fs::clip_statistics(poses.data(), n);
    REQUIRE(s.ok());
    REQUIRE(s->size() == static_cast<size_t>(fs::kClipStatDims));
    for (int d = 0; d < fs::kPoseDim; ++d) {
        const double slope = d % 3 == 0 ? 1 : -2;
        CHECK((*s)[d] == Approx(d + 1.5 * slope));
        CHECK((*s)[fs::kPoseDim + d] == Approx(std::abs(slope) * std::sqrt(1.25)));   // std of 0,1,2,3
        CHECK((*s)[2 * fs::kPoseDim + d] == Approx(std::abs(slope)));
    }
}

TEST_CASE("clip statistics refuse short or non-finite clips", "[features][stats]") {
    std::vector<float> poses(2 * fs::kPoseDim, 0.0f);
    CHECK_FALSE(fs::clip_statistics(poses.data(), 1).ok());
    poses[70] = NAN;
    auto r = fs::clip_statistics(poses.data(), 2);
    REQUIRE_FALSE(r.ok());
    CHECK(r.error().message.find("frame 1") != std::string::npos);
    fs::PoseFeatures f;
    f.num_frames = 3;
    f.poses.assign(10, 0.0f);
    CHECK_FALSE(fs::clip_statistics(f).ok());
}

TEST_CASE("moving posture statistics: exact on a clip's own numbers, refuses statistics of another size", "[features][stats]") {
    fs::PoseFeatures f;
    f.num_frames = 4;
    f.poses.resize(4 * fs::kPoseDim);
    for (int t = 0; t < 4; ++t)
        for (int d = 0; d < fs::kPoseDim; ++d) f.poses[static_cast<size_t>(t) * fs::kPoseDim + d] = static_cast<float>(d + t);
    auto own = fs::clip_statistics(f);
    REQUIRE(own.ok());
    std::vector<float> target = *own;
    for (int d = 0; d < fs::kPoseDim; ++d) {
        target[static_cast<size_t>(d)] += 1.0f;                                // mean up by 1
        target[static_cast<size_t>(fs::kPoseDim + d)] *= 2.0f;                 // spread doubled
    }
    fs::PoseFeatures g = f;
    REQUIRE(fs::move_posture_statistics(g, *own, target).ok());
    auto moved = fs::clip_statistics(g);
    REQUIRE(moved.ok());
    for (int d = 0; d < fs::kPoseDim; ++d) {
        CHECK((*moved)[static_cast<size_t>(d)] == Approx(target[static_cast<size_t>(d)]));
        CHECK((*moved)[static_cast<size_t>(fs::kPoseDim + d)] == Approx(target[static_cast<size_t>(fs::kPoseDim + d)]));
    }
    fs::PoseFeatures h = f;
    REQUIRE(fs::move_posture_statistics(h, *own, target, true).ok());   // keep_spread: the mean alone
    auto kept = fs::clip_statistics(h);
    REQUIRE(kept.ok());
    CHECK((*kept)[0] == Approx(target[0]));
    CHECK((*kept)[fs::kPoseDim] == Approx((*own)[fs::kPoseDim]));
    std::vector<float> short_target(10, 0.0f);
    CHECK_FALSE(fs::move_posture_statistics(g, *own, short_target).ok());
    CHECK_FALSE(fs::move_posture_statistics(g, short_target, target).ok());
    fs::PoseFeatures torn = f;
    torn.poses.pop_back();
    CHECK_FALSE(fs::move_posture_statistics(torn, *own, target).ok());
}
