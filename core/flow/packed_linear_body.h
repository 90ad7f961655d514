// The row kernel's driver, compiled once per instruction set: included only by
// packed_linear_avx2.cpp and packed_linear_avx512.cpp, after each has defined its
// block<MR> (MR rows x 32 columns) in this namespace. Everything here has internal linkage (an anonymous
// namespace, no std:: templates), so the AVX-512 copy can never stand in for the AVX2 one.
#pragma once

#include "core/flow/packed_linear_kernels.h"

#include <cstdint>

namespace fs::flow::detail {
namespace {

constexpr int kMaxRows = 6;

using BlockFn = void (*)(float*, int64_t, const float*, int64_t, const float*, int64_t, const float*, int);
// blocks[mr] computes mr rows of one 32-column block: this TU's block<MR>.
constexpr BlockFn kBlocks[kMaxRows + 1] = {nullptr, block<1>, block<2>, block<3>, block<4>, block<5>, block<6>};

inline int64_t min_i64(int64_t a, int64_t b) { return a < b ? a : b; }

// y (M x N) = x (M x K) B (K x N) + bias, or y += x B with accumulate; N a multiple of 32.
inline void gemm_rows_driver(float* y, int64_t ldy, const float* x, int64_t ldx, const float* B, int64_t ldb,
                             const float* bias, int64_t M, int K, int N, bool accumulate) {
    alignas(64) static const float zeros[kColBlock] = {};
    // Row panels of 96 keep a panel's x rows in L1 while the column blocks sweep B.
    constexpr int64_t kPanel = 16 * kMaxRows;
    for (int64_t p0 = 0; p0 < M; p0 += kPanel) {
        const int64_t p1 = min_i64(M, p0 + kPanel);
        for (int c0 = 0; c0 < N; c0 += kColBlock) {
            const float* b0 = accumulate ? nullptr : bias ? bias + c0 : zeros;
            for (int64_t r0 = p0; r0 < p1; r0 += kMaxRows) {
                const int mr = static_cast<int>(min_i64(kMaxRows, p1 - r0));
                kBlocks[mr](y + r0 * ldy + c0, ldy, x + r0 * ldx, ldx, B + c0, ldb, b0, K);
            }
        }
    }
}

}  // namespace
}  // namespace fs::flow::detail
