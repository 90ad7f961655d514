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
