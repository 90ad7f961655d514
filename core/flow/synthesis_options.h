// How batch-1 synthesis runs: a setting of the process (the CLI's --precision), never part
// of a model or stored in model files.
//
// precision: the weights of the matrix products in the fast synthesis paths. fp32 (the
// default, what the golden tests pin) or bf16: weights rounded to bfloat16 once when they
// are packed, the activation vector rounded per product, float32 accumulation
// (_mm512_dpbf16_ps); LayerNorm, softmax, residuals and the flow's own layers stay float32.
// bf16 needs AVX512_BF16 (isa.h: bf16_available()); FlowModel::set_synthesis refuses it
// elsewhere, and for configurations without a bf16 path.
// fast: false runs the generic kernels (Eigen products), the reference the fast paths are
// tested and benchmarked against.
#pragma once

#include "core/flow/precision.h"

#include <cstdint>
#include <string>

namespace fs::flow {

struct SynthesisOptions {
    Precision precision = Precision::fp32;
    bool fast = true;
};

// How the frames were split over the cores: the team's threads, and the frame from which
// thread 0 went on alone because the team's barrier had to sleep (a busy machine; -1: it
// never did). Paths without a frame split report one thread.
struct SynthesisTeam {
    int threads = 1;
    int alone_from = -1;
};
// What the last synthesize() call ran, for benchmarks: the products' kernels (e.g.
// "gemv-bf16-avx512bf16", "gemv-fp32-avx512", "rows-fp32-avx512", "eigen"), the bytes of
// matrix-product weights one frame reads (0 where not counted) and the team.
struct SynthesisReport {
    std::string kernels;
    int64_t weight_bytes_per_frame = 0;
    SynthesisTeam team;
};

}  // namespace fs::flow
