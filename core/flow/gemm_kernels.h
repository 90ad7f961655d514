// The blocked GEMM's entry points per instruction set, for gemm.cpp's dispatch and the
// tests. gemm_avx512.cpp (-mavx512f) and gemm_bf16_avx512.cpp (-mavx512bf16) are each
// compiled alone with their flags and include nothing but <cstdint>, <immintrin.h>, this
// header and gemm_body.h, for the reason packed_linear_kernels.h gives: no inline or
// template code compiled with AVX-512 may be shared with another object.
//
// C (M x N, row stride ldc) = op(A) op(B) + bias, or C += op(A) op(B) with accumulate.
//   op(A) is M x K: A stored row-major M x K (lda), or with trans_a stored K x M.
//   op(B) is K x N: B stored row-major K x N (ldb), or with trans_b stored N x K.
//   bias: N values added to every row (null: none); ignored with accumulate.
// Every element is  (bias + s_0) + s_1 + ...  where s_p is the fused multiply-add chain of
// k-block p (kGemmKc values of k, increasing), whatever M, the row offset or the tile, so
// rows split over threads or ranks give the same bits.
#pragma once

#include <cstdint>

namespace fs::flow::detail {

struct GemmArgs {
    bool trans_a, trans_b;
    int64_t M, N, K;
    const float* A;
    int64_t lda;
    const float* B;
    int64_t ldb;
    float* C;
    int64_t ldc;
    const float* bias;
    bool accumulate;
};

// Values of k per block (fp32), and the register tile.
constexpr int64_t kGemmKc = 256;
constexpr int kGemmMr = 12, kGemmNr = 32;
constexpr int64_t kGemmMc = 144;   // rows of op(A) per packed block (a multiple of kGemmMr)
// fp32 products of op(A) = A^T and op(B) = B (the weight gradients dW = dy^T x) with
// M x N up to this many values read their operands in place (gemm_f32_in_place_avx512).
constexpr int64_t kGemmInPlaceMaxMN = 256 * 256;

// Floats of workspace gemm_*_avx512 needs for N columns: the packed A block and a packed
// B block of all N columns (64-byte aligned by the caller).
int64_t gemm_workspace_floats(int64_t N);

// fp32 products on AVX-512F. work: gemm_workspace_floats(N) floats, 64-byte aligned.
void gemm_f32_avx512(const GemmArgs& g, float* work);
// The same products for trans_a and not trans_b, with no packing and no workspace: the
// tile broadcasts A's row k and loads B's row k where they are. Each packed panel of a
// small M x N product over a long K would serve only a few tiles, so packing cost as
// much as it saved. Same k blocks and chains as gemm_f32_avx512, so the same bits.
void gemm_f32_in_place_avx512(const GemmArgs& g);
// bf16 products (AVX512_BF16): A and B rounded to bfloat16 (nearest even) as they are
// packed, pairs of k multiplied and summed in float32 (_mm512_dpbf16_ps), C in float32.
void gemm_bf16_avx512(const GemmArgs& g, float* work);

// Whether the file was compiled with AVX-512F / with AVX512_BF16 (false: the functions
// above must not be called).
bool gemm_avx512_built();
bool gemm_bf16_built();

}  // namespace fs::flow::detail
