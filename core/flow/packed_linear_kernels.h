// The row kernel's entry points per instruction set, for packed_linear.cpp's dispatch and
// the tests. Each variant is its own translation unit (packed_linear_avx2.cpp,
// packed_linear_avx512.cpp, the latter compiled with -mavx512f) that includes nothing but
// <cstdint>, <immintrin.h> and packed_linear_body.h: no inline or template code that
// another TU also instantiates may be compiled with AVX-512, or the linker could keep the
// AVX-512 copy for an AVX2 CPU.
//
// Both variants compute every output element as bias (or y) + x_r0 w_0c + x_r1 w_1c + ...,
// one fused multiply-add per k in increasing k, so they give the same bits.
#pragma once

#include <cstdint>

namespace fs::flow::detail {

// Columns per register block of every variant: PackedLinear::kColBlock.
constexpr int kColBlock = 32;

// gemm_rows (packed_linear.h) on one instruction set.
void gemm_rows_avx2(float* y, int64_t ldy, const float* x, int64_t ldx, const float* B, int64_t ldb,
                    const float* bias, int64_t M, int K, int N, bool accumulate);
void gemm_rows_avx512(float* y, int64_t ldy, const float* x, int64_t ldx, const float* B, int64_t ldb,
                      const float* bias, int64_t M, int K, int N, bool accumulate);
// Whether gemm_rows_avx512 was compiled with AVX-512 (false: the compiler lacks -mavx512f,
// and gemm_rows_avx512 forwards to gemm_rows_avx2).
bool avx512_kernels_built();

}  // namespace fs::flow::detail
