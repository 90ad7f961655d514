// PackedGemv: a float Linear layer (y = W x + b, W stored out x in as PyTorch) laid out once
// for products with one row, in float32 or bfloat16 (SynthesisOptions::precision).
//
// Why: batch-1 wen2021 synthesis multiplies one token by 85 M weights per frame and reads
// each once, so its speed is the memory's read bandwidth. The layout puts each 32-column
// block of W^T in one contiguous run (in x 32 floats, or the bf16 pair order of
// bf16_kernels.h, half the bytes), so a thread's share of the columns is one sequential
// stream. fp32 blocks run on the row kernel (packed_linear.h: bias + sum over k in
// increasing k); bf16 on bf16_kernels.h's. Either way a column's bits do not depend on
// which thread computes it or how the blocks were split.
#pragma once

#include "core/flow/aligned_vector.h"
#include "core/flow/packed_linear_kernels.h"
#include "core/flow/synthesis_options.h"

#include <cstdint>

namespace fs::flow {

struct PackedGemv {
    static constexpr int kBlock = detail::kColBlock;   // 32 columns

    int in = 0, out = 0, blocks = 0;   // blocks = ceil(out / 32)
    Precision precision = Precision::fp32;
    AlignedVector<float> w32;          // fp32: blocks x in x 32 (on 2 MiB pages where large)
    AlignedVector<uint16_t> w16;       // bf16: blocks x ceil(in / 2) x 64
    AlignedVector<float> b;            // blocks x 32 (0 without bias and in the padding)

    // W: out x in (row-major), bias: out or null. Re-uses the buffers when called again.
    // bf16 rounds W with bf16_round (to nearest even). Row r of the result is W's row
    // row_of[r] where row_of is given (out entries), else row r.
    void pack(const float* W, const float* bias, int in_, int out_, Precision p, const int* row_of = nullptr);

    // y[32 b0 .. 32 b1) = (W x + b) on column blocks [b0, b1); y has blocks x 32 entries
    // (the padding columns get 0). fp32 reads x (in floats); bf16 reads xpairs, x as
    // bf16_pairs() gives it. bf16 only where bf16_available().
    void apply(float* y, const float* x, const uint32_t* xpairs, int b0, int b1) const;

    // Bytes of weights one full product reads (padding included; bias not).
    int64_t weight_bytes() const;
};

// float -> bfloat16 bits, round to nearest even, as vcvtne2ps2bf16: NaN stays (quiet) NaN,
// denormals become signed zero.
uint16_t bf16_round(float x);
float bf16_to_float(uint16_t h);
// x (K floats) -> (K + 1) / 2 bf16 pairs (bf16_kernels.h's layout) with the AVX512_BF16
// conversion. Only where bf16_available().
void bf16_pairs(uint32_t* xpairs, const float* x, int K);

}  // namespace fs::flow
