// LayerNorm over rows of 64 channels (kernels.h: layernorm_forward, layernorm_backward; the
// compact and lstm configurations' d_model), on AVX-512F for kernels.h's dispatch and the
// tests. Its own translation unit (layernorm_avx512.cpp, compiled with -mavx512f) under
// packed_linear_kernels.h's rule. A row is four registers, so a row's mean, variance and
// the backward pass's two sums are four-register trees; results agree with the template's
// to rounding, not bit for bit.
#pragma once

#include <cstdint>

namespace fs::flow::detail {

// y (N x 64, row stride ldy) = (x - mean) rstd w + b, population variance, eps 1e-5;
// mean[i] and rstd[i] = 1 / sqrt(var + eps) saved per row.
void layernorm64_forward_avx512(float* y, int64_t ldy, float* mean, float* rstd, const float* x, int64_t ldx, const float* w,
                                const float* b, int64_t N);
// dx += the gradient through the normalisation for dy (N x 64), with the forward pass's x,
// mean and rstd; dw += sum over rows of dy (x - mean) rstd and db += sum of dy, where not null.
void layernorm64_backward_avx512(float* dx, int64_t lddx, float* dw, float* db, const float* dy, int64_t lddy, const float* x,
                                 int64_t ldx, const float* mean, const float* rstd, const float* w, int64_t N);
// Whether the two were compiled with AVX-512 (false: never called).
bool layernorm_avx512_built();

}  // namespace fs::flow::detail
