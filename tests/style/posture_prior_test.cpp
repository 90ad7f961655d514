#include "core/style/posture_prior.h"

#include "core/features/clip_statistics.h"
#include "core/features/pose_features.h"
#include "core/rig/foot_contact.h"
#include "style/style_util.h"

#include <catch2/catch.hpp>

#include <cmath>

namespace {

std::vector<float> statistics_of(const fs::CanonicalMotion& m) {
    auto s = fs::clip_statistics(fs::compute_features(m));
    REQUIRE(s.ok());
    return std::move(s).value();
}

fs::style::PosturePrior bundled_prior() { return style_test::bundled_posture_prior(); }

double max_position_error(const fs::CanonicalMotion& a, const fs::CanonicalMotion& b) {
    REQUIRE(a.positions.size() == b.positions.size());
    double err = 0;
    for (size_t i = 0; i < a.positions.size(); ++i) err = std::max(err, (a.positions[i] - b.positions[i]).norm());
    return err;
}

// Two joints' floor (core/rig/foot_contact.h), metres.
double floor_of(const fs::CanonicalMotion& m, int left, int right) {
    std::vector<double> h;
    for (int t = 0; t < m.num_frames; ++t)
        for (int j : {left, right}) h.push_back(m.at(t, j).y());
    return fs::toe_floor(h);
}

}  // namespace

TEST_CASE("posture prior: statistics that are exactly its five terms give those terms back", "[style][prior]") {
    // w_true(t, k) = 0.01 (t + 1) + 0.001 k; roots spread over speeds and turns of both signs.
    std::vector<std::vector<float>> stats;
    std::vector<fs::style::RootMotion> roots;
    for (int i = 0; i < 14; ++i) {
        fs::style::RootMotion r;
        r.forward_mps = 0.2 * i;
        r.turning_radps = 0.3 * std::sin(1.7 * i);
        const double x[fs::style::kPosturePriorTerms] = {1.0, r.forward_mps, r.turning_radps, r.forward_mps * r.forward_mps,
                                                         std::abs(r.turning_radps)};
        std::vector<float> s(fs::kClipStatDims, 0.5f);   // the third block is not fit
        for (int k = 0; k < fs::style::kPosturePriorStats; ++k) {
            double v = 0;
            for (int t = 0; t < fs::style::kPosturePriorTerms; ++t) v += x[t] * (0.01 * (t + 1) + 0.001 * k);
            s[static_cast<size_t>(k)] = static_cast<float>(v);
        }
        stats.push_back(s);
        roots.push_back(r);
    }
    auto p = fs::style::fit_posture_prior(stats, roots);
    REQUIRE(p.ok());
    CHECK(p->clips == 14);
    for (int t = 0; t < fs::style::kPosturePriorTerms; ++t)
        for (int k = 0; k < fs::style::kPosturePriorStats; k += 7)
            CHECK(p->weights[static_cast<size_t>(t * fs::style::kPosturePriorStats + k)] == Approx(0.01 * (t + 1) + 0.001 * k).margin(1e-4));
    const std::vector<float> e = fs::style::expected_statistics(*p, roots[5]);
    REQUIRE(e.size() == static_cast<size_t>(fs::style::kPosturePriorStats));
    for (int k = 0; k < fs::style::kPosturePriorStats; ++k) CHECK(e[static_cast<size_t>(k)] == Approx(stats[5][static_cast<size_t>(k)]).margin(1e-4));
}

TEST_CASE("posture prior: a library of one speed and no turns still fits (minimum norm)", "[style][prior]") {
    std::vector<std::vector<float>> stats(12, std::vector<float>(fs::kClipStatDims, 0.25f));
    std::vector<fs::style::RootMotion> roots(12, fs::style::RootMotion{1.2, 0.0});
    auto p = fs::style::fit_posture_prior(stats, roots);
    REQUIRE(p.ok());
    for (float e : fs::style::expected_statistics(*p, roots[0])) CHECK(e == Approx(0.25f).margin(1e-5));
}

TEST_CASE("posture prior refuses too few clips, mismatched sizes and non-finite values", "[style][prior]") {
    std::vector<std::vector<float>> stats(fs::style::kMinPosturePriorClips, std::vector<float>(fs::kClipStatDims, 0.1f));
    std::vector<fs::style::RootMotion> roots(fs::style::kMinPosturePriorClips);
    for (size_t i = 0; i < roots.size(); ++i) roots[i].forward_mps = 0.1 * static_cast<double>(i);
    REQUIRE(fs::style::fit_posture_prior(stats, roots).ok());
    auto few = fs::style::fit_posture_prior({stats.begin(), stats.end() - 1}, {roots.begin(), roots.end() - 1});
    REQUIRE_FALSE(few.ok());
    CHECK(few.error().message.find("at least") != std::string::npos);
    CHECK_FALSE(fs::style::fit_posture_prior({stats.begin(), stats.end() - 1}, roots).ok());
    auto short_row = stats;
    short_row[3].resize(10);
    CHECK_FALSE(fs::style::fit_posture_prior(short_row, roots).ok());
    auto nan_stat = stats;
    nan_stat[2][4] = NAN;
    CHECK_FALSE(fs::style::fit_posture_prior(nan_stat, roots).ok());
    auto nan_root = roots;
    nan_root[1].turning_radps = INFINITY;
    CHECK_FALSE(fs::style::fit_posture_prior(stats, nan_root).ok());
}

TEST_CASE("posture analogy: strength 0 and a clip's own style give the clip back", "[style][prior]") {
    const fs::style::PosturePrior prior = bundled_prior();
    const fs::CanonicalMotion c = style_test::load_canonical("dataset-2_walk_normal_001.bvh");
    const fs::CanonicalMotion s = style_test::load_canonical("dataset-2_run_elderly_021.bvh");
    auto zero = fs::style::posture_analogy(c, s, prior, 0.0f);
    REQUIRE(zero.ok());
    CHECK(max_position_error(*zero, c) < 2e-3);   // metres: the features' round trip through the world
    auto self = fs::style::posture_analogy(c, c, prior);
    REQUIRE(self.ok());
    CHECK(max_position_error(*self, c) < 2e-3);
}

TEST_CASE("posture analogy: the output's statistics are the prior's at C plus S's difference from the prior", "[style][prior]") {
    const fs::style::PosturePrior prior = bundled_prior();
    const fs::CanonicalMotion c = style_test::load_canonical("dataset-2_walk_normal_001.bvh");
    const fs::CanonicalMotion s = style_test::load_canonical("dataset-2_run_elderly_021.bvh");
    auto out = fs::style::posture_analogy(c, s, prior);
    REQUIRE(out.ok());
    REQUIRE(out->num_frames == c.num_frames);
    const std::vector<float> so = statistics_of(*out), ss = statistics_of(s);
    const std::vector<float> ec = fs::style::expected_statistics(prior, fs::style::root_motion(c));
    const std::vector<float> es = fs::style::expected_statistics(prior, fs::style::root_motion(s));
    // Every coordinate but the feet's heights: the analogy's mean and spread.
    auto foot_height = [](int d) {
        return d % 3 == 1 && (d / 3 == fs::kToesL || d / 3 == fs::kToesR || d / 3 == fs::kFootL || d / 3 == fs::kFootR);
    };
    for (int d = 0; d < fs::kPoseDim; ++d) {
        const size_t m = static_cast<size_t>(d), v = static_cast<size_t>(fs::kPoseDim + d);
        if (!foot_height(d)) CHECK(so[m] == Approx(ec[m] + ss[m] - es[m]).margin(3e-3));
        CHECK(so[v] == Approx(std::max(ec[v], 1e-3f) * ss[v] / std::max(es[v], 1e-3f)).margin(3e-3));
    }
    // The feet's heights only scale about C's floor: the toes stay on it, though the mean
    // the analogy asks for would put them 1 cm or more off it.
    CHECK(floor_of(*out, fs::kToesL, fs::kToesR) == Approx(floor_of(c, fs::kToesL, fs::kToesR)).margin(2e-3));
    CHECK(floor_of(*out, fs::kFootL, fs::kFootR) == Approx(floor_of(c, fs::kFootL, fs::kFootR)).margin(2e-3));
    const size_t toe = 3 * fs::kToesL + 1;
    CHECK(std::abs(ec[toe] + ss[toe] - es[toe] - so[toe]) > 0.01);
    // The root path stays C's: the hips end where C's do.
    CHECK((out->at(out->num_frames - 1, fs::kHips) - c.at(c.num_frames - 1, fs::kHips)).norm() < 0.1);
    // Half the strength lands in between: the mean moves half way.
    auto half = fs::style::posture_analogy(c, s, prior, 0.5f);
    REQUIRE(half.ok());
    const std::vector<float> sh = statistics_of(*half), sc = statistics_of(c);
    for (int d = 0; d < fs::kPoseDim; ++d)
        if (!foot_height(d)) CHECK(sh[static_cast<size_t>(d)] == Approx(0.5f * (sc[static_cast<size_t>(d)] + so[static_cast<size_t>(d)])).margin(3e-3));
    CHECK(floor_of(*half, fs::kToesL, fs::kToesR) == Approx(floor_of(c, fs::kToesL, fs::kToesR)).margin(2e-3));
}

TEST_CASE("posture analogy refuses a malformed prior, a strength out of range and one-frame clips", "[style][prior]") {
    const fs::style::PosturePrior prior = bundled_prior();
    const fs::CanonicalMotion c = style_test::load_canonical("dataset-2_walk_normal_001.bvh");
    fs::style::PosturePrior bad = prior;
    bad.weights.pop_back();
    CHECK_FALSE(fs::style::posture_analogy(c, c, bad).ok());
    CHECK_FALSE(fs::style::posture_analogy(c, c, prior, -0.1f).ok());
    CHECK_FALSE(fs::style::posture_analogy(c, c, prior, 2.5f).ok());
    CHECK_FALSE(fs::style::posture_analogy(c, c, prior, NAN).ok());
    CHECK_FALSE(fs::style::posture_analogy(style_test::head_of(c, 1), c, prior).ok());
    CHECK_FALSE(fs::style::posture_analogy(c, style_test::head_of(c, 1), prior).ok());
}

TEST_CASE("posture prior of a dataset: its training split's clips, read back from standardized features", "[style][prior]") {
    fs::DatasetOptions o;
    o.test_fraction = 0.0;   // every bundled clip trains (build_dataset still moves one to the test split)
    auto ds = fs::build_dataset({std::string(FLOWSTYLE_SOURCE_DIR) + "/assets/clips"}, o);
    REQUIRE(ds.ok());
    auto p = fs::style::fit_posture_prior(*ds);
    REQUIRE(p.ok());
    std::vector<std::vector<float>> stats;
    std::vector<fs::style::RootMotion> roots;
    for (int c = 0; c < ds->num_clips(); ++c) {
        if (ds->split[static_cast<size_t>(c)] != 0) continue;
        auto m = fs::load_canonical(ds->paths[static_cast<size_t>(c)]);
        REQUIRE(m.ok());
        stats.push_back(statistics_of(*m));
        roots.push_back(fs::style::root_motion(*m));
    }
    CHECK(p->clips == static_cast<int>(roots.size()));
    auto q = fs::style::fit_posture_prior(stats, roots);
    REQUIRE(q.ok());
    for (size_t k = 0; k < p->weights.size(); ++k) CHECK(p->weights[k] == Approx(q->weights[k]).margin(2e-4));
}

TEST_CASE("posture analogy of a blend: weight 1 is that style, two halves of one clip are that clip", "[style][prior]") {
    const fs::style::PosturePrior prior = bundled_prior();
    const fs::CanonicalMotion c = style_test::load_canonical("dataset-2_walk_normal_001.bvh");
    const fs::CanonicalMotion a = style_test::load_canonical("dataset-2_run_elderly_021.bvh");
    const fs::CanonicalMotion b = style_test::load_canonical("dataset-2_walk_active_018.bvh");
    auto one = fs::style::posture_analogy(c, a, prior);
    auto first = fs::style::posture_analogy(c, {&a, &b}, {1.0f, 0.0f}, prior);
    auto halves = fs::style::posture_analogy(c, {&a, &a}, {0.5f, 0.5f}, prior);
    REQUIRE((one.ok() && first.ok() && halves.ok()));
    CHECK(max_position_error(*first, *one) < 1e-6);
    CHECK(max_position_error(*halves, *one) < 1e-5);
    auto mixed = fs::style::posture_analogy(c, {&a, &b}, {0.5f, 0.5f}, prior);
    REQUIRE(mixed.ok());
    CHECK(max_position_error(*mixed, *one) > 1e-3);   // the second style moves it
    CHECK_FALSE(fs::style::posture_analogy(c, {&a, &b}, {1.0f}, prior).ok());
    CHECK_FALSE(fs::style::posture_analogy(c, {&a, &b}, {0.0f, 0.0f}, prior).ok());
    CHECK_FALSE(fs::style::posture_analogy(c, {&a, &b}, {-1.0f, 2.0f}, prior).ok());
    CHECK_FALSE(fs::style::posture_analogy(c, {}, {}, prior).ok());
}

TEST_CASE("group posture priors: one group is the pooled fit, a group's own slope is found, bad labels are refused", "[style][prior]") {
    // Two groups of 60 clips over speeds 0.3-3 m/s and turns of both signs; group 1's
    // statistics grow by 0.05 more per m/s than group 0's.
    std::vector<std::vector<float>> stats;
    std::vector<fs::style::RootMotion> roots;
    std::vector<int> labels;
    for (int i = 0; i < 120; ++i) {
        fs::style::RootMotion r{0.3 + 2.7 * (i % 60) / 59.0, 0.5 * std::sin(1.3 * i)};
        const int g = i / 60;
        std::vector<float> s(fs::kClipStatDims, 0.5f);
        for (int k = 0; k < fs::style::kPosturePriorStats; ++k)
            s[static_cast<size_t>(k)] = static_cast<float>(0.1 + 0.001 * k + (0.02 + 0.05 * g) * r.forward_mps + 0.01 * r.turning_radps);
        stats.push_back(s);
        roots.push_back(r);
        labels.push_back(g);
    }
    auto pooled = fs::style::fit_posture_prior(stats, roots);
    REQUIRE(pooled.ok());
    auto one = fs::style::fit_group_posture_priors(stats, roots, std::vector<int>(120, 0), 1);
    REQUIRE(one.ok());
    REQUIRE(one->size() == pooled->weights.size());
    for (size_t k = 0; k < one->size(); ++k) CHECK((*one)[k] == Approx(pooled->weights[k]).margin(1e-5));
    auto two = fs::style::fit_group_posture_priors(stats, roots, labels, 2);
    REQUIRE(two.ok());
    // With the pooled fit as the base: the same priors; with a malformed base: refused.
    auto based = fs::style::fit_group_posture_priors(stats, roots, labels, 2, &*pooled);
    REQUIRE(based.ok());
    for (size_t k = 0; k < two->size(); ++k) CHECK((*based)[k] == Approx((*two)[k]).margin(1e-5));
    fs::style::PosturePrior short_base;
    short_base.weights.assign(10, 0.0f);
    CHECK_FALSE(fs::style::fit_group_posture_priors(stats, roots, labels, 2, &short_base).ok());
    REQUIRE(two->size() == 2 * pooled->weights.size());
    fs::style::PosturePrior g0, g1;
    const size_t per = pooled->weights.size();
    g0.weights.assign(two->begin(), two->begin() + static_cast<long>(per));
    g1.weights.assign(two->begin() + static_cast<long>(per), two->end());
    // Each group's change from 1 to 2.5 m/s: 0.03 and 0.105 (0.02 + 0.05 g per m/s, times
    // 1.5), shrunk toward the pooled 0.0675 by the ridge, by well under a fifth.
    const fs::style::RootMotion slow{1.0, 0.0}, fast{2.5, 0.0};
    for (int k : {0, 50, 125}) {
        const double d0 = fs::style::expected_statistics(g0, fast)[k] - fs::style::expected_statistics(g0, slow)[k];
        const double d1 = fs::style::expected_statistics(g1, fast)[k] - fs::style::expected_statistics(g1, slow)[k];
        CHECK(d0 == Approx(0.03).margin(0.0075));
        CHECK(d1 == Approx(0.105).margin(0.0075));
    }
    auto out_of_range = labels;
    out_of_range[7] = 2;
    CHECK_FALSE(fs::style::fit_group_posture_priors(stats, roots, out_of_range, 2).ok());
    CHECK_FALSE(fs::style::fit_group_posture_priors(stats, roots, labels, 3).ok());   // group 2 has no clip
    CHECK_FALSE(fs::style::fit_group_posture_priors(stats, roots, {labels.begin(), labels.end() - 1}, 2).ok());
    auto nan_stat = stats;
    nan_stat[4][2] = NAN;
    CHECK_FALSE(fs::style::fit_group_posture_priors(nan_stat, roots, labels, 2).ok());
}

TEST_CASE("group analogy: C's statistics plus the groups' change at C's root and half S's own difference", "[style][prior]") {
    const fs::style::PosturePrior prior = bundled_prior();
    const fs::CanonicalMotion c = style_test::load_canonical("dataset-2_walk_normal_001.bvh");
    const fs::CanonicalMotion s = style_test::load_canonical("dataset-2_run_elderly_021.bvh");
    // Group 0: the bundled prior; group 1: the same with every height's mean 2 cm higher
    // and every spread scaled by 1.2 (its intercepts and slopes). (Heights: a sideways or
    // forward shift of the whole body is the root's, which stays C's.)
    std::vector<float> priors = prior.weights;
    priors.insert(priors.end(), prior.weights.begin(), prior.weights.end());
    const size_t per = prior.weights.size();
    for (int t = 0; t < fs::style::kPosturePriorTerms; ++t)
        for (int k = 0; k < fs::style::kPosturePriorStats; ++k) {
            float& w = priors[per + static_cast<size_t>(t * fs::style::kPosturePriorStats + k)];
            if (k < fs::kPoseDim) w += t == 0 && k % 3 == 1 ? 0.02f : 0.0f;
            else w *= 1.2f;
        }
    fs::style::AnalogyGroups groups;
    groups.content = &c;
    groups.content_group = 0;
    groups.style_groups = {1};
    groups.priors = &priors;
    auto out = fs::style::posture_analogy(c, s, prior, 1.0f, &groups);
    REQUIRE(out.ok());
    const std::vector<float> so = statistics_of(*out), ss = statistics_of(s), sc = statistics_of(c);
    fs::style::PosturePrior g1;
    g1.weights.assign(priors.begin() + static_cast<long>(per), priors.end());
    const std::vector<float> es = fs::style::expected_statistics(g1, fs::style::root_motion(s));
    auto foot_height = [](int d) {
        return d % 3 == 1 && (d / 3 == fs::kToesL || d / 3 == fs::kToesR || d / 3 == fs::kFootL || d / 3 == fs::kFootR);
    };
    const double r = fs::style::kStyleResidual;
    for (int d = 0; d < fs::kPoseDim; ++d) {
        const size_t m = static_cast<size_t>(d), v = static_cast<size_t>(fs::kPoseDim + d);
        if (!foot_height(d)) CHECK(so[m] == Approx(sc[m] + (d % 3 == 1 ? 0.02 : 0.0) + r * (ss[m] - es[m])).margin(3e-3));
        CHECK(so[v] == Approx(sc[v] * 1.2 * std::pow(ss[v] / std::max(es[v], 1e-3f), r)).margin(3e-3));
    }
    CHECK(floor_of(*out, fs::kToesL, fs::kToesR) == Approx(floor_of(c, fs::kToesL, fs::kToesR)).margin(2e-3));
    // Strength 0 gives C back; the plain analogy is another motion.
    auto zero = fs::style::posture_analogy(c, s, prior, 0.0f, &groups);
    REQUIRE(zero.ok());
    CHECK(max_position_error(*zero, c) < 2e-3);
    auto plain = fs::style::posture_analogy(c, s, prior);
    REQUIRE(plain.ok());
    CHECK(max_position_error(*plain, *out) > 1e-2);
    // Refused: groups not one per style clip, out of the priors' range, no content, no priors.
    auto bad = groups;
    bad.style_groups = {1, 0};
    CHECK_FALSE(fs::style::posture_analogy(c, s, prior, 1.0f, &bad).ok());
    bad = groups;
    bad.style_groups = {2};
    CHECK_FALSE(fs::style::posture_analogy(c, s, prior, 1.0f, &bad).ok());
    bad = groups;
    bad.content_group = -1;
    CHECK_FALSE(fs::style::posture_analogy(c, s, prior, 1.0f, &bad).ok());
    bad = groups;
    bad.content = nullptr;
    CHECK_FALSE(fs::style::posture_analogy(c, s, prior, 1.0f, &bad).ok());
    const std::vector<float> short_priors(per + 3, 0.0f);
    bad = groups;
    bad.priors = &short_priors;
    CHECK_FALSE(fs::style::posture_analogy(c, s, prior, 1.0f, &bad).ok());
}
