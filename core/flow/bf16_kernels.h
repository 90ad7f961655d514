// The bf16 matrix-vector kernel's entry points, for packed_gemv.cpp's dispatch and the
// tests. bf16_gemv_avx512.cpp, compiled alone with -mavx512f -mavx512bf16, includes nothing
// but <cstdint>, <immintrin.h>, packed_linear_kernels.h and this header: no inline or
// template code that another TU also instantiates may be compiled with AVX-512 (see
// packed_linear_kernels.h). Call only where bf16_available() (isa.h).
//
// A bf16 matrix is W^T (K x N, N a multiple of kColBlock = 32) in blocks of 32 columns,
// each one contiguous run: for k-pair p (rows 2p and 2p+1; an odd K gets a zero row) 64
// bf16 values, the block's two 16-column halves each as 16 pairs [w(2p, c), w(2p+1, c)].
// Block b starts at b * kpairs * 64. x goes in as kpairs pairs [x(2p), x(2p+1)], packed
// into 32-bit words (low half x(2p)).
//
// Arithmetic, per output column c (what the scalar reference in the tests does):
//   even = b[c] + dot_0 + dot_2 + ...,  odd = 0 + dot_1 + dot_3 + ...,  y[c] = even + odd,
// where each "acc + dot_p" is one _mm512_dpbf16_ps step: acc += w(2p+1,c) x(2p+1), then
// acc += w(2p,c) x(2p); the products are exact in float32, each sum rounds to nearest
// even, denormal inputs and results are flushed to zero. Two chains per half (p even and
// odd) so the dot products' latency overlaps.
#pragma once

#include <cstdint>

namespace fs::flow::detail {

// y[32 b0 .. 32 b1) = W x + bias on blocks [b0, b1) of w (bias: 32 per block).
void gemv_bf16_avx512(float* y, const uint16_t* w, const uint32_t* xpairs, const float* bias, int kpairs, int b0,
                      int b1);
// x (K floats) -> (K + 1) / 2 pairs, each value rounded to nearest even (vcvtne2ps2bf16:
// NaN stays NaN, denormals become zero); an odd K's last pair gets a zero high half.
void bf16_pairs_avx512(uint32_t* xpairs, const float* x, int K);
// Whether the two above were compiled with AVX512_BF16 (false: the compiler lacks
// -mavx512bf16, and they must not be called).
bool bf16_kernels_built();

}  // namespace fs::flow::detail
