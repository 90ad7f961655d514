// Style transfer with a trained flow (../shared/spec/reference-model.md, "Style transfer").
//
//   1. encode_style: the style clip S's canonical features, standardized with the MODEL's
//      statistics; z_t = f(x^S_t | x^S_{t-10..t-1}, c^S_{t-10..t}) for every frame t >= tau
//      of S (FlowModel::encode): (N_S - tau) x 63 latents and log p per frame.
//   2. synthesize_content: frame by frame for the content clip C,
//      x_t = f^-1(z_t | previously generated x, control c^C), t = tau..N_C-1, with z_t
//      taken from S (index (t - tau) mod (N_S - tau): cycled when S is shorter). The first
//      tau frames are C's own (standardized) poses, or zero (the training mean pose) with
//      zero_init, mixed towards S's first tau poses by TransferOptions::style_start.
//      Optional edit of the latents before synthesis (LatentEdit).
//      Which latents drive synthesis (TransferOptions::latents, ::strength):
//        sequence   z^S_t, S's own sequence (the paper's transfer);
//        statistics C's own latents z^C_t (C encoded with its own context and controls)
//                   re-normalised per dimension to S's per-clip latent mean and spread:
//                   z_t = mu_S + sigma_S * (z^C_t - mu_C) / sigma_C, which keeps C's timing
//                   (its gait phase) and gives it S's latent statistics;
//        sampled    z_t ~ N(mu_S, sigma_S^2) per dimension, seeded (TransferOptions::seed);
//      then z_t <- (1 - alpha) z^C_t + alpha z_t (alpha = strength: 0 gives C's own latents,
//      whose synthesis reproduces C; 1 the chosen style latents), then the LatentEdit.
//      The poses are un-standardized and put in the world with C's root trajectory: C's
//      raw controls and start state (features_to_world).
// Result: 21 canonical joints' world positions, metres, Y up, 30 fps, one frame per frame
// of C (at 30 fps), carrying C's mapping and units so export restores C's units and axes.
//
// Threads: FlowModel calls are not thread-safe; one model must be used by one transfer at
// a time. progress / cancel are polled from other threads (the GUI's worker pattern).
#pragma once

#include "core/common/error.h"
#include "core/features/pose_features.h"
#include "core/flow/model_file.h"
#include "core/rig/canonical_motion.h"

#include <atomic>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace fs::style {

// The latents of a style clip.
struct StyleEncoding {
    int frames = 0;                 // L = N_S - tau latent frames
    std::vector<float> z;           // L x 63, standard normal if the clip is "typical"
    std::vector<float> log_p;       // L: log p(x_t | context), nats per frame
    double nll_per_dim = 0;         // -mean(log_p) / 63
    std::vector<float> mean;        // 63: per-dimension mean of z over the frames
    std::vector<float> spread;      // 63: per-dimension population std of z over the frames
    std::vector<float> context;     // tau x 63: S's first tau poses, standardized (style_start)
};

// Fills enc.mean / enc.spread from enc.z (frames >= 1).
void set_latent_statistics(StyleEncoding& enc);

// Applied to every latent before synthesis, per dimension d:
//   z'_d = temperature * scale_d * z_d + offset_d
// (empty offset / scale = 0 / 1). Sliders move offset; temperature < 1 calms the motion.
struct LatentEdit {
    std::vector<float> offset;      // empty or 63
    std::vector<float> scale;       // empty or 63
    float temperature = 1.0f;
    bool identity() const { return offset.empty() && scale.empty() && temperature == 1.0f; }
};

enum class LatentSource { sequence, statistics, sampled };   // see the header comment
// "sequence" / "statistics" / "sampled" (the command line's --latents); false for another name.
bool latent_source_from_name(const std::string& name, LatentSource& out);

struct TransferOptions {
    bool zero_init = false;         // first tau frames = 0 (mean pose) instead of C's own
    // In [0, 1]: the first tau frames are (1 - w) x (C's own poses, or 0 with zero_init)
    // + w x S's first tau poses (StyleEncoding::context), w = style_start x min(strength, 1),
    // so strength 0 keeps C's own start as well as its latents. 1 = start from S: most of a
    // style lives in the context, not the latents (bench/results/style-start.md).
    float style_start = 0.0f;
    LatentSource latents = LatentSource::sequence;
    float strength = 1.0f;          // alpha in [0, 2]: 0 = C's own latents, 1 = the style's (> 1 extrapolates)
    uint64_t seed = 0;              // LatentSource::sampled's draws (core/common/rng.h)
    LatentEdit edit;
    // C's own encoding (encode_style of the content clip) when the caller already has it:
    // the statistics mode and strength != 1 need C's latents, and this skips encoding C
    // again (the GUI caches encodings per clip). Null: C is encoded here. Must be C's: its
    // frame count is checked, its values are not.
    const StyleEncoding* content_encoding = nullptr;
    // The model C's own latents are encoded with when content_encoding is null (null: the
    // synthesis model). A transfer on a model adapted to S passes the unadapted one: C's
    // latents under its own style (under the adapted model they would only reproduce C).
    const flow::FlowModel* content_model = nullptr;
    // Polled during synthesis: progress in [0, 1] written, cancel read (may be null).
    std::atomic<float>* progress = nullptr;
    const std::atomic<bool>* cancel = nullptr;
    int chunk_frames = 16;          // frames per synthesize() call between progress updates
    // Partial output (the GUI's progressive Result viewport): called on the synthesizing
    // thread after every chunk with the frames finished so far, frames [0, ready) of the
    // result's motion (world positions, bit-identical to those frames of the final
    // StyleResult::motion: the root trajectory is integrated causally). Null: no calls.
    // Costs one features_to_world of `ready` frames per chunk.
    std::function<void(const CanonicalMotion& partial)> on_frames;
};

struct StyleResult {
    CanonicalMotion motion;         // N_C frames x 21, metres, Y up, 30 fps; C's mapping/units
    PoseFeatures features;          // un-standardized synthesized poses + C's controls/start
    std::vector<float> poses_std;   // N_C x 63, the synthesized poses, standardized units
    int style_frames_used = 0;      // distinct latent frames used (min(L, N_C - tau))
    bool cycled = false;            // the style's latents were reused (L < N_C - tau)
    double seconds = 0;             // wall clock of synthesis
};

// Fails when S has <= tau frames (nothing to encode) or the stats are malformed. The
// clip's file is not known here: callers name it.
Result<StyleEncoding> encode_style(const flow::FlowModel& model, const Standardization& stats,
                                   const CanonicalMotion& style);

// Whether synthesis with these options uses C's own latents (the statistics mode, or a
// strength other than 1): then TransferOptions::content_encoding saves encoding C.
bool needs_content_latents(const TransferOptions& options);

// Fails when C has <= tau frames, the encoding is empty or an edit has the wrong size;
// returns a cancelled Error (Error::cancelled()) when options.cancel was set.
Result<StyleResult> synthesize_content(const flow::FlowModel& model, const Standardization& stats,
                                       const StyleEncoding& style, const CanonicalMotion& content,
                                       const TransferOptions& options = {});

// encode_style + synthesize_content.
Result<StyleResult> transfer_style(const flow::FlowModel& model, const Standardization& stats,
                                   const CanonicalMotion& style, const CanonicalMotion& content,
                                   const TransferOptions& options = {});

// L latent frames drawn from N(0, temperature^2 I) (a random style), reproducible by seed
// on every platform (fs::Rng's normal()).
StyleEncoding sample_latents(int frames, uint64_t seed, float temperature = 1.0f);

// A weighted blend of style encodings: weights >= 0 with a positive sum, normalised to sum
// 1; L = the longest encoding's frames, each encoding cycled to it; per frame
// z_t = sum_i w_i z^i_(t mod L_i) (and log p likewise); mean / spread are the weighted sums
// of the encodings' own (the latent-statistics and sampled modes blend statistics, not
// frames). One style of weight 1 gives that style's encoding exactly. Fails on an empty
// list, mismatched sizes, an empty encoding or bad weights.
Result<StyleEncoding> blend_styles(const std::vector<StyleEncoding>& styles, const std::vector<float>& weights);

// log p of a motion under the model: the clip encoded like a style clip (encode_style),
// returned as NLL nats per dimension (the naturalness figure of an output).
Result<double> motion_nll_per_dim(const flow::FlowModel& model, const Standardization& stats, const CanonicalMotion& motion);

}  // namespace fs::style
