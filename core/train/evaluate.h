// Held-out likelihood: the figure the spec reports and the peer's train.py prints.
//
// The mean over every frame with >= tau earlier frames in the chosen clips of
// -log p(x_t | x_{t-tau..t-1}, c_{t-tau..t}) / 63, in nats per dimension.
// compact, baseline: batched FlowModel::nll over windows of tau + 1 frames;
// wen2021: FlowModel::encode of each clip as one causal sequence (the window band).
#pragma once

#include "core/flow/flow_model.h"
#include "core/train/sampler.h"

#include <cstdint>
#include <limits>
#include <vector>

namespace fs::train {

struct NllResult {
    double nll_per_dim = std::numeric_limits<double>::quiet_NaN();
    int64_t frames = 0;   // predicted frames averaged over
    int clips = 0;        // clips that contributed (longer than tau)
};

// poses: rows x 63, controls: rows x 3 (standardized with the model's statistics).
// `batch` bounds the windows per nll call (memory).
NllResult mean_nll_per_dim(flow::FlowModel& model, const float* poses, const float* controls,
                           const std::vector<ClipRange>& clips, int batch = 1024);

}  // namespace fs::train
