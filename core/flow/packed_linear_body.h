// The row kernel's driver, compiled once per instruction set: included only by
// packed_linear_avx2.cpp and packed_linear_avx512.cpp, after each has defined its
// block<MR> (MR rows x 32 columns, MR up to its kMaxRows) and one_row (one row over up to
// kRowBlocks 32-column blocks) in this namespace. Everything here has internal linkage (an anonymous
// namespace, no std:: templates), so the AVX-512 copy can never stand in for the AVX2 one.
#pragma once

#include "core/flow/packed_linear_kernels.h"

#include <cstdint>

namespace fs::flow::detail {
namespace {

// mr (1..kMaxRows, the including TU's tallest block) rows of one 32-column block.
template <int MR = kMaxRows>
inline void block_rows(int mr, float* y, int64_t ldy, const float* x, int64_t ldx, const float* w, int64_t ldw,
                       const float* b, int K) {
    if constexpr (MR > 1) {
        if (mr < MR) return block_rows<MR - 1>(mr, y, ldy, x, ldx, w, ldw, b, K);
    }
    block<MR>(y, ldy, x, ldx, w, ldw, b, K);
}

inline int64_t min_i64(int64_t a, int64_t b) { return a < b ? a : b; }

// y (M x N) = x (M x K) B (K x N) + bias, or y += x B with accumulate; N a multiple of 32.
inline void gemm_rows_driver(float* y, int64_t ldy, const float* x, int64_t ldx, const float* B, int64_t ldb,
                             const float* bias, int64_t M, int K, int N, bool accumulate) {
    alignas(64) static const float zeros[kRowBlocks * kColBlock] = {};
    // Row panels of 96 keep a panel's x rows in L1 while the column blocks sweep B.
    constexpr int64_t kPanel = 96;
    static_assert(kPanel % kMaxRows == 0, "whole blocks per panel");
    if (M == 1) {   // batch-1 synthesis: all columns of the row at once
        for (int c0 = 0; c0 < N; c0 += kRowBlocks * kColBlock)
            one_row(static_cast<int>(min_i64(kRowBlocks, (N - c0) / kColBlock)), y + c0, x, B + c0, ldb,
                    accumulate ? nullptr : bias ? bias + c0 : zeros, K);
        return;
    }
    for (int64_t p0 = 0; p0 < M; p0 += kPanel) {
        const int64_t p1 = min_i64(M, p0 + kPanel);
        for (int c0 = 0; c0 < N; c0 += kColBlock) {
            const float* b0 = accumulate ? nullptr : bias ? bias + c0 : zeros;
            for (int64_t r0 = p0; r0 < p1; r0 += kMaxRows) {
                const int mr = static_cast<int>(min_i64(kMaxRows, p1 - r0));
                block_rows(mr, y + r0 * ldy + c0, ldy, x + r0 * ldx, ldx, B + c0, ldb, b0, K);
            }
        }
    }
}

}  // namespace
}  // namespace fs::flow::detail
