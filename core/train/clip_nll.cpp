#include "core/train/clip_nll.h"

#include "core/features/pose_features.h"

#include <cmath>
#include <cstdio>

namespace fs::train {

Result<NllResult> clip_nll_per_dim(flow::FlowModel& model, const Standardization& stats, const CanonicalMotion& clip,
                                   const std::string& path) {
    if (auto st = stats.validate(path); !st) return st.error();
    const int tau = model.context();
    if (clip.num_frames <= tau) {
        char source[64] = "";
        if (std::abs(clip.source_fps - kCanonicalFps) > 1e-4 * kCanonicalFps)
            std::snprintf(source, sizeof source, ", resampled from %g fps", clip.source_fps);
        return file_error(path, "the clip is too short to encode: " + std::to_string(clip.num_frames) + " frames at 30 fps" +
                                    source + "; the model needs more than its context of " + std::to_string(tau) + " frames");
    }
    PoseFeatures f = compute_features(clip);
    stats.standardize(f.poses.data(), f.controls.data(), f.num_frames);
    const NllResult r = mean_nll_per_dim(model, f.poses.data(), f.controls.data(), {ClipRange{0, f.num_frames}});
    if (r.frames == 0 || !std::isfinite(r.nll_per_dim))
        return file_error(path, "the clip's likelihood under the model is not finite");
    return r;
}

}  // namespace fs::train
