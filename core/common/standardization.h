// Per-channel standardization of the canonical features (core/common/feature_layout.h):
// standardized = (raw - mean) / std. The one type the features compute over a training
// split, the model file stores, and training, style transfer and evaluation apply.
#pragma once

#include "core/common/error.h"
#include "core/common/feature_layout.h"

#include <cstdint>
#include <string>
#include <vector>

namespace fs {

struct Standardization {
    // Raw units: poses metres (facing frame), controls metres / radians per frame.
    std::vector<float> pose_mean, pose_std;         // kPoseDim each
    std::vector<float> control_mean, control_std;   // kControlDim each

    // In place over `frames` rows: poses frames x kPoseDim, controls frames x kControlDim;
    // either may be null (left alone). Assumes validate() passes.
    void standardize(float* poses, float* controls, int64_t frames) const;     // x <- (x - mean) / std
    void destandardize(float* poses, float* controls, int64_t frames) const;   // x <- x * std + mean

    // Sizes kPoseDim/kPoseDim/kControlDim/kControlDim, every value finite, every std > 0.
    // Errors name `path` (the file the numbers came from; empty when none).
    Status validate(const std::string& path = {}) const;
};

// Data standardized with `from` re-expressed in the standardization `to`, in place:
// x' = ((x * from.std + from.mean) - to.mean) / to.std per channel, in double so that a
// round trip through identical statistics is exact. poses: frames x kPoseDim, controls:
// frames x kControlDim.
void restandardize(std::vector<float>& poses, std::vector<float>& controls, const Standardization& from,
                   const Standardization& to);

}  // namespace fs
