// Configuration of a flow model: data, not code branches. Stored as JSON in model files.
//
// The named configurations are those of ../shared/spec/reference-model.md ("wen2021",
// "compact") plus the paper's Table 1 rows: "baseline" (an MLP conditioner on [a'; flattened
// context], no autoregressive conditioner) and "lstm" (MoGlow's recurrent coupling).
#pragma once

#include "core/common/error.h"
#include "core/common/feature_layout.h"

#include <nlohmann/json.hpp>

#include <optional>
#include <string>

namespace fs::flow {

// The coupling's split of the pose: a' = its first 31 numbers conditions the affine map
// of a'' = the last 32.
constexpr int kDA = 31;
// Widths that follow from the context tau (frames), one definition each:
// the flattened context [x_{t-tau..t-1}; c_{t-tau..t}] that wen2021 and baseline read
// (663 at tau 10),
constexpr int cond_width(int tau) { return tau * kPoseDim + (tau + 1) * kControlDim; }
// and wen2021's token [a'; flattened context], its d_model (no input projection; 694 at tau 10).
constexpr int wen2021_width(int tau) { return kDA + cond_width(tau); }

enum class ConditionerKind {
    compact,    // Transformer over tau + 1 tokens: tau context frames and the query [a'; c_t]
    wen2021,    // the paper's: causal Transformer over a window's predicted frames (band W)
    baseline,   // MLP on [a'; flattened context]
    lstm,       // LSTM over the tau context frames, its last hidden state and [a'; c_t] into an MLP head
};
// The JSON spelling: "compact" | "wen2021" | "baseline" | "lstm"; nullopt for anything else.
std::optional<ConditionerKind> parse_conditioner(const std::string& name);

struct FlowConfig {
    std::string name = "compact";        // free text
    // The conditioner's JSON spelling, one that parse_conditioner() accepts (from_json and
    // named() check it); kind() is its parsed form.
    std::string conditioner = "compact";
    int steps = 16;                      // K flow steps
    // tau: frames of pose history each predicted frame is conditioned on, 1..kMaxContextFrames
    // (JSON "context"; absent in older files: the default). Fixes the conditioner's shapes.
    int context = kDefaultContextFrames;
    int d_model = 64;                    // lstm: the LSTM's hidden size; wen2021: wen2021_width(context)
    int heads = 4;
    int layers = 2;                      // lstm: 1 (one LSTM layer)
    int d_ff = 128;                      // feed-forward width (baseline: hidden width; lstm: the head's hidden width)
    int window = 22;                     // wen2021: attention band W (= predicted frames per training window)
    // wen2021: the absolute positions (sinusoidal PE) the model is trained on and used at.
    // Each training step's windows start at a position drawn uniformly from
    // [0, positions - predicted frames], so encode and synthesis of a clip longer than one
    // window stay on positions the model has seen; they take positions modulo `positions`.
    // 0: every window starts at 0 (the reference's training), and positions beyond the
    // window are ones the model never saw: its NLL then grows with clip length.
    int positions = 0;

    // Training defaults (the spec's), used by core/train unless overridden.
    int batch = 256;                     // frames (compact, baseline) or windows (wen2021)
    int train_frames = 11;               // frames per training sample: context + predicted (row models: context + 1)
    double lr = 1e-3;
    int warmup_steps = 0;                // Noam warm-up; 0 = constant lr
    double clip_value = 0;               // 0 = off
    double clip_norm = 0;                // 0 = off

    ConditionerKind kind() const;

    // What callers ask instead of comparing conditioner names:
    // A window (or an encoded clip) is one causal sequence whose predicted frames attend
    // to earlier predicted frames (wen2021), not independent rows of tau + 1 frames.
    bool causal_sequences() const { return kind() == ConditionerKind::wen2021; }
    // Frames of one training sample: context + predicted (one for the row models).
    int frames_per_sample() const { return causal_sequences() ? train_frames : context + 1; }
    // Whether synthesizing a long clip in chunks (each seeded with the previous chunk's
    // last tau poses) is the same computation as one call: when every frame sees only its
    // tau frames of context.
    bool synthesis_chunkable() const { return !causal_sequences(); }

    // This configuration with `frames` of context, checked as from_json checks a file:
    // train_frames keeps its predicted frames (train_frames - context) and wen2021's
    // d_model follows. The way to change the context of a configuration in code.
    Result<FlowConfig> with_context(int frames) const;

    nlohmann::json to_json() const;
    // Keys absent take the named configuration's values; a "context" without
    // "train_frames" shifts train_frames with it (the same predicted frames per sample).
    static Result<FlowConfig> from_json(const nlohmann::json& j);
    // "compact", "wen2021", "baseline", "lstm", or a path to a JSON file.
    static Result<FlowConfig> named(const std::string& name_or_path);
    // What a training starts from (train --config NAME --context N, the editor's Model
    // panel): named(name_or_path) with `context` frames, or its own context when 0.
    static Result<FlowConfig> named(const std::string& name_or_path, int context);
};

}  // namespace fs::flow
