#include "core/eval/frame_judge.h"

#include "core/common/feature_layout.h"

#include <catch2/catch.hpp>

#include <cmath>

namespace {

// A clip of `frames` poses around `centre` (every coordinate), wobbling by +-0.01.
std::vector<float> clip_at(float centre, int frames) {
    std::vector<float> p(static_cast<size_t>(frames) * fs::kPoseDim);
    for (int t = 0; t < frames; ++t)
        for (int d = 0; d < fs::kPoseDim; ++d) p[static_cast<size_t>(t) * fs::kPoseDim + d] = centre + 0.01f * std::sin(0.7f * (t + d));
    return p;
}

}  // namespace

TEST_CASE("frame judge: frames take their nearest real frame's clip, the clip the majority", "[eval][frame_judge]") {
    // Clips 0, 1 near 0 ("a"), clips 2, 3 near 1 ("b"); content labels cut across.
    const std::vector<std::vector<float>> real = {clip_at(0.0f, 8), clip_at(0.05f, 8), clip_at(1.0f, 8), clip_at(1.05f, 8)};
    const std::vector<std::string> style = {"a", "a", "b", "b"}, content = {"x", "y", "x", "y"};
    auto j = fs::eval::build_frame_judge(real);
    REQUIRE(j.ok());
    CHECK(j->clips == 4);
    CHECK(j->clip_of.size() == 4 * 8 / fs::eval::kFrameJudgeStride);
    CHECK(j->vote(j->nearest_clips(clip_at(0.96f, 6)), style) == "b");
    CHECK(j->vote(j->nearest_clips(clip_at(0.02f, 6)), style) == "a");
    // Six frames near 0.9 and four near 0.1: the majority wins.
    std::vector<float> mixed = clip_at(0.9f, 6), low = clip_at(0.1f, 4);
    mixed.insert(mixed.end(), low.begin(), low.end());
    CHECK(j->vote(j->nearest_clips(mixed), style) == "b");
    // One search serves both label sets; leaving clips out moves the votes.
    const std::vector<int> nearest = j->nearest_clips(clip_at(1.06f, 5));
    for (int c : nearest) CHECK(c == 3);
    CHECK(j->vote(nearest, style) == "b");
    CHECK(j->vote(nearest, content) == "y");
    CHECK(j->vote(j->nearest_clips(clip_at(1.06f, 5), {3}), content) == "x");   // clip 2 is nearest then
    // Nothing to vote with: every clip left out, no frames, labels not one per clip.
    for (int c : j->nearest_clips(clip_at(0.0f, 3), {0, 1, 2, 3})) CHECK(c == -1);
    CHECK(j->vote(j->nearest_clips(clip_at(0.0f, 3), {0, 1, 2, 3}), style).empty());
    CHECK(j->vote(j->nearest_clips({}), style).empty());
    CHECK(j->vote(j->nearest_clips(clip_at(0.0f, 3)), {"a", "b"}).empty());
}

TEST_CASE("frame judge: leave-one-out accuracy per label set", "[eval][frame_judge]") {
    const std::vector<std::vector<float>> real = {clip_at(0.0f, 8), clip_at(0.05f, 8), clip_at(1.0f, 8), clip_at(1.05f, 8)};
    auto acc = fs::eval::frame_judge_loo_accuracy(real, {{"a", "a", "b", "b"}, {"x", "y", "x", "y"}});
    REQUIRE(acc.ok());
    REQUIRE(acc->size() == 2);
    CHECK((*acc)[0] == 1.0);   // each clip's nearest other clip shares its style
    CHECK((*acc)[1] == 0.0);   // and never its content
    CHECK_FALSE(fs::eval::frame_judge_loo_accuracy(real, {{"a", "b"}}).ok());
}

TEST_CASE("frame judge refuses no clips, an empty clip and non-finite frames", "[eval][frame_judge]") {
    CHECK_FALSE(fs::eval::build_frame_judge({}).ok());
    CHECK_FALSE(fs::eval::build_frame_judge({clip_at(0.0f, 4), {}}).ok());
    std::vector<float> bad = clip_at(0.0f, 4);
    bad[70] = NAN;
    auto r = fs::eval::build_frame_judge({clip_at(0.0f, 4), bad});
    REQUIRE_FALSE(r.ok());
    CHECK(r.error().message.find("non-finite") != std::string::npos);
}
