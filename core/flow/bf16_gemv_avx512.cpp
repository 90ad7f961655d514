// The bf16 matrix-vector kernel on AVX512_BF16 (see bf16_kernels.h for the layout and the
// arithmetic). core/CMakeLists.txt compiles this file alone with -mavx512f -mavx512bf16
// where the compiler takes them; the process calls it only after isa.cpp's CPU check.
// Nothing but raw intrinsics and this file's own internal functions.
#include "core/flow/bf16_kernels.h"
#include "core/flow/packed_linear_kernels.h"

#if defined(__AVX512F__) && defined(__AVX512BF16__)
#include <immintrin.h>

namespace fs::flow::detail {
namespace {

static_assert(kColBlock == 32, "a block is two 16-lane halves");

inline __m512bh as_bh(__m512i v) { return (__m512bh)v; }

// One 32-column block: two halves x two chains (even and odd k-pairs).
void block(float* y, const uint16_t* w, const uint32_t* xp, const float* b, int kp) {
    __m512 e0 = _mm512_loadu_ps(b), e1 = _mm512_loadu_ps(b + 16);
    __m512 o0 = _mm512_setzero_ps(), o1 = _mm512_setzero_ps();
    int p = 0;
    for (; p + 1 < kp; p += 2) {
        const __m512bh xe = as_bh(_mm512_set1_epi32(int(xp[p]))), xo = as_bh(_mm512_set1_epi32(int(xp[p + 1])));
        const uint16_t* we = w + p * 64;
        e0 = _mm512_dpbf16_ps(e0, as_bh(_mm512_loadu_si512(we)), xe);
        e1 = _mm512_dpbf16_ps(e1, as_bh(_mm512_loadu_si512(we + 32)), xe);
        o0 = _mm512_dpbf16_ps(o0, as_bh(_mm512_loadu_si512(we + 64)), xo);
        o1 = _mm512_dpbf16_ps(o1, as_bh(_mm512_loadu_si512(we + 96)), xo);
    }
    if (p < kp) {
        const __m512bh xe = as_bh(_mm512_set1_epi32(int(xp[p])));
        e0 = _mm512_dpbf16_ps(e0, as_bh(_mm512_loadu_si512(w + p * 64)), xe);
        e1 = _mm512_dpbf16_ps(e1, as_bh(_mm512_loadu_si512(w + p * 64 + 32)), xe);
    }
    _mm512_storeu_ps(y, _mm512_add_ps(e0, o0));
    _mm512_storeu_ps(y + 16, _mm512_add_ps(e1, o1));
}

}  // namespace

void gemv_bf16_avx512(float* y, const uint16_t* w, const uint32_t* xpairs, const float* bias, int kpairs, int b0,
                      int b1) {
    for (int bl = b0; bl < b1; ++bl)
        block(y + bl * kColBlock, w + int64_t(bl) * kpairs * 64, xpairs, bias + bl * kColBlock, kpairs);
}

void bf16_pairs_avx512(uint32_t* xpairs, const float* x, int K) {
    // vcvtne2ps2bf16 (a, b): the low 16 results from b, the high 16 from a. 32 floats give
    // 16 pairs; the pair order in memory is the floats' order.
    int k = 0;
    for (; k + 32 <= K; k += 32) {
        const __m512bh v = _mm512_cvtne2ps_pbh(_mm512_loadu_ps(x + k + 16), _mm512_loadu_ps(x + k));
        _mm512_storeu_si512(xpairs + k / 2, (__m512i)v);
    }
    if (k < K) {
        const int rest = K - k;   // 1..31 floats: masked loads, zeros beyond K
        const __mmask16 lo = __mmask16(rest >= 16 ? 0xFFFF : (1u << rest) - 1);
        const __mmask16 hi = __mmask16(rest <= 16 ? 0 : (1u << (rest - 16)) - 1);
        const __m512bh v = _mm512_cvtne2ps_pbh(_mm512_maskz_loadu_ps(hi, x + k + 16), _mm512_maskz_loadu_ps(lo, x + k));
        const int pairs = (rest + 1) / 2;
        _mm512_mask_storeu_epi32(xpairs + k / 2, __mmask16((1u << pairs) - 1), (__m512i)v);
    }
}

bool bf16_kernels_built() { return true; }

}  // namespace fs::flow::detail

#else   // the compiler has no AVX512_BF16: never called (bf16_kernels_built() is false)

namespace fs::flow::detail {

void gemv_bf16_avx512(float*, const uint16_t*, const uint32_t*, const float*, int, int, int) {}
void bf16_pairs_avx512(uint32_t*, const float*, int) {}
bool bf16_kernels_built() { return false; }

}  // namespace fs::flow::detail

#endif
