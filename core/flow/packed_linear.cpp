#include "core/flow/packed_linear.h"

#include <algorithm>

#if defined(__AVX512F__) || (defined(__AVX2__) && defined(__FMA__))
#include <immintrin.h>
#endif

namespace fs::flow {

void PackedLinear::pack(const float* W, const float* bias, int in_, int out_) {
    in = in_;
    out = out_;
    out_pad = (out + kColBlock - 1) / kColBlock * kColBlock;
    wt.assign(size_t(in) * size_t(out_pad), 0.0f);
    b.assign(size_t(out_pad), 0.0f);
    for (int o = 0; o < out; ++o)
        for (int i = 0; i < in; ++i) wt[size_t(i) * size_t(out_pad) + size_t(o)] = W[size_t(o) * size_t(in) + size_t(i)];
    if (bias) std::copy(bias, bias + out, b.begin());
}

namespace {

// One block: MR rows x 32 columns, accumulators in registers, k in increasing order.
#if defined(__AVX512F__)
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
#elif defined(__AVX2__) && defined(__FMA__)
// 32 columns as two 16-column halves: 6 rows x 2 ymm accumulators fit the 16 registers.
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

using BlockFn = void (*)(float*, int64_t, const float*, int64_t, const float*, int64_t, const float*, int);
constexpr int kMaxRows = 6;
constexpr BlockFn kBlocks[kMaxRows + 1] = {nullptr, block<1>, block<2>, block<3>, block<4>, block<5>, block<6>};

}  // namespace

void gemm_rows(float* y, int64_t ldy, const float* x, int64_t ldx, const float* B, int64_t ldb, const float* bias,
               int64_t M, int K, int N, bool accumulate) {
    alignas(64) static const float zeros[PackedLinear::kColBlock] = {};
    // Row panels of 96 keep a panel's x rows in L1 while the column blocks sweep B.
    constexpr int64_t kPanel = 16 * kMaxRows;
    for (int64_t p0 = 0; p0 < M; p0 += kPanel) {
        const int64_t p1 = std::min(M, p0 + kPanel);
        for (int c0 = 0; c0 < N; c0 += PackedLinear::kColBlock) {
            const float* b0 = accumulate ? nullptr : bias ? bias + c0 : zeros;
            for (int64_t r0 = p0; r0 < p1; r0 += kMaxRows) {
                const int mr = static_cast<int>(std::min<int64_t>(kMaxRows, p1 - r0));
                kBlocks[mr](y + r0 * ldy + c0, ldy, x + r0 * ldx, ldx, B + c0, ldb, b0, K);
            }
        }
    }
}

void PackedLinear::apply(float* y, int64_t ldy, const float* x, int64_t ldx, int M) const {
    gemm_rows(y, ldy, x, ldx, wt.data(), out_pad, b.data(), M, in, out_pad, false);
}

}  // namespace fs::flow
