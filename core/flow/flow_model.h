// The stylized-motion flow: K steps of (ActNorm, LU invertible linear, affine coupling)
// with a Transformer (or MLP) conditioner, standard normal base. Exact log-likelihood,
// exact inverse, autoregressive synthesis.
//
// Shapes (row-major, batch first, all standardized feature units):
//   pose x_t (63), control c_t (3), context tau = context() frames (the config's; 10 in
//   every named configuration, core/common/feature_layout.h).
//   A WindowBatch is B windows of N consecutive frames; frames tau..N-1 are predicted,
//   each conditioned on x_{t-tau..t-1} and c_{t-tau..t}. compact/baseline training uses
//   N = tau + 1 (one predicted frame per sample); wen2021 uses N = train_frames (32 at
//   tau 10: 22 predicted frames, causal attention over them).
// Parameter names are the peer's state_dict names (../shared/bench/peer_torch/model.py),
// so golden sets and peer checkpoints load by name.
#pragma once

#include "core/common/error.h"
#include "core/flow/flow_config.h"
#include "core/flow/synthesis_options.h"

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace fs {
class ThreadPool;
}

namespace fs::flow {

template <class T>
class BasicFlowModel;

struct Parameter {
    std::string name;                 // e.g. "steps.3.coupling.T.head.weight"
    std::vector<int64_t> shape;       // as the peer stores it (Linear weight: out x in)
    std::vector<float> value;
    std::vector<float> grad;          // same size as value; empty for buffers (trainable == false)
    bool trainable = true;
};

struct WindowBatch {
    int batch = 0;                    // B windows
    int frames = 0;                   // N frames per window (> tau)
    const float* poses = nullptr;     // B x N x 63
    const float* controls = nullptr;  // B x N x 3
    // wen2021: the absolute position of every window's first predicted frame (its PE;
    // FlowConfig::positions). The other conditioners ignore it.
    int64_t first_position = 0;
};

class FlowModel {
public:
    static Result<FlowModel> create(const FlowConfig& config, uint64_t seed);
    // A model with this one's configuration and every tensor (buffers included) copied;
    // the thread pool and the synthesis / precision settings are the defaults. Gradients
    // start at zero. Why: fine-tuning a copy (core/style/style_adaptation.h) leaves the
    // caller's model as it is.
    Result<FlowModel> clone() const;
    FlowModel(FlowModel&&) noexcept;
    FlowModel& operator=(FlowModel&&) noexcept;
    ~FlowModel();

    const FlowConfig& config() const;
    // tau, the frames of context every predicted frame is conditioned on (config().context).
    int context() const;
    int64_t num_trainable() const;

    // Stable order; pointers stay valid for the model's lifetime. After writing values
    // (optimiser step, loading a file) call parameters_changed() so derived weights
    // (LU products, inverses, the packed synthesis weights) are rebuilt.
    std::vector<Parameter*> parameters();
    std::vector<const Parameter*> parameters() const;   // the same tensors, read-only
    Parameter* find(const std::string& name);
    void parameters_changed();
    void zero_grad();

    // Error contract: data_init, encode and synthesize check their sizes and pointers and
    // return an Error naming the problem. nll, called once per training step, has a
    // precondition instead (batch >= 1, frames > tau, non-null poses and controls), which
    // a debug build asserts; a release build returns NaN for a batch that breaks it.

    // ActNorm data-dependent initialisation on this batch (zero mean, unit variance per
    // channel at every step's input). Marks the model initialised.
    Status data_init(const WindowBatch& batch);
    bool initialized() const;

    // Mean over all predicted frames of -log p(x_t | context), nats per frame. With
    // accumulate_grad, adds d(mean)/d(parameter) into each Parameter::grad.
    double nll(const WindowBatch& batch, bool accumulate_grad);

    // One clip of N > tau frames -> z ((N - tau) x 63) and log p per predicted frame
    // (N - tau; log_p may be null); wen2021 runs the clip as one causal sequence with the
    // window band.
    Status encode(const float* poses, const float* controls, int frames, float* z, float* log_p) const;

    // Autoregressive: T >= 0 latents, tau initial poses, (tau + T) controls ->
    // (tau + T) poses (the first tau are init_poses). wen2021 keeps a key/value cache.
    Status synthesize(const float* z, int T, const float* init_poses, const float* controls, float* poses_out) const;

    // Threads used by the batched kernels (deterministic for a given count).
    void set_thread_pool(ThreadPool* pool);
    ThreadPool* thread_pool() const;

    // How synthesize() runs (synthesis_options.h; a setting, not stored in model files).
    // Refuses bf16 where it cannot run (isa.h: bf16_unavailable_reason()) and for the
    // configurations without a bf16 path (all but wen2021), and changes nothing then.
    Status set_synthesis(const SynthesisOptions& options);
    // The arithmetic of the batched products: nll (training, its gradient) and encode;
    // synthesis has set_synthesis. bf16 is refused, with the reason, where it cannot run and
    // for the configurations without a bf16 path (all but wen2021).
    Status set_batched_precision(Precision precision);

    // The implementation (basic_flow_model.h): batched forward_rows / inverse_rows,
    // flops_per_frame, synthesize_uncached, the store budget.
    BasicFlowModel<float>& basic();
    const BasicFlowModel<float>& basic() const;

private:
    Status check_precision(Precision precision, const std::string& what) const;
    struct Impl;
    explicit FlowModel(std::unique_ptr<Impl> impl);
    std::unique_ptr<Impl> impl_;
};

}  // namespace fs::flow
