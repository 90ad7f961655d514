// The posture prior and the posture analogy; what and why in posture_prior.h.
#include "core/style/posture_prior.h"

#include "core/features/clip_statistics.h"
#include "core/features/pose_features.h"
#include "core/rig/canonical_skeleton.h"
#include "core/rig/foot_contact.h"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <string>
#include <utility>
#include <vector>

namespace fs::style {
namespace {

constexpr float kSpreadFloor = 1e-3f;   // metres: a coordinate the prior says does not move

Eigen::Matrix<double, 1, kPosturePriorTerms> regressors(const RootMotion& r) {
    Eigen::Matrix<double, 1, kPosturePriorTerms> x;
    x << 1.0, r.forward_mps, r.turning_radps, r.forward_mps * r.forward_mps, std::abs(r.turning_radps);
    return x;
}

// The floor (core/rig/foot_contact.h's toe_floor) of a pair of joints in facing-frame
// poses (frames x kPoseDim), whose y is world height.
double joint_floor(const std::vector<float>& poses, int frames, int left, int right) {
    std::vector<double> heights;
    heights.reserve(2 * static_cast<size_t>(frames));
    for (int t = 0; t < frames; ++t)
        for (int j : {left, right}) heights.push_back(poses[static_cast<size_t>(t) * kPoseDim + 3 * j + 1]);
    return toe_floor(std::move(heights));
}

}  // namespace

Result<PosturePrior> fit_posture_prior(const std::vector<std::vector<float>>& statistics, const std::vector<RootMotion>& roots) {
    const int n = static_cast<int>(roots.size());
    if (n < kMinPosturePriorClips)
        return make_error("posture prior: " + std::to_string(n) + " clips, at least " + std::to_string(kMinPosturePriorClips) + " are needed");
    if (statistics.size() != roots.size())
        return make_error("posture prior: " + std::to_string(statistics.size()) + " statistics for " + std::to_string(n) + " clips");
    Eigen::MatrixXd x(n, kPosturePriorTerms), y(n, kPosturePriorStats);
    for (int i = 0; i < n; ++i) {
        const RootMotion& r = roots[static_cast<size_t>(i)];
        if (!std::isfinite(r.forward_mps) || !std::isfinite(r.turning_radps))
            return make_error("posture prior: clip " + std::to_string(i) + "'s root motion is not finite");
        const std::vector<float>& s = statistics[static_cast<size_t>(i)];
        if (s.size() != static_cast<size_t>(kClipStatDims))
            return make_error("posture prior: clip " + std::to_string(i) + " has " + std::to_string(s.size()) + " statistics, not " +
                              std::to_string(kClipStatDims));
        x.row(i) = regressors(r);
        for (int k = 0; k < kPosturePriorStats; ++k) {
            if (!std::isfinite(s[static_cast<size_t>(k)])) return make_error("posture prior: clip " + std::to_string(i) + " has a non-finite statistic");
            y(i, k) = s[static_cast<size_t>(k)];
        }
    }
    // A library without turns (or of one speed) makes columns collinear: the orthogonal
    // decomposition gives the minimum-norm fit then.
    const Eigen::MatrixXd w = x.completeOrthogonalDecomposition().solve(y);
    PosturePrior p;
    p.clips = n;
    p.weights.resize(static_cast<size_t>(kPosturePriorTerms) * kPosturePriorStats);
    for (int t = 0; t < kPosturePriorTerms; ++t)
        for (int k = 0; k < kPosturePriorStats; ++k) p.weights[static_cast<size_t>(t) * kPosturePriorStats + k] = static_cast<float>(w(t, k));
    return p;
}

std::vector<float> expected_statistics(const PosturePrior& prior, const RootMotion& root) {
    const auto x = regressors(root);
    std::vector<float> out(kPosturePriorStats, 0.0f);
    for (int k = 0; k < kPosturePriorStats; ++k) {
        double v = 0;
        for (int t = 0; t < kPosturePriorTerms; ++t) v += x(t) * prior.weights[static_cast<size_t>(t) * kPosturePriorStats + k];
        out[static_cast<size_t>(k)] = static_cast<float>(v);
    }
    return out;
}

Result<PosturePrior> fit_posture_prior(const Dataset& data) {
    std::vector<std::vector<float>> stats;
    std::vector<RootMotion> roots;
    std::vector<float> poses, controls;
    for (int c = 0; c < data.num_clips(); ++c) {
        if (data.split[static_cast<size_t>(c)] != 0) continue;
        const int64_t begin = data.clip_starts[static_cast<size_t>(c)], end = data.clip_end(c);
        const int frames = static_cast<int>(end - begin);
        if (frames < 2) continue;
        poses.assign(data.poses.begin() + begin * kPoseDim, data.poses.begin() + end * kPoseDim);
        controls.assign(data.controls.begin() + begin * kControlDim, data.controls.begin() + end * kControlDim);
        data.stats.destandardize(poses.data(), controls.data(), frames);
        auto s = clip_statistics(poses.data(), frames);
        if (!s) return make_error("posture prior, " + data.paths[static_cast<size_t>(c)] + ": " + s.error().message);
        stats.push_back(std::move(s).value());
        roots.push_back(root_motion(controls.data(), frames));
    }
    return fit_posture_prior(stats, roots);
}

Result<PosturePrior> posture_prior_of(const flow::LoadedModel& model, const std::string& path) {
    if (model.posture_prior.empty())
        return file_error(path, "the model has no posture prior (attach one: flowstyle-cli prior --model " + path + " --data DATA... --out M.fsm)");
    return model.posture_prior;
}

Result<CanonicalMotion> posture_analogy(const CanonicalMotion& motion, const std::vector<const CanonicalMotion*>& styles,
                                        const std::vector<float>& weights, const PosturePrior& prior, float strength) {
    if (prior.weights.size() != static_cast<size_t>(kPosturePriorTerms) * kPosturePriorStats)
        return make_error("posture analogy: the posture prior holds " + std::to_string(prior.weights.size()) + " weights, not " +
                          std::to_string(kPosturePriorTerms * kPosturePriorStats));
    if (!(strength >= 0.0f && strength <= 2.0f)) return make_error("posture analogy: the strength must be in [0, 2]");
    if (styles.empty() || weights.size() != styles.size()) return make_error("posture analogy: the style weights must be one per style clip");
    double total = 0;
    for (float w : weights) {
        if (!(std::isfinite(w) && w >= 0.0f)) return make_error("posture analogy: a style weight is negative or not finite");
        total += w;
    }
    if (!(total > 0)) return make_error("posture analogy: the style weights sum to zero");
    PoseFeatures f = compute_features(motion);
    auto x = clip_statistics(f);
    if (!x) return make_error("posture analogy, the motion: " + x.error().message);
    const std::vector<float> ex = expected_statistics(prior, root_motion(f.controls.data(), f.num_frames));
    // The styles' difference from the prior: sum of w (mu - E_mu), sum of w log(sigma / E_sigma).
    std::vector<double> dmu(kPoseDim, 0.0), dlog(kPoseDim, 0.0);
    for (size_t i = 0; i < styles.size(); ++i) {
        const double w = weights[i] / total;
        if (w == 0.0) continue;
        const PoseFeatures fs_i = compute_features(*styles[i]);
        auto s = clip_statistics(fs_i);
        if (!s) return make_error("posture analogy, the style clip: " + s.error().message);
        const std::vector<float> es = expected_statistics(prior, root_motion(fs_i.controls.data(), fs_i.num_frames));
        for (int d = 0; d < kPoseDim; ++d) {
            const size_t m = static_cast<size_t>(d), v = static_cast<size_t>(kPoseDim + d);
            dmu[m] += w * ((*s)[m] - es[m]);
            dlog[m] += w * std::log(std::max((*s)[v], 1e-6f) / std::max(es[v], kSpreadFloor));
        }
    }
    std::vector<float> target = *x;
    for (int d = 0; d < kPoseDim; ++d) {
        const size_t m = static_cast<size_t>(d), v = static_cast<size_t>(kPoseDim + d);
        const double mu = ex[m] + dmu[m];
        const double log_sd = std::log(std::max(ex[v], kSpreadFloor)) + dlog[m];
        target[m] = static_cast<float>((*x)[m] + strength * (mu - (*x)[m]));
        const double own = std::log(std::max((*x)[v], 1e-6f));
        target[v] = static_cast<float>(std::exp(own + strength * (log_sd - own)));
    }
    // The feet's heights keep X's floor. S's toes drag or lift above the prior in their
    // swing, not in their stance, so S's mean would push X's stance into or off the ground
    // (4 cm off it on a run in an active walk's style, where the foot lock then finds no
    // contact). The toes and ankles only scale about their floor (both sides' 5th percentile,
    // core/rig/foot_contact.h) by the spread's ratio r: y' = floor + r (y - floor), which is
    // the move below with the mean floor + r (mu - floor).
    for (auto [left, right] : {std::pair{kToesL, kToesR}, std::pair{kFootL, kFootR}}) {
        const double floor = joint_floor(f.poses, f.num_frames, left, right);
        for (int j : {left, right}) {
            const size_t m = static_cast<size_t>(3 * j + 1), v = static_cast<size_t>(kPoseDim) + m;
            const double ratio = target[v] / std::max((*x)[v], 1e-6f);
            target[m] = static_cast<float>(floor + ratio * ((*x)[m] - floor));
        }
    }
    if (Status st = move_posture_statistics(f, *x, target); !st) return make_error("posture analogy: " + st.error().message);
    return features_to_motion(f, motion);
}

Result<CanonicalMotion> posture_analogy(const CanonicalMotion& motion, const CanonicalMotion& style, const PosturePrior& prior,
                                        float strength) {
    return posture_analogy(motion, {&style}, {1.0f}, prior, strength);
}

}  // namespace fs::style
