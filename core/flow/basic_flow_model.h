// BasicFlowModel<T>: the flow of flow_model.h templated on the scalar type. FlowModel is
// BasicFlowModel<float> behind a pimpl; the double instance exists for gradient checks.
//
// Memory: activations live in per-thread workspaces that only grow, so repeated calls of
// the same size do not allocate. A chunk keeps the conditioner activations of all K steps
// for the backward pass when they fit in store_budget_bytes, else it keeps one step's and
// recomputes each step's conditioner forward during backward (same numbers, ~1/3 more work).
// Calls on one model are not thread-safe (the workspaces are shared), const ones included.
//
// Preconditions, asserted in debug builds (FlowModel checks them and returns Errors):
// batches have batch >= 1 and frames > tau with non-null poses and controls; encode's
// frames > tau; synthesize's Tn >= 0; outputs are non-null and sized as stated.
#pragma once

#include "core/common/thread_pool.h"
#include "core/flow/conditioner.h"
#include "core/flow/flow_config.h"
#include "core/flow/synthesis_options.h"

#include <memory>
#include <string>
#include <vector>

namespace fs::flow {

template <class T>
struct BasicWindowBatch {
    int batch = 0;
    int frames = 0;
    const T* poses = nullptr;     // batch x frames x 63
    const T* controls = nullptr;  // batch x frames x 3
    int64_t first_position = 0;   // wen2021: position of each window's first predicted frame
};

template <class T>
class BasicFlowModel {
public:
    static Result<BasicFlowModel> create(const FlowConfig& config, uint64_t seed);
    BasicFlowModel(BasicFlowModel&&) noexcept;
    BasicFlowModel& operator=(BasicFlowModel&&) noexcept;
    ~BasicFlowModel();

    const FlowConfig& config() const;
    int64_t num_trainable() const;
    std::vector<ParamT<T>*> parameters();
    ParamT<T>* find(const std::string& name);
    void parameters_changed();
    void zero_grad();

    void data_init(const BasicWindowBatch<T>& batch);
    bool initialized() const;

    // Mean -log p over the predicted frames (nats/frame); optionally adds its gradient.
    double nll(const BasicWindowBatch<T>& batch, bool accumulate_grad);

    // Teacher-forced f for every predicted frame of every window: z (rows x 63) and
    // log-det per frame; rows = batch * (frames - tau), window-major. wen2021: each window
    // is one causal sequence (positions 0..frames-tau-1, band W).
    void forward_rows(const BasicWindowBatch<T>& batch, T* z, double* logdet) const;
    // Exact inverse with the same teacher-forced context: z (rows x 63) -> x (rows x 63).
    void inverse_rows(const BasicWindowBatch<T>& batch, const T* z, T* x) const;

    void encode(const T* poses, const T* controls, int frames, T* z, T* log_p) const;
    void synthesize(const T* z, int Tn, const T* init_poses, const T* controls, T* poses_out) const;
    // wen2021: recompute every coupling over all earlier steps (O(T^2)): the reference the
    // key/value cache is tested against. compact/baseline: same as synthesize().
    void synthesize_uncached(const T* z, int Tn, const T* init_poses, const T* controls, T* poses_out) const;

    void set_thread_pool(ThreadPool* pool);
    ThreadPool* thread_pool() const;
    // How synthesize() runs (synthesis_options.h); unchecked here (FlowModel::set_synthesis
    // checks): bf16 where it cannot run packs fp32. last_synthesis(): what the last call ran.
    void set_synthesis(const SynthesisOptions& options);
    // The precision of the batched products (nll and its gradient, encode; precision.h);
    // unchecked here (FlowModel::set_batched_precision checks).
    void set_batched_precision(Precision precision);
    SynthesisReport last_synthesis() const;
    void set_store_budget_bytes(size_t bytes);
    // Whether the last gradient pass recomputed the conditioner forwards (over budget).
    bool last_backward_recomputed() const;

    // Forward FLOPs per predicted frame (multiply-add = 2) for the given window length.
    double flops_per_frame(int frames) const;

    struct Impl;

private:
    explicit BasicFlowModel(std::unique_ptr<Impl> impl);
    std::unique_ptr<Impl> impl_;
};

extern template class BasicFlowModel<float>;
extern template class BasicFlowModel<double>;

}  // namespace fs::flow
