// Adam (Kingma & Ba), exactly as torch.optim.Adam without weight decay or amsgrad:
//   m = b1 m + (1 - b1) g,  v = b2 v + (1 - b2) g^2,
//   p -= lr / (1 - b1^t) * m / (sqrt(v) / sqrt(1 - b2^t) + eps).
// Moments are float32 like the parameters; bias corrections in double.
// Only trainable parameters (Parameter::trainable) are updated.
//
// wen2021's 85 M parameters make the update and the clipping passes over a few hundred MB,
// bound by memory bandwidth, so they split over a pool when given one. The update is per
// element, and the norm sums fixed blocks (kBlock elements of one parameter) in block
// order, so neither depends on the thread count.
#pragma once

#include "core/common/thread_pool.h"
#include "core/flow/flow_model.h"

#include <cstdint>
#include <vector>

namespace fs::train {

struct AdamOptions {
    double beta1 = 0.9;
    double beta2 = 0.999;
    double eps = 1e-8;
};

class Adam {
public:
    Adam() = default;
    explicit Adam(std::vector<flow::Parameter*> params, AdamOptions options = {});

    // One update with learning rate `lr` from each parameter's grad (pool: optional).
    void step(double lr, ThreadPool* pool = nullptr);

    int64_t steps() const { return t_; }
    const AdamOptions& options() const { return opt_; }
    const std::vector<flow::Parameter*>& params() const { return params_; }

    // State for checkpoints: one (m, v) pair per trainable parameter, in params() order.
    std::vector<std::vector<float>> m, v;
    void set_steps(int64_t t) { t_ = t; }

private:
    std::vector<flow::Parameter*> params_;   // trainable only
    AdamOptions opt_;
    int64_t t_ = 0;
};

// Gradient clipping as torch.nn.utils: first every grad element into [-clip_value,
// clip_value] (0 = off), then the global L2 norm to at most clip_norm (0 = off; scale
// clip_norm / (norm + 1e-6) when larger). Returns the global L2 norm after the value
// clipping and before the norm clipping (what torch's clip_grad_norm_ returns); NaN or
// Inf when a gradient is not finite (the grads are then left as they are).
double clip_gradients(const std::vector<flow::Parameter*>& params, double clip_value, double clip_norm,
                      ThreadPool* pool = nullptr);

// Global L2 norm of the trainable grads (double accumulation, per block, blocks in order).
double grad_norm(const std::vector<flow::Parameter*>& params, ThreadPool* pool = nullptr);

}  // namespace fs::train
