// attention16 (kernels.h: heads of 16 channels over at most 16 keys, the compact
// conditioner's attention) on AVX-512F, for kernels.h's dispatch and the tests. Its own
// translation unit (attention16_avx512.cpp, compiled with -mavx512f) that includes nothing
// but <cstdint> and <immintrin.h>, under packed_linear_kernels.h's rule: no inline or
// template code another TU instantiates may be compiled with AVX-512.
//
// One zmm register holds a head's 16 channels, or one query's scores over the keys (lanes
// j >= Tk masked off). Same contract and layouts as kernels::attention16_forward and
// attention16_backward; the sums run in another order, so results agree with the
// template's to rounding, not bit for bit.
#pragma once

#include <cstdint>

namespace fs::flow::detail {

// kernels::AttentionInputs<float> without Eigen's types: q (S*Tq rows, ldq apart), k and v
// (S*Tk rows, ldkv apart), H heads of 16 channels (head h at column 16 h), Tk <= 16.
struct Attention16Args {
    const float* q;
    int64_t ldq;
    const float* k;
    const float* v;
    int64_t ldkv;
    int64_t S, Tq, Tk, H;
    float scale;
};

// o (S*Tq rows, ldo apart) = softmax(scale Q K^T) V per sequence and head; P (S x H x Tq x
// Tk) gets the probabilities.
void attention16_forward_avx512(float* o, int64_t ldo, float* P, const Attention16Args& a);
// dout (S*Tq rows, ldo apart) -> dq (S*Tq rows, lddq apart), dk and dv (S*Tk rows, lddkv
// apart): added into them, or written where set.
void attention16_backward_avx512(float* dq, int64_t lddq, float* dk, float* dv, int64_t lddkv, const float* dout,
                                 int64_t ldo, const float* P, const Attention16Args& a, bool set);
// Whether the two were compiled with AVX-512 (false: the compiler lacks -mavx512f, and
// kernels.h never calls them).
bool attention16_avx512_built();

}  // namespace fs::flow::detail
