// Inputs shared by several subcommands: codes files. (Numbers: the validators in
// app/cli/command.h; clips: fs::load_canonical in core/features/dataset.h; the shipped
// model: app/cli/default_model.h.)
// Every error names the file it is about.
#pragma once

#include "core/common/error.h"

#include <cstdint>
#include <string>
#include <vector>

namespace fs::cli {

// A codes file: a 2-D .npy of float32 (or float64), N >= min_rows rows of D >= 1 finite
// values, read as N x D float, row-major.
struct Codes {
    int rows = 0, dim = 0;
    std::vector<float> values;
};
Result<Codes> read_codes(const std::string& path, int min_rows);

}  // namespace fs::cli
