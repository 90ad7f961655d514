// Shared fixtures of the style tests: a real clip as canonical motion, its feature
// statistics, and an untrained but data-initialised flow (compact unless asked, context 10
// or the one asked for) whose conditioner heads are randomised (a zero head would ignore
// the context and hide plumbing errors).
#pragma once

#include "core/features/pose_features.h"
#include "core/flow/flow_model.h"
#include "core/flow/model_file.h"
#include "core/motion/bvh.h"
#include "core/rig/canonical_motion.h"
#include "core/features/clip_statistics.h"
#include "core/style/posture_prior.h"
#include "core/style/style_transfer.h"

#include <catch2/catch.hpp>

#include <cmath>
#include <cstdlib>
#include <random>
#include <string>
#include <vector>

namespace style_test {

inline fs::CanonicalMotion load_canonical(const std::string& file) {
    auto clip = fs::read_bvh(std::string(FLOWSTYLE_SOURCE_DIR) + "/assets/clips/" + file);
    REQUIRE(clip.ok());
    auto c = fs::to_canonical(*clip);
    REQUIRE(c.ok());
    return std::move(c).value();
}

// First `frames` frames of a motion.
inline fs::CanonicalMotion head_of(const fs::CanonicalMotion& m, int frames) {
    fs::CanonicalMotion out = m;
    out.num_frames = frames;
    out.positions.resize(static_cast<size_t>(frames) * fs::kCanonicalJoints);
    return out;
}

// Frames [start, start + frames) of a motion.
inline fs::CanonicalMotion segment_of(const fs::CanonicalMotion& m, int start, int frames) {
    fs::CanonicalMotion out = m;
    out.num_frames = frames;
    out.positions.assign(m.positions.begin() + static_cast<ptrdiff_t>(start) * fs::kCanonicalJoints,
                         m.positions.begin() + static_cast<ptrdiff_t>(start + frames) * fs::kCanonicalJoints);
    return out;
}

inline fs::Standardization stats_of(const fs::PoseFeatures& f) {
    fs::Standardization s;
    auto fill = [&](const std::vector<float>& v, int dim, std::vector<float>& mean, std::vector<float>& sd) {
        mean.assign(static_cast<size_t>(dim), 0.0f);
        sd.assign(static_cast<size_t>(dim), 0.0f);
        const int n = static_cast<int>(v.size()) / dim;
        for (int d = 0; d < dim; ++d) {
            double m = 0, q = 0;
            for (int t = 0; t < n; ++t) m += v[static_cast<size_t>(t * dim + d)];
            m /= n;
            for (int t = 0; t < n; ++t) q += std::pow(v[static_cast<size_t>(t * dim + d)] - m, 2);
            mean[static_cast<size_t>(d)] = static_cast<float>(m);
            sd[static_cast<size_t>(d)] = static_cast<float>(std::max(std::sqrt(q / n), 1e-5));
        }
    };
    fill(f.poses, fs::kPoseDim, s.pose_mean, s.pose_std);
    fill(f.controls, fs::kControlDim, s.control_mean, s.control_std);
    return s;
}

// The posture prior (core/style/posture_prior.h) of the ten bundled Bandai clips.
inline fs::style::PosturePrior bundled_posture_prior() {
    const char* const files[] = {"dataset-2_run_elderly_021.bvh",          "dataset-2_run_normal_003.bvh",
                                 "dataset-2_run_youthful_038.bvh",         "dataset-2_walk-turn-left_feminine_024.bvh",
                                 "dataset-2_walk-turn-right_masculine_019.bvh", "dataset-2_walk_active_018.bvh",
                                 "dataset-2_walk_elderly_001.bvh",         "dataset-2_walk_exhausted_001.bvh",
                                 "dataset-2_walk_normal_001.bvh",          "dataset-2_wave-both-hands_exhausted_011.bvh"};
    std::vector<std::vector<float>> stats;
    std::vector<fs::style::RootMotion> roots;
    for (const char* f : files) {
        const fs::CanonicalMotion m = load_canonical(f);
        auto s = fs::clip_statistics(fs::compute_features(m));
        REQUIRE(s.ok());
        stats.push_back(std::move(s).value());
        roots.push_back(fs::style::root_motion(m));
    }
    auto p = fs::style::fit_posture_prior(stats, roots);
    REQUIRE(p.ok());
    return std::move(p).value();
}

struct Fixture {
    fs::CanonicalMotion clip;
    fs::Standardization stats;
    fs::flow::FlowModel model;
};

// config: "compact" (4 steps), or "wen2021" (2 steps, d_ff 64: the paper's conditioner at
// a size the tests can afford); context: tau.
inline Fixture make_fixture(uint64_t seed = 7, const std::string& config = "compact",
                            int context = fs::kDefaultContextFrames) {
    fs::CanonicalMotion clip = load_canonical("dataset-2_walk_elderly_001.bvh");
    // Sanitized builds run the flow ~20x slower: a shorter clip, the same assertions.
    if (std::getenv("FLOWSTYLE_SANITIZED")) clip = head_of(clip, 120);
    fs::PoseFeatures f = fs::compute_features(clip);
    fs::Standardization stats = stats_of(f);
    auto cfg = fs::flow::FlowConfig::named(config)->with_context(context);
    REQUIRE(cfg.ok());
    cfg->steps = 4;   // plumbing, not capacity: a short flow keeps the sanitized run fast
    if (config == "wen2021") {
        cfg->steps = 2;
        cfg->d_ff = 64;
    }
    auto model = fs::flow::FlowModel::create(*cfg, seed);
    REQUIRE(model.ok());
    // data_init on every (tau + 1)-frame window of the clip.
    const int tau = model->context(), n = f.num_frames, w = tau + 1, b = n - tau;
    std::vector<float> poses = f.poses, controls = f.controls;
    stats.standardize(poses.data(), controls.data(), n);
    std::vector<float> bp, bc;
    for (int s = 0; s < b; ++s) {
        bp.insert(bp.end(), poses.begin() + s * fs::kPoseDim, poses.begin() + (s + w) * fs::kPoseDim);
        bc.insert(bc.end(), controls.begin() + s * fs::kControlDim, controls.begin() + (s + w) * fs::kControlDim);
    }
    fs::flow::WindowBatch batch{b, w, bp.data(), bc.data()};
    REQUIRE(model->data_init(batch));
    std::mt19937 rng(static_cast<unsigned>(seed));
    std::normal_distribution<float> normal(0.0f, 0.05f);
    for (fs::flow::Parameter* p : model->parameters())
        if (p->name.find("head") != std::string::npos)
            for (float& v : p->value) v = normal(rng);
    model->parameters_changed();
    return Fixture{std::move(clip), std::move(stats), std::move(model).value()};
}

// Standardized features of a motion, as the model sees them.
inline fs::PoseFeatures standardized(const Fixture& fx, const fs::CanonicalMotion& m) {
    fs::PoseFeatures f = fs::compute_features(m);
    fx.stats.standardize(f.poses.data(), f.controls.data(), f.num_frames);
    return f;
}

// Largest |a_i - b_i| over n values.
inline float max_abs_diff(const float* a, const float* b, size_t n) {
    float m = 0;
    for (size_t i = 0; i < n; ++i) m = std::max(m, std::abs(a[i] - b[i]));
    return m;
}

}  // namespace style_test
