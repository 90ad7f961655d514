// The blocked GEMM's bf16 kernel on AVX512_BF16 (gemm_kernels.h; the driver is
// gemm_body.h). Pairs of k are packed as bfloat16 (rounded to nearest even) into 32-bit
// words, so one _mm512_dpbf16_ps does two k per lane where the fp32 tile does one.
// core/CMakeLists.txt compiles this file alone with -mavx512f -mavx512bf16 -mfma; nothing
// but raw intrinsics and internal functions, see gemm_kernels.h.
#include "core/flow/gemm_kernels.h"

#if defined(__AVX512F__) && defined(__AVX512BF16__) && defined(__FMA__)
#include <immintrin.h>

#include "core/flow/gemm_body.h"

namespace fs::flow::detail {
namespace {

// k values per block (pairs x 2): the same bytes per packed panel as fp32's KC.
constexpr int64_t KC16 = 2 * kGemmKc;


// The 32-bit words of k pairs (k, k + 1) for 16 lanes: bfloat16 of lo in the low half, of hi
// in the high half. vcvtne2ps2bf16 rounds both to nearest even into [lo 0..15, hi 0..15];
// one word permute interleaves them.
inline __m512 pairs(__m512 lo, __m512 hi) {
    const __m512i both = (__m512i)_mm512_cvtne2ps_pbh(hi, lo);
    const __m512i order = _mm512_set_epi16(31, 15, 30, 14, 29, 13, 28, 12, 27, 11, 26, 10, 25, 9, 24, 8, 23, 7, 22, 6,
                                           21, 5, 20, 4, 19, 3, 18, 2, 17, 1, 16, 0);
    return _mm512_castsi512_ps(_mm512_permutexvar_epi16(order, both));
}

// As gemm_avx512.cpp's packs with a panel row per k pair: kc values of k -> ceil(kc / 2)
// rows (an odd kc's last pair has a zero high half; a block of 16 k is 8 pairs).
void pack_a16(float* Ap, const GemmArgs& g, int64_t m0, int64_t mc, int64_t k0, int64_t kc) {
    pack_a_panels(Ap, (kc + 1) / 2, g, m0, mc, k0, kc, [](float* panel, int64_t k, const __m512 (&v)[16], int64_t kn) {
        for (int64_t q = 0; 2 * q < kn; ++q)
            _mm512_mask_storeu_ps(panel + (k / 2 + q) * MR, lanes(MR), pairs(v[2 * q], v[2 * q + 1]));
    });
}
void pack_b16(float* Bp, const GemmArgs& g, int64_t k0, int64_t kc) {
    pack_b_panels(Bp, (kc + 1) / 2, g, k0, kc, [](float* half, int64_t k, const __m512 (&v)[16], int64_t kn) {
        for (int64_t q = 0; 2 * q < kn; ++q) _mm512_store_ps(half + (k / 2 + q) * NR, pairs(v[2 * q], v[2 * q + 1]));
    });
}

void tile_bf16(int64_t kp, const float* __restrict a, const float* __restrict b, float* c, int64_t ldc, int mr,
               __mmask16 m0, __mmask16 m1, const float* bias, bool load_c) {
    __m512 acc[MR][2];
#pragma GCC unroll 12
    for (int r = 0; r < MR; ++r) acc[r][0] = acc[r][1] = _mm512_setzero_ps();
    for (int64_t q = 0; q < kp; ++q) {
        const __m512bh b0 = (__m512bh)_mm512_load_ps(b), b1 = (__m512bh)_mm512_load_ps(b + 16);
#pragma GCC unroll 12
        for (int r = 0; r < MR; ++r) {
            const __m512bh ar = (__m512bh)_mm512_set1_ps(a[r]);
            acc[r][0] = _mm512_dpbf16_ps(acc[r][0], ar, b0);
            acc[r][1] = _mm512_dpbf16_ps(acc[r][1], ar, b1);
        }
        a += MR;
        b += NR;
    }
    store_tile(acc, c, ldc, mr, m0, m1, bias, load_c);
}

}  // namespace

void gemm_bf16_avx512(const GemmArgs& g, float* work) { blocked(g, work, KC16, 2, pack_a16, pack_b16, tile_bf16); }

bool gemm_bf16_built() { return true; }

}  // namespace fs::flow::detail

#else   // the compiler has no AVX512_BF16: never called (gemm_bf16_built() is false)

namespace fs::flow::detail {
void gemm_bf16_avx512(const GemmArgs&, float*) {}
bool gemm_bf16_built() { return false; }
}  // namespace fs::flow::detail

#endif
