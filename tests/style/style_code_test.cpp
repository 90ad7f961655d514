#include "core/style/style_code.h"

#include "core/features/pose_features.h"

#include "style_util.h"

#include <catch2/catch.hpp>

#include <cmath>

using namespace fs;

TEST_CASE("the style code is the latents' per-dimension mean and spread", "[style_code]") {
    style::StyleEncoding enc;
    enc.frames = 3;
    enc.z.resize(3 * kPoseDim);
    for (int t = 0; t < 3; ++t)
        for (int d = 0; d < kPoseDim; ++d) enc.z[static_cast<size_t>(t * kPoseDim + d)] = static_cast<float>(d * 0.1 + (t - 1) * (d % 5));
    const std::vector<float> code = style::style_code(enc);
    REQUIRE(code.size() == static_cast<size_t>(style::kStyleCodeDim));
    for (int d = 0; d < kPoseDim; ++d) {
        CHECK(code[static_cast<size_t>(d)] == Approx(d * 0.1).margin(1e-6));                 // mean
        CHECK(code[static_cast<size_t>(kPoseDim + d)] == Approx((d % 5) * std::sqrt(2.0 / 3.0)).margin(1e-6));   // population std
    }
    enc.frames = 1;
    enc.z.resize(kPoseDim);
    const std::vector<float> one = style::style_code(enc);
    REQUIRE(one.size() == static_cast<size_t>(style::kStyleCodeDim));
    for (int d = 0; d < kPoseDim; ++d) CHECK(one[static_cast<size_t>(kPoseDim + d)] == 0.0f);
    // Empty or malformed encodings have no code.
    enc.frames = 2;
    CHECK(style::style_code(enc).empty());
    CHECK(style::style_code(style::StyleEncoding{}).empty());
}

TEST_CASE("neutral-context latents depend on the frame itself, not on the clip's past", "[style_code]") {
    style_test::Fixture fx = style_test::make_fixture();
    const int tau = fx.model.context();
    // Move the left hand 5 cm up in frames [20, 30): the root and facing do not use the
    // hand, so only those frames' pose features change.
    CanonicalMotion moved = fx.clip;
    for (int t = 20; t < 30; ++t) moved.positions[static_cast<size_t>(t) * kCanonicalJoints + kHandL].y() += 0.05;
    auto a = style::encode_neutral(fx.model, fx.stats, fx.clip);
    auto b = style::encode_neutral(fx.model, fx.stats, moved);
    auto own_a = style::encode_style(fx.model, fx.stats, fx.clip);
    auto own_b = style::encode_style(fx.model, fx.stats, moved);
    REQUIRE((a.ok() && b.ok() && own_a.ok() && own_b.ok()));
    REQUIRE(a->frames == fx.clip.num_frames - tau);
    const auto frame = [](const style::StyleEncoding& e, int t, int tau_) {
        const auto* p = e.z.data() + static_cast<size_t>(t - tau_) * kPoseDim;
        return std::vector<float>(p, p + kPoseDim);
    };
    for (int t = 20; t < 30; ++t) CHECK(frame(*a, t, tau) != frame(*b, t, tau));     // the moved frames
    for (int t = 30; t < 30 + tau; ++t) {
        CHECK(frame(*a, t, tau) == frame(*b, t, tau));            // neutral: the past does not matter
        CHECK(frame(*own_a, t, tau) != frame(*own_b, t, tau));    // own context: it does
    }
    for (float v : a->z) CHECK(std::isfinite(v));
    CHECK(std::isfinite(a->nll_per_dim));
    // Malformed statistics and clips without a latent frame are refused.
    Standardization bad = fx.stats;
    bad.pose_std[3] = 0;
    CHECK(!style::encode_neutral(fx.model, bad, fx.clip).ok());
    CHECK(!style::encode_neutral(fx.model, fx.stats, style_test::head_of(fx.clip, tau)).ok());
}

TEST_CASE("neutral-context latents from a clip's standardized features are the clip's own", "[style_code]") {
    style_test::Fixture fx = style_test::make_fixture();
    auto enc = style::encode_neutral(fx.model, fx.stats, fx.clip);
    REQUIRE(enc.ok());
    fs::PoseFeatures f = fs::compute_features(fx.clip);
    fx.stats.standardize(f.poses.data(), f.controls.data(), f.num_frames);
    auto same = style::encode_neutral_standardized(fx.model, f.poses.data(), f.controls.data(), f.num_frames);
    REQUIRE(same.ok());
    CHECK(same->z == enc->z);
    CHECK(same->log_p == enc->log_p);
    CHECK_FALSE(style::encode_neutral_standardized(fx.model, f.poses.data(), f.controls.data(), fx.model.context()).ok());
}

TEST_CASE("embed_clip is style_code of the clip's neutral-context encoding, and refuses clips too short", "[style_code]") {
    style_test::Fixture fx = style_test::make_fixture();
    auto code = style::embed_clip(fx.model, fx.stats, fx.clip);
    REQUIRE(code.ok());
    auto enc = style::encode_neutral(fx.model, fx.stats, fx.clip);
    REQUIRE(enc.ok());
    CHECK(*code == style::style_code(*enc));
    auto own = style::encode_style(fx.model, fx.stats, fx.clip);
    REQUIRE(own.ok());
    CHECK(*code != style::style_code(*own));
    for (float v : *code) CHECK(std::isfinite(v));
    // The spread half is a standard deviation.
    for (int d = 0; d < kPoseDim; ++d) CHECK((*code)[static_cast<size_t>(kPoseDim + d)] >= 0.0f);
    // A different part of the clip gives a different code.
    auto part = style::embed_clip(fx.model, fx.stats, style_test::head_of(fx.clip, 40));
    REQUIRE(part.ok());
    CHECK(*part != *code);

    const int tau = fx.model.context();
    auto shortest = style::embed_clip(fx.model, fx.stats, style_test::head_of(fx.clip, tau + style::kMinCodeFrames));
    CHECK(shortest.ok());
    auto too_short = style::embed_clip(fx.model, fx.stats, style_test::head_of(fx.clip, tau + 1));
    REQUIRE(!too_short.ok());
    CHECK(too_short.error().message.find("too short") != std::string::npos);
    CHECK(too_short.error().message.find(std::to_string(tau + 1) + " frames") != std::string::npos);
}
