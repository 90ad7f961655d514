#include "core/eval/posture_matching.h"

#include "core/features/clip_statistics.h"
#include "core/features/pose_features.h"

namespace fs::eval {

Result<CanonicalMotion> match_posture_statistics(const CanonicalMotion& content, const CanonicalMotion& style, PostureMatch mode) {
    PoseFeatures fc = compute_features(content);
    auto sc = clip_statistics(fc);
    if (!sc) return make_error("the content clip: " + sc.error().message);
    auto ss = clip_statistics(compute_features(style));
    if (!ss) return make_error("the style clip: " + ss.error().message);
    if (Status st = move_posture_statistics(fc, *sc, *ss, mode == PostureMatch::mean_only); !st) return st.error();
    return features_to_motion(fc, content);
}

}  // namespace fs::eval
