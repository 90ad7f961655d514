// GELU on AVX-512F (gelu_kernels.h). core/CMakeLists.txt compiles this file alone with
// -mavx512f -mfma where the compiler takes them; kernels.h calls it only where kernel_isa()
// is AVX-512. Nothing but raw intrinsics, avx512_math.h and this file's own functions.
#include "core/flow/gelu_kernels.h"

#if defined(__AVX512F__) && defined(__FMA__)
#include "core/flow/avx512_math.h"

#include <immintrin.h>

namespace fs::flow::detail {
namespace {

constexpr float kK0 = 0.7978845608028654f, kK1 = 0.044715f;

// s = sigmoid(2u) = 1 / (1 + e^{-2u}); far below zero e^{-2u} is clamped large, so s -> 0.
inline __m512 sig2u(__m512 x) {
    const __m512 x2 = _mm512_mul_ps(x, x);
    const __m512 u = _mm512_mul_ps(_mm512_set1_ps(kK0), _mm512_fmadd_ps(_mm512_mul_ps(_mm512_set1_ps(kK1), x2), x, x));
    const __m512 e = avx512::exp(_mm512_mul_ps(_mm512_set1_ps(-2.0f), u));
    return _mm512_div_ps(_mm512_set1_ps(1.0f), _mm512_add_ps(_mm512_set1_ps(1.0f), e));
}

inline __mmask16 tail(int64_t left) { return left >= 16 ? __mmask16(0xffff) : __mmask16((1u << left) - 1); }

}  // namespace

void gelu_forward_avx512(float* y, const float* x, int64_t n) {
    for (int64_t i = 0; i < n; i += 16) {
        const __mmask16 m = tail(n - i);
        const __m512 xv = _mm512_maskz_loadu_ps(m, x + i);
        _mm512_mask_storeu_ps(y + i, m, _mm512_mul_ps(xv, sig2u(xv)));
    }
}

void gelu_backward_avx512(float* dx, const float* dy, const float* x, const float* y, int64_t n, bool set) {
    const __m512 one = _mm512_set1_ps(1.0f), half = _mm512_set1_ps(0.5f);
    for (int64_t i = 0; i < n; i += 16) {
        const __mmask16 m = tail(n - i);
        const __m512 xv = _mm512_maskz_loadu_ps(m, x + i), yv = _mm512_maskz_loadu_ps(m, y + i);
        // s = y / x (y = x s); at x = 0, s = sigmoid(0)
        const __mmask16 nz = _mm512_cmp_ps_mask(xv, _mm512_setzero_ps(), _CMP_NEQ_OQ);
        const __m512 s = _mm512_mask_div_ps(half, nz, yv, xv);
        // s + 2 x s (1 - s) k0 (1 + 3 k1 x^2), with x s = y
        const __m512 du = _mm512_mul_ps(_mm512_set1_ps(2.0f * kK0),
                                        _mm512_fmadd_ps(_mm512_set1_ps(3.0f * kK1), _mm512_mul_ps(xv, xv), one));
        const __m512 d = _mm512_fmadd_ps(_mm512_mul_ps(yv, _mm512_sub_ps(one, s)), du, s);
        __m512 g = _mm512_mul_ps(_mm512_maskz_loadu_ps(m, dy + i), d);
        if (!set) g = _mm512_add_ps(_mm512_maskz_loadu_ps(m, dx + i), g);
        _mm512_mask_storeu_ps(dx + i, m, g);
    }
}

bool gelu_avx512_built() { return true; }

}  // namespace fs::flow::detail

#else   // the compiler has no AVX-512: never called (gelu_avx512_built() is false)

namespace fs::flow::detail {

void gelu_forward_avx512(float*, const float*, int64_t) {}
void gelu_backward_avx512(float*, const float*, const float*, const float*, int64_t, bool) {}
bool gelu_avx512_built() { return false; }

}  // namespace fs::flow::detail

#endif
