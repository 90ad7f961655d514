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

}  // namespace

// Panel row q of a 16-value k block is the pair (2q, 2q + 1); an odd block's last pair has a
// zero high half (v past the block is 0).
void gemm_bf16_avx512(const GemmArgs& g, float* work) {
    blocked<2>(
        g, work, KC16, [](const __m512 (&v)[16], int64_t q) { return pairs(v[2 * q], v[2 * q + 1]); },
        [](__m512 acc, __m512 a, __m512 b) { return _mm512_dpbf16_ps(acc, (__m512bh)a, (__m512bh)b); });
}

bool gemm_bf16_built() { return true; }

}  // namespace fs::flow::detail

#else   // the compiler has no AVX512_BF16: never called (gemm_bf16_built() is false)

namespace fs::flow::detail {
void gemm_bf16_avx512(const GemmArgs&, float*) {}
bool gemm_bf16_built() { return false; }
}  // namespace fs::flow::detail

#endif
