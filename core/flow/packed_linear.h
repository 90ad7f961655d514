// PackedLinear: a float Linear layer (y = x W^T + b, W stored out x in as PyTorch) with
// its weights transposed and padded once, for products with a handful of rows.
//
// Why: batch-1 synthesis multiplies 1 to 11 token rows by each weight matrix, 16 couplings
// a frame. A general GEMM re-packs the weight operand on every call, which at these sizes
// costs about as much as the arithmetic. Here W^T (in x out_pad, row-major, out_pad a
// multiple of 32) is laid out once and a register-blocked kernel (up to 6 or 12 rows x 32
// columns of accumulators) streams it; every output element is bias + sum over k in
// increasing k, whatever the row count, so splitting rows over threads gives the same bits.
#pragma once

#include "core/flow/aligned_vector.h"
#include "core/flow/packed_linear_kernels.h"

#include <Eigen/Core>

#include <cstdint>
#include <vector>

namespace fs::flow {

struct PackedLinear {
    int in = 0, out = 0, out_pad = 0;
    AlignedVector<float> wt;   // in x out_pad
    AlignedVector<float> b;    // out_pad (0 without bias)

    static constexpr int kColBlock = detail::kColBlock;

    // W: out x in (row-major), b: out or null. Re-uses the buffers when called again.
    void pack(const float* W, const float* bias, int in_, int out_);

    // y (M x out_pad, row stride ldy >= out_pad) = x (M x in, stride ldx) W^T + b.
    // Columns out..out_pad-1 of y receive zeros.
    void apply(float* y, int64_t ldy, const float* x, int64_t ldx, int M) const;
};

// The same kernel on a caller's row-major B: y (M x N) = x (M x K) B (K x N) + bias, or
// with accumulate y += x B (bias unused). N must be a multiple of 32; any M and K.
void gemm_rows(float* y, int64_t ldy, const float* x, int64_t ldx, const float* B, int64_t ldb, const float* bias,
               int64_t M, int K, int N, bool accumulate);

}  // namespace fs::flow
