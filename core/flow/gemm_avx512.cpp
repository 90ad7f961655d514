// The blocked GEMM's fp32 kernel on AVX-512F (gemm_kernels.h; the driver is gemm_body.h).
// core/CMakeLists.txt compiles this file alone with -mavx512f -mfma; nothing but raw
// intrinsics and internal functions, see gemm_kernels.h.
#include "core/flow/gemm_kernels.h"

#if defined(__AVX512F__) && defined(__FMA__)
#include <immintrin.h>

#include "core/flow/gemm_body.h"

namespace fs::flow::detail {
namespace {

// Ap: ceil(mc / MR) panels of kc x MR (op(A)'s rows m0.., k0..; rows past mc are 0).
void pack_a(float* Ap, const GemmArgs& g, int64_t m0, int64_t mc, int64_t k0, int64_t kc) {
    pack_a_panels(Ap, kc, g, m0, mc, k0, kc, [](float* panel, int64_t k, const __m512 (&v)[16], int64_t kn) {
        for (int64_t c = 0; c < kn; ++c) _mm512_mask_storeu_ps(panel + (k + c) * MR, lanes(MR), v[c]);
    });
}
// Bp: ceil(N / NR) panels of kc x NR (op(B)'s rows k0.., every column; columns past N are 0).
void pack_b(float* Bp, const GemmArgs& g, int64_t k0, int64_t kc) {
    pack_b_panels(Bp, kc, g, k0, kc, [](float* half, int64_t k, const __m512 (&v)[16], int64_t kn) {
        for (int64_t c = 0; c < kn; ++c) _mm512_store_ps(half + (k + c) * NR, v[c]);
    });
}

// kc steps of the 12 x 32 tile on packed panels a (kc x MR) and b (kc x NR).
void tile_f32(int64_t kc, const float* __restrict a, const float* __restrict b, float* c, int64_t ldc, int mr,
              __mmask16 m0, __mmask16 m1, const float* bias, bool load_c) {
    __m512 acc[MR][2];
#pragma GCC unroll 12
    for (int r = 0; r < MR; ++r) acc[r][0] = acc[r][1] = _mm512_setzero_ps();
    for (int64_t k = 0; k < kc; ++k) {
        const __m512 b0 = _mm512_load_ps(b), b1 = _mm512_load_ps(b + 16);
#pragma GCC unroll 12
        for (int r = 0; r < MR; ++r) {
            const __m512 ar = _mm512_set1_ps(a[r]);
            acc[r][0] = _mm512_fmadd_ps(ar, b0, acc[r][0]);
            acc[r][1] = _mm512_fmadd_ps(ar, b1, acc[r][1]);
        }
        a += MR;
        b += NR;
    }
    store_tile(acc, c, ldc, mr, m0, m1, bias, load_c);
}

}  // namespace

int64_t gemm_workspace_floats(int64_t N) { return round_up(N, NR) * KC + MC * KC + 64; }

void gemm_f32_avx512(const GemmArgs& g, float* work) { blocked(g, work, KC, 1, pack_a, pack_b, tile_f32); }

bool gemm_avx512_built() { return true; }

}  // namespace fs::flow::detail

#else   // the compiler has no AVX-512: never called (gemm_avx512_built() is false)

namespace fs::flow::detail {
int64_t gemm_workspace_floats(int64_t) { return 0; }
void gemm_f32_avx512(const GemmArgs&, float*) {}
bool gemm_avx512_built() { return false; }
}  // namespace fs::flow::detail

#endif
