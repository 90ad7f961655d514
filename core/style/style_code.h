// The style code of a clip: one fixed-size vector per clip, computed from the flow's
// latents, that places the clip in the style space (the GUI's map and latent sliders,
// `flowstyle-cli embed`, the eval's silhouette).
//
// Which latents. encode_style (core/style/style_transfer.h) gives z_t = f(x_t | the clip's
// own previous tau poses, controls): what the flow could not predict from the clip's own
// past. The style is mostly in that past, so it is mostly explained away: codes made from
// these latents separate styles worse than plain posture statistics do. The code therefore
// uses the *neutral-context* latents of encode_neutral below:
//   z0_t = f(x_t | tau context poses all equal to the training mean pose (0 in the model's
//          standardized units), the clip's own controls c_{t-tau..t})
// for every frame t >= tau: each pose measured against what the model expects of an
// average past moving the same way, i.e. the pose whitened by the model given the motion
// of the root. (The same neutral start transfer uses with zero_init.)
//
// The code, per latent dimension d (63, the pose channels):
//   [0, 63)    mean_t z0_t[d]                    (the style's offset)
//   [63, 126)  std_t z0_t[d]  (population, /L)   (the style's spread)
// over the clip's L = N - tau latent frames, in latent units.
//
// Measured (bench/style_space/, rows in bench/results/style_space.md): silhouette by
// style label on the 83 held-out Bandai locomotion clips, the 20-minute compact
// model shipped until stop 21 (eval's style space, the same code: 0.117, CHI 9.13 for it,
// 0.120, CHI 9.95 for the 70-minute one shipped now, assets/models/README.md):
//   neutral-context z mean+std (this code)      0.120 (CHI 9.30)
//   own-context z mean+std (style_code of encode_style)   0.084 (CHI 6.36)
//   posture statistics (pose features' mean+std, metres)  0.097 (CHI 7.22)
// Adding the mean |z_t - z_{t-1}|, lag autocovariances, quantiles, the covariance or
// log p did not help (same table).
//
// Over a library of clips, what the clips' root motion explains is taken out of these codes
// before the map and sliders use them (core/style/style_space.h: 0.120 -> 0.204 on the
// same clips).
//
// Cost: one flow evaluation of tau + 1 frames per frame of the clip (about 1 ms per frame
// for the compact model on one core).
#pragma once

#include "core/common/error.h"
#include "core/flow/model_file.h"
#include "core/rig/canonical_motion.h"
#include "core/style/style_transfer.h"

#include <vector>

namespace fs::style {

constexpr int kStyleCodeDim = 126;
constexpr int kMinCodeFrames = 2;   // latent frames needed for a spread

// Per-dimension mean and spread (as above) of any latents: enc.frames >= 1 latent frames
// (spread 0 for one frame). Empty when the encoding is empty or malformed
// (z.size() != frames * 63).
std::vector<float> style_code(const StyleEncoding& enc);

// The neutral-context latents of every frame t >= tau (see above); log_p and nll_per_dim
// are those of the poses under that context. Fails when the clip has <= tau frames (at
// 30 fps), the statistics are malformed or the features are not finite. The clip's file
// is not known here: callers name it.
Result<StyleEncoding> encode_neutral(const flow::FlowModel& model, const Standardization& stats,
                                     const CanonicalMotion& clip);
// The same from a clip's features as the model reads them: poses n x 63 and controls n x 3,
// standardized with the model's statistics (a Dataset's rows, core/features/dataset.h).
// Fails when n <= tau or the encoding is not finite.
Result<StyleEncoding> encode_neutral_standardized(const flow::FlowModel& model, const float* poses, const float* controls, int n);

// The clip's style code: style_code(encode_neutral(clip)). Fails when the clip has fewer
// than tau + kMinCodeFrames frames at 30 fps (the message gives both counts) or the
// encoding fails.
Result<std::vector<float>> embed_clip(const flow::FlowModel& model, const Standardization& stats,
                                      const CanonicalMotion& clip);

}  // namespace fs::style
