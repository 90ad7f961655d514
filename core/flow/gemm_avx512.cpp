// The blocked GEMM's fp32 kernel on AVX-512F (gemm_kernels.h; the driver is gemm_body.h).
// core/CMakeLists.txt compiles this file alone with -mavx512f -mfma; nothing but raw
// intrinsics and internal functions, see gemm_kernels.h.
#include "core/flow/gemm_kernels.h"

#if defined(__AVX512F__) && defined(__FMA__)
#include <immintrin.h>

#include "core/flow/gemm_body.h"

namespace fs::flow::detail {

int64_t gemm_workspace_floats(int64_t N) { return round_up(N, NR) * KC + MC * KC + 64; }

void gemm_f32_avx512(const GemmArgs& g, float* work) {
    blocked<1>(
        g, work, KC, [](const __m512 (&v)[16], int64_t q) { return v[q]; },
        [](__m512 acc, __m512 a, __m512 b) { return _mm512_fmadd_ps(a, b, acc); });
}

void gemm_f32_in_place_avx512(const GemmArgs& g) { in_place(g); }

bool gemm_avx512_built() { return true; }

}  // namespace fs::flow::detail

#else   // the compiler has no AVX-512: never called (gemm_avx512_built() is false)

namespace fs::flow::detail {
int64_t gemm_workspace_floats(int64_t) { return 0; }
void gemm_f32_avx512(const GemmArgs&, float*) {}
void gemm_f32_in_place_avx512(const GemmArgs&) {}
bool gemm_avx512_built() { return false; }
}  // namespace fs::flow::detail

#endif
