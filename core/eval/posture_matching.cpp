#include "core/eval/posture_matching.h"

#include "core/eval/clip_statistics.h"
#include "core/features/pose_features.h"

#include <algorithm>

namespace fs::eval {

Result<CanonicalMotion> match_posture_statistics(const CanonicalMotion& content, const CanonicalMotion& style, PostureMatch mode) {
    PoseFeatures fc = compute_features(content);
    const PoseFeatures fs_ = compute_features(style);
    auto sc = clip_statistics(fc);
    if (!sc) return make_error("the content clip: " + sc.error().message);
    auto ss = clip_statistics(fs_);
    if (!ss) return make_error("the style clip: " + ss.error().message);
    for (int t = 0; t < fc.num_frames; ++t)
        for (int d = 0; d < kPoseDim; ++d) {
            float& x = fc.poses[static_cast<size_t>(t) * kPoseDim + d];
            const float mu_c = (*sc)[d], mu_s = (*ss)[d];
            if (mode == PostureMatch::mean_only) {
                x = x - mu_c + mu_s;
            } else {
                const float sd_c = std::max((*sc)[kPoseDim + d], 1e-6f), sd_s = (*ss)[kPoseDim + d];
                x = mu_s + sd_s * (x - mu_c) / sd_c;
            }
        }
    return features_to_motion(fc, content);
}

}  // namespace fs::eval
