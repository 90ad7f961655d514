// GELU, tanh form (kernels.h: gelu_forward, gelu_backward), on AVX-512F for kernels.h's
// dispatch and the tests. Its own translation unit (gelu_avx512.cpp, compiled with
// -mavx512f) under packed_linear_kernels.h's rule.
//
// With s = sigmoid(2u), u = sqrt(2/pi) (x + 0.044715 x^3): 0.5 (1 + tanh u) = s and
// 1 - tanh^2 u = 4 s (1 - s). The forward pass takes one exponential per element; the
// backward pass none, as gelu(x) = x s gives s = gelu(x) / x. Results agree with the
// template's to rounding, not bit for bit.
#pragma once

#include <cstdint>

namespace fs::flow::detail {

// y = gelu(x), n contiguous values.
void gelu_forward_avx512(float* y, const float* x, int64_t n);
// dx (+)= dy gelu'(x), n contiguous values: written where set, else added. y = gelu(x) as
// gelu_forward_avx512 wrote it.
void gelu_backward_avx512(float* dx, const float* dy, const float* x, const float* y, int64_t n, bool set);
// Whether the two were compiled with AVX-512 (false: never called).
bool gelu_avx512_built();

}  // namespace fs::flow::detail
