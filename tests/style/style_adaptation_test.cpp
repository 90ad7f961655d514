#include "style_util.h"

#include "core/style/style_adaptation.h"
#include "core/style/style_transfer.h"

#include <Eigen/SVD>

#include <algorithm>
#include <atomic>
#include <limits>

using namespace style_test;
using fs::kPoseDim;

namespace {

// Every tensor's values, in parameters() order.
std::vector<std::vector<float>> values_of(fs::flow::FlowModel& m) {
    std::vector<std::vector<float>> v;
    for (auto* p : m.parameters()) v.push_back(p->value);
    return v;
}

// A short adaptation for the tests: `steps` Adam steps of 16 windows at lr 1e-3.
fs::style::AdaptOptions quick_adapt(int steps) {
    fs::style::AdaptOptions o;
    o.steps = steps;
    o.batch = 16;
    o.lr = 1e-3;
    return o;
}

double nll_of(const Fixture& fx, const fs::flow::FlowModel& m, const fs::CanonicalMotion& clip) {
    auto nll = fs::style::motion_nll_per_dim(m, fx.stats, clip);
    REQUIRE(nll.ok());
    return *nll;
}

// `adapted` (adapt_to_style with `o`) fits the style clip better than the base model by
// 0.05 nats/dim, and adapting again with the same options gives the same values.
void check_fits_and_repeats(const Fixture& fx, const fs::style::AdaptOptions& o, fs::flow::FlowModel& adapted) {
    const double base = nll_of(fx, fx.model, fx.clip), fitted = nll_of(fx, adapted, fx.clip);
    INFO("NLL of the style clip: base " << base << ", adapted " << fitted << " nats/dim");
    CHECK(fitted < base - 0.05);
    auto again = fs::style::adapt_to_style(fx.model, fx.stats, fx.clip, o);
    REQUIRE(again.ok());
    CHECK(values_of(*again) == values_of(adapted));
}

}  // namespace

TEST_CASE("style adaptation: invalid options and clips are errors", "[style][adapt]") {
    Fixture fx = make_fixture();
    fs::style::AdaptOptions o;
    o.steps = 2;
    auto bad = [&](const fs::style::AdaptOptions& a, const fs::CanonicalMotion& clip, const std::string& says) {
        auto r = fs::style::adapt_to_style(fx.model, fx.stats, clip, a);
        REQUIRE_FALSE(r.ok());
        INFO(r.error().message);
        CHECK(r.error().message.find(says) != std::string::npos);
    };
    fs::style::AdaptOptions a = o;
    a.steps = -1;
    bad(a, fx.clip, "steps");
    a = o;
    a.batch = 0;
    bad(a, fx.clip, "batch");
    a = o;
    a.rank = -1;
    bad(a, fx.clip, "rank");
    for (float w : {-0.5f, 2.5f, std::numeric_limits<float>::quiet_NaN()}) {
        a = o;
        a.neutral_reference = w;
        bad(a, fx.clip, "neutral reference");
    }
    for (double lr : {0.0, -1e-4, std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity()}) {
        a = o;
        a.lr = lr;
        bad(a, fx.clip, "learning rate");
    }
    // compact's window is tau + 1 = 11 frames.
    bad(o, head_of(fx.clip, fx.model.context()), "frames");
    fs::CanonicalMotion nan_clip = fx.clip;
    nan_clip.positions[5].x() = std::numeric_limits<float>::quiet_NaN();
    bad(o, nan_clip, "not finite");
    fs::Standardization broken = fx.stats;
    broken.pose_std.pop_back();
    CHECK_FALSE(fs::style::adapt_to_style(fx.model, broken, fx.clip, o).ok());
}

TEST_CASE("style adaptation: zero steps is an exact copy, and the base model is left as it was", "[style][adapt]") {
    Fixture fx = make_fixture();
    const auto before = values_of(fx.model);
    fs::style::AdaptOptions o;
    auto copy = fs::style::adapt_to_style(fx.model, fx.stats, fx.clip, o);
    REQUIRE(copy.ok());
    CHECK(values_of(*copy) == before);
    CHECK(nll_of(fx, *copy, fx.clip) == nll_of(fx, fx.model, fx.clip));

    o.steps = 5;
    auto adapted = fs::style::adapt_to_style(fx.model, fx.stats, fx.clip, o);
    REQUIRE(adapted.ok());
    CHECK(values_of(fx.model) == before);
    CHECK(values_of(*adapted) != before);
}

TEST_CASE("style adaptation fits the style clip and is reproducible by seed", "[style][adapt]") {
    Fixture fx = make_fixture();
    fs::style::AdaptOptions o = quick_adapt(30);
    o.seed = 3;
    std::atomic<float> progress{0.0f};
    o.progress = &progress;
    auto a = fs::style::adapt_to_style(fx.model, fx.stats, fx.clip, o);
    REQUIRE(a.ok());
    CHECK(progress.load() == 1.0f);
    check_fits_and_repeats(fx, o, *a);
    o.seed = 4;
    auto other = fs::style::adapt_to_style(fx.model, fx.stats, fx.clip, o);
    REQUIRE(other.ok());
    CHECK(values_of(*other) != values_of(*a));
}

TEST_CASE("style adaptation: cancel stops it with a cancelled error", "[style][adapt]") {
    Fixture fx = make_fixture();
    fs::style::AdaptOptions o;
    o.steps = 1000;
    std::atomic<bool> cancel{true};
    o.cancel = &cancel;
    auto r = fs::style::adapt_to_style(fx.model, fx.stats, fx.clip, o);
    REQUIRE_FALSE(r.ok());
    CHECK(r.error().cancelled());
}

TEST_CASE("style adaptation runs on wen2021 (windows of train_frames at a drawn position)", "[style][adapt]") {
    Fixture fx = make_fixture(7, "wen2021");
    fs::style::AdaptOptions o;
    o.steps = 10;
    o.batch = 4;
    o.lr = 3e-4;
    auto a = fs::style::adapt_to_style(fx.model, fx.stats, fx.clip, o);
    REQUIRE(a.ok());
    CHECK(nll_of(fx, *a, fx.clip) < nll_of(fx, fx.model, fx.clip));
}

TEST_CASE("style adaptation: the biases set holds biases, norm gains and ActNorm, no weight matrices", "[style][adapt]") {
    using fs::style::AdaptedTensors;
    using fs::style::is_adapted;
    for (const char* n : {"steps.0.coupling.T.head.bias", "steps.3.coupling.T.blocks.1.ln2.weight", "steps.2.actnorm.b",
                          "steps.2.actnorm.logs", "steps.0.coupling.T.layers.0.self_attn.in_proj_bias",
                          "steps.0.coupling.T.layers.1.norm1.weight", "steps.0.coupling.T.ln_f.weight", "x.lstm.bias"})
        CHECK(is_adapted(n, AdaptedTensors::biases));
    for (const char* n : {"steps.0.coupling.T.head.weight", "steps.0.coupling.T.blocks.0.qkv.weight", "steps.1.invlin.l",
                          "steps.1.invlin.logabs", "steps.0.coupling.T.layers.0.self_attn.in_proj_weight",
                          "steps.0.coupling.T.pos", "initialized", "x.lstm.weight_hh"})
        CHECK_FALSE(is_adapted(n, AdaptedTensors::biases));
    CHECK(is_adapted("steps.0.coupling.T.head.weight", AdaptedTensors::all));
    AdaptedTensors t = AdaptedTensors::all;
    CHECK(fs::style::adapted_tensors_from_name("biases", t));
    CHECK(t == AdaptedTensors::biases);
    CHECK_FALSE(fs::style::adapted_tensors_from_name("weights", t));

    // A biases-only adaptation changes those tensors and no other.
    Fixture fx = make_fixture();
    fs::style::AdaptOptions o;
    o.steps = 5;
    o.lr = 1e-3;
    o.tensors = AdaptedTensors::biases;
    auto a = fs::style::adapt_to_style(fx.model, fx.stats, fx.clip, o);
    REQUIRE(a.ok());
    const auto base = fx.model.parameters(), adapted = a->parameters();
    int changed = 0;
    for (size_t i = 0; i < base.size(); ++i) {
        INFO(base[i]->name);
        if (!is_adapted(base[i]->name, AdaptedTensors::biases)) CHECK(adapted[i]->value == base[i]->value);
        else changed += adapted[i]->value != base[i]->value;
    }
    CHECK(changed > 0);
}

TEST_CASE("style adaptation of low rank: each weight matrix changes by at most that rank, and it fits the clip", "[style][adapt]") {
    Fixture fx = make_fixture();
    fs::style::AdaptOptions o = quick_adapt(30);
    o.rank = 2;
    auto a = fs::style::adapt_to_style(fx.model, fx.stats, fx.clip, o);
    REQUIRE(a.ok());
    const auto base = fx.model.parameters(), adapted = a->parameters();
    int low = 0, full = 0;
    for (size_t i = 0; i < base.size(); ++i) {
        const fs::flow::Parameter& p = *base[i];
        INFO(p.name);
        if (!p.trainable) {
            CHECK(adapted[i]->value == p.value);
            continue;
        }
        CHECK(adapted[i]->value != p.value);   // vectors and matrices both move
        if (p.shape.size() != 2 || std::min(p.shape[0], p.shape[1]) <= o.rank) {
            ++full;
            continue;
        }
        ++low;
        // The change's singular values past the rank are rounding, against the largest.
        Eigen::MatrixXd d(p.shape[0], p.shape[1]);
        for (int64_t r = 0; r < p.shape[0]; ++r)
            for (int64_t c = 0; c < p.shape[1]; ++c) {
                const size_t k = static_cast<size_t>(r * p.shape[1] + c);
                d(r, c) = static_cast<double>(adapted[i]->value[k]) - static_cast<double>(p.value[k]);
            }
        const Eigen::VectorXd sv = Eigen::JacobiSVD<Eigen::MatrixXd>(d).singularValues();
        REQUIRE(sv.size() > o.rank);
        CHECK(sv(0) > 0);
        CHECK(sv(o.rank) < 1e-4 * sv(0));
    }
    CHECK(low > 0);
    CHECK(full > 0);
    check_fits_and_repeats(fx, o, *a);
}

TEST_CASE("style adaptation against a neutral reference subtracts the adaptation to the base model's rendition of S", "[style][adapt]") {
    Fixture fx = make_fixture();
    fs::style::AdaptOptions o = quick_adapt(10);
    o.seed = 5;
    auto plain = fs::style::adapt_to_style(fx.model, fx.stats, fx.clip, o);
    REQUIRE(plain.ok());
    // N by hand: S's latents and controls under the base model from the mean-pose start.
    fs::style::TransferOptions t;
    t.zero_init = true;
    t.edit.temperature = fs::style::kRecommendedTemperature;
    auto neutral_clip = fs::style::transfer_style(fx.model, fx.stats, fx.clip, fx.clip, t);
    REQUIRE(neutral_clip.ok());
    auto neutral = fs::style::adapt_to_style(fx.model, fx.stats, neutral_clip->motion, o);
    REQUIRE(neutral.ok());
    o.neutral_reference = 0.5f;
    // The two fine-tunings share the progress (half each); it ends at 1.
    std::atomic<float> progress{0.0f};
    o.progress = &progress;
    auto task = fs::style::adapt_to_style(fx.model, fx.stats, fx.clip, o);
    REQUIRE(task.ok());
    CHECK(progress.load() == 1.0f);
    o.progress = nullptr;
    const auto base = fx.model.parameters(), s_p = plain->parameters(), n_p = neutral->parameters(), t_p = task->parameters();
    double moved = 0;
    for (size_t k = 0; k < base.size(); ++k) {
        INFO(base[k]->name);
        if (!base[k]->trainable) {
            CHECK(t_p[k]->value == base[k]->value);
            continue;
        }
        for (size_t i = 0; i < base[k]->value.size(); ++i) {
            const float want = s_p[k]->value[i] - 0.5f * (n_p[k]->value[i] - base[k]->value[i]);
            REQUIRE(t_p[k]->value[i] == want);
            moved += std::abs(t_p[k]->value[i] - s_p[k]->value[i]);
        }
    }
    CHECK(moved > 0);
}

TEST_CASE("style adaptation with the mirror image fits the mirrored clip too", "[style][adapt]") {
    Fixture fx = make_fixture();
    const fs::CanonicalMotion mirrored = fs::mirror_left_right(fx.clip);
    fs::style::AdaptOptions o = quick_adapt(30);
    auto plain = fs::style::adapt_to_style(fx.model, fx.stats, fx.clip, o);
    o.mirror = true;
    auto both = fs::style::adapt_to_style(fx.model, fx.stats, fx.clip, o);
    REQUIRE(plain.ok());
    REQUIRE(both.ok());
    const double m_plain = nll_of(fx, *plain, mirrored), m_both = nll_of(fx, *both, mirrored);
    INFO("NLL of the mirrored clip: adapted on S " << m_plain << ", on S and its mirror " << m_both);
    CHECK(m_both < m_plain);
    CHECK(nll_of(fx, *both, fx.clip) < nll_of(fx, fx.model, fx.clip));
}

namespace {
fs::Status combine(const fs::flow::FlowModel& base, const fs::flow::FlowModel& adapted, float alpha, fs::flow::FlowModel& out) {
    return fs::style::combine_adaptations(base, {&adapted}, {1.0f}, alpha, out);
}
}  // namespace

TEST_CASE("combine_adaptations: strength 0 is the base model, 1 the adapted, between is between", "[style][adapt]") {
    Fixture fx = make_fixture();
    fs::style::AdaptOptions o = quick_adapt(10);
    auto adapted = fs::style::adapt_to_style(fx.model, fx.stats, fx.clip, o);
    REQUIRE(adapted.ok());
    auto out = fx.model.clone();
    REQUIRE(out.ok());
    REQUIRE(combine(fx.model, *adapted, 0.0f, *out));
    CHECK(values_of(*out) == values_of(fx.model));
    REQUIRE(combine(fx.model, *adapted, 1.0f, *out));
    CHECK(values_of(*out) == values_of(*adapted));
    REQUIRE(combine(fx.model, *adapted, 0.5f, *out));
    const auto b = fx.model.parameters(), a = adapted->parameters(), m = out->parameters();
    for (size_t k = 0; k < m.size(); ++k)
        for (size_t i = 0; i < m[k]->value.size(); i += 97)
            CHECK(m[k]->value[i] == Approx(0.5 * (b[k]->value[i] + a[k]->value[i])).margin(1e-6));
    // Strength 0 synthesizes what the base model does: the content's own latents give C.
    fs::style::TransferOptions t;
    t.strength = 0.0f;
    REQUIRE(combine(fx.model, *adapted, 0.0f, *out));
    auto style_enc = fs::style::encode_style(*adapted, fx.stats, head_of(fx.clip, 40));
    REQUIRE(style_enc.ok());
    t.content_model = &fx.model;   // C's latents under the unadapted model, as transfer passes them
    auto r = fs::style::synthesize_content(*out, fx.stats, *style_enc, fx.clip, t);
    REQUIRE(r.ok());
    const fs::PoseFeatures want = standardized(fx, fx.clip);
    CHECK(max_abs_diff(r->poses_std.data(), want.poses.data(), want.poses.size()) < 1e-3f);

    for (float bad : {-0.1f, 2.5f, std::numeric_limits<float>::quiet_NaN()}) CHECK_FALSE(combine(fx.model, *adapted, bad, *out).ok());
    Fixture other = make_fixture(7, "compact", 12);
    CHECK_FALSE(combine(fx.model, other.model, 0.5f, *out).ok());
    const std::vector<const fs::flow::FlowModel*> one{&*adapted};
    CHECK_FALSE(fs::style::combine_adaptations(fx.model, {}, {}, 1.0f, *out).ok());
    CHECK_FALSE(fs::style::combine_adaptations(fx.model, one, {1.0f, 1.0f}, 1.0f, *out).ok());
    for (float w : {-1.0f, 0.0f, std::numeric_limits<float>::infinity()})
        CHECK_FALSE(fs::style::combine_adaptations(fx.model, one, {w}, 1.0f, *out).ok());
    CHECK_FALSE(fs::style::combine_adaptations(fx.model, {nullptr}, {1.0f}, 1.0f, *out).ok());
}

TEST_CASE("combine_adaptations blends per-clip adaptations by weight, also in place on one of them", "[style][adapt]") {
    Fixture fx = make_fixture();
    const fs::CanonicalMotion other = load_canonical("dataset-2_run_youthful_038.bvh");
    fs::style::AdaptOptions o = quick_adapt(10);
    auto a = fs::style::adapt_to_style(fx.model, fx.stats, fx.clip, o);
    auto b = fs::style::adapt_to_style(fx.model, fx.stats, other, o);
    REQUIRE(a.ok());
    REQUIRE(b.ok());
    auto out = fx.model.clone();
    REQUIRE(out.ok());
    // Weight 0 leaves a model out; weights are normalised (3 : 1 is 0.75 : 0.25).
    REQUIRE(fs::style::combine_adaptations(fx.model, {&*a, &*b}, {3.0f, 1.0f}, 1.0f, *out));
    const auto base = fx.model.parameters(), pa = a->parameters(), pb = b->parameters(), po = out->parameters();
    for (size_t k = 0; k < po.size(); ++k)
        for (size_t i = 0; i < po[k]->value.size(); i += 101) {
            const double want = base[k]->value[i] + 0.75 * (pa[k]->value[i] - base[k]->value[i]) + 0.25 * (pb[k]->value[i] - base[k]->value[i]);
            CHECK(po[k]->value[i] == Approx(want).margin(1e-6));
        }
    REQUIRE(fs::style::combine_adaptations(fx.model, {&*a, &*b}, {1.0f, 0.0f}, 1.0f, *out));
    for (size_t k = 0; k < po.size(); ++k)
        for (size_t i = 0; i < po[k]->value.size(); i += 101) CHECK(po[k]->value[i] == Approx(pa[k]->value[i]).margin(1e-6));
    // In place: out is the adapted model itself.
    const auto before = values_of(*a);
    REQUIRE(fs::style::combine_adaptations(fx.model, {&*a}, {1.0f}, 0.5f, *a));
    for (size_t k = 0; k < pa.size(); ++k)
        for (size_t i = 0; i < pa[k]->value.size(); i += 101)
            CHECK(pa[k]->value[i] == Approx(0.5 * (base[k]->value[i] + before[k][i])).margin(1e-6));
}

TEST_CASE("TransferOptions::content_model: C's latents come from the model named there", "[style][adapt]") {
    Fixture fx = make_fixture();
    fs::style::AdaptOptions o = quick_adapt(20);
    auto adapted = fs::style::adapt_to_style(fx.model, fx.stats, fx.clip, o);
    REQUIRE(adapted.ok());
    auto enc = fs::style::encode_style(*adapted, fx.stats, fx.clip);
    REQUIRE(enc.ok());
    const fs::PoseFeatures want = standardized(fx, fx.clip);
    auto error_of = [&](const fs::flow::FlowModel* content_model) {
        fs::style::TransferOptions t;
        t.latents = fs::style::LatentSource::statistics;   // uses C's latents ...
        t.strength = 0.0f;                                 // ... and only them
        t.content_model = content_model;
        auto r = fs::style::synthesize_content(*adapted, fx.stats, *enc, fx.clip, t);
        REQUIRE(r.ok());
        return max_abs_diff(r->poses_std.data(), want.poses.data(), want.poses.size());
    };
    // C's latents under the synthesis model itself give C back; under the base model they
    // are C's innovations under its own style, which the adapted model turns into another motion.
    CHECK(error_of(nullptr) < 1e-3f);
    CHECK(error_of(&fx.model) > 1e-2f);
}
