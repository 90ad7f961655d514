// The likelihood of one clip under a model: how far inside the model's distribution a
// clip is (flowstyle-cli info). Same figure as the held-out NLL (evaluate.h): the mean
// over frames t >= tau of -log p(x_t | x_{t-tau..t-1}, c_{t-tau..t}) / 63, nats per
// dimension, with the clip's features standardized by the MODEL's statistics.
#pragma once

#include "core/common/error.h"
#include "core/flow/model_file.h"
#include "core/rig/canonical_motion.h"
#include "core/train/evaluate.h"

#include <string>

namespace fs::train {

// Fails, naming `path`, when the clip has no more than tau frames at 30 fps (nothing to
// predict) or the likelihood is not finite.
Result<NllResult> clip_nll_per_dim(flow::FlowModel& model, const Standardization& stats, const CanonicalMotion& clip,
                                   const std::string& path);

}  // namespace fs::train
