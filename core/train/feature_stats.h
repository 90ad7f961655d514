// Between the dataset's Standardization (core/features) and the model file's FeatureStats
// (core/flow, which must not depend on features): the same numbers, two structs.
#pragma once

#include "core/features/dataset.h"
#include "core/flow/model_file.h"

#include <vector>

namespace fs::train {

flow::FeatureStats to_feature_stats(const Standardization& s);
Standardization to_standardization(const flow::FeatureStats& s);

// Data standardized with `from` re-expressed in the standardization `to`:
// x' = ((x * from.std + from.mean) - to.mean) / to.std, per channel, in place.
// poses: frames x 63, controls: frames x 3.
void restandardize(std::vector<float>& poses, std::vector<float>& controls, const Standardization& from,
                   const flow::FeatureStats& to);

// Stable fingerprint of a dataset's arrays (FNV-1a 64 over clip layout, split,
// statistics and values):
// a checkpoint refuses to resume on different data.
uint64_t data_fingerprint(const Dataset& data);

}  // namespace fs::train
