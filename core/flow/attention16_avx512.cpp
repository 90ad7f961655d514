// attention16 on AVX-512F (attention16_kernels.h). core/CMakeLists.txt compiles this file
// alone with -mavx512f -mfma where the compiler takes them; kernels.h calls it only where
// kernel_isa() is AVX-512. Nothing but raw intrinsics, avx512_math.h and this file's own
// functions.
//
// Per sequence and head, the Tk key rows (16 channels each) are loaded into 16 registers
// and transposed there (lanes = keys), so a query's scores are 16 broadcast multiply-adds
// and its softmax runs on one register. The template version transposes through memory, one
// value at a time, and runs the softmax on scalars.
#include "core/flow/attention16_kernels.h"

#if defined(__AVX512F__) && defined(__FMA__)
#include "core/flow/avx512_math.h"

#include <immintrin.h>

namespace fs::flow::detail {
namespace {

// The Tk rows of one head (ld apart) as columns: lane j of t[c] = row j, channel c; 0 for j >= Tk.
inline void load_transposed(__m512 (&t)[16], const float* a, int64_t ld, int64_t Tk) {
    for (int j = 0; j < 16; ++j) t[j] = j < Tk ? _mm512_loadu_ps(a + j * ld) : _mm512_setzero_ps();
    avx512::transpose16(t);
}

}  // namespace

void attention16_forward_avx512(float* o, int64_t ldo, float* P, const kernels::AttentionInputs<float>& a) {
    const int64_t Tq = a.Tq, Tk = a.Tk, H = a.H;
    const __mmask16 keys = static_cast<__mmask16>((1u << Tk) - 1);
    const __m512 scale = _mm512_set1_ps(a.scale);
    alignas(64) float p[16];
    __m512 kt[16];
    for (int64_t s = 0; s < a.S; ++s)
        for (int64_t h = 0; h < H; ++h) {
            const float* Q = a.q + s * Tq * a.ldq + h * 16;
            const float* V = a.v + s * Tk * a.ldkv + h * 16;
            float* O = o + s * Tq * ldo + h * 16;
            float* Ph = P + (s * H + h) * Tq * Tk;
            load_transposed(kt, a.k + s * Tk * a.ldkv + h * 16, a.ldkv, Tk);
            for (int64_t i = 0; i < Tq; ++i) {
                const float* qi = Q + i * a.ldq;
                __m512 sc = _mm512_setzero_ps();
                for (int c = 0; c < 16; ++c) sc = _mm512_fmadd_ps(_mm512_set1_ps(qi[c]), kt[c], sc);
                sc = _mm512_mul_ps(scale, sc);
                const float m = _mm512_mask_reduce_max_ps(keys, sc);
                const __m512 e = _mm512_maskz_mov_ps(keys, avx512::exp(_mm512_sub_ps(sc, _mm512_set1_ps(m))));
                const __m512 pr = _mm512_div_ps(e, _mm512_set1_ps(_mm512_reduce_add_ps(e)));
                _mm512_store_ps(p, pr);
                _mm512_mask_storeu_ps(Ph + i * Tk, keys, pr);
                __m512 acc = _mm512_setzero_ps();
                for (int64_t j = 0; j < Tk; ++j) acc = _mm512_fmadd_ps(_mm512_set1_ps(p[j]), _mm512_loadu_ps(V + j * a.ldkv), acc);
                _mm512_storeu_ps(O + i * ldo, acc);
            }
        }
}

void attention16_backward_avx512(const kernels::AttentionGrads<float>& g, const float* dout, int64_t ldo, const float* P,
                                 const kernels::AttentionInputs<float>& a, bool set) {
    const auto [dq, lddq, dk, dv, lddkv] = g;
    const int64_t Tq = a.Tq, Tk = a.Tk, H = a.H;
    const __mmask16 keys = static_cast<__mmask16>((1u << Tk) - 1);
    const __m512 scale = _mm512_set1_ps(a.scale);
    alignas(64) float ds[16];
    __m512 vt[16], dK[16], dV[16];
    for (int64_t s = 0; s < a.S; ++s)
        for (int64_t h = 0; h < H; ++h) {
            const float* Q = a.q + s * Tq * a.ldq + h * 16;
            const float* K = a.k + s * Tk * a.ldkv + h * 16;
            const float* G = dout + s * Tq * ldo + h * 16;
            const float* Ph = P + (s * H + h) * Tq * Tk;
            float* dQ = dq + s * Tq * lddq + h * 16;
            load_transposed(vt, a.v + s * Tk * a.ldkv + h * 16, a.ldkv, Tk);
            for (int j = 0; j < 16; ++j) dK[j] = dV[j] = _mm512_setzero_ps();
            for (int64_t i = 0; i < Tq; ++i) {
                const float* gi = G + i * ldo;
                const float* pi = Ph + i * Tk;
                // dP_ij = dO_i . v_j; dS = P o (dP - rowsum(P o dP)), times the scale
                __m512 dp = _mm512_setzero_ps();
                for (int c = 0; c < 16; ++c) dp = _mm512_fmadd_ps(_mm512_set1_ps(gi[c]), vt[c], dp);
                const __m512 pv = _mm512_maskz_loadu_ps(keys, pi);
                const float dot = _mm512_reduce_add_ps(_mm512_mul_ps(pv, dp));
                _mm512_store_ps(ds, _mm512_mul_ps(scale, _mm512_mul_ps(pv, _mm512_sub_ps(dp, _mm512_set1_ps(dot)))));
                const __m512 gv = _mm512_loadu_ps(gi), qv = _mm512_loadu_ps(Q + i * a.ldq);
                __m512 dqi = _mm512_setzero_ps();
                for (int64_t j = 0; j < Tk; ++j) {
                    const __m512 dsj = _mm512_set1_ps(ds[j]);
                    dqi = _mm512_fmadd_ps(dsj, _mm512_loadu_ps(K + j * a.ldkv), dqi);
                    dK[j] = _mm512_fmadd_ps(dsj, qv, dK[j]);
                    dV[j] = _mm512_fmadd_ps(_mm512_set1_ps(pi[j]), gv, dV[j]);
                }
                float* dqo = dQ + i * lddq;
                _mm512_storeu_ps(dqo, set ? dqi : _mm512_add_ps(_mm512_loadu_ps(dqo), dqi));
            }
            for (int64_t j = 0; j < Tk; ++j) {
                float* dko = dk + (s * Tk + j) * lddkv + h * 16;
                float* dvo = dv + (s * Tk + j) * lddkv + h * 16;
                _mm512_storeu_ps(dko, set ? dK[j] : _mm512_add_ps(_mm512_loadu_ps(dko), dK[j]));
                _mm512_storeu_ps(dvo, set ? dV[j] : _mm512_add_ps(_mm512_loadu_ps(dvo), dV[j]));
            }
        }
}

bool attention16_avx512_built() { return true; }

}  // namespace fs::flow::detail

#else   // the compiler has no AVX-512: never called (attention16_avx512_built() is false)

namespace fs::flow::detail {

void attention16_forward_avx512(float*, int64_t, float*, const kernels::AttentionInputs<float>&) {}
void attention16_backward_avx512(const kernels::AttentionGrads<float>&, const float*, int64_t, const float*,
                                 const kernels::AttentionInputs<float>&, bool) {}
bool attention16_avx512_built() { return false; }

}  // namespace fs::flow::detail

#endif
