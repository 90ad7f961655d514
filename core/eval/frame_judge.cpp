#include "core/eval/frame_judge.h"

#include "core/common/feature_layout.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>

namespace fs::eval {

Result<FrameJudge> build_frame_judge(const std::vector<std::vector<float>>& poses) {
    if (poses.empty()) return make_error("frame judge: no real clips");
    FrameJudge j;
    j.clips = static_cast<int>(poses.size());
    for (size_t c = 0; c < poses.size(); ++c) {
        const int n = static_cast<int>(poses[c].size() / kPoseDim);
        if (n < 1) return make_error("frame judge: real clip " + std::to_string(c) + " has no complete frame");
        for (float v : poses[c])   // every frame, kept or not: such a clip is not real motion
            if (!std::isfinite(v)) return make_error("frame judge: real clip " + std::to_string(c) + " holds a non-finite value");
        for (int t = 0; t < n; t += kFrameJudgeStride) {
            for (int d = 0; d < kPoseDim; ++d) j.frames.push_back(poses[c][static_cast<size_t>(t) * kPoseDim + d]);
            j.clip_of.push_back(static_cast<int>(c));
        }
    }
    const size_t n = j.clip_of.size();
    j.mean.assign(kPoseDim, 0.0f);
    j.scale.assign(kPoseDim, 1.0f);
    for (int d = 0; d < kPoseDim; ++d) {
        double m = 0, q = 0;
        for (size_t i = 0; i < n; ++i) m += j.frames[i * kPoseDim + d];
        m /= static_cast<double>(n);
        for (size_t i = 0; i < n; ++i) q += std::pow(j.frames[i * kPoseDim + d] - m, 2);
        j.mean[static_cast<size_t>(d)] = static_cast<float>(m);
        j.scale[static_cast<size_t>(d)] = static_cast<float>(1.0 / std::max(std::sqrt(q / static_cast<double>(n)), 1e-4));
    }
    for (size_t i = 0; i < n; ++i)
        for (int d = 0; d < kPoseDim; ++d) {
            float& v = j.frames[i * kPoseDim + d];
            v = (v - j.mean[static_cast<size_t>(d)]) * j.scale[static_cast<size_t>(d)];
        }
    return j;
}

std::vector<int> FrameJudge::nearest_clips(const std::vector<float>& poses, const std::vector<int>& excluded) const {
    std::vector<char> skip(static_cast<size_t>(clips), 0);
    for (int e : excluded)
        if (e >= 0 && e < clips) skip[static_cast<size_t>(e)] = 1;
    const int n = static_cast<int>(poses.size() / kPoseDim);
    std::vector<int> out(static_cast<size_t>(n), -1);
    float x[kPoseDim];
    for (int t = 0; t < n; ++t) {
        for (int d = 0; d < kPoseDim; ++d)
            x[d] = (poses[static_cast<size_t>(t) * kPoseDim + d] - mean[static_cast<size_t>(d)]) * scale[static_cast<size_t>(d)];
        float best = std::numeric_limits<float>::infinity();
        for (size_t i = 0; i < clip_of.size(); ++i) {
            if (skip[static_cast<size_t>(clip_of[i])]) continue;
            const float* f = &frames[i * kPoseDim];
            float dist = 0;
            for (int d = 0; d < kPoseDim; ++d) dist += (x[d] - f[d]) * (x[d] - f[d]);
            if (dist < best) {
                best = dist;
                out[static_cast<size_t>(t)] = clip_of[i];
            }
        }
    }
    return out;
}

std::string FrameJudge::vote(const std::vector<int>& nearest, const std::vector<std::string>& labels) const {
    if (labels.size() != static_cast<size_t>(clips)) return "";
    std::map<std::string, int> votes;
    for (int c : nearest)
        if (c >= 0) ++votes[labels[static_cast<size_t>(c)]];
    std::string out;
    int most = 0;
    for (const auto& [label, count] : votes)   // std::map: alphabetical, so ties go to the first
        if (count > most) {
            most = count;
            out = label;
        }
    return out;
}

Result<std::vector<double>> frame_judge_loo_accuracy(const std::vector<std::vector<float>>& poses,
                                                     const std::vector<std::vector<std::string>>& label_sets) {
    for (const auto& labels : label_sets)
        if (labels.size() != poses.size())
            return make_error("frame judge: " + std::to_string(labels.size()) + " labels for " + std::to_string(poses.size()) + " clips");
    auto j = build_frame_judge(poses);
    if (!j) return j.error();
    std::vector<double> right(label_sets.size(), 0.0);
    for (size_t c = 0; c < poses.size(); ++c) {
        const std::vector<int> nearest = j->nearest_clips(poses[c], {static_cast<int>(c)});
        for (size_t k = 0; k < label_sets.size(); ++k) right[k] += j->vote(nearest, label_sets[k]) == label_sets[k][c];
    }
    for (double& r : right) r /= static_cast<double>(poses.size());
    return right;
}

}  // namespace fs::eval
