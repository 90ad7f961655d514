#include "core/style/style_code.h"

#include "core/common/finite.h"
#include "core/features/pose_features.h"

#include <algorithm>
#include <cmath>
#include <string>

namespace fs::style {

std::vector<float> style_code(const StyleEncoding& enc) {
    if (enc.frames < 1 || enc.z.size() != static_cast<size_t>(enc.frames) * kPoseDim) return {};
    std::vector<double> sum(kPoseDim, 0.0);
    for (int t = 0; t < enc.frames; ++t)
        for (int d = 0; d < kPoseDim; ++d) sum[static_cast<size_t>(d)] += enc.z[static_cast<size_t>(t) * kPoseDim + d];
    std::vector<float> code(kStyleCodeDim);
    for (int d = 0; d < kPoseDim; ++d) {
        const double mean = sum[static_cast<size_t>(d)] / enc.frames;
        double s = 0;   // two passes: no cancellation for latents far from 0
        for (int t = 0; t < enc.frames; ++t) {
            const double v = enc.z[static_cast<size_t>(t) * kPoseDim + d] - mean;
            s += v * v;
        }
        code[static_cast<size_t>(d)] = static_cast<float>(mean);
        code[static_cast<size_t>(kPoseDim + d)] = static_cast<float>(std::sqrt(s / enc.frames));
    }
    return code;
}

Result<StyleEncoding> encode_neutral_standardized(const flow::FlowModel& model, const float* poses, const float* controls, int n) {
    const int tau = model.context();
    if (n <= tau)
        return make_error("the clip has " + std::to_string(n) + " frames at 30 fps; the model needs more than " + std::to_string(tau));
    StyleEncoding enc;
    enc.frames = n - tau;
    enc.z.resize(static_cast<size_t>(enc.frames) * kPoseDim);
    enc.log_p.resize(static_cast<size_t>(enc.frames));
    // One window of tau + 1 frames per frame: tau mean poses (zeros), then x_t; the
    // controls are the clip's own c_{t-tau..t}.
    std::vector<float> window(static_cast<size_t>(tau + 1) * kPoseDim, 0.0f);
    for (int t = tau; t < n; ++t) {
        std::copy_n(poses + static_cast<ptrdiff_t>(t) * kPoseDim, kPoseDim, window.begin() + static_cast<ptrdiff_t>(tau) * kPoseDim);
        if (Status st = model.encode(window.data(), controls + static_cast<size_t>(t - tau) * kControlDim, tau + 1,
                                     enc.z.data() + static_cast<size_t>(t - tau) * kPoseDim, enc.log_p.data() + (t - tau));
            !st)
            return st.error();
    }
    double sum = 0;
    for (float lp : enc.log_p) sum += lp;
    enc.nll_per_dim = -sum / (static_cast<double>(enc.frames) * kPoseDim);
    if (!all_finite(enc.z)) return make_error("the model's encoding of the clip is not finite");
    return enc;
}

Result<StyleEncoding> encode_neutral(const flow::FlowModel& model, const Standardization& stats,
                                     const CanonicalMotion& clip) {
    if (Status st = stats.validate(); !st) return st.error();
    PoseFeatures f = compute_features(clip);
    const int n = f.num_frames;   // encode_neutral_standardized refuses n <= tau
    if (!all_finite(f.poses) || !all_finite(f.controls)) return make_error("the clip's features are not finite");
    stats.standardize(f.poses.data(), f.controls.data(), n);
    return encode_neutral_standardized(model, f.poses.data(), f.controls.data(), n);
}

Result<std::vector<float>> embed_clip(const flow::FlowModel& model, const Standardization& stats,
                                      const CanonicalMotion& clip) {
    const int need = model.context() + kMinCodeFrames;
    if (clip.num_frames < need)
        return make_error("the clip is too short to embed: " + std::to_string(clip.num_frames) +
                          " frames at 30 fps, the model needs at least " + std::to_string(need));
    auto enc = encode_neutral(model, stats, clip);
    if (!enc) return enc.error();
    std::vector<float> code = style_code(*enc);
    if (code.empty()) return make_error("the clip's encoding is empty");
    return code;
}

}  // namespace fs::style
