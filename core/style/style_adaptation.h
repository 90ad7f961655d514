// Style adaptation: a copy of the flow fine-tuned by maximum likelihood on the style clip S
// alone, so that its p(x_t | previous poses, controls) becomes S's.
//
// Why: in an autoregressive flow the style is explained by the history, so S's latents
// z_t are innovations that carry little of it, and a style started from S's poses fades
// as C's controls pull the gait back to the library's average (bench/results/
// style-decay.md). Fine-tuning puts the style into the conditional itself, which then
// carries it under C's controls. It does so within S's content type: a model adapted to a
// walk walks on a run's controls (bench/results/style-adaptation.md). It is unsupervised,
// as the paper's training: S's own frames, no labels, the same loss.
//
// The loss is the training loss (FlowModel::nll) on windows of S drawn uniformly with
// replacement (compact / baseline / lstm: tau + 1 frames; wen2021: train_frames, at a
// position drawn as in training), clipped as the configuration clips, Adam at a constant
// rate. Seeded: the same inputs give the same weights at the same thread count.
//
// Cost: steps x batch predicted frames of training: for compact, kRecommendedAdaptSteps x
// 64 windows took 14.5 s on one thread and 8.4 s on two (measured 2026-12-22).
#pragma once

#include "core/common/error.h"
#include "core/common/standardization.h"
#include "core/flow/flow_model.h"
#include "core/rig/canonical_motion.h"

#include <atomic>
#include <cstdint>
#include <string>
#include <vector>

namespace fs::style {

// Which tensors adaptation may change. biases: every bias vector, LayerNorm gain and
// ActNorm offset and log-scale ("BitFit"): shifts of what each layer computes, without
// the weights that tie a pose to its history and controls (a smaller change; measured, it
// keeps more of C's gait and carries far less style).
enum class AdaptedTensors { all, biases };
// "all" / "biases" (the command line's --adapt-tensors); false for another name.
bool adapted_tensors_from_name(const std::string& name, AdaptedTensors& out);
// Whether a tensor of this name is in the set.
bool is_adapted(const std::string& tensor_name, AdaptedTensors which);

// What `flowstyle-cli transfer` and the editor adapt with unless told otherwise: the
// measured best of bench/results/style-adaptation.md (with C's own start, temperature 0.7).
constexpr int kRecommendedAdaptSteps = 300;
// The most steps a front end accepts (the CLI's --adapt-steps, the editor's option and
// script). Not a practical bound: 300 steps take about 17 s on this project's 2 cores, so
// 2^20 would take some 16 hours.
constexpr int kMaxAdaptSteps = 1 << 20;
// The latent temperature measured best with it (the transfer's and the editor's default,
// and the neutral reference's synthesis, AdaptOptions::neutral_reference).
constexpr float kRecommendedTemperature = 0.7f;

struct AdaptOptions {
    int steps = 0;          // Adam steps; 0 = no adaptation
    int batch = 64;         // windows a step
    double lr = 3e-4;       // constant
    uint64_t seed = 0;      // window draws
    AdaptedTensors tensors = AdaptedTensors::all;
    // Adapt on S and S mirrored left to right (mirror_left_right), windows drawn from both:
    // a style is mostly symmetric, its turning is not, so a right-turning S should not teach
    // the model to lean right whatever C's controls say (measured: no gain, off by default).
    bool mirror = false;
    // Low-rank adaptation (LoRA, Hu et al. 2021): every weight matrix (out x in) changes
    // only by B x A, B out x rank (starting at 0), A rank x in (random); vectors change in
    // full. Why: a change of few directions should learn S's style and forget less of how
    // the base model follows C's controls. 0: every tensor changes in full. A matrix
    // with min(out, in) <= rank changes in full. Measured (rank 8, bench/results/
    // style-adaptation.md, stop 22): far less style, as much gait lost; off by default.
    int rank = 0;
    // Task arithmetic against a neutral reference (after Ilharco et al. 2023, "Editing
    // models with task arithmetic"): also adapt the base model, with the same options, on
    // N = the base model's own rendition of S's motion (S's latents and controls from the
    // mean-pose start, temperature kRecommendedTemperature: S's content in the library's
    // average style), and return
    //   adapted_S - neutral_reference x (adapted_N - base).
    // Why: fine-tuning on a walk teaches the model to walk whatever the controls say as
    // well as S's style; N shares the first and lacks the second, so the difference keeps
    // the style and cancels S's content. 0: off; twice the cost. Measured (same table):
    // at 1 it breaks the model (jitter 2x), at 0.25 it keeps the gait and loses style
    // across content types; off by default.
    float neutral_reference = 0.0f;
    bool active() const { return steps > 0; }
    // progress in [0, 1] written, cancel read (both may be null), polled every step.
    std::atomic<float>* progress = nullptr;
    const std::atomic<bool>* cancel = nullptr;
};

// Fails when the options are out of range (steps < 0, batch < 1, lr not finite and > 0, rank < 0,
// neutral_reference not in [0, 2]),
// when the clip has too few frames for one window or its features are not finite, or when
// every step's loss was non-finite; returns Error::cancelled() when cancelled. The copy
// uses `base`'s thread pool. The clip is not named in errors (the caller knows its file).
Result<flow::FlowModel> adapt_to_style(const flow::FlowModel& base, const Standardization& stats,
                                       const CanonicalMotion& style, const AdaptOptions& options);

// Blends and the style strength, in weight space: every trainable tensor of `out` set to
//   base + alpha x sum_i w_i (adapted_i - base),   w = weights / sum(weights),
// (buffers copied from base). A model of weight 1 (the others 0) at alpha 1 gives it
// exactly, alpha 0 the base model exactly, so strength 0 still synthesizes C with C's own
// latents; > 1 extrapolates (TransferOptions::strength's range, [0, 2]). Why not adapt on
// the blend's clips together: then every move of a blend weight (the GUI's map) would
// fine-tune again, while this costs one pass over the weights. `out` is a model of the same
// configuration (a clone of base, or one of the adapted models itself). Fails on an empty
// list, mismatched sizes or configurations, or bad weights or alpha.
Status combine_adaptations(const flow::FlowModel& base, const std::vector<const flow::FlowModel*>& adapted,
                           const std::vector<float>& weights, float alpha, flow::FlowModel& out);

}  // namespace fs::style
