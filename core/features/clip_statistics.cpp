#include "core/features/clip_statistics.h"

#include <algorithm>
#include <cmath>
#include <string>

namespace fs {

Result<std::vector<float>> clip_statistics(const float* poses, int frames) {
    if (frames < 2) return make_error("clip statistics need at least 2 frames, got " + std::to_string(frames));
    for (size_t i = 0; i < static_cast<size_t>(frames) * kPoseDim; ++i)
        if (!std::isfinite(poses[i])) return make_error("clip statistics: a pose value is not finite (frame " + std::to_string(i / kPoseDim) + ")");
    std::vector<float> out(kClipStatDims);
    for (int d = 0; d < kPoseDim; ++d) {
        double m = 0, v = 0, dd = 0;
        for (int t = 0; t < frames; ++t) m += poses[static_cast<size_t>(t) * kPoseDim + d];
        m /= frames;
        for (int t = 0; t < frames; ++t) {
            const double x = poses[static_cast<size_t>(t) * kPoseDim + d];
            v += (x - m) * (x - m);
            if (t > 0) dd += std::abs(x - poses[static_cast<size_t>(t - 1) * kPoseDim + d]);
        }
        out[d] = static_cast<float>(m);
        out[kPoseDim + d] = static_cast<float>(std::sqrt(v / frames));
        out[2 * kPoseDim + d] = static_cast<float>(dd / (frames - 1));
    }
    return out;
}

Result<std::vector<float>> clip_statistics(const PoseFeatures& f) {
    if (f.poses.size() != static_cast<size_t>(f.num_frames) * kPoseDim)
        return make_error("clip statistics: the features hold " + std::to_string(f.poses.size()) + " pose values for " +
                          std::to_string(f.num_frames) + " frames");
    return clip_statistics(f.poses.data(), f.num_frames);
}

Status move_posture_statistics(PoseFeatures& f, const std::vector<float>& own, const std::vector<float>& target, bool keep_spread) {
    if (target.size() != static_cast<size_t>(kClipStatDims) || own.size() != static_cast<size_t>(kClipStatDims))
        return make_error("posture statistics: statistics of " + std::to_string(own.size()) + " and " + std::to_string(target.size()) +
                          " values, not " + std::to_string(kClipStatDims));
    if (f.poses.size() != static_cast<size_t>(f.num_frames) * kPoseDim)
        return make_error("posture statistics: the features hold " + std::to_string(f.poses.size()) + " pose values for " +
                          std::to_string(f.num_frames) + " frames");
    for (int t = 0; t < f.num_frames; ++t)
        for (int d = 0; d < kPoseDim; ++d) {
            float& x = f.poses[static_cast<size_t>(t) * kPoseDim + d];
            const float mu = own[static_cast<size_t>(d)], mu_t = target[static_cast<size_t>(d)];
            if (keep_spread) {
                x = x - mu + mu_t;
            } else {
                const float sd = std::max(own[static_cast<size_t>(kPoseDim + d)], 1e-6f), sd_t = target[static_cast<size_t>(kPoseDim + d)];
                x = mu_t + sd_t * (x - mu) / sd;
            }
        }
    return ok_status();
}

}  // namespace fs
