// LayerNorm of 64 channels on AVX-512F (layernorm_kernels.h). core/CMakeLists.txt compiles
// this file alone with -mavx512f -mfma where the compiler takes them; kernels.h calls it
// only where kernel_isa() is AVX-512. Nothing but raw intrinsics and this file's own functions.
#include "core/flow/layernorm_kernels.h"

#if defined(__AVX512F__) && defined(__FMA__)
#include <immintrin.h>

namespace fs::flow::detail {
namespace {

// The sum of a row's four registers: (r0 + r1) + (r2 + r3), then across the lanes.
inline float sum4(__m512 r0, __m512 r1, __m512 r2, __m512 r3) {
    return _mm512_reduce_add_ps(_mm512_add_ps(_mm512_add_ps(r0, r1), _mm512_add_ps(r2, r3)));
}

}  // namespace

void layernorm64_forward_avx512(float* y, int64_t ldy, float* mean, float* rstd, const float* x, int64_t ldx, const float* w,
                                const float* b, int64_t N) {
    __m512 W[4], B[4];
    for (int k = 0; k < 4; ++k) {
        W[k] = _mm512_loadu_ps(w + 16 * k);
        B[k] = _mm512_loadu_ps(b + 16 * k);
    }
    const float inv_c = 1.0f / 64.0f;
    for (int64_t i = 0; i < N; ++i) {
        const float* xi = x + i * ldx;
        __m512 v[4];
        for (int k = 0; k < 4; ++k) v[k] = _mm512_loadu_ps(xi + 16 * k);
        const float m = sum4(v[0], v[1], v[2], v[3]) * inv_c;
        const __m512 mv = _mm512_set1_ps(m);
        for (int k = 0; k < 4; ++k) v[k] = _mm512_sub_ps(v[k], mv);
        const float var = sum4(_mm512_mul_ps(v[0], v[0]), _mm512_mul_ps(v[1], v[1]), _mm512_mul_ps(v[2], v[2]),
                               _mm512_mul_ps(v[3], v[3])) * inv_c;
        const float r = 1.0f / __builtin_sqrtf(var + 1e-5f);
        const __m512 rv = _mm512_set1_ps(r);
        float* yi = y + i * ldy;
        for (int k = 0; k < 4; ++k) _mm512_storeu_ps(yi + 16 * k, _mm512_fmadd_ps(_mm512_mul_ps(v[k], rv), W[k], B[k]));
        mean[i] = m;
        rstd[i] = r;
    }
}

void layernorm64_backward_avx512(float* dx, int64_t lddx, float* dw, float* db, const float* dy, int64_t lddy, const float* x,
                                 int64_t ldx, const float* mean, const float* rstd, const float* w, int64_t N) {
    __m512 W[4], DW[4], DB[4];
    for (int k = 0; k < 4; ++k) {
        W[k] = _mm512_loadu_ps(w + 16 * k);
        DW[k] = dw ? _mm512_loadu_ps(dw + 16 * k) : _mm512_setzero_ps();
        DB[k] = db ? _mm512_loadu_ps(db + 16 * k) : _mm512_setzero_ps();
    }
    const float inv_c = 1.0f / 64.0f;
    for (int64_t i = 0; i < N; ++i) {
        const float* xi = x + i * ldx;
        const float* gi = dy + i * lddy;
        const __m512 mv = _mm512_set1_ps(mean[i]), rv = _mm512_set1_ps(rstd[i]);
        __m512 nrm[4], g[4], dn[4], dnn[4];
        for (int k = 0; k < 4; ++k) {
            nrm[k] = _mm512_mul_ps(_mm512_sub_ps(_mm512_loadu_ps(xi + 16 * k), mv), rv);
            g[k] = _mm512_loadu_ps(gi + 16 * k);
            dn[k] = _mm512_mul_ps(g[k], W[k]);
            dnn[k] = _mm512_mul_ps(dn[k], nrm[k]);
        }
        const __m512 s1 = _mm512_set1_ps(sum4(dn[0], dn[1], dn[2], dn[3]) * inv_c);
        const __m512 s2 = _mm512_set1_ps(sum4(dnn[0], dnn[1], dnn[2], dnn[3]) * inv_c);
        float* dxi = dx + i * lddx;
        for (int k = 0; k < 4; ++k) {
            // (dn - s1 - nrm s2) r
            const __m512 t = _mm512_mul_ps(_mm512_sub_ps(_mm512_sub_ps(dn[k], s1), _mm512_mul_ps(nrm[k], s2)), rv);
            _mm512_storeu_ps(dxi + 16 * k, _mm512_add_ps(_mm512_loadu_ps(dxi + 16 * k), t));
            DW[k] = _mm512_fmadd_ps(g[k], nrm[k], DW[k]);
            DB[k] = _mm512_add_ps(DB[k], g[k]);
        }
    }
    for (int k = 0; k < 4; ++k) {
        if (dw) _mm512_storeu_ps(dw + 16 * k, DW[k]);
        if (db) _mm512_storeu_ps(db + 16 * k, DB[k]);
    }
}

bool layernorm_avx512_built() { return true; }

}  // namespace fs::flow::detail

#else   // the compiler has no AVX-512: never called (layernorm_avx512_built() is false)

namespace fs::flow::detail {

void layernorm64_forward_avx512(float*, int64_t, float*, float*, const float*, int64_t, const float*, const float*, int64_t) {}
void layernorm64_backward_avx512(float*, int64_t, float*, float*, const float*, int64_t, const float*, int64_t, const float*,
                                 const float*, const float*, int64_t) {}
bool layernorm_avx512_built() { return false; }

}  // namespace fs::flow::detail

#endif
