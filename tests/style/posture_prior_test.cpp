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
