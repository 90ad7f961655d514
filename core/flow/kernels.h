// Tensor kernels of the flow, forward and backward side by side (llm.c style).
//
// Everything is row-major, batch first, on raw pointers with explicit leading dimensions
// (ld = distance in elements between consecutive rows), templated on the scalar type
// (float for the model, double for the gradient checks). The Linear layers' large float
// products go through gemm() (gemm.h: the blocked AVX-512 kernel where it runs, fp32 or
// bf16); the others through Eigen::Map, as Eigen GEMMs on the caller's buffers.
//
// Backward functions ADD into their gradient outputs (d_in, dW, db), so a caller zeroes
// them first or accumulates over several uses; a null gradient pointer skips that term.
#pragma once

#include "core/flow/attention16_kernels.h"
#include "core/flow/attention_views.h"
#include "core/flow/gelu_kernels.h"
#include "core/flow/gemm.h"
#include "core/flow/isa.h"
#include "core/flow/layernorm_kernels.h"
#include "core/flow/packed_linear.h"

#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <type_traits>
#include <vector>

namespace fs::flow::kernels {

using Index = Eigen::Index;
static_assert(std::is_same_v<Index, std::ptrdiff_t>, "attention_views.h spells Eigen::Index as std::ptrdiff_t");
template <class T> using RowMat = Eigen::Matrix<T, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
template <class T> using MatMap = Eigen::Map<RowMat<T>, Eigen::Unaligned, Eigen::OuterStride<>>;
template <class T> using CMatMap = Eigen::Map<const RowMat<T>, Eigen::Unaligned, Eigen::OuterStride<>>;
template <class T> using ArrMap = Eigen::Map<Eigen::Array<T, Eigen::Dynamic, 1>>;
template <class T> using CArrMap = Eigen::Map<const Eigen::Array<T, Eigen::Dynamic, 1>>;
template <class T> using RowVecMap = Eigen::Map<Eigen::Matrix<T, 1, Eigen::Dynamic>>;
template <class T> using CRowVecMap = Eigen::Map<const Eigen::Matrix<T, 1, Eigen::Dynamic>>;

template <class T> MatMap<T> mat(T* p, Index rows, Index cols, Index ld) { return MatMap<T>(p, rows, cols, Eigen::OuterStride<>(ld)); }
template <class T> CMatMap<T> cmat(const T* p, Index rows, Index cols, Index ld) { return CMatMap<T>(p, rows, cols, Eigen::OuterStride<>(ld)); }

// ---------------------------------------------------------------------------------------
// Linear: y (N x out) = x (N x in) W^T + b, W stored (out x in) as PyTorch.
//
// float products of many rows and an output width that is a multiple of 32 (every
// product of the compact conditioner) run on PackedLinear's register-blocked kernel
// (linear_forward_rows, linear_dx_rows), with W^T laid out per call (in x out values,
// against N x in x out multiply-adds): Eigen's GEMM re-packs both operands of these skinny
// products and reaches about half the speed.
constexpr Index kPackedMinRows = 64;
// Only when the row kernels run on AVX-512 (kernel_isa(), chosen at run time): with AVX2's
// 16 vector registers Eigen's GEMM measured faster. (The row kernels themselves run on
// every CPU, so their tests run everywhere.)
inline bool packed_rows() { return kernel_isa() == Isa::Avx512; }
inline bool packed_shape(Index N, Index out) {
    return N >= kPackedMinRows && out % PackedLinear::kColBlock == 0 && packed_rows();
}
// A (rows x cols, row stride lda) transposed into a per-thread buffer (cols x rows).
inline float* packed_transpose(const float* A, Index lda, Index rows, Index cols) {
    thread_local AlignedVector<float> t;
    if (t.size() < size_t(rows * cols)) t.resize(size_t(rows * cols));
    mat(t.data(), cols, rows, rows) = cmat(A, rows, cols, lda).transpose();
    return t.data();
}
// y = x W^T + b on the row kernel; out a multiple of 32.
inline void linear_forward_rows(float* y, Index ldy, const float* x, Index ldx, const float* W, const float* b,
                                Index N, Index in, Index out) {
    gemm_rows(y, ldy, x, ldx, packed_transpose(W, in, out, in), out, b, N, int(in), int(out), false);
}
// dx += dy W (dx = dy W with set) on the row kernel; in a multiple of 32. W (out x in) is
// already the row-major right operand.
inline void linear_dx_rows(float* dx, Index lddx, const float* dy, Index lddy, const float* W, Index N, Index in,
                           Index out, bool set) {
    gemm_rows(dx, lddx, dy, lddy, W, in, nullptr, N, int(out), int(in), !set);
}

// The blocked GEMM takes a float product where it runs, the product is large
// (gemm_worth_blocking) and its reduction is at least kBlockedMinK long; bf16 asks for it
// in bfloat16 whatever the reduction (callers check bf16_available()). So compact's forward
// and dx products (reductions of 64-128) stay on the row kernel. Its dW products (a
// reduction over the chunk's rows into a small matrix) take the blocked kernel's in-place
// path (gemm_in_place) at any length.
constexpr Index kBlockedMinK = 256;
inline bool blocked_shape(Index M, Index N, Index K, Precision p) {
    return gemm_worth_blocking(M, N, K) && (p == Precision::bf16 || (gemm_blocked() && K >= kBlockedMinK));
}

template <class T>
void linear_forward(T* y, Index ldy, const T* x, Index ldx, const T* W, const T* b, Index N, Index in, Index out,
                    Precision p = Precision::fp32) {
    if constexpr (std::is_same_v<T, float>) {
        if (blocked_shape(N, out, in, p)) return gemm({false, true, N, out, in, x, ldx, W, in, y, ldy, b, false}, p);
        if (packed_shape(N, out)) return linear_forward_rows(y, ldy, x, ldx, W, b, N, in, out);
    }
    auto Y = mat(y, N, out, ldy);
    Y.noalias() = cmat(x, N, in, ldx) * cmat(W, out, in, in).transpose();
    if (b) Y.rowwise() += CRowVecMap<T>(b, out);
}
// dx += dy W (dx = dy W with set). W's rows are ldw apart (default: in).
template <class T>
void linear_dx(T* dx, Index lddx, const T* dy, Index lddy, const T* W, Index N, Index in, Index out, bool set,
               Precision p = Precision::fp32, Index ldw = 0) {
    if (ldw == 0) ldw = in;
    if constexpr (std::is_same_v<T, float>) {
        if (blocked_shape(N, in, out, p)) return gemm({false, false, N, in, out, dy, lddy, W, ldw, dx, lddx, nullptr, !set}, p);
        if (ldw == in && packed_shape(N, in)) return linear_dx_rows(dx, lddx, dy, lddy, W, N, in, out, set);
    }
    auto DX = mat(dx, N, in, lddx);
    if (set) DX.noalias() = cmat(dy, N, out, lddy) * cmat(W, out, in, ldw);
    else DX.noalias() += cmat(dy, N, out, lddy) * cmat(W, out, in, ldw);
}
// dW += dy^T x, a reduction over the N rows.
template <class T>
void linear_dw(T* dW, const T* dy, Index lddy, const T* x, Index ldx, Index N, Index in, Index out,
               Precision p = Precision::fp32) {
    if constexpr (std::is_same_v<T, float>) {
        const GemmArgs g{true, false, out, in, N, dy, lddy, x, ldx, dW, in, nullptr, true};
        if (blocked_shape(out, in, N, p) || (p == Precision::fp32 && gemm_in_place(g))) return gemm(g, p);
    }
    // (Elsewhere Eigen's GEMM: it measured faster than the row kernel on this long reduction.)
    mat(dW, out, in, in).noalias() += cmat(dy, N, out, lddy).transpose() * cmat(x, N, in, ldx);
}
// dx += dy W (dx = dy W with set_dx);  dW += dy^T x;  db += colsum(dy). Null pointers
// skip their term.
template <class T>
void linear_backward(T* dx, Index lddx, T* dW, T* db, const T* dy, Index lddy, const T* x, Index ldx, const T* W,
                     Index N, Index in, Index out, bool set_dx = false, Precision p = Precision::fp32) {
    if (dx) linear_dx(dx, lddx, dy, lddy, W, N, in, out, set_dx, p);
    if (dW) linear_dw(dW, dy, lddy, x, ldx, N, in, out, p);
    // row by row: a column-wise sum of a row-major matrix walks each column with a stride
    if (db) {
        RowVecMap<T> B(db, out);
        for (Index i = 0; i < N; ++i) B += CRowVecMap<T>(dy + i * lddy, out);
    }
}

// ---------------------------------------------------------------------------------------
// LayerNorm over the last dim (population variance, eps 1e-5), affine. Saves mean and
// 1/std per row for the backward pass.
// Both directions take rows of CC channels (Eigen::Dynamic: C), so that d_model 64 runs on
// fixed-size arrays; Eigen's vectorised row reductions rather than scalar loops.
template <class T, int CC>
void layernorm_forward_rows(T* y, Index ldy, T* mean, T* rstd, const T* x, Index ldx, const T* w, const T* b, Index N,
                            Index C) {
    using CMap = Eigen::Map<const Eigen::Array<T, CC, 1>>;
    const CMap W(w, C), B(b, C);
    for (Index i = 0; i < N; ++i) {
        const CMap X(x + i * ldx, C);
        const T m = X.sum() / T(C);
        const T v = (X - m).square().sum() / T(C);
        const T r = T(1) / std::sqrt(v + T(1e-5));
        Eigen::Map<Eigen::Array<T, CC, 1>>(y + i * ldy, C) = ((X - m) * r) * W + B;
        mean[i] = m;
        rstd[i] = r;
    }
}
// float rows of 64 run on AVX-512 (layernorm_kernels.h) where kernel_isa() chose it.
inline bool layernorm_avx512() {
    static const bool ok = kernel_isa() == Isa::Avx512 && detail::layernorm_avx512_built();
    return ok;
}
template <class T>
void layernorm_forward(T* y, Index ldy, T* mean, T* rstd, const T* x, Index ldx, const T* w, const T* b, Index N, Index C) {
    if constexpr (std::is_same_v<T, float>)
        if (C == 64 && layernorm_avx512()) return detail::layernorm64_forward_avx512(y, ldy, mean, rstd, x, ldx, w, b, N);
    if (C == 64) layernorm_forward_rows<T, 64>(y, ldy, mean, rstd, x, ldx, w, b, N, C);
    else layernorm_forward_rows<T, Eigen::Dynamic>(y, ldy, mean, rstd, x, ldx, w, b, N, C);
}
template <class T, int CC>
void layernorm_backward_rows(T* dx, Index lddx, T* dw, T* db, const T* dy, Index lddy, const T* x, Index ldx,
                             const T* mean, const T* rstd, const T* w, Index N, Index C) {
    using A = Eigen::Array<T, CC, 1>;
    using CMap = Eigen::Map<const A>;
    using Map = Eigen::Map<A>;
    const CMap W(w, C);
    for (Index i = 0; i < N; ++i) {
        const CMap X(x + i * ldx, C), G(dy + i * lddy, C);
        const T m = mean[i], r = rstd[i];
        const A nrm = (X - m) * r;
        const A dn = G * W;
        const T s1 = dn.sum() / T(C), s2 = (dn * nrm).sum() / T(C);
        Map(dx + i * lddx, C) += (dn - s1 - nrm * s2) * r;
        if (dw) Map(dw, C) += G * nrm;
        if (db) Map(db, C) += G;
    }
}
template <class T>
void layernorm_backward(T* dx, Index lddx, T* dw, T* db, const T* dy, Index lddy, const T* x, Index ldx,
                        const T* mean, const T* rstd, const T* w, Index N, Index C) {
    if constexpr (std::is_same_v<T, float>)
        if (C == 64 && layernorm_avx512())
            return detail::layernorm64_backward_avx512(dx, lddx, dw, db, dy, lddy, x, ldx, mean, rstd, w, N);
    if (C == 64) layernorm_backward_rows<T, 64>(dx, lddx, dw, db, dy, lddy, x, ldx, mean, rstd, w, N, C);
    else layernorm_backward_rows<T, Eigen::Dynamic>(dx, lddx, dw, db, dy, lddy, x, ldx, mean, rstd, w, N, C);
}

// ---------------------------------------------------------------------------------------
// GELU, tanh form: 0.5 x (1 + tanh(sqrt(2/pi) (x + 0.044715 x^3))). Contiguous n values.
// float GELU runs on AVX-512 (gelu_kernels.h) where kernel_isa() chose it.
inline bool gelu_avx512() {
    static const bool ok = kernel_isa() == Isa::Avx512 && detail::gelu_avx512_built();
    return ok;
}
template <class T>
void gelu_forward(T* y, const T* x, Index n) {
    if constexpr (std::is_same_v<T, float>)
        if (gelu_avx512()) return detail::gelu_forward_avx512(y, x, n);
    const T k0 = T(0.7978845608028654), k1 = T(0.044715);
    CArrMap<T> X(x, n);
    ArrMap<T>(y, n) = T(0.5) * X * (T(1) + (k0 * (X + k1 * X * X * X)).tanh());
}
// y: gelu(x) as gelu_forward wrote it. The AVX-512 kernel reads sigmoid(2u) off it
// (gelu_kernels.h); here tanh is evaluated again, once per element into a block on the
// stack: as an Eigen expression used twice in g it would be computed three times.
template <class T>
void gelu_backward(T* dx, const T* dy, const T* x, [[maybe_unused]] const T* y, Index n, bool set_dx = false) {
    if constexpr (std::is_same_v<T, float>)
        if (gelu_avx512()) return detail::gelu_backward_avx512(dx, dy, x, y, n, set_dx);
    const T k0 = T(0.7978845608028654), k1 = T(0.044715);
    constexpr Index kBlock = 512;
    alignas(64) T tb[kBlock];
    for (Index i0 = 0; i0 < n; i0 += kBlock) {
        const Index m = std::min(kBlock, n - i0);
        CArrMap<T> X(x + i0, m);
        ArrMap<T> t(tb, m);
        t = (k0 * (X + k1 * X * X * X)).tanh();
        const auto g =
            CArrMap<T>(dy + i0, m) * (T(0.5) * (T(1) + t) + T(0.5) * X * (T(1) - t * t) * k0 * (T(1) + T(3) * k1 * X * X));
        if (set_dx) ArrMap<T>(dx + i0, m) = g;
        else ArrMap<T>(dx + i0, m) += g;
    }
}

// ReLU. Backward uses the output (y > 0 iff x > 0).
template <class T>
void relu_forward(T* y, const T* x, Index n) { ArrMap<T>(y, n) = CArrMap<T>(x, n).max(T(0)); }
template <class T>
void relu_backward(T* dx, const T* dy, const T* y, Index n, bool set_dx = false) {
    const auto g = (CArrMap<T>(y, n) > T(0)).select(CArrMap<T>(dy, n), T(0));
    if (set_dx) ArrMap<T>(dx, n) = g;
    else ArrMap<T>(dx, n) += g;
}

// ---------------------------------------------------------------------------------------
// Row softmax in place over `cols` entries of `rows` rows (ld apart); entries equal to
// -inf stay 0.
template <class T>
void softmax_rows(T* s, Index rows, Index cols, Index ld) {
    auto S = mat(s, rows, cols, ld);
    for (Index i = 0; i < rows; ++i) {
        auto r = S.row(i).array();
        const T m = r.maxCoeff();
        r = (r - m).exp();
        r /= r.sum();
    }
}
// dS = P o (dP - rowsum(P o dP)), in place on dp.
template <class T>
void softmax_rows_backward(T* dp, const T* p, Index rows, Index cols, Index ld) {
    auto D = mat(dp, rows, cols, ld);
    auto P = cmat(p, rows, cols, ld);
    for (Index i = 0; i < rows; ++i) {
        const T dot = (D.row(i).array() * P.row(i).array()).sum();
        D.row(i).array() = P.row(i).array() * (D.row(i).array() - dot);
    }
}

// ---------------------------------------------------------------------------------------
// Multi-head attention, full (no mask), for S independent sequences:
//   per sequence s and head h: O = softmax(scale Q K^T) V, Q (Tq x dh), K, V (Tk x dh).
// q row r of sequence s is q + (s*Tq + r)*ldq, head h at column h*dh (same for k, v, o).
// P (S x H x Tq x Tk) keeps the probabilities for the backward pass.
//
// The operands: AttentionInputs and AttentionGrads (attention_views.h).
//
// HeadAt: where head h of sequence s starts in a query-side array (q, o, dq, dout: Tq
// rows per sequence), in a key-side one (k, v, dk, dv: Tk rows), and in P.
struct HeadAt {
    Index s, h, Tq, Tk, H, dh;
    Index q(Index ld) const { return s * Tq * ld + h * dh; }
    Index kv(Index ld) const { return s * Tk * ld + h * dh; }
    Index p() const { return (s * H + h) * Tq * Tk; }
};

// Heads of 16 channels over at most 16 keys (compact: 11 tokens, d_model 64, 4 heads)
// take attention16_*: a head's keys are transposed into a 16 x 16 tile so every score
// row is 16 multiply-adds across the keys and every output row 16 across the channels,
// where Eigen's products of these tiny dynamic blocks run scalar.
//
// t[c * 16 + j] = a[j * ld + c] for the Tk rows of a head's 16 channels, 0 for j >= Tk.
template <class T>
void tile16_transpose(T* t, const T* a, Index ld, Index Tk) {
    for (int c = 0; c < 16; ++c)
        for (int j = 0; j < 16; ++j) t[c * 16 + j] = j < Tk ? a[j * ld + c] : T(0);
}
template <class T>
void attention16_forward(T* o, Index ldo, T* P, const AttentionInputs<T>& a) {
    const auto [q, ldq, kk, v, ldkv, S, Tq, Tk, H, dh, scale] = a;
    (void)dh;   // 16
    constexpr int L = 16;
    alignas(64) T kt[L * L];
    alignas(64) T sc[L];
    for (Index s = 0; s < S; ++s)
        for (Index h = 0; h < H; ++h) {
            const HeadAt at{s, h, Tq, Tk, H, L};
            const T* V = v + at.kv(ldkv);
            T* p = P + at.p();
            tile16_transpose(kt, kk + at.kv(ldkv), ldkv, Tk);
            for (Index i = 0; i < Tq; ++i) {
                const T* qi = q + at.q(ldq) + i * ldq;
                for (int j = 0; j < L; ++j) sc[j] = 0;
                for (int c = 0; c < L; ++c) {
                    const T a = qi[c];
                    for (int j = 0; j < L; ++j) sc[j] += a * kt[c * L + j];
                }
                T m = -std::numeric_limits<T>::infinity();
                for (Index j = 0; j < Tk; ++j) m = std::max(m, scale * sc[j]);
                for (int j = 0; j < L; ++j) sc[j] = scale * sc[j] - m;
                Eigen::Map<Eigen::Array<T, L, 1>, Eigen::Aligned64> E(sc);
                E = E.exp();
                T sum = 0;
                for (Index j = 0; j < Tk; ++j) sum += sc[j];
                T* pi = p + i * Tk;
                for (Index j = 0; j < Tk; ++j) pi[j] = sc[j] / sum;
                alignas(64) T acc[L] = {};
                for (Index j = 0; j < Tk; ++j) {
                    const T w = pi[j];
                    const T* vj = V + j * ldkv;
                    for (int c = 0; c < L; ++c) acc[c] += w * vj[c];
                }
                T* oi = o + at.q(ldo) + i * ldo;
                for (int c = 0; c < L; ++c) oi[c] = acc[c];
            }
        }
}
// Same contract as attention_backward.
template <class T>
void attention16_backward(const AttentionGrads<T>& g, const T* dout, Index ldo, const T* P, const AttentionInputs<T>& a,
                          bool set) {
    const auto [q, ldq, kk, v, ldkv, S, Tq, Tk, H, dh, scale] = a;
    const auto [dq, lddq, dk, dv, lddkv] = g;
    (void)dh;   // 16
    constexpr int L = 16;
    alignas(64) T vt[L * L];
    alignas(64) T dK[L * L], dV[L * L];
    alignas(64) T dp[L];
    for (Index s = 0; s < S; ++s)
        for (Index h = 0; h < H; ++h) {
            const HeadAt at{s, h, Tq, Tk, H, L};
            const T* K = kk + at.kv(ldkv);
            const T* p = P + at.p();
            tile16_transpose(vt, v + at.kv(ldkv), ldkv, Tk);
            for (int i = 0; i < L * L; ++i) dK[i] = dV[i] = 0;
            for (Index i = 0; i < Tq; ++i) {
                const T* pi = p + i * Tk;
                const T* gi = dout + at.q(ldo) + i * ldo;
                const T* qi = q + at.q(ldq) + i * ldq;
                // dP_ij = dO_i . v_j
                for (int j = 0; j < L; ++j) dp[j] = 0;
                for (int c = 0; c < L; ++c) {
                    const T a = gi[c];
                    for (int j = 0; j < L; ++j) dp[j] += a * vt[c * L + j];
                }
                T dot = 0;
                for (Index j = 0; j < Tk; ++j) dot += pi[j] * dp[j];
                alignas(64) T dqi[L] = {};
                for (Index j = 0; j < Tk; ++j) {
                    const T ds = scale * (pi[j] * (dp[j] - dot)), w = pi[j];
                    const T* kj = K + j * ldkv;
                    T* dkj = dK + j * L;
                    T* dvj = dV + j * L;
                    for (int c = 0; c < L; ++c) {
                        dqi[c] += ds * kj[c];
                        dkj[c] += ds * qi[c];
                        dvj[c] += w * gi[c];
                    }
                }
                T* dqo = dq + at.q(lddq) + i * lddq;
                for (int c = 0; c < L; ++c) dqo[c] = set ? dqi[c] : dqo[c] + dqi[c];
            }
            for (Index j = 0; j < Tk; ++j) {
                T* dko = dk + at.kv(lddkv) + j * lddkv;
                T* dvo = dv + at.kv(lddkv) + j * lddkv;
                for (int c = 0; c < L; ++c) {
                    dko[c] = set ? dK[j * L + c] : dko[c] + dK[j * L + c];
                    dvo[c] = set ? dV[j * L + c] : dvo[c] + dV[j * L + c];
                }
            }
        }
}

// Heads attention16 takes: 16 channels over at most 16 keys (compact's 11 tokens). Its
// float version runs on AVX-512 (attention16_kernels.h) where kernel_isa() chose it.
inline bool attention16_fits(Index dh, Index Tk) { return dh == 16 && Tk <= 16; }
inline bool attention16_avx512() {
    static const bool ok = kernel_isa() == Isa::Avx512 && detail::attention16_avx512_built();
    return ok;
}

template <class T>
void attention_forward(T* o, Index ldo, T* P, const AttentionInputs<T>& a) {
    const auto [q, ldq, kk, v, ldkv, S, Tq, Tk, H, dh, scale] = a;
    if (attention16_fits(dh, Tk)) {
        if constexpr (std::is_same_v<T, float>)
            if (attention16_avx512()) return detail::attention16_forward_avx512(o, ldo, P, a);
        attention16_forward(o, ldo, P, a);
        return;
    }
    for (Index s = 0; s < S; ++s)
        for (Index h = 0; h < H; ++h) {
            const HeadAt at{s, h, Tq, Tk, H, dh};
            T* p = P + at.p();
            auto Q = cmat(q + at.q(ldq), Tq, dh, ldq);
            auto K = cmat(kk + at.kv(ldkv), Tk, dh, ldkv);
            auto V = cmat(v + at.kv(ldkv), Tk, dh, ldkv);
            auto Pm = mat(p, Tq, Tk, Tk);
            Pm.noalias() = scale * Q.lazyProduct(K.transpose());
            softmax_rows(p, Tq, Tk, Tk);
            mat(o + at.q(ldo), Tq, dh, ldo).noalias() = Pm.lazyProduct(V);
        }
}
// dout (S*Tq rows, ldo apart) -> adds into g.dq, g.dk, g.dv; with set, writes them (every
// entry is written once, so no zeroing is needed). scratch: Tq * Tk values.
template <class T>
void attention_backward(const AttentionGrads<T>& g, const T* dout, Index ldo, const T* P, const AttentionInputs<T>& a,
                        T* scratch, bool set = false) {
    const auto [q, ldq, kk, v, ldkv, S, Tq, Tk, H, dh, scale] = a;
    const auto [dq, lddq, dk, dv, lddkv] = g;
    if (attention16_fits(dh, Tk)) {
        if constexpr (std::is_same_v<T, float>)
            if (attention16_avx512())
                return detail::attention16_backward_avx512(g, dout, ldo, P, a, set);
        attention16_backward(g, dout, ldo, P, a, set);
        return;
    }
    for (Index s = 0; s < S; ++s)
        for (Index h = 0; h < H; ++h) {
            const HeadAt at{s, h, Tq, Tk, H, dh};
            const T* p = P + at.p();
            auto Pm = cmat(p, Tq, Tk, Tk);
            auto dO = cmat(dout + at.q(ldo), Tq, dh, ldo);
            auto Q = cmat(q + at.q(ldq), Tq, dh, ldq);
            auto K = cmat(kk + at.kv(ldkv), Tk, dh, ldkv);
            auto V = cmat(v + at.kv(ldkv), Tk, dh, ldkv);
            auto dP = mat(scratch, Tq, Tk, Tk);
            dP.noalias() = dO.lazyProduct(V.transpose());
            auto dV = mat(dv + at.kv(lddkv), Tk, dh, lddkv);
            auto dQ = mat(dq + at.q(lddq), Tq, dh, lddq);
            auto dK = mat(dk + at.kv(lddkv), Tk, dh, lddkv);
            if (set) dV.noalias() = Pm.transpose().lazyProduct(dO);
            else dV.noalias() += Pm.transpose().lazyProduct(dO);
            softmax_rows_backward(scratch, p, Tq, Tk, Tk);
            if (set) {
                dQ.noalias() = scale * dP.lazyProduct(K);
                dK.noalias() = scale * dP.transpose().lazyProduct(Q);
            } else {
                dQ.noalias() += scale * dP.lazyProduct(K);
                dK.noalias() += scale * dP.transpose().lazyProduct(Q);
            }
        }
}

// Banded causal attention over S sequences of Tn tokens (a.Tq = a.Tk = Tn: q, k, v all Tn
// rows per sequence): query j sees keys i with j - W < i <= j. Computed in blocks of W
// queries, so a long sequence costs O(Tn W), not O(Tn^2). P (S x H x Tn x W) stores row j's
// weights at r = i - (j - W + 1) (0 where i < 0).
// [h0, h1) restricts the heads (threads split them); default all.
template <class T>
void band_attention_forward(T* o, Index ldo, T* P, const AttentionInputs<T>& a, Index W, T* scratch /* W x 2W */,
                            Index h0 = 0, Index h1 = -1) {
    const auto [q, ldq, kk, v, ldkv, S, Tn, Tk, H, dh, scale] = a;
    (void)Tk;   // = Tn
    const T ninf = -std::numeric_limits<T>::infinity();
    if (h1 < 0) h1 = H;
    for (Index s = 0; s < S; ++s)
        for (Index h = h0; h < h1; ++h)
            for (Index j0 = 0; j0 < Tn; j0 += W) {
                const Index j1 = std::min(Tn, j0 + W), nq = j1 - j0;
                const Index k0 = std::max<Index>(0, j0 - W + 1), nk = j1 - k0;
                auto Q = cmat(q + (s * Tn + j0) * ldq + h * dh, nq, dh, ldq);
                auto K = cmat(kk + (s * Tn + k0) * ldkv + h * dh, nk, dh, ldkv);
                auto V = cmat(v + (s * Tn + k0) * ldkv + h * dh, nk, dh, ldkv);
                auto Sc = mat(scratch, nq, nk, nk);
                Sc.noalias() = scale * (Q * K.transpose());
                for (Index r = 0; r < nq; ++r) {
                    const Index j = j0 + r;
                    for (Index c = 0; c < nk; ++c) {
                        const Index i = k0 + c;
                        if (i > j || i <= j - W) Sc(r, c) = ninf;
                    }
                }
                softmax_rows(scratch, nq, nk, nk);
                mat(o + (s * Tn + j0) * ldo + h * dh, nq, dh, ldo).noalias() = Sc * V;
                for (Index r = 0; r < nq; ++r) {
                    const Index j = j0 + r;
                    T* pr = P + ((s * H + h) * Tn + j) * W;
                    for (Index x = 0; x < W; ++x) {
                        const Index i = j - W + 1 + x;
                        pr[x] = (i >= k0) ? Sc(r, i - k0) : T(0);
                    }
                }
            }
}
// Adds into g.dq, g.dk, g.dv.
template <class T>
void band_attention_backward(const AttentionGrads<T>& g, const T* dout, Index ldo, const T* P,
                             const AttentionInputs<T>& a, Index W, T* scratch /* 2 x W x 2W */) {
    const auto [q, ldq, kk, v, ldkv, S, Tn, Tk, H, dh, scale] = a;
    const auto [dq, lddq, dk, dv, lddkv] = g;
    (void)Tk;   // = Tn
    for (Index s = 0; s < S; ++s)
        for (Index h = 0; h < H; ++h)
            for (Index j0 = 0; j0 < Tn; j0 += W) {
                const Index j1 = std::min(Tn, j0 + W), nq = j1 - j0;
                const Index k0 = std::max<Index>(0, j0 - W + 1), nk = j1 - k0;
                T* pb = scratch;
                T* dp = scratch + W * 2 * W;
                auto Pm = mat(pb, nq, nk, nk);
                for (Index r = 0; r < nq; ++r) {
                    const Index j = j0 + r;
                    const T* pr = P + ((s * H + h) * Tn + j) * W;
                    for (Index c = 0; c < nk; ++c) {
                        const Index x = k0 + c - (j - W + 1);
                        Pm(r, c) = (x >= 0 && x < W) ? pr[x] : T(0);
                    }
                }
                auto dO = cmat(dout + (s * Tn + j0) * ldo + h * dh, nq, dh, ldo);
                auto Q = cmat(q + (s * Tn + j0) * ldq + h * dh, nq, dh, ldq);
                auto K = cmat(kk + (s * Tn + k0) * ldkv + h * dh, nk, dh, ldkv);
                auto V = cmat(v + (s * Tn + k0) * ldkv + h * dh, nk, dh, ldkv);
                auto dP = mat(dp, nq, nk, nk);
                dP.noalias() = dO * V.transpose();
                mat(dv + (s * Tn + k0) * lddkv + h * dh, nk, dh, lddkv).noalias() += Pm.transpose() * dO;
                softmax_rows_backward(dp, pb, nq, nk, nk);
                mat(dq + (s * Tn + j0) * lddq + h * dh, nq, dh, lddq).noalias() += scale * (dP * K);
                mat(dk + (s * Tn + k0) * lddkv + h * dh, nk, dh, lddkv).noalias() += scale * (dP.transpose() * Q);
            }
}

}  // namespace fs::flow::kernels
