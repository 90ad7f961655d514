// Large float matrix products of training and encoding (the wen2021 conditioner's Linear
// layers, forward and backward), owned here: which kernel runs them and its workspace.
//
// C (M x N, row stride ldc) = op(A) op(B) + bias, or C += op(A) op(B) with accumulate:
//   op(A) is M x K, A stored row-major M x K (lda), or with trans_a stored K x M;
//   op(B) is K x N, B stored row-major K x N (ldb), or with trans_b stored N x K;
//   bias: N values added to every row, or null; ignored with accumulate.
//
// Where kernel_isa() is AVX-512, the blocked kernel of gemm_kernels.h runs (packed
// panels, 12 x 32 register tiles, one thread: callers split rows over threads; small
// weight gradients read in place); elsewhere Eigen's GEMM. Precision::bf16 rounds both operands to bfloat16 and needs
// bf16_available() (isa.h); the caller checks, gemm() throws std::logic_error otherwise.
#pragma once

#include "core/flow/gemm_kernels.h"
#include "core/flow/precision.h"

#include <cstdint>

namespace fs::flow {

using GemmArgs = detail::GemmArgs;

void gemm(const GemmArgs& g, Precision precision = Precision::fp32);

// The blocked kernel is what gemm() runs in fp32 here (an AVX-512 CPU and build, and
// FLOWSTYLE_ISA allows it).
bool gemm_blocked();
// fp32 products the blocked kernel reads in place, unpacked (gemm_kernels.h): weight
// gradients C += A^T B small enough that packing would not pay. Any K.
inline bool gemm_in_place(const GemmArgs& g) {
    return gemm_blocked() && g.trans_a && !g.trans_b && g.M * g.N <= detail::kGemmInPlaceMaxMN;
}
// Products worth the blocked kernel's packing: below this, callers keep their own paths.
inline bool gemm_worth_blocking(int64_t M, int64_t N, int64_t K) {
    return M >= 32 && N >= 16 && K >= 32 && M * N * K >= (int64_t(1) << 21);
}
// "blocked-fp32-avx512", "blocked-bf16-avx512bf16" or "eigen": what gemm() runs for the
// precision, for benchmarks' reports.
const char* gemm_kernel_name(Precision precision = Precision::fp32);

}  // namespace fs::flow
