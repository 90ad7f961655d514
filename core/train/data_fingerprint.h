// Stable fingerprint of a dataset's arrays (FNV-1a 64 over clip layout, split,
// statistics and values): a checkpoint refuses to resume on different data.
#pragma once

#include "core/features/dataset.h"

#include <cstdint>

namespace fs::train {

uint64_t data_fingerprint(const Dataset& data);

}  // namespace fs::train
