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

// The regressors and statistics of a library as matrices (n x terms, n x stats).
Status design_of(const std::vector<std::vector<float>>& statistics, const std::vector<RootMotion>& roots, Eigen::MatrixXd& x,
                 Eigen::MatrixXd& y) {
    const int n = static_cast<int>(roots.size());
    if (n < kMinPosturePriorClips)
        return make_error("posture prior: " + std::to_string(n) + " clips, at least " + std::to_string(kMinPosturePriorClips) + " are needed");
    if (statistics.size() != roots.size())
        return make_error("posture prior: " + std::to_string(statistics.size()) + " statistics for " + std::to_string(n) + " clips");
    x.resize(n, kPosturePriorTerms);
    y.resize(n, kPosturePriorStats);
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
    return ok_status();
}

// A library without turns (or of one speed) makes columns collinear: the orthogonal
// decomposition gives the minimum-norm fit then.
Eigen::MatrixXd least_squares(const Eigen::MatrixXd& x, const Eigen::MatrixXd& y) { return x.completeOrthogonalDecomposition().solve(y); }

void store(const Eigen::MatrixXd& w, float* out) {   // terms x stats, row-major
    for (int t = 0; t < kPosturePriorTerms; ++t)
        for (int k = 0; k < kPosturePriorStats; ++k) out[static_cast<size_t>(t) * kPosturePriorStats + k] = static_cast<float>(w(t, k));
}

// The statistics a prior's weights (terms x stats, row-major) give at a root motion.
std::vector<float> expected(const float* weights, const RootMotion& root) {
    const auto x = regressors(root);
    std::vector<float> out(kPosturePriorStats, 0.0f);
    for (int k = 0; k < kPosturePriorStats; ++k) {
        double v = 0;
        for (int t = 0; t < kPosturePriorTerms; ++t) v += x(t) * weights[static_cast<size_t>(t) * kPosturePriorStats + k];
        out[static_cast<size_t>(k)] = static_cast<float>(v);
    }
    return out;
}

}  // namespace

Result<PosturePrior> fit_posture_prior(const std::vector<std::vector<float>>& statistics, const std::vector<RootMotion>& roots) {
    Eigen::MatrixXd x, y;
    if (Status st = design_of(statistics, roots, x, y); !st) return st.error();
    PosturePrior p;
    p.clips = static_cast<int64_t>(roots.size());
    p.weights.resize(static_cast<size_t>(kPosturePriorTerms) * kPosturePriorStats);
    store(least_squares(x, y), p.weights.data());
    return p;
}

Result<std::vector<float>> fit_group_posture_priors(const std::vector<std::vector<float>>& statistics, const std::vector<RootMotion>& roots,
                                                    const std::vector<int>& labels, int groups, const PosturePrior* base) {
    Eigen::MatrixXd x, y;
    if (Status st = design_of(statistics, roots, x, y); !st) return st.error();
    if (labels.size() != roots.size() || groups < 1)
        return make_error("posture prior: " + std::to_string(labels.size()) + " group labels for " + std::to_string(roots.size()) + " clips");
    std::vector<std::vector<int>> members(static_cast<size_t>(groups));
    for (size_t i = 0; i < labels.size(); ++i) {
        if (labels[i] < 0 || labels[i] >= groups)
            return make_error("posture prior: clip " + std::to_string(i) + "'s group " + std::to_string(labels[i]) + " is not in [0, " +
                              std::to_string(groups) + ")");
        members[static_cast<size_t>(labels[i])].push_back(static_cast<int>(i));
    }
    if (base && base->weights.size() != static_cast<size_t>(kPosturePriorTerms) * kPosturePriorStats)
        return make_error("posture prior: the base prior holds " + std::to_string(base->weights.size()) + " weights");
    Eigen::MatrixXd pooled(kPosturePriorTerms, kPosturePriorStats);
    if (base)
        for (int t = 0; t < kPosturePriorTerms; ++t)
            for (int k = 0; k < kPosturePriorStats; ++k) pooled(t, k) = base->weights[static_cast<size_t>(t) * kPosturePriorStats + k];
    else
        pooled = least_squares(x, y);
    const Eigen::MatrixXd residual = y - x * pooled;
    std::vector<float> out(static_cast<size_t>(groups) * kPosturePriorTerms * kPosturePriorStats);
    for (int g = 0; g < groups; ++g) {
        const std::vector<int>& rows = members[static_cast<size_t>(g)];
        if (rows.empty()) return make_error("posture prior: group " + std::to_string(g) + " has no clip");
        Eigen::MatrixXd xg(static_cast<int>(rows.size()), kPosturePriorTerms), rg(static_cast<int>(rows.size()), kPosturePriorStats);
        for (size_t i = 0; i < rows.size(); ++i) xg.row(static_cast<int>(i)) = x.row(rows[i]), rg.row(static_cast<int>(i)) = residual.row(rows[i]);
        const Eigen::MatrixXd gram = xg.transpose() * xg + kGroupPriorRidge * Eigen::MatrixXd::Identity(kPosturePriorTerms, kPosturePriorTerms);
        store(pooled + gram.ldlt().solve(xg.transpose() * rg), out.data() + static_cast<size_t>(g) * kPosturePriorTerms * kPosturePriorStats);
    }
    return out;
}

std::vector<float> expected_statistics(const PosturePrior& prior, const RootMotion& root) { return expected(prior.weights.data(), root); }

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
                                        const std::vector<float>& weights, const PosturePrior& prior, float strength,
                                        const AnalogyGroups* groups) {
    constexpr size_t kValues = static_cast<size_t>(kPosturePriorTerms) * kPosturePriorStats;
    if (prior.weights.size() != kValues)
        return make_error("posture analogy: the posture prior holds " + std::to_string(prior.weights.size()) + " weights, not " +
                          std::to_string(kValues));
    if (!(strength >= 0.0f && strength <= 2.0f)) return make_error("posture analogy: the strength must be in [0, 2]");
    if (styles.empty() || weights.size() != styles.size()) return make_error("posture analogy: the style weights must be one per style clip");
    double total = 0;
    for (float w : weights) {
        if (!(std::isfinite(w) && w >= 0.0f)) return make_error("posture analogy: a style weight is negative or not finite");
        total += w;
    }
    if (!(total > 0)) return make_error("posture analogy: the style weights sum to zero");
    if (groups) {
        const size_t g = groups->priors ? groups->priors->size() / kValues : 0;
        bool ok = groups->content && g >= 1 && groups->priors->size() == g * kValues && groups->style_groups.size() == styles.size() &&
                  groups->content_group >= 0 && static_cast<size_t>(groups->content_group) < g;
        for (int s : groups->style_groups) ok = ok && s >= 0 && static_cast<size_t>(s) < g;
        if (!ok) return make_error("posture analogy: the style groups are not one per clip within the metric's group priors");
    }
    PoseFeatures f = compute_features(motion);
    auto x = clip_statistics(f);
    if (!x) return make_error("posture analogy, the motion: " + x.error().message);
    const RootMotion root = root_motion(f.controls.data(), f.num_frames);
    // The base the styles' terms add to: the prior at X's root (the analogy), or C's own
    // statistics (the group analogy); mean, log spread.
    std::vector<double> base_mu(kPoseDim), base_log(kPoseDim);
    std::vector<float> content_stats;
    if (groups) {
        const PoseFeatures fc = compute_features(*groups->content);
        auto c = clip_statistics(fc);
        if (!c) return make_error("posture analogy, the content clip: " + c.error().message);
        content_stats = std::move(c).value();
    }
    const std::vector<float> ex = groups ? std::vector<float>{} : expected_statistics(prior, root);
    for (int d = 0; d < kPoseDim; ++d) {
        const size_t m = static_cast<size_t>(d), v = static_cast<size_t>(kPoseDim + d);
        base_mu[m] = groups ? content_stats[m] : ex[m];
        base_log[m] = std::log(groups ? std::max(content_stats[v], 1e-6f) : std::max(ex[v], kSpreadFloor));
    }
    const auto group_prior = [&](int g) { return groups->priors->data() + static_cast<size_t>(g) * kValues; };
    const std::vector<float> e_content = groups ? expected(group_prior(groups->content_group), root) : std::vector<float>{};
    // The styles' terms: sum of w (mu - E_mu), sum of w log(sigma / E_sigma); in the group
    // analogy, w (E_gS(X) - E_gC(X) + kStyleResidual (mu(S) - E_gS(S))) and its log-spread like.
    std::vector<double> dmu(kPoseDim, 0.0), dlog(kPoseDim, 0.0);
    for (size_t i = 0; i < styles.size(); ++i) {
        const double w = weights[i] / total;
        if (w == 0.0) continue;
        const PoseFeatures fs_i = compute_features(*styles[i]);
        auto s = clip_statistics(fs_i);
        if (!s) return make_error("posture analogy, the style clip: " + s.error().message);
        const RootMotion style_root = root_motion(fs_i.controls.data(), fs_i.num_frames);
        const int g = groups ? groups->style_groups[i] : -1;
        const std::vector<float> es = groups ? expected(group_prior(g), style_root) : expected_statistics(prior, style_root);
        const std::vector<float> eg = groups ? expected(group_prior(g), root) : std::vector<float>{};
        const double own = groups ? kStyleResidual : 1.0;
        for (int d = 0; d < kPoseDim; ++d) {
            const size_t m = static_cast<size_t>(d), v = static_cast<size_t>(kPoseDim + d);
            dmu[m] += w * own * ((*s)[m] - es[m]);
            dlog[m] += w * own * std::log(std::max((*s)[v], 1e-6f) / std::max(es[v], kSpreadFloor));
            if (groups) {
                dmu[m] += w * (eg[m] - e_content[m]);
                dlog[m] += w * std::log(std::max(eg[v], kSpreadFloor) / std::max(e_content[v], kSpreadFloor));
            }
        }
    }
    std::vector<float> target = *x;
    for (int d = 0; d < kPoseDim; ++d) {
        const size_t m = static_cast<size_t>(d), v = static_cast<size_t>(kPoseDim + d);
        const double mu = base_mu[m] + dmu[m];
        const double log_sd = base_log[m] + dlog[m];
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
                                        float strength, const AnalogyGroups* groups) {
    return posture_analogy(motion, {&style}, {1.0f}, prior, strength, groups);
}

}  // namespace fs::style
