// The row kernel on AVX-512F: up to 12 rows x 2 zmm accumulators (of the 32 registers)
// per 32-column block. core/CMakeLists.txt compiles this file alone with -mavx512f -mfma where
// the compiler takes them; the process calls it only after isa.cpp's CPU check. Nothing but
// raw intrinsics and this file's own internal functions: see packed_linear_kernels.h.
#include "core/flow/packed_linear_kernels.h"

#if defined(__AVX512F__) && defined(__FMA__)
#include <immintrin.h>

namespace fs::flow::detail {
namespace {

// The tallest block: 12 rows x 2 zmm accumulators, so each load of w feeds 12 FMAs.
constexpr int kMaxRows = 12;

// The accumulators start from b (a row of 32), or from y itself when b is null.
template <int MR>
void block(float* y, int64_t ldy, const float* x, int64_t ldx, const float* w, int64_t ldw, const float* b, int K) {
    __m512 acc[MR][2];
    for (int r = 0; r < MR; ++r) {
        acc[r][0] = _mm512_loadu_ps(b ? b : y + r * ldy);
        acc[r][1] = _mm512_loadu_ps(b ? b + 16 : y + r * ldy + 16);
    }
    for (int k = 0; k < K; ++k) {
        const __m512 w0 = _mm512_loadu_ps(w + k * ldw), w1 = _mm512_loadu_ps(w + k * ldw + 16);
        for (int r = 0; r < MR; ++r) {
            const __m512 xr = _mm512_set1_ps(x[r * ldx + k]);
            acc[r][0] = _mm512_fmadd_ps(xr, w0, acc[r][0]);
            acc[r][1] = _mm512_fmadd_ps(xr, w1, acc[r][1]);
        }
    }
    for (int r = 0; r < MR; ++r) {
        _mm512_storeu_ps(y + r * ldy, acc[r][0]);
        _mm512_storeu_ps(y + r * ldy + 16, acc[r][1]);
    }
}

// One row over NB 32-column blocks at once (NB up to kRowBlocks): 2 NB independent chains
// instead of block<1>'s two, which wait on the FMA's latency, and w read row after row
// (batch-1 synthesis streams its weights from the L3). Same chains as block<1>.
constexpr int kRowBlocks = 8;
template <int NB>
void row_blocks(float* y, const float* x, const float* w, int64_t ldw, const float* b, int K) {
    __m512 acc[2 * NB];
    for (int c = 0; c < 2 * NB; ++c) acc[c] = _mm512_loadu_ps(b ? b + 16 * c : y + 16 * c);
    for (int k = 0; k < K; ++k) {
        const __m512 xk = _mm512_set1_ps(x[k]);
        for (int c = 0; c < 2 * NB; ++c) acc[c] = _mm512_fmadd_ps(xk, _mm512_loadu_ps(w + k * ldw + 16 * c), acc[c]);
    }
    for (int c = 0; c < 2 * NB; ++c) _mm512_storeu_ps(y + 16 * c, acc[c]);
}
template <int NB = kRowBlocks>
void one_row(int nb, float* y, const float* x, const float* w, int64_t ldw, const float* b, int K) {
    if constexpr (NB > 1) {
        if (nb < NB) return one_row<NB - 1>(nb, y, x, w, ldw, b, K);
    }
    row_blocks<NB>(y, x, w, ldw, b, K);
}

}  // namespace
}  // namespace fs::flow::detail

#include "core/flow/packed_linear_body.h"

namespace fs::flow::detail {

void gemm_rows_avx512(float* y, int64_t ldy, const float* x, int64_t ldx, const float* B, int64_t ldb,
                      const float* bias, int64_t M, int K, int N, bool accumulate) {
    gemm_rows_driver(y, ldy, x, ldx, B, ldb, bias, M, K, N, accumulate);
}

bool avx512_kernels_built() { return true; }

}  // namespace fs::flow::detail

#else   // the compiler has no AVX-512: never chosen (avx512_kernels_built() is false)

namespace fs::flow::detail {

void gemm_rows_avx512(float* y, int64_t ldy, const float* x, int64_t ldx, const float* B, int64_t ldb,
                      const float* bias, int64_t M, int K, int N, bool accumulate) {
    gemm_rows_avx2(y, ldy, x, ldx, B, ldb, bias, M, K, N, accumulate);
}

bool avx512_kernels_built() { return false; }

}  // namespace fs::flow::detail

#endif
