// The row kernel on AVX2 + FMA (the default build's target; scalar where the compiler
// targets neither). See packed_linear_kernels.h.
#include "core/flow/packed_linear_kernels.h"

#if defined(__AVX2__) && defined(__FMA__)
#include <immintrin.h>
#endif

namespace fs::flow::detail {
namespace {

// The tallest block: 6 rows x 2 ymm accumulators fit the 16 registers.
constexpr int kMaxRows = 6;

// One block: MR rows x 32 columns, accumulators in registers, k in increasing order. The
// accumulators start from b (a row of 32), or from y itself when b is null.
#if defined(__AVX2__) && defined(__FMA__)
// 32 columns as two 16-column halves.
template <int MR>
void half(float* y, int64_t ldy, const float* x, int64_t ldx, const float* w, int64_t ldw, const float* b, int K) {
    __m256 acc[MR][2];
    for (int r = 0; r < MR; ++r) {
        acc[r][0] = _mm256_loadu_ps(b ? b : y + r * ldy);
        acc[r][1] = _mm256_loadu_ps(b ? b + 8 : y + r * ldy + 8);
    }
    for (int k = 0; k < K; ++k) {
        const __m256 w0 = _mm256_loadu_ps(w + k * ldw), w1 = _mm256_loadu_ps(w + k * ldw + 8);
        for (int r = 0; r < MR; ++r) {
            const __m256 xr = _mm256_broadcast_ss(x + r * ldx + k);
            acc[r][0] = _mm256_fmadd_ps(xr, w0, acc[r][0]);
            acc[r][1] = _mm256_fmadd_ps(xr, w1, acc[r][1]);
        }
    }
    for (int r = 0; r < MR; ++r) {
        _mm256_storeu_ps(y + r * ldy, acc[r][0]);
        _mm256_storeu_ps(y + r * ldy + 8, acc[r][1]);
    }
}
template <int MR>
void block(float* y, int64_t ldy, const float* x, int64_t ldx, const float* w, int64_t ldw, const float* b, int K) {
    half<MR>(y, ldy, x, ldx, w, ldw, b, K);
    half<MR>(y + 16, ldy, x, ldx, w + 16, ldw, b ? b + 16 : nullptr, K);
}
#else
template <int MR>
void block(float* y, int64_t ldy, const float* x, int64_t ldx, const float* w, int64_t ldw, const float* b, int K) {
    for (int r = 0; r < MR; ++r) {
        float acc[32];
        for (int c = 0; c < 32; ++c) acc[c] = b ? b[c] : y[r * ldy + c];
        for (int k = 0; k < K; ++k)
            for (int c = 0; c < 32; ++c) acc[c] += x[r * ldx + k] * w[k * ldw + c];
        for (int c = 0; c < 32; ++c) y[r * ldy + c] = acc[c];
    }
}
#endif

// One row over nb 32-column blocks: block<1> on each (16 registers hold no more).
constexpr int kRowBlocks = 1;
void one_row(int nb, float* y, const float* x, const float* w, int64_t ldw, const float* b, int K) {
    for (int i = 0; i < nb; ++i) block<1>(y + 32 * i, 0, x, 0, w + 32 * i, ldw, b ? b + 32 * i : nullptr, K);
}

}  // namespace
}  // namespace fs::flow::detail

#include "core/flow/packed_linear_body.h"

namespace fs::flow::detail {

void gemm_rows_avx2(float* y, int64_t ldy, const float* x, int64_t ldx, const float* B, int64_t ldb,
                    const float* bias, int64_t M, int K, int N, bool accumulate) {
    gemm_rows_driver(y, ldy, x, ldx, B, ldb, bias, M, K, N, accumulate);
}

}  // namespace fs::flow::detail
