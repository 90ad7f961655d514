// attention16 on AVX-512F (attention16_kernels.h). core/CMakeLists.txt compiles this file
// alone with -mavx512f -mfma where the compiler takes them; kernels.h calls it only where
// kernel_isa() is AVX-512. Nothing but raw intrinsics, avx512_math.h and this file's own
// functions.
//
// Forward, per sequence and head: with few queries, the Tk key rows (16 channels each) are
// loaded into 16 registers and transposed there (lanes = keys), so a query's scores are 16
// broadcast multiply-adds and its softmax runs on one register; with more, the queries go
// in the lanes instead (forward_lanes). Backward: the first layout. The template version
// transposes through memory, one value at a time, and runs the softmax on scalars.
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

// The softmax's denominator, one tree for both layouts below so that they give the same
// bits: s1_i = e_i + e_(i+8), s2_i = s1_i + s1_(i+4), s3_i = s2_i + s2_(i+2), s3_0 + s3_1.
// Here over the lanes of e; every lane gets the sum.
inline __m512 lane_sum(__m512 e) {
    e = _mm512_add_ps(e, _mm512_shuffle_f32x4(e, e, 0x4E));   // lanes i ^ 8
    e = _mm512_add_ps(e, _mm512_shuffle_f32x4(e, e, 0xB1));   // lanes i ^ 4
    e = _mm512_add_ps(e, _mm512_permute_ps(e, 0x4E));         // lanes i ^ 2
    return _mm512_add_ps(e, _mm512_permute_ps(e, 0xB1));      // lanes i ^ 1
}

// One query at a time: its scores over the keys in one register (lanes = keys).
void forward_rows(float* O, int64_t ldo, float* Ph, const float* Q, int64_t ldq, const float* K, const float* V,
                  int64_t ldkv, int64_t Tq, int64_t Tk, __m512 scale) {
    const __mmask16 keys = static_cast<__mmask16>((1u << Tk) - 1);
    alignas(64) float p[16];
    __m512 kt[16];
    load_transposed(kt, K, ldkv, Tk);
    for (int64_t i = 0; i < Tq; ++i) {
        const float* qi = Q + i * ldq;
        __m512 sc = _mm512_setzero_ps();
        for (int c = 0; c < 16; ++c) sc = _mm512_fmadd_ps(_mm512_set1_ps(qi[c]), kt[c], sc);
        sc = _mm512_mul_ps(scale, sc);
        const float m = _mm512_mask_reduce_max_ps(keys, sc);
        const __m512 e = _mm512_maskz_mov_ps(keys, avx512::exp(_mm512_sub_ps(sc, _mm512_set1_ps(m))));
        const __m512 pr = _mm512_div_ps(e, lane_sum(e));
        _mm512_store_ps(p, pr);
        _mm512_mask_storeu_ps(Ph + i * Tk, keys, pr);
        __m512 acc = _mm512_setzero_ps();
        for (int64_t j = 0; j < Tk; ++j) acc = _mm512_fmadd_ps(_mm512_set1_ps(p[j]), _mm512_loadu_ps(V + j * ldkv), acc);
        _mm512_storeu_ps(O + i * ldo, acc);
    }
}

// Up to 16 queries at once, one per lane: e[j] holds every query's score for key j, so the
// softmax's max and sum are lane-wise and the 16 chains of a product are independent (one
// query's chains wait on each other's latency). The same products, chains, max and sum
// tree as forward_rows, so the same bits, whatever the queries are grouped with.
void forward_lanes(float* O, int64_t ldo, float* Ph, const float* Q, int64_t ldq, const float* K, const float* V,
                   int64_t ldkv, int64_t nq, int64_t Tk, __m512 scale) {
    const __mmask16 keys = static_cast<__mmask16>((1u << Tk) - 1);
    __m512 r[16], e[16];
    for (int i = 0; i < 16; ++i) r[i] = i < nq ? _mm512_loadu_ps(Q + i * ldq) : _mm512_setzero_ps();
    avx512::transpose16(r);   // r[c], lane i = query i's channel c
    for (int j = 0; j < 16; ++j) {
        e[j] = _mm512_setzero_ps();
        if (j >= Tk) continue;
        for (int c = 0; c < 16; ++c) e[j] = _mm512_fmadd_ps(_mm512_set1_ps(K[j * ldkv + c]), r[c], e[j]);
        e[j] = _mm512_mul_ps(scale, e[j]);
    }
    __m512 m = e[0];
    for (int j = 1; j < Tk; ++j) m = _mm512_max_ps(m, e[j]);
    for (int j = 0; j < Tk; ++j) e[j] = avx512::exp(_mm512_sub_ps(e[j], m));
    __m512 s1[8];
    for (int i = 0; i < 8; ++i) s1[i] = _mm512_add_ps(e[i], e[i + 8]);
    for (int i = 0; i < 4; ++i) s1[i] = _mm512_add_ps(s1[i], s1[i + 4]);
    for (int i = 0; i < 2; ++i) s1[i] = _mm512_add_ps(s1[i], s1[i + 2]);
    const __m512 sum = _mm512_add_ps(s1[0], s1[1]);
    for (int j = 0; j < Tk; ++j) e[j] = _mm512_div_ps(e[j], sum);
    // o[c], lane i = sum_j p_ij v_jc (j increasing), from e before it is transposed for P
    for (int c = 0; c < 16; ++c) {
        r[c] = _mm512_setzero_ps();
        for (int j = 0; j < Tk; ++j) r[c] = _mm512_fmadd_ps(e[j], _mm512_set1_ps(V[j * ldkv + c]), r[c]);
    }
    avx512::transpose16(e);   // e[i]: query i's probabilities over the keys
    avx512::transpose16(r);   // r[i]: query i's output row
    for (int i = 0; i < nq; ++i) {
        _mm512_mask_storeu_ps(Ph + i * Tk, keys, e[i]);
        _mm512_storeu_ps(O + i * ldo, r[i]);
    }
}

// In training the backward pass reads the forward pass's activations long after they left
// the caches, and a sequence's rows are too few for the hardware prefetcher to lock on.
// So head h of sequence s asks for head h's lines of sequence sn = s + 1: its Q, K and V
// rows, dout and P, and the rows of dq, dk and dv it will write. A hint only: the same
// bits. Measured: 650-780 -> 400-460 ns a head from DRAM in a micro-benchmark (the same
// from L1 and L2), and compact's train_step +1.8 % in four interleaved rounds.
void prefetch_next(const kernels::AttentionGrads<float>& g, const float* dout, int64_t ldo, const float* P,
                   const kernels::AttentionInputs<float>& a, int64_t sn, int64_t h) {
    const auto line = [](const float* p) { _mm_prefetch(reinterpret_cast<const char*>(p), _MM_HINT_T0); };
    const int64_t Tq = a.Tq, Tk = a.Tk;
    for (int64_t r = 0; r < Tk; ++r) {
        line(a.k + (sn * Tk + r) * a.ldkv + h * 16);
        line(a.v + (sn * Tk + r) * a.ldkv + h * 16);
        __builtin_prefetch(g.dk + (sn * Tk + r) * g.lddkv + h * 16, 1);
        __builtin_prefetch(g.dv + (sn * Tk + r) * g.lddkv + h * 16, 1);
    }
    for (int64_t r = 0; r < Tq; ++r) {
        line(a.q + (sn * Tq + r) * a.ldq + h * 16);
        line(dout + (sn * Tq + r) * ldo + h * 16);
        __builtin_prefetch(g.dq + (sn * Tq + r) * g.lddq + h * 16, 1);
    }
    const float* ph = P + (sn * a.H + h) * Tq * Tk;
    for (int64_t c = 0; c < Tq * Tk; c += 16) line(ph + c);
}

// Below this many query rows a head runs one query at a time: the lanes' transposes and
// the exponential of all 16 keys cost more than they save.
constexpr int64_t kLanesMinQueries = 4;

}  // namespace

void attention16_forward_avx512(float* o, int64_t ldo, float* P, const kernels::AttentionInputs<float>& a) {
    const int64_t Tq = a.Tq, Tk = a.Tk, H = a.H;
    const __m512 scale = _mm512_set1_ps(a.scale);
    for (int64_t s = 0; s < a.S; ++s)
        for (int64_t h = 0; h < H; ++h) {
            const float* Q = a.q + s * Tq * a.ldq + h * 16;
            const float* K = a.k + s * Tk * a.ldkv + h * 16;
            const float* V = a.v + s * Tk * a.ldkv + h * 16;
            float* O = o + s * Tq * ldo + h * 16;
            float* Ph = P + (s * H + h) * Tq * Tk;
            if (Tq < kLanesMinQueries) {
                forward_rows(O, ldo, Ph, Q, a.ldq, K, V, a.ldkv, Tq, Tk, scale);
                continue;
            }
            for (int64_t i = 0; i < Tq; i += 16)
                forward_lanes(O + i * ldo, ldo, Ph + i * Tk, Q + i * a.ldq, a.ldq, K, V, a.ldkv,
                              Tq - i < 16 ? Tq - i : 16, Tk, scale);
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
            if (s + 1 < a.S) prefetch_next(g, dout, ldo, P, a, s + 1, h);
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
