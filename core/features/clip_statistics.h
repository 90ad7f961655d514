// Per-clip posture statistics: the description of a clip the style and content judges
// read (core/eval/judge.h), the posture-matching baselines (core/eval/posture_matching.h)
// and the posture analogy (core/style/posture_prior.h) move.
//
// Input: the clip's facing-frame joint coordinates, i.e. PoseFeatures::poses
// (core/features/pose_features.h, unstandardized, metres), frames x 63.
// Output: kClipStatDims = 189 values:
//   [0, 63)    per-dimension mean over frames;
//   [63, 126)  per-dimension population standard deviation (spread);
//   [126, 189) per-dimension mean absolute frame-to-frame change |x_t - x_{t-1}|
//              (metres per frame at the clip's 30 fps).
#pragma once

#include "core/common/error.h"
#include "core/features/pose_features.h"

#include <vector>

namespace fs {

constexpr int kClipStatDims = 3 * kPoseDim;

// Fails when frames < 2 or a value is not finite.
Result<std::vector<float>> clip_statistics(const float* poses, int frames);
Result<std::vector<float>> clip_statistics(const PoseFeatures& features);

// Moves a clip's facing-frame coordinates from their own statistics `own` (the caller's
// clip_statistics of these features) to target per-dimension means mu*_d and spreads
// sigma*_d (both kClipStatDims values of which [0, 63) and [63, 126) are read):
//   x' = mu*_d + sigma*_d * (x - mu_d) / max(sigma_d, 1e-6 m)
// or, with keep_spread, x' = x - mu_d + mu*_d. The change per frame (the third block)
// follows the spread. Fails on statistics of another size or features of another length.
Status move_posture_statistics(PoseFeatures& features, const std::vector<float>& own, const std::vector<float>& target,
                               bool keep_spread = false);

}  // namespace fs
