// The operands of the flow's multi-head attention as views (kernels.h: attention_forward,
// attention_backward, band_attention_*), in a header of their own so that the AVX-512
// kernels (attention16_kernels.h), which include no Eigen, take the same structs.
//
// Full attention for S independent sequences: per sequence s and head h,
// O = softmax(scale Q K^T) V with Q (Tq x dh), K, V (Tk x dh). q row r of sequence s is
// q + (s*Tq + r)*ldq, head h at column h*dh (the same for k, v, o).
#pragma once

#include <cstddef>

namespace fs::flow::kernels {

// q (S*Tq rows, ldq apart), k and v (S*Tk rows, ldkv apart, often interleaved in one Q|K|V
// buffer), the sizes and the score scale (1/sqrt(dh)). Strides and sizes are Eigen::Index.
template <class T>
struct AttentionInputs {
    const T* q;
    std::ptrdiff_t ldq;
    const T* k;
    const T* v;
    std::ptrdiff_t ldkv;
    std::ptrdiff_t S, Tq, Tk, H, dh;
    T scale;
};
// Gradients of q, k, v: the same layouts with their own row strides.
template <class T>
struct AttentionGrads {
    T* dq;
    std::ptrdiff_t lddq;
    T* dk;
    T* dv;
    std::ptrdiff_t lddkv;
};

}  // namespace fs::flow::kernels
