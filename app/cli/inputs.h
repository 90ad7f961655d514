// Inputs shared by several subcommands: BVH clips and codes files. (Numbers: the
// validators in app/cli/command.h; the shipped model: app/cli/default_model.h.)
// Every error names the file it is about.
#pragma once

#include "core/common/error.h"
#include "core/motion/bvh.h"
#include "core/rig/canonical_motion.h"

#include <cstdint>
#include <string>
#include <vector>

namespace fs::cli {

// Reader warnings on stderr, one line each ("flowstyle-cli: warning: FILE: ..."; a Clip's
// or a Dataset's): a MOTION block that ends before its Frames: count loads up to its last
// full frame, and the user must hear why the output is shorter than the file says.
void print_warnings(const std::vector<std::string>& warnings);

// fs::load_canonical (core/features/dataset.h) with the file's warnings printed; `keep`
// as there (the clip as read), or null.
Result<CanonicalMotion> load_clip(const std::string& path, Clip* keep = nullptr);

// A codes file: a 2-D .npy of float32 (or float64), N >= min_rows rows of D >= 1 finite
// values, read as N x D float, row-major.
struct Codes {
    int rows = 0, dim = 0;
    std::vector<float> values;
};
Result<Codes> read_codes(const std::string& path, int min_rows);

}  // namespace fs::cli
