// A library's style space: its clips' style codes (core/style/style_code.h) with what
// their root motion explains taken out. The latent sliders (PCA) work on these, and the map
// (t-SNE) and the eval's silhouette too where the model has no style metric (with one, they
// use core/style/style_metric.h, which starts from this removal); one clip's own code stays
// style_code's.
//
// Why. A code is the mean and spread of the clip's neutral-context latents, and what the
// root does (walk forward, run, turn) moves those more than the style does: on the 83
// held-out Bandai locomotion clips the shipped model's codes separate styles with a
// silhouette of 0.12 over all four content types, but 0.30-0.52 within each. Across the
// library the part of every code dimension that is linear in the clip's mean forward
// speed and mean turning rate is mostly content. Removing it lifts the silhouette to 0.20
// with the within-type figures unchanged (bench/results/style_space.md). The sideways
// speed is not taken out: doing so too lowered the run clips' own figure (0.46 -> 0.38).
//
// The fit, per code dimension d over the library's n clips: least squares of c_d on the
// centred regressors (forward - mean, turning - mean), each column scaled to unit spread
// (a column without spread is dropped), then c_d minus that fit. Unsupervised: only the
// clips' own controls, never a label. The library mean of every dimension is kept, so the
// spreads (dimensions 63..125) stay positive on average (the sliders divide by them).
#pragma once

#include "core/common/error.h"
#include "core/rig/canonical_motion.h"

#include <vector>

namespace fs::style {

// Fewer clips than this: too few to fit the two slopes and see what is left.
constexpr int kMinRootMotionClips = 4;

// What a clip's root does, from the controls the flow is conditioned on
// (core/features/pose_features.h): their mean over the clip's frames.
struct RootMotion {
    double forward_mps = 0;     // forward speed, m/s, in the facing frame
    double turning_radps = 0;   // yaw rate, rad/s, > 0 turning left
};

// All zeros for a clip with fewer than 2 complete frames (no velocity).
RootMotion root_motion(const CanonicalMotion& clip);
// The same from a clip's controls (PoseFeatures::controls, unstandardized, frames x 3).
RootMotion root_motion(const float* controls, int frames);

// codes: roots.size() rows of kStyleCodeDim floats, row-major. Fails when fewer than
// kMinRootMotionClips rows, the sizes disagree, or a value is not finite.
// apply_root_motion(fit_root_motion(codes, roots), codes, roots).
Result<std::vector<float>> remove_root_motion(const std::vector<float>& codes, const std::vector<RootMotion>& roots);

// The fit above, kept to apply to clips outside the library (core/style/style_metric.h).
struct RootMotionFit {
    double mean[2] = {0, 0};      // the library's mean forward speed (m/s) and turning (rad/s)
    double scale[2] = {0, 0};     // their spreads (population); 0: a column without spread, unused
    std::vector<double> slopes;   // 2 x kStyleCodeDim, row-major: code units per unit-spread regressor
};
// Fails as remove_root_motion does.
Result<RootMotionFit> fit_root_motion(const std::vector<float>& codes, const std::vector<RootMotion>& roots);
// Each row i of codes (roots.size() rows of kStyleCodeDim) minus
// sum_k (root_i[k] - mean[k]) / scale[k] * slopes[k]. The library mean stays.
std::vector<float> apply_root_motion(const RootMotionFit& fit, const std::vector<float>& codes, const std::vector<RootMotion>& roots);

// The library's style space as the map, the sliders and the eval's silhouette use it:
// remove_root_motion, or the codes as they are for a library of fewer than
// kMinRootMotionClips clips (a map of two or three clips still shows them). Fails as
// remove_root_motion does otherwise.
Result<std::vector<float>> library_style_space(const std::vector<float>& codes, const std::vector<RootMotion>& roots);

}  // namespace fs::style
