// The blocked GEMM's driver and the pieces both precisions share (gemm_kernels.h),
// included only by gemm_avx512.cpp (fp32) and gemm_bf16_avx512.cpp (bf16), after
// <immintrin.h>, each compiled with its own AVX-512 flags. Internal linkage throughout (an
// anonymous namespace), so neither file's copy can stand in for the other's.
//
// The arrangement is Goto's / BLIS's:
//   for each block of k:                    pack op(B)'s k rows, all N columns, into
//                                           kGemmNr-wide panels (k-major);
//     for each block of kGemmMc rows:       pack op(A)'s rows into kGemmMr-high panels;
//       for each B panel, each A panel:     a 12 x 32 register tile (24 zmm accumulators)
//                                           over the block's k.
// A B panel stays in L1 while the A panels of the row block stream past it from L2.
// Packing turns every transpose into the same unit-stride tile and pads the tails with
// zeros; the tile stores its valid rows, with masks for the column tail.
#pragma once

#include "core/flow/avx512_math.h"
#include "core/flow/gemm_kernels.h"

namespace fs::flow::detail {
namespace {

constexpr int MR = kGemmMr, NR = kGemmNr;
constexpr int64_t KC = kGemmKc, MC = kGemmMc;

inline int64_t min64(int64_t a, int64_t b) { return a < b ? a : b; }
inline int64_t round_up(int64_t a, int64_t m) { return (a + m - 1) / m * m; }

inline __mmask16 lanes(int64_t n) { return n >= 16 ? __mmask16(0xFFFF) : n <= 0 ? __mmask16(0) : __mmask16((1u << n) - 1); }

// ---- packing: 16 values of k at a time, as vectors across a panel --------------------------
// v[c] = row c of a block of `rows` rows (ld apart) and `cols` columns, 0 past them; with
// transposed, v[c] = column c of it.
inline void load_block(__m512 (&v)[16], const float* src, int64_t ld, int64_t rows, int64_t cols, bool transposed) {
    const __mmask16 m = lanes(cols);
    for (int i = 0; i < 16; ++i) v[i] = i < rows ? _mm512_maskz_loadu_ps(m, src + i * ld) : _mm512_setzero_ps();
    if (!transposed) return;
    // A transposed block reads 16 rows side by side, more streams than the hardware
    // prefetcher follows: ask for each row's line 256 bytes ahead.
    for (int i = 0; i < 16 && i < rows; ++i) _mm_prefetch(reinterpret_cast<const char*>(src + i * ld + 64), _MM_HINT_T0);
    avx512::transpose16(v);
}
// v[c], lane r = op(A)(m + r, k + c), for r < mr and c < kn (else 0).
inline void a_vectors(__m512 (&v)[16], const GemmArgs& g, int64_t m, int64_t mr, int64_t k, int64_t kn) {
    if (g.trans_a) load_block(v, g.A + k * g.lda + m, g.lda, kn, mr, false);   // stored K x M
    else load_block(v, g.A + m * g.lda + k, g.lda, mr, kn, true);              // stored M x K
}
// v[c], lane j = op(B)(k + c, n + j), for j < nn and c < kn (else 0).
inline void b_vectors(__m512 (&v)[16], const GemmArgs& g, int64_t n, int64_t nn, int64_t k, int64_t kn) {
    if (g.trans_b) load_block(v, g.B + n * g.ldb + k, g.ldb, nn, kn, true);    // stored N x K
    else load_block(v, g.B + k * g.ldb + n, g.ldb, kn, nn, false);             // stored K x N
}
// The packing of either precision: kstep values of k make one packed panel row, and
// row(v, q) gives row q (q < ceil(kn / kstep)) of the 16 values of k in v (fp32: v[q];
// bf16: v[2q] and v[2q+1] as bfloat16 pairs). Every row of a panel is written; rows and
// columns past the matrix are 0.
//
// Ap: ceil(mc / MR) panels of ceil(kc / kstep) x MR, op(A)'s rows m0.., k0...
template <int kstep, class Row>
void pack_a_panels(float* Ap, const GemmArgs& g, int64_t m0, int64_t mc, int64_t k0, int64_t kc, Row row) {
    const int64_t panel_k = (kc + kstep - 1) / kstep;
    __m512 v[16];
    for (int64_t p = 0; p < mc; p += MR)
        for (int64_t k = 0; k < kc; k += 16) {
            const int64_t kn = min64(16, kc - k);
            a_vectors(v, g, m0 + p, min64(MR, mc - p), k0 + k, kn);
            float* dst = Ap + p * panel_k + k / kstep * MR;
            for (int64_t q = 0; q * kstep < kn; ++q) _mm512_mask_storeu_ps(dst + q * MR, lanes(MR), row(v, q));
        }
}
// Bp: ceil(N / NR) panels of ceil(kc / kstep) x NR, op(B)'s rows k0.., every column (as
// two 16-column halves).
template <int kstep, class Row>
void pack_b_panels(float* Bp, const GemmArgs& g, int64_t k0, int64_t kc, Row row) {
    const int64_t panel_k = (kc + kstep - 1) / kstep;
    __m512 v[16];
    for (int64_t j = 0; j < g.N; j += NR)
        for (int h = 0; h < NR / 16; ++h)
            for (int64_t k = 0; k < kc; k += 16) {
                const int64_t kn = min64(16, kc - k);
                b_vectors(v, g, j + 16 * h, min64(16, g.N - j - 16 * h), k0 + k, kn);
                float* dst = Bp + j * panel_k + 16 * h + k / kstep * NR;
                for (int64_t q = 0; q * kstep < kn; ++q) _mm512_store_ps(dst + q * NR, row(v, q));
            }
}

// C rows [0, rows) of a tile (R rows of 2 x 16 accumulators; columns masked by m0, m1)
// = base + acc, base = C itself (load_c), else bias, else 0.
template <int R>
inline void store_rows(const __m512 (&acc)[R][2], int rows, float* c, int64_t ldc, __mmask16 m0, __mmask16 m1,
                       const float* bias, bool load_c) {
    const __m512 z = _mm512_setzero_ps();
    const __m512 bias0 = bias ? _mm512_maskz_loadu_ps(m0, bias) : z, bias1 = bias ? _mm512_maskz_loadu_ps(m1, bias + 16) : z;
#pragma GCC unroll 12
    for (int r = 0; r < R; ++r) {
        if (r >= rows) break;
        float* cr = c + r * ldc;
        const __m512 c0 = load_c ? _mm512_maskz_loadu_ps(m0, cr) : bias0;
        const __m512 c1 = load_c ? _mm512_maskz_loadu_ps(m1, cr + 16) : bias1;
        _mm512_mask_storeu_ps(cr, m0, _mm512_add_ps(c0, acc[r][0]));
        _mm512_mask_storeu_ps(cr + 16, m1, _mm512_add_ps(c1, acc[r][1]));
    }
}

// ---- the tile -------------------------------------------------------------------------
// steps rows of the 12 x 32 tile on packed panels a (steps x MR) and b (steps x NR), then
// C rows [0, mr) = base + acc, base = C itself (load_c), else bias, else 0. madd(acc, a, b)
// is one panel row's multiply-add with a broadcast value of a (fp32: an FMA; bf16: a
// bfloat16 pair dot product).
template <class Madd>
inline void tile(Madd madd, int64_t steps, const float* __restrict a, const float* __restrict b, float* c, int64_t ldc,
                 int mr, __mmask16 m0, __mmask16 m1, const float* bias, bool load_c) {
    __m512 acc[MR][2];
#pragma GCC unroll 12
    for (int r = 0; r < MR; ++r) acc[r][0] = acc[r][1] = _mm512_setzero_ps();
    for (int64_t k = 0; k < steps; ++k) {
        const __m512 b0 = _mm512_load_ps(b), b1 = _mm512_load_ps(b + 16);
#pragma GCC unroll 12
        for (int r = 0; r < MR; ++r) {
            const __m512 ar = _mm512_set1_ps(a[r]);
            acc[r][0] = madd(acc[r][0], ar, b0);
            acc[r][1] = madd(acc[r][1], ar, b1);
        }
        a += MR;
        b += NR;
    }
    store_rows<MR>(acc, mr, c, ldc, m0, m1, bias, load_c);
}

// ---- products read in place (fp32, A stored K x M, B stored K x N) ----------------------
// The weight gradients of a layer (dW = dy^T x) are such products: a long reduction over a
// chunk's rows into a small matrix. Each packed panel of them would serve only M / MC or
// N / NR tiles, so packing costs as much as it saves; here the tile broadcasts op(A)'s
// values from A's row k and loads op(B)'s 32 values from B's row k, in place.
// R rows of the 12 x 32 tile over steps values of k, then C rows = base + acc as tile()
// (the same chain, so the same bits as the packed kernel). B's rows are prefetched kAhead
// rows ahead: they are the activations of the forward pass, long out of the caches
// (measured: the in-place kernel with it 7 % faster a training step, without it no faster
// than packing).
constexpr int64_t kAhead = 16;
template <int R>
inline void tile_in_place(int64_t steps, const float* a, int64_t lda, const float* b, int64_t ldb, float* c, int64_t ldc,
                          __mmask16 m0, __mmask16 m1, const float* bias, bool load_c) {
    __m512 acc[R][2];
#pragma GCC unroll 12
    for (int r = 0; r < R; ++r) acc[r][0] = acc[r][1] = _mm512_setzero_ps();
    for (int64_t k = 0; k < steps; ++k) {
        const __m512 b0 = _mm512_maskz_loadu_ps(m0, b), b1 = _mm512_maskz_loadu_ps(m1, b + 16);
        _mm_prefetch(reinterpret_cast<const char*>(b + kAhead * ldb), _MM_HINT_T0);
        _mm_prefetch(reinterpret_cast<const char*>(b + kAhead * ldb + 16), _MM_HINT_T0);
#pragma GCC unroll 12
        for (int r = 0; r < R; ++r) {
            const __m512 ar = _mm512_set1_ps(a[r]);
            acc[r][0] = _mm512_fmadd_ps(ar, b0, acc[r][0]);
            acc[r][1] = _mm512_fmadd_ps(ar, b1, acc[r][1]);
        }
        a += lda;
        b += ldb;
    }
    store_rows<R>(acc, R, c, ldc, m0, m1, bias, load_c);
}
template <int R = MR>
inline void tile_in_place_rows(int mr, int64_t steps, const float* a, int64_t lda, const float* b, int64_t ldb, float* c,
                               int64_t ldc, __mmask16 m0, __mmask16 m1, const float* bias, bool load_c) {
    if constexpr (R > 1) {
        if (mr < R) return tile_in_place_rows<R - 1>(mr, steps, a, lda, b, ldb, c, ldc, m0, m1, bias, load_c);
    }
    tile_in_place<R>(steps, a, lda, b, ldb, c, ldc, m0, m1, bias, load_c);
}
// C = bias (or 0) where K is 0 and the product adds nothing.
void fill_bias(const GemmArgs& g) {
    for (int64_t i = 0; i < g.M; ++i)
        for (int64_t j = 0; j < g.N; ++j) g.C[i * g.ldc + j] = g.bias ? g.bias[j] : 0.0f;
}

// The loops of the in-place path: the same k blocks as blocked(), and for each, every
// 32-column block of B against every 12-row block of A^T. (The other loop order, for
// products wider than tall, measured the same.)
inline void in_place(const GemmArgs& g) {
    if (g.M <= 0 || g.N <= 0) return;
    if (g.K <= 0) {
        if (!g.accumulate) fill_bias(g);
        return;
    }
    for (int64_t k0 = 0; k0 < g.K; k0 += KC) {
        const int64_t kc = min64(KC, g.K - k0);
        const bool load_c = g.accumulate || k0 > 0;
        const float* bias = load_c ? nullptr : g.bias;
        for (int64_t j = 0; j < g.N; j += NR) {
            const int64_t nr = min64(NR, g.N - j);
            for (int64_t p = 0; p < g.M; p += MR)
                tile_in_place_rows(int(min64(MR, g.M - p)), kc, g.A + k0 * g.lda + p, g.lda, g.B + k0 * g.ldb + j,
                                   g.ldb, g.C + p * g.ldc + j, g.ldc, lanes(nr), lanes(nr - 16), bias ? bias + j : nullptr,
                                   load_c);
        }
    }
}

// The loops over blocks, panels and tiles, for either precision: kb values of k per block,
// kstep of them per packed panel row; row packs them (pack_*_panels), madd multiplies (tile).
template <int kstep, class Row, class Madd>
void blocked(const GemmArgs& g, float* work, int64_t kb, Row row, Madd madd) {
    if (g.M <= 0 || g.N <= 0) return;
    if (g.K <= 0) {
        if (!g.accumulate) fill_bias(g);
        return;
    }
    float* Bp = work;
    float* Ap = work + round_up(g.N, NR) * ((kb + kstep - 1) / kstep);
    for (int64_t k0 = 0; k0 < g.K; k0 += kb) {
        const int64_t kc = min64(kb, g.K - k0), steps = (kc + kstep - 1) / kstep;
        pack_b_panels<kstep>(Bp, g, k0, kc, row);
        const bool load_c = g.accumulate || k0 > 0;
        const float* bias = load_c ? nullptr : g.bias;
        for (int64_t m0 = 0; m0 < g.M; m0 += MC) {
            const int64_t mc = min64(MC, g.M - m0);
            pack_a_panels<kstep>(Ap, g, m0, mc, k0, kc, row);
            for (int64_t j = 0; j < g.N; j += NR) {
                const int64_t nr = min64(NR, g.N - j);
                const __mmask16 lo = lanes(nr), hi = lanes(nr - 16);
                for (int64_t p = 0; p < mc; p += MR)
                    tile(madd, steps, Ap + p * steps, Bp + j * steps, g.C + (m0 + p) * g.ldc + j, g.ldc,
                         int(min64(MR, mc - p)), lo, hi, bias ? bias + j : nullptr, load_c);
            }
        }
    }
}

}  // namespace
}  // namespace fs::flow::detail
