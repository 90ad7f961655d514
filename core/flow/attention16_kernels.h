// attention16 (kernels.h: heads of 16 channels over at most 16 keys, the compact
// conditioner's attention) on AVX-512F, for kernels.h's dispatch and the tests. Its own
// translation unit (attention16_avx512.cpp, compiled with -mavx512f) that includes nothing
// but <cstdint>, <immintrin.h>, avx512_math.h and attention_views.h (plain structs), under
// packed_linear_kernels.h's rule: no inline or template code another TU instantiates may be
// compiled with AVX-512.
//
// One zmm register holds a head's 16 channels, or one query's scores over the keys (lanes
// j >= Tk masked off). Same contract and layouts as kernels::attention16_forward and
// attention16_backward; the sums run in another order, so results agree with the
// template's to rounding, not bit for bit.
#pragma once

#include "core/flow/attention_views.h"

#include <cstdint>

namespace fs::flow::detail {

// a: heads of a.dh = 16 channels (head h at column 16 h) over a.Tk <= 16 keys.
// o (S*Tq rows, ldo apart) = softmax(scale Q K^T) V per sequence and head; P (S x H x Tq x
// Tk) gets the probabilities.
void attention16_forward_avx512(float* o, int64_t ldo, float* P, const kernels::AttentionInputs<float>& a);
// dout (S*Tq rows, ldo apart) -> g.dq, g.dk, g.dv: added into them, or written where set.
void attention16_backward_avx512(const kernels::AttentionGrads<float>& g, const float* dout, int64_t ldo, const float* P,
                                 const kernels::AttentionInputs<float>& a, bool set);
// Whether the two were compiled with AVX-512 (false: the compiler lacks -mavx512f, and
// kernels.h never calls them).
bool attention16_avx512_built();

}  // namespace fs::flow::detail
