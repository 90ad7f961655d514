#include "style_util.h"

#include "core/flow/isa.h"

#include <algorithm>
#include <atomic>
#include <limits>

using namespace style_test;
using fs::kPoseDim;

namespace {

// z of synthesized poses under the content's controls: must equal the latents fed in.
std::vector<float> reencode(const Fixture& fx, const fs::style::StyleResult& r, const fs::CanonicalMotion& content) {
    fs::PoseFeatures c = standardized(fx, content);
    const int tau = fx.model.context(), n = c.num_frames;
    std::vector<float> z(static_cast<size_t>(n - tau) * kPoseDim), lp(static_cast<size_t>(n - tau));
    REQUIRE(fx.model.encode(r.poses_std.data(), c.controls.data(), n, z.data(), lp.data()));
    return z;
}

// A self-transfer's standardized poses are the clip's own, up to float rounding.
void check_reproduces_clip(const Fixture& fx, const fs::style::StyleResult& r) {
    const fs::PoseFeatures want = standardized(fx, fx.clip);
    REQUIRE(r.poses_std.size() == want.poses.size());
    const float err = max_abs_diff(r.poses_std.data(), want.poses.data(), want.poses.size());
    INFO("max |x - x_S| (standardized) = " << err);
    CHECK(err < 1e-3f);
}

}  // namespace

TEST_CASE("self-transfer with init from the clip reproduces the clip", "[style]") {
    Fixture fx = make_fixture();
    auto r = fs::style::transfer_style(fx.model, fx.stats, fx.clip, fx.clip);
    REQUIRE(r.ok());
    check_reproduces_clip(fx, *r);
    CHECK_FALSE(r->cycled);
    // World positions: the clip's own, up to float rounding of the features (metres).
    REQUIRE(r->motion.num_frames == fx.clip.num_frames);
    double werr = 0;
    for (size_t i = 0; i < fx.clip.positions.size(); ++i) werr = std::max(werr, (r->motion.positions[i] - fx.clip.positions[i]).norm());
    INFO("max world error " << werr * 1000 << " mm");
    CHECK(werr < 2e-3);
}

TEST_CASE("at context 20 self-transfer reproduces the clip, in chunks too, and 20-frame clips are refused", "[style][context]") {
    Fixture fx = make_fixture(7, "compact", 20);
    REQUIRE(fx.model.context() == 20);
    std::vector<fs::CanonicalMotion> parts;
    fs::style::TransferOptions opt;
    opt.chunk_frames = 7;   // chunks seeded with the previous chunk's last 20 poses
    opt.on_frames = [&](const fs::CanonicalMotion& m) { parts.push_back(m); };
    auto r = fs::style::transfer_style(fx.model, fx.stats, fx.clip, fx.clip, opt);
    REQUIRE(r.ok());
    check_reproduces_clip(fx, *r);
    // the synthesized poses re-encode to the latents they came from (the style's own)
    auto enc = fs::style::encode_style(fx.model, fx.stats, fx.clip);
    REQUIRE(enc.ok());
    CHECK(enc->frames == fx.clip.num_frames - 20);
    const std::vector<float> z = reencode(fx, *r, fx.clip);
    CHECK(max_abs_diff(z.data(), enc->z.data(), z.size()) < 1e-3f);
    REQUIRE(parts.size() > 1);
    for (const fs::CanonicalMotion& m : parts) {
        double d = 0;
        for (size_t i = 0; i < m.positions.size(); ++i) d = std::max(d, (m.positions[i] - r->motion.positions[i]).norm());
        CHECK(d == 0.0);
    }

    auto shortest = fs::style::encode_style(fx.model, fx.stats, head_of(fx.clip, 21));
    REQUIRE(shortest.ok());
    CHECK(shortest->frames == 1);
    auto short_style = fs::style::encode_style(fx.model, fx.stats, head_of(fx.clip, 20));
    REQUIRE_FALSE(short_style.ok());
    CHECK(short_style.error().message.find("the model needs more than 20") != std::string::npos);
    auto short_content = fs::style::synthesize_content(fx.model, fx.stats, *enc, head_of(fx.clip, 20));
    REQUIRE_FALSE(short_content.ok());
    CHECK(short_content.error().message.find("content clip") != std::string::npos);
}

TEST_CASE("a shorter style clip's latents are cycled", "[style]") {
    Fixture fx = make_fixture();
    const int tau = fx.model.context(), L = 23;
    const fs::CanonicalMotion style = head_of(fx.clip, tau + L);
    auto enc = fs::style::encode_style(fx.model, fx.stats, style);
    REQUIRE(enc.ok());
    REQUIRE(enc->frames == L);
    auto r = fs::style::synthesize_content(fx.model, fx.stats, *enc, fx.clip);
    REQUIRE(r.ok());
    CHECK(r->cycled);
    CHECK(r->style_frames_used == L);
    const std::vector<float> z = reencode(fx, *r, fx.clip);
    const int steps = fx.clip.num_frames - tau;
    float err = 0;
    for (int t = 0; t < steps; ++t)
        err = std::max(err, max_abs_diff(z.data() + static_cast<size_t>(t) * kPoseDim,
                                         enc->z.data() + static_cast<size_t>(t % L) * kPoseDim, kPoseDim));
    INFO("max |f(x_t) - z_(t mod L)| = " << err);
    CHECK(err < 1e-3f);
    // The first frames come from the content clip.
    const fs::PoseFeatures c = standardized(fx, fx.clip);
    CHECK(max_abs_diff(r->poses_std.data(), c.poses.data(), static_cast<size_t>(tau) * kPoseDim) == 0.0f);
}

TEST_CASE("zero initialise gives finite output starting from the mean pose", "[style]") {
    Fixture fx = make_fixture();
    const fs::CanonicalMotion style = load_canonical("dataset-2_walk_exhausted_001.bvh");
    fs::style::TransferOptions opt;
    opt.zero_init = true;
    std::atomic<float> progress{0.0f};
    opt.progress = &progress;
    auto r = fs::style::transfer_style(fx.model, fx.stats, style, fx.clip, opt);
    REQUIRE(r.ok());
    CHECK(progress.load() == 1.0f);
    const int tau = fx.model.context();
    for (int i = 0; i < tau * kPoseDim; ++i) REQUIRE(r->poses_std[static_cast<size_t>(i)] == 0.0f);
    for (const auto& p : r->motion.positions) REQUIRE(p.allFinite());
    // The root floor point follows the content's trajectory.
    const auto got = fs::integrate_controls(r->features);
    const auto want = fs::root_trajectory(fx.clip);
    REQUIRE(got.size() == want.size());
    double err = 0;
    for (size_t f = 0; f < got.size(); ++f) err = std::max(err, (got[f].position - want[f].position).norm());
    CHECK(err < 2e-3);
}

TEST_CASE("latent edits are applied before synthesis", "[style]") {
    Fixture fx = make_fixture();
    auto enc = fs::style::encode_style(fx.model, fx.stats, fx.clip);
    REQUIRE(enc.ok());
    fs::style::TransferOptions opt;
    opt.edit.offset.assign(kPoseDim, 0.0f);
    opt.edit.offset[5] = 0.5f;
    opt.edit.scale.assign(kPoseDim, 1.0f);
    opt.edit.scale[7] = 2.0f;
    opt.edit.temperature = 0.5f;
    auto r = fs::style::synthesize_content(fx.model, fx.stats, *enc, fx.clip, opt);
    REQUIRE(r.ok());
    const std::vector<float> z = reencode(fx, *r, fx.clip);
    float err = 0;
    for (int t = 0; t < enc->frames; ++t)
        for (int d = 0; d < kPoseDim; ++d) {
            const float zin = enc->z[static_cast<size_t>(t * kPoseDim + d)];
            const float want = 0.5f * (d == 7 ? 2.0f : 1.0f) * zin + (d == 5 ? 0.5f : 0.0f);
            err = std::max(err, std::abs(z[static_cast<size_t>(t * kPoseDim + d)] - want));
        }
    CHECK(err < 1e-3f);

    opt.edit.offset.resize(3);
    CHECK_FALSE(fs::style::synthesize_content(fx.model, fx.stats, *enc, fx.clip, opt).ok());
}

TEST_CASE("cancel stops synthesis, short clips are refused", "[style]") {
    Fixture fx = make_fixture();
    std::atomic<bool> cancel{true};
    fs::style::TransferOptions opt;
    opt.cancel = &cancel;
    auto r = fs::style::transfer_style(fx.model, fx.stats, fx.clip, fx.clip, opt);
    REQUIRE_FALSE(r.ok());
    CHECK(r.error().cancelled());

    const int tau = fx.model.context();
    auto short_style = fs::style::encode_style(fx.model, fx.stats, head_of(fx.clip, tau));
    REQUIRE_FALSE(short_style.ok());
    CHECK(short_style.error().message.find("style clip") != std::string::npos);
    auto enc = fs::style::encode_style(fx.model, fx.stats, fx.clip);
    REQUIRE(enc.ok());
    auto short_content = fs::style::synthesize_content(fx.model, fx.stats, *enc, head_of(fx.clip, 5));
    REQUIRE_FALSE(short_content.ok());
    CHECK(short_content.error().message.find("content clip") != std::string::npos);
}

TEST_CASE("sampled latents are reproducible and standard normal", "[style]") {
    const auto a = fs::style::sample_latents(200, 42), b = fs::style::sample_latents(200, 42);
    CHECK(a.z == b.z);
    double m = 0, q = 0;
    for (float v : a.z) m += v;
    m /= static_cast<double>(a.z.size());
    for (float v : a.z) q += (v - m) * (v - m);
    q /= static_cast<double>(a.z.size());
    CHECK(std::abs(m) < 0.05);
    CHECK(std::abs(q - 1.0) < 0.05);
    CHECK(a.nll_per_dim == Approx(0.5 * std::log(2 * 3.14159265358979) + 0.5 * q).epsilon(0.01));
}

// The exhausted walk as the style, the fixture clip's first `frames` frames as the content,
// and both encodings (the strength tests mix S's latents with C's own).
struct StyleAndContent {
    fs::CanonicalMotion content;
    fs::style::StyleEncoding style_enc, content_enc;
};
StyleAndContent style_and_content(const Fixture& fx, int frames) {
    StyleAndContent sc;
    sc.content = head_of(fx.clip, std::min(fx.clip.num_frames, frames));
    auto enc_s = fs::style::encode_style(fx.model, fx.stats, load_canonical("dataset-2_walk_exhausted_001.bvh"));
    auto enc_c = fs::style::encode_style(fx.model, fx.stats, sc.content);
    REQUIRE(enc_s.ok());
    REQUIRE(enc_c.ok());
    sc.style_enc = std::move(enc_s).value();
    sc.content_enc = std::move(enc_c).value();
    return sc;
}

TEST_CASE("strength 0 reproduces the content's own synthesis, strength 1 the plain transfer", "[style][strength]") {
    Fixture fx = make_fixture();
    const StyleAndContent sc = style_and_content(fx, 90);
    const fs::CanonicalMotion& content = sc.content;
    auto own = fs::style::synthesize_content(fx.model, fx.stats, sc.content_enc, content);
    auto plain = fs::style::synthesize_content(fx.model, fx.stats, sc.style_enc, content);
    REQUIRE(own.ok());
    REQUIRE(plain.ok());
    for (auto mode : {fs::style::LatentSource::sequence, fs::style::LatentSource::statistics, fs::style::LatentSource::sampled}) {
        fs::style::TransferOptions o;
        o.latents = mode;
        o.strength = 0.0f;
        auto r0 = fs::style::synthesize_content(fx.model, fx.stats, sc.style_enc, content, o);
        REQUIRE(r0.ok());
        const float e0 = max_abs_diff(r0->poses_std.data(), own->poses_std.data(), own->poses_std.size());
        INFO("mode " << static_cast<int>(mode) << ": strength 0 vs C's own synthesis " << e0);
        CHECK(e0 < 1e-5f);
    }
    fs::style::TransferOptions one;
    one.strength = 1.0f;
    auto r1 = fs::style::synthesize_content(fx.model, fx.stats, sc.style_enc, content, one);
    REQUIRE(r1.ok());
    CHECK(r1->poses_std == plain->poses_std);
    // Halfway lies between: neither end point.
    fs::style::TransferOptions half;
    half.strength = 0.5f;
    auto rh = fs::style::synthesize_content(fx.model, fx.stats, sc.style_enc, content, half);
    REQUIRE(rh.ok());
    CHECK(max_abs_diff(rh->poses_std.data(), plain->poses_std.data(), plain->poses_std.size()) > 1e-3f);
    CHECK(max_abs_diff(rh->poses_std.data(), own->poses_std.data(), own->poses_std.size()) > 1e-3f);
    fs::style::TransferOptions bad;
    bad.strength = 2.5f;
    CHECK_FALSE(fs::style::synthesize_content(fx.model, fx.stats, sc.style_enc, content, bad).ok());
}

TEST_CASE("a given content encoding gives the same bits as encoding the content again", "[style][strength]") {
    Fixture fx = make_fixture();
    const StyleAndContent sc = style_and_content(fx, 60);
    const fs::CanonicalMotion& content = sc.content;
    for (auto mode : {fs::style::LatentSource::sequence, fs::style::LatentSource::statistics}) {
        fs::style::TransferOptions o;
        o.latents = mode;
        o.strength = 0.5f;
        auto fresh = fs::style::synthesize_content(fx.model, fx.stats, sc.style_enc, content, o);
        o.content_encoding = &sc.content_enc;
        auto cached = fs::style::synthesize_content(fx.model, fx.stats, sc.style_enc, content, o);
        REQUIRE(fresh.ok());
        REQUIRE(cached.ok());
        CHECK(cached->poses_std == fresh->poses_std);
        // And it is the given encoding that is used: other latents of the same length
        // give another result.
        fs::style::StyleEncoding other = sc.content_enc;
        for (float& z : other.z) z = -z;
        o.content_encoding = &other;
        auto altered = fs::style::synthesize_content(fx.model, fx.stats, sc.style_enc, content, o);
        REQUIRE(altered.ok());
        CHECK(altered->poses_std != fresh->poses_std);
    }
    // Another clip's encoding (a different length) is refused, naming both counts.
    fs::style::TransferOptions wrong;
    wrong.strength = 0.5f;
    wrong.content_encoding = &sc.style_enc;
    auto r = fs::style::synthesize_content(fx.model, fx.stats, sc.style_enc, content, wrong);
    REQUIRE_FALSE(r.ok());
    CHECK(r.error().message.find("content encoding has " + std::to_string(sc.style_enc.frames)) != std::string::npos);
}

TEST_CASE("latent statistics mode moves C's latents to S's mean and spread", "[style][latents]") {
    Fixture fx = make_fixture();
    const fs::CanonicalMotion style = load_canonical("dataset-2_walk_exhausted_001.bvh");
    const fs::CanonicalMotion content = head_of(fx.clip, std::min(fx.clip.num_frames, 90));
    auto enc_s = fs::style::encode_style(fx.model, fx.stats, style);
    REQUIRE(enc_s.ok());
    REQUIRE(enc_s->mean.size() == static_cast<size_t>(kPoseDim));
    REQUIRE(enc_s->spread.size() == static_cast<size_t>(kPoseDim));
    fs::style::TransferOptions o;
    o.latents = fs::style::LatentSource::statistics;
    auto r = fs::style::synthesize_content(fx.model, fx.stats, *enc_s, content, o);
    REQUIRE(r.ok());
    // The latents that produced the output (exact inverse) carry S's per-dimension statistics.
    fs::style::StyleEncoding used;
    used.z = reencode(fx, *r, content);
    used.frames = static_cast<int>(used.z.size() / kPoseDim);
    fs::style::set_latent_statistics(used);
    for (int d = 0; d < kPoseDim; ++d) {
        CHECK(used.mean[d] == Approx(enc_s->mean[d]).margin(2e-3));
        CHECK(used.spread[d] == Approx(enc_s->spread[d]).margin(2e-3));
    }
    // Sampled mode: reproducible by seed, different across seeds.
    fs::style::TransferOptions s1, s2;
    s1.latents = s2.latents = fs::style::LatentSource::sampled;
    s1.seed = 3;
    s2.seed = 4;
    auto a = fs::style::synthesize_content(fx.model, fx.stats, *enc_s, content, s1);
    auto b = fs::style::synthesize_content(fx.model, fx.stats, *enc_s, content, s1);
    auto c = fs::style::synthesize_content(fx.model, fx.stats, *enc_s, content, s2);
    REQUIRE((a.ok() && b.ok() && c.ok()));
    CHECK(a->poses_std == b->poses_std);
    CHECK(a->poses_std != c->poses_std);
}

TEST_CASE("a blend with one weight 1 equals that style, weights are normalised", "[style][blend]") {
    Fixture fx = make_fixture();
    const fs::CanonicalMotion sa = load_canonical("dataset-2_walk_exhausted_001.bvh");
    const fs::CanonicalMotion sb = load_canonical("dataset-2_walk_normal_001.bvh");
    auto ea = fs::style::encode_style(fx.model, fx.stats, sa);
    auto eb = fs::style::encode_style(fx.model, fx.stats, sb);
    REQUIRE((ea.ok() && eb.ok()));
    auto only_a = fs::style::blend_styles({*ea, *eb}, {1.0f, 0.0f});
    REQUIRE(only_a.ok());
    CHECK(only_a->frames == std::max(ea->frames, eb->frames));
    for (int t = 0; t < only_a->frames; ++t)
        for (int d = 0; d < kPoseDim; ++d)
            REQUIRE(only_a->z[static_cast<size_t>(t) * kPoseDim + d] == ea->z[static_cast<size_t>(t % ea->frames) * kPoseDim + d]);
    auto single = fs::style::blend_styles({*ea}, {1.0f});
    REQUIRE(single.ok());
    CHECK(single->z == ea->z);
    CHECK(single->mean == ea->mean);
    auto r_blend = fs::style::synthesize_content(fx.model, fx.stats, *single, fx.clip);
    auto r_plain = fs::style::synthesize_content(fx.model, fx.stats, *ea, fx.clip);
    REQUIRE((r_blend.ok() && r_plain.ok()));
    CHECK(r_blend->poses_std == r_plain->poses_std);
    // 0.7 / 0.3 and 7 / 3 are the same blend; frame 0 is the weighted sum.
    auto x = fs::style::blend_styles({*ea, *eb}, {0.7f, 0.3f});
    auto y = fs::style::blend_styles({*ea, *eb}, {7.0f, 3.0f});
    REQUIRE((x.ok() && y.ok()));
    for (size_t i = 0; i < x->z.size(); ++i) REQUIRE(x->z[i] == Approx(y->z[i]).margin(1e-6));
    CHECK(x->z[0] == Approx(0.7 * ea->z[0] + 0.3 * eb->z[0]).margin(1e-5));
    CHECK(x->mean[5] == Approx(0.7 * ea->mean[5] + 0.3 * eb->mean[5]).margin(1e-5));
    // Bad blends.
    CHECK_FALSE(fs::style::blend_styles({}, {}).ok());
    CHECK_FALSE(fs::style::blend_styles({*ea, *eb}, {1.0f}).ok());
    CHECK_FALSE(fs::style::blend_styles({*ea, *eb}, {0.0f, 0.0f}).ok());
    CHECK_FALSE(fs::style::blend_styles({*ea, *eb}, {-1.0f, 2.0f}).ok());
    CHECK_FALSE(fs::style::blend_styles({*ea, fs::style::StyleEncoding{}}, {1.0f, 1.0f}).ok());
}

TEST_CASE("style initialisation starts from the style clip's first poses", "[style][init]") {
    Fixture fx = make_fixture();
    const int tau = fx.model.context();
    const fs::CanonicalMotion style = load_canonical("dataset-2_walk_exhausted_001.bvh");
    auto enc = fs::style::encode_style(fx.model, fx.stats, style);
    REQUIRE(enc.ok());
    REQUIRE(enc->context.size() == static_cast<size_t>(tau) * kPoseDim);
    const fs::PoseFeatures s = standardized(fx, style);
    CHECK(max_abs_diff(enc->context.data(), s.poses.data(), enc->context.size()) == 0.0f);

    fs::style::TransferOptions opt;
    opt.style_start = 1.0f;
    auto r = fs::style::synthesize_content(fx.model, fx.stats, *enc, fx.clip, opt);
    REQUIRE(r.ok());
    CHECK(max_abs_diff(r->poses_std.data(), s.poses.data(), static_cast<size_t>(tau) * kPoseDim) == 0.0f);
    // The latents fed in are still exactly what the output encodes to under C's controls.
    const std::vector<float> z = reencode(fx, *r, fx.clip);
    const int steps = std::min(enc->frames, fx.clip.num_frames - tau);
    CHECK(max_abs_diff(z.data(), enc->z.data(), static_cast<size_t>(steps) * kPoseDim) < 1e-3f);
    // On the clip itself, style and content initialisation are the same start.
    auto self = fs::style::encode_style(fx.model, fx.stats, fx.clip);
    REQUIRE(self.ok());
    auto a = fs::style::synthesize_content(fx.model, fx.stats, *self, fx.clip, opt);
    auto b = fs::style::synthesize_content(fx.model, fx.stats, *self, fx.clip);
    REQUIRE((a.ok() && b.ok()));
    CHECK(a->poses_std == b->poses_std);

    // Blends carry the weighted mean of the start poses; weight 1 gives that style's.
    auto only = fs::style::blend_styles({*enc, *self}, {1.0f, 0.0f});
    REQUIRE(only.ok());
    CHECK(only->context == enc->context);
    auto half = fs::style::blend_styles({*enc, *self}, {0.5f, 0.5f});
    REQUIRE(half.ok());
    CHECK(half->context[7] == Approx(0.5 * enc->context[7] + 0.5 * self->context[7]).margin(1e-6));

    // Weight 1/2: halfway between C's and S's first poses; with zero_init, half of S's.
    const fs::PoseFeatures c = standardized(fx, fx.clip);
    opt.style_start = 0.5f;
    auto mid = fs::style::synthesize_content(fx.model, fx.stats, *enc, fx.clip, opt);
    REQUIRE(mid.ok());
    CHECK(mid->poses_std[9] == Approx(0.5 * c.poses[9] + 0.5 * s.poses[9]).margin(1e-6));
    opt.zero_init = true;
    auto half_zero = fs::style::synthesize_content(fx.model, fx.stats, *enc, fx.clip, opt);
    REQUIRE(half_zero.ok());
    CHECK(half_zero->poses_std[9] == Approx(0.5 * s.poses[9]).margin(1e-6));
    opt.zero_init = false;
    opt.style_start = 1.0f;

    // Strength scales the start too: strength 0 is C's own synthesis whatever the start
    // weight, strength 1/2 starts halfway.
    opt.strength = 0.0f;
    auto own = fs::style::synthesize_content(fx.model, fx.stats, *enc, fx.clip, opt);
    fs::style::TransferOptions plain0;
    plain0.strength = 0.0f;
    auto own_plain = fs::style::synthesize_content(fx.model, fx.stats, *enc, fx.clip, plain0);
    REQUIRE((own.ok() && own_plain.ok()));
    CHECK(own->poses_std == own_plain->poses_std);
    opt.strength = 0.5f;
    auto half_strength = fs::style::synthesize_content(fx.model, fx.stats, *enc, fx.clip, opt);
    REQUIRE(half_strength.ok());
    CHECK(half_strength->poses_std[9] == Approx(0.5 * c.poses[9] + 0.5 * s.poses[9]).margin(1e-6));
    opt.strength = 1.0f;

    // Refused: a weight outside [0, 1], and an encoding without start poses.
    for (float bad : {-0.1f, 1.5f, std::numeric_limits<float>::quiet_NaN()}) {
        fs::style::TransferOptions b = opt;
        b.style_start = bad;
        CHECK_FALSE(fs::style::synthesize_content(fx.model, fx.stats, *enc, fx.clip, b).ok());
    }
    const fs::style::StyleEncoding sampled = fs::style::sample_latents(40, 3);
    auto refused = fs::style::synthesize_content(fx.model, fx.stats, sampled, fx.clip, opt);
    REQUIRE_FALSE(refused.ok());
    CHECK(refused.error().message.find("start poses") != std::string::npos);
}

TEST_CASE("partial frames arrive per chunk, growing, equal to the final motion's first frames", "[style][partial]") {
    Fixture fx = make_fixture();
    auto enc = fs::style::encode_style(fx.model, fx.stats, fx.clip);
    REQUIRE(enc.ok());
    std::vector<fs::CanonicalMotion> parts;
    fs::style::TransferOptions opt;
    opt.chunk_frames = 7;
    opt.on_frames = [&](const fs::CanonicalMotion& m) { parts.push_back(m); };
    auto r = fs::style::synthesize_content(fx.model, fx.stats, *enc, fx.clip, opt);
    REQUIRE(r.ok());
    const int tau = fx.model.context(), steps = fx.clip.num_frames - tau;
    const bool chunked = fx.model.config().synthesis_chunkable();
    // One call per chunk but the last (that one is the result itself).
    REQUIRE(static_cast<int>(parts.size()) == (chunked ? (steps + 6) / 7 - 1 : 0));
    int prev = tau;
    for (const fs::CanonicalMotion& m : parts) {
        CHECK(m.num_frames > prev);
        prev = m.num_frames;
        REQUIRE(m.positions.size() == static_cast<size_t>(m.num_frames) * fs::kCanonicalJoints);
        double err = 0;
        for (size_t i = 0; i < m.positions.size(); ++i) err = std::max(err, (m.positions[i] - r->motion.positions[i]).norm());
        CHECK(err == 0.0);
        CHECK(m.mapping.rig == r->motion.mapping.rig);
    }
}

TEST_CASE("wen2021: a bf16 transfer stays near the fp32 one, which reproduces the clip", "[style][bf16]") {
    Fixture fx = make_fixture(7, "wen2021");
    // 40 frames (30 synthesized): an untrained random flow amplifies any difference frame
    // after frame (over the whole 414-frame clip even the two fp32 paths' rounding grows
    // to 0.08), so the comparison is made where it measures the products, not the chaos.
    fx.clip = head_of(fx.clip, 40);
    REQUIRE(fx.model.set_synthesis({fs::flow::Precision::fp32, false}).ok());
    auto r0 = fs::style::transfer_style(fx.model, fx.stats, fx.clip, fx.clip);
    REQUIRE(fx.model.set_synthesis({fs::flow::Precision::fp32, true}).ok());
    auto r32 = fs::style::transfer_style(fx.model, fx.stats, fx.clip, fx.clip);
    REQUIRE(r0.ok());
    REQUIRE(r32.ok());
    const fs::PoseFeatures want = standardized(fx, fx.clip);
    const size_t n = want.poses.size();
    REQUIRE(r32->poses_std.size() == n);
    const float err32 = max_abs_diff(r32->poses_std.data(), want.poses.data(), n);
    const float err0 = max_abs_diff(r32->poses_std.data(), r0->poses_std.data(), n);
    INFO("fp32: max |x - x_S| (standardized) = " << err32 << "; fast vs generic " << err0);
    CHECK(err32 < 1e-3f);
    CHECK(err0 < 1e-4f);
    const fs::Status st = fx.model.set_synthesis({fs::flow::Precision::bf16, true});
    if (!fs::flow::bf16_available()) {
        WARN("bf16 not run: " << fs::flow::bf16_unavailable_reason());
        CHECK_FALSE(st.ok());
        return;
    }
    REQUIRE(st.ok());
    auto r16 = fs::style::transfer_style(fx.model, fx.stats, fx.clip, fx.clip);
    REQUIRE(r16.ok());
    REQUIRE(r16->poses_std.size() == n);
    float scale = 0;
    for (float v : want.poses) scale = std::max(scale, std::abs(v));
    const float err16 = max_abs_diff(r16->poses_std.data(), r32->poses_std.data(), n);
    INFO("bf16 vs fp32: max diff " << err16 << " (standardized) of max |x| " << scale << " over " << fx.clip.num_frames
                                   << " frames");
    CHECK(err16 > 0.0f);
    // bf16 weights and products: a few parts in a thousand per product, carried through
    // the autoregression; bound: 5% of the largest standardized coordinate.
    CHECK(err16 < 0.05f * scale);
    CHECK(fx.model.set_synthesis({fs::flow::Precision::fp32, true}).ok());
}
