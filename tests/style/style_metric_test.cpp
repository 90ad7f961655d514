#include "core/style/style_metric.h"

#include "core/analysis/cluster_scores.h"
#include "core/features/clip_statistics.h"
#include "core/rig/canonical_skeleton.h"
#include "rig/rig_test_util.h"

#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <random>
#include <vector>

using fs::style::RootMotion;
using fs::style::StyleMetricClip;

namespace {

constexpr int D = fs::style::kStyleCodeDim;
using Vec = std::vector<float>;

// A synthetic library in code space, shaped like the Bandai locomotion one: 4 styles, each
// with straight walks, turning walks (their windows first walk straight, then turn) and
// runs. What a clip does moves its code twice as far as its style does, and a run carries
// its style at 0.8 of a walk's plus a direction of its own per style (a style's run is not
// its walk plus a run). `clips` per style and kind. Every clip carries posture statistics
// (its style's offset on every value, plus its speed's). With `tempo`, a style's walks and
// runs are both faster the higher its index, and its runs carry none of its walks' style
// direction, only one of their own: codes alone cannot tell which runs are whose.
struct Library {
    std::vector<StyleMetricClip> clips;
    std::vector<int> style;
};

Library make_library(int clips, uint64_t seed, bool tempo = false) {
    std::mt19937_64 rng(42);   // the styles and contents: the same in every library
    std::normal_distribution<float> g(0, 1);
    const auto direction = [&](float norm) {
        Vec v(D);
        double s = 0;
        for (float& x : v) x = g(rng), s += x * x;
        for (float& x : v) x = static_cast<float>(x * norm / std::sqrt(s));
        return v;
    };
    std::vector<Vec> styles, run_styles;
    for (int s = 0; s < 4; ++s) styles.push_back(direction(5));
    for (int s = 0; s < 4; ++s) run_styles.push_back(direction(4));
    const Vec walk = direction(10), turn = direction(10), run = direction(10);
    std::mt19937_64 noise_rng(seed);
    std::normal_distribution<float> noise(0, 0.2f);
    std::mt19937_64 stat_rng(seed + 100);
    const auto sample = [&](const Vec& a, float sa, const Vec& b, float sb, const Vec& c, float sc) {
        Vec v(D);
        for (int d = 0; d < D; ++d) v[static_cast<size_t>(d)] = sa * a[static_cast<size_t>(d)] + sb * b[static_cast<size_t>(d)] + sc * c[static_cast<size_t>(d)] + noise(noise_rng);
        return v;
    };
    const Vec none(D, 0.0f);
    Library lib;
    for (int s = 0; s < 4; ++s)
        for (int kind = 0; kind < 3; ++kind)
            for (int i = 0; i < clips; ++i) {
                StyleMetricClip c;
                const float style_scale = kind == 2 ? (tempo ? 0.0f : 0.8f) : 1.0f;
                for (int w = 0; w < 8; ++w) {
                    Vec v = kind == 0   ? sample(styles[static_cast<size_t>(s)], 1, walk, 1, none, 0)
                            : kind == 1 ? sample(styles[static_cast<size_t>(s)], 1, w < 4 ? walk : turn, 1, none, 0)
                                        : sample(styles[static_cast<size_t>(s)], style_scale, run, 1, run_styles[static_cast<size_t>(s)], 1);
                    c.window_codes.insert(c.window_codes.end(), v.begin(), v.end());
                }
                c.code = kind == 0   ? sample(styles[static_cast<size_t>(s)], 1, walk, 1, none, 0)
                         : kind == 1 ? sample(styles[static_cast<size_t>(s)], 1, walk, 0.5f, turn, 0.5f)
                                     : sample(styles[static_cast<size_t>(s)], style_scale, run, 1, run_styles[static_cast<size_t>(s)], 1);
                c.root = kind == 0 ? RootMotion{1.2, 0.0} : kind == 1 ? RootMotion{1.0, 0.4} : RootMotion{2.6, 0.0};
                if (tempo) c.root.forward_mps += (kind == 2 ? 0.3 : 0.1) * s + 0.01 * i;
                c.statistics.assign(fs::kClipStatDims, 0.0f);
                for (size_t k = 0; k < c.statistics.size(); ++k)
                    c.statistics[k] = static_cast<float>(0.1 + 0.02 * s + 0.05 * c.root.forward_mps + 0.001 * static_cast<double>(k) + 0.1 * noise(stat_rng));
                lib.clips.push_back(std::move(c));
                lib.style.push_back(s);
            }
    return lib;
}

}  // namespace

TEST_CASE("the style metric ties one style's walks, turns and runs together without labels", "[style_metric]") {
    const Library train = make_library(12, 1), held = make_library(5, 2);
    auto metric = fs::style::fit_style_metric(train.clips, 0);
    INFO((metric ? std::string("ok") : metric.error().str()));
    REQUIRE(metric);
    CHECK(metric->groups == 4);
    CHECK(metric->clips == 144);
    CHECK(metric->dims == 3);   // groups - 1
    std::vector<float> codes;
    std::vector<RootMotion> roots;
    for (const auto& c : held.clips) codes.insert(codes.end(), c.code.begin(), c.code.end()), roots.push_back(c.root);
    auto mapped = fs::style::apply_style_metric(*metric, codes, roots);
    REQUIRE(mapped);
    const int n = static_cast<int>(roots.size());
    auto removed = fs::style::remove_root_motion(codes, roots);
    REQUIRE(removed);
    const double before = fs::analysis::silhouette(removed->data(), n, D, held.style);
    const double after = fs::analysis::silhouette(mapped->data(), n, metric->dims, held.style);
    INFO("silhouette by style: root motion removed " << before << ", the metric " << after);
    CHECK(after > 0.7);
    CHECK(after > before + 0.2);
    // One clip's row does not depend on the others.
    std::vector<float> one(codes.begin(), codes.begin() + D);
    auto alone = fs::style::apply_style_metric(*metric, one, {roots[0]});
    REQUIRE(alone);
    for (int j = 0; j < metric->dims; ++j) CHECK((*alone)[static_cast<size_t>(j)] == Approx((*mapped)[static_cast<size_t>(j)]));
    // Deterministic for a seed.
    auto again = fs::style::fit_style_metric(train.clips, 0);
    REQUIRE(again);
    CHECK(again->projection == metric->projection);
}

TEST_CASE("the style metric refuses libraries it cannot learn from", "[style_metric]") {
    const Library lib = make_library(12, 1);
    // Too few travelling clips: the same library standing still.
    std::vector<StyleMetricClip> still = lib.clips;
    for (auto& c : still) c.root.forward_mps = 0.1;
    auto e = fs::style::fit_style_metric(still);
    REQUIRE_FALSE(e);
    CHECK(e.error().message.find("travel") != std::string::npos);
    // No clip changes what it does: one window each, no cluster shared.
    std::vector<StyleMetricClip> single = lib.clips;
    for (auto& c : single) c.window_codes.resize(D);
    e = fs::style::fit_style_metric(single);
    REQUIRE_FALSE(e);
    CHECK(e.error().message.find("windows") != std::string::npos);
    // Malformed and non-finite codes are named.
    std::vector<StyleMetricClip> bad = lib.clips;
    bad[3].code.pop_back();
    e = fs::style::fit_style_metric(bad);
    REQUIRE_FALSE(e);
    CHECK(e.error().message.find("clip 3") != std::string::npos);
    bad = lib.clips;
    bad[5].window_codes[7] = std::numeric_limits<float>::quiet_NaN();
    CHECK_FALSE(fs::style::fit_style_metric(bad));
    // Applying: no metric, or codes that do not match their roots.
    CHECK_FALSE(fs::style::apply_style_metric({}, lib.clips[0].code, {lib.clips[0].root}));
    auto metric = fs::style::fit_style_metric(lib.clips);
    REQUIRE(metric);
    CHECK_FALSE(fs::style::apply_style_metric(*metric, lib.clips[0].code, {}));
    Vec nan = lib.clips[0].code;
    nan[0] = std::numeric_limits<float>::infinity();
    CHECK_FALSE(fs::style::apply_style_metric(*metric, nan, {lib.clips[0].root}));
}

namespace {

// The style group style_groups gives each clip, and whether it is one group per style.
bool one_group_per_style(const fs::style::StyleMetric& metric, const Library& lib) {
    std::vector<float> codes;
    std::vector<RootMotion> roots;
    for (const auto& c : lib.clips) codes.insert(codes.end(), c.code.begin(), c.code.end()), roots.push_back(c.root);
    auto groups = fs::style::style_groups(metric, codes, roots);
    REQUIRE(groups);
    std::vector<int> of_style(4, -1);
    for (size_t i = 0; i < lib.clips.size(); ++i) {
        int& g = of_style[static_cast<size_t>(lib.style[i])];
        if (g < 0) g = (*groups)[i];
        if (g != (*groups)[i]) return false;
    }
    for (int a = 0; a < 4; ++a)
        for (int b = a + 1; b < 4; ++b)
            if (of_style[static_cast<size_t>(a)] == of_style[static_cast<size_t>(b)]) return false;
    return true;
}

}  // namespace

TEST_CASE("the style metric's groups: a group per style over walks and runs, each with a posture prior", "[style_metric]") {
    const Library train = make_library(12, 1), held = make_library(5, 2);
    auto metric = fs::style::fit_style_metric(train.clips, 0);
    REQUIRE(metric);
    REQUIRE(metric->has_groups());
    CHECK(metric->group_means.size() == static_cast<size_t>(2 * metric->groups * metric->dims));
    CHECK(metric->group_priors.size() == static_cast<size_t>(metric->groups) * fs::flow::kPosturePriorValues);
    CHECK(one_group_per_style(*metric, held));
    // Without the clips' statistics: a metric, and no groups; style_groups says so.
    std::vector<StyleMetricClip> bare = train.clips;
    for (auto& c : bare) c.statistics.clear();
    auto plain = fs::style::fit_style_metric(bare, 0);
    REQUIRE(plain);
    CHECK(plain->projection == metric->projection);
    CHECK_FALSE(plain->has_groups());
    auto none = fs::style::style_groups(*plain, held.clips[0].code, {held.clips[0].root});
    REQUIRE_FALSE(none);
    CHECK(none.error().message.find("no style groups") != std::string::npos);
}

TEST_CASE("the style metric ties a style's runs to its walks by tempo where their codes cannot", "[style_metric]") {
    const Library train = make_library(12, 1, true), held = make_library(5, 2, true);
    auto metric = fs::style::fit_style_metric(train.clips, 0);
    INFO((metric ? std::string("ok") : metric.error().str()));
    REQUIRE(metric);
    CHECK(metric->groups == 4);
    CHECK(one_group_per_style(*metric, held));
}

TEST_CASE("a transfer's style groups: each clip's group under the shipped model's metric", "[style_metric]") {
    // analogy_groups is style_group_of per clip, content first, and both are style_groups of
    // the clips' codes (embed_clip); the shipped metric puts an elderly walk and an elderly
    // run in one group (step 7) and a normal walk in another.
    auto loaded = fs::flow::load_model(std::string(FLOWSTYLE_SOURCE_DIR) + "/assets/models/flowstyle.fsm");
    REQUIRE(loaded.ok());
    REQUIRE(loaded->style_metric.has_groups());
    std::vector<fs::CanonicalMotion> clips;
    for (const char* name : {"dataset-2_walk_normal_001.bvh", "dataset-2_walk_elderly_001.bvh", "dataset-2_run_elderly_021.bvh"})
        clips.push_back(rigtest::canonical(rigtest::load(rigtest::sample_clip(name))));
    std::vector<float> codes;
    std::vector<RootMotion> roots;
    for (const auto& c : clips) {
        auto code = fs::style::embed_clip(loaded->model, loaded->stats, c);
        REQUIRE(code);
        codes.insert(codes.end(), code->begin(), code->end());
        roots.push_back(fs::style::root_motion(c));
    }
    auto want = fs::style::style_groups(loaded->style_metric, codes, roots);
    REQUIRE(want);
    for (size_t i = 0; i < clips.size(); ++i) {
        auto g = fs::style::style_group_of(loaded->model, loaded->stats, loaded->style_metric, clips[i]);
        REQUIRE(g);
        CHECK(*g == (*want)[i]);
    }
    auto a = fs::style::analogy_groups(loaded->model, loaded->stats, loaded->style_metric, clips[0], {&clips[1], &clips[2]});
    REQUIRE(a);
    CHECK(a->content == &clips[0]);
    CHECK(a->content_group == (*want)[0]);
    CHECK(a->style_groups == std::vector<int>{(*want)[1], (*want)[2]});
    CHECK(a->priors == &loaded->style_metric.group_priors);
    CHECK((*want)[1] == (*want)[2]);
    CHECK((*want)[0] != (*want)[1]);
    // A clip too short to embed is named; a metric without groups is refused.
    fs::CanonicalMotion cut = clips[1];
    cut.num_frames = 3;
    cut.positions.resize(static_cast<size_t>(3) * fs::kCanonicalJoints);
    auto short_style = fs::style::analogy_groups(loaded->model, loaded->stats, loaded->style_metric, clips[0], {&cut});
    REQUIRE_FALSE(short_style);
    CHECK(short_style.error().message.find("style clip 1") != std::string::npos);
    fs::flow::StyleMetric plain = loaded->style_metric;
    plain.group_means.clear();
    plain.group_priors.clear();
    CHECK_FALSE(fs::style::style_group_of(loaded->model, loaded->stats, plain, clips[0]));
}
