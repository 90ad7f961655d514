#include "core/eval/posture_matching.h"

#include "core/features/clip_statistics.h"
#include "core/features/pose_features.h"
#include "style/style_util.h"

#include <catch2/catch.hpp>

TEST_CASE("posture matching moves the content's statistics to the style's", "[eval][matching]") {
    const fs::CanonicalMotion c = style_test::load_canonical("dataset-2_walk_normal_001.bvh");
    const fs::CanonicalMotion s = style_test::load_canonical("dataset-2_walk_elderly_001.bvh");
    auto sc = fs::clip_statistics(fs::compute_features(c));
    auto ss = fs::clip_statistics(fs::compute_features(s));
    REQUIRE((sc.ok() && ss.ok()));
    for (auto mode : {fs::eval::PostureMatch::mean_and_spread, fs::eval::PostureMatch::mean_only}) {
        auto m = fs::eval::match_posture_statistics(c, s, mode);
        REQUIRE(m.ok());
        REQUIRE(m->num_frames == c.num_frames);
        auto so = fs::clip_statistics(fs::compute_features(*m));   // back through the world: the features round trip
        REQUIRE(so.ok());
        for (int d = 0; d < fs::kPoseDim; ++d) {
            CHECK((*so)[d] == Approx((*ss)[d]).margin(3e-3));   // metres
            const float want_spread = mode == fs::eval::PostureMatch::mean_only ? (*sc)[fs::kPoseDim + d] : (*ss)[fs::kPoseDim + d];
            CHECK((*so)[fs::kPoseDim + d] == Approx(want_spread).margin(3e-3));
        }
        // The root trajectory is the content's: same hips path on the floor.
        CHECK((m->at(m->num_frames - 1, fs::kHips) - c.at(c.num_frames - 1, fs::kHips)).norm() < 0.1);
    }
    // Matching a clip to itself gives the clip back.
    auto self = fs::eval::match_posture_statistics(c, c, fs::eval::PostureMatch::mean_and_spread);
    REQUIRE(self.ok());
    double err = 0;
    for (size_t i = 0; i < c.positions.size(); ++i) err = std::max(err, (self->positions[i] - c.positions[i]).norm());
    CHECK(err < 2e-3);
}

TEST_CASE("posture matching refuses one-frame clips", "[eval][matching]") {
    const fs::CanonicalMotion c = style_test::load_canonical("dataset-2_walk_normal_001.bvh");
    CHECK_FALSE(fs::eval::match_posture_statistics(c, style_test::head_of(c, 1), fs::eval::PostureMatch::mean_only).ok());
    CHECK_FALSE(fs::eval::match_posture_statistics(style_test::head_of(c, 1), c, fs::eval::PostureMatch::mean_only).ok());
}
