// Tensor kernels of the flow, forward and backward side by side (llm.c style).
//
// Everything is row-major, batch first, on raw pointers with explicit leading dimensions
// (ld = distance in elements between consecutive rows), templated on the scalar type
// (float for the model, double for the gradient checks). Matrix products go through
// Eigen::Map, so the hot paths are Eigen GEMMs on the caller's buffers.
//
// Backward functions ADD into their gradient outputs (d_in, dW, db), so a caller zeroes
// them first or accumulates over several uses; a null gradient pointer skips that term.
#pragma once

#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

namespace fs::flow::k {

using Index = Eigen::Index;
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
template <class T>
void linear_forward(T* y, Index ldy, const T* x, Index ldx, const T* W, const T* b, Index N, Index in, Index out) {
    auto Y = mat(y, N, out, ldy);
    Y.noalias() = cmat(x, N, in, ldx) * cmat(W, out, in, in).transpose();
    if (b) Y.rowwise() += CRowVecMap<T>(b, out);
}
// Same, adding into y (y += x W^T [+ b]).
template <class T>
void linear_forward_add(T* y, Index ldy, const T* x, Index ldx, const T* W, const T* b, Index N, Index in, Index out) {
    auto Y = mat(y, N, out, ldy);
    Y.noalias() += cmat(x, N, in, ldx) * cmat(W, out, in, in).transpose();
    if (b) Y.rowwise() += CRowVecMap<T>(b, out);
}
// dx += dy W (dx = dy W with set_dx);  dW += dy^T x;  db += colsum(dy).
template <class T>
void linear_backward(T* dx, Index lddx, T* dW, T* db, const T* dy, Index lddy, const T* x, Index ldx, const T* W,
                     Index N, Index in, Index out, bool set_dx = false) {
    auto DY = cmat(dy, N, out, lddy);
    if (dx && set_dx) mat(dx, N, in, lddx).noalias() = DY * cmat(W, out, in, in);
    else if (dx) mat(dx, N, in, lddx).noalias() += DY * cmat(W, out, in, in);
    if (dW) mat(dW, out, in, in).noalias() += DY.transpose() * cmat(x, N, in, ldx);
    if (db) RowVecMap<T>(db, out) += DY.colwise().sum();
}

// ---------------------------------------------------------------------------------------
// LayerNorm over the last dim (population variance, eps 1e-5), affine. Saves mean and
// 1/std per row for the backward pass.
template <class T>
void layernorm_forward(T* y, Index ldy, T* mean, T* rstd, const T* x, Index ldx, const T* w, const T* b, Index N, Index C) {
    // Eigen's vectorised row reductions rather than scalar loops.
    const CArrMap<T> W(w, C), B(b, C);
    for (Index i = 0; i < N; ++i) {
        const CArrMap<T> X(x + i * ldx, C);
        const T m = X.sum() / T(C);
        const T v = (X - m).square().sum() / T(C);
        const T r = T(1) / std::sqrt(v + T(1e-5));
        ArrMap<T>(y + i * ldy, C) = ((X - m) * r) * W + B;
        mean[i] = m;
        rstd[i] = r;
    }
}
template <class T>
void layernorm_backward(T* dx, Index lddx, T* dw, T* db, const T* dy, Index lddy, const T* x, Index ldx,
                        const T* mean, const T* rstd, const T* w, Index N, Index C) {
    for (Index i = 0; i < N; ++i) {
        const T* xi = x + i * ldx;
        const T* gi = dy + i * lddy;
        const T m = mean[i], r = rstd[i];
        T s1 = 0, s2 = 0;
        for (Index c = 0; c < C; ++c) {
            const T n = (xi[c] - m) * r, dn = gi[c] * w[c];
            s1 += dn;
            s2 += dn * n;
        }
        s1 /= T(C);
        s2 /= T(C);
        T* di = dx + i * lddx;
        for (Index c = 0; c < C; ++c) {
            const T n = (xi[c] - m) * r, dn = gi[c] * w[c];
            di[c] += (dn - s1 - n * s2) * r;
            if (dw) dw[c] += gi[c] * n;
            if (db) db[c] += gi[c];
        }
    }
}

// ---------------------------------------------------------------------------------------
// GELU, tanh form: 0.5 x (1 + tanh(sqrt(2/pi) (x + 0.044715 x^3))). Contiguous n values.
template <class T>
void gelu_forward(T* y, const T* x, Index n) {
    const T k0 = T(0.7978845608028654), k1 = T(0.044715);
    CArrMap<T> X(x, n);
    ArrMap<T>(y, n) = T(0.5) * X * (T(1) + (k0 * (X + k1 * X * X * X)).tanh());
}
template <class T>
void gelu_backward(T* dx, const T* dy, const T* x, Index n, bool set_dx = false) {
    const T k0 = T(0.7978845608028654), k1 = T(0.044715);
    CArrMap<T> X(x, n);
    const auto t = (k0 * (X + k1 * X * X * X)).tanh();
    const auto g = CArrMap<T>(dy, n) * (T(0.5) * (T(1) + t) + T(0.5) * X * (T(1) - t * t) * k0 * (T(1) + T(3) * k1 * X * X));
    if (set_dx) ArrMap<T>(dx, n) = g;
    else ArrMap<T>(dx, n) += g;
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
template <class T>
void attention_forward(T* o, Index ldo, T* P, const T* q, Index ldq, const T* kk, const T* v, Index ldkv,
                       Index S, Index Tq, Index Tk, Index H, Index dh, T scale) {
    for (Index s = 0; s < S; ++s)
        for (Index h = 0; h < H; ++h) {
            T* p = P + (s * H + h) * Tq * Tk;
            auto Q = cmat(q + s * Tq * ldq + h * dh, Tq, dh, ldq);
            auto K = cmat(kk + s * Tk * ldkv + h * dh, Tk, dh, ldkv);
            auto V = cmat(v + s * Tk * ldkv + h * dh, Tk, dh, ldkv);
            auto Pm = mat(p, Tq, Tk, Tk);
            Pm.noalias() = scale * Q.lazyProduct(K.transpose());
            softmax_rows(p, Tq, Tk, Tk);
            mat(o + s * Tq * ldo + h * dh, Tq, dh, ldo).noalias() = Pm.lazyProduct(V);
        }
}
// Adds dq, dk, dv (same layouts as q, k, v); with set, writes them (every entry is
// written once, so no zeroing is needed). scratch: Tq * Tk values.
template <class T>
void attention_backward(T* dq, Index lddq, T* dk, T* dv, Index lddkv, const T* dout, Index ldo, const T* P,
                        const T* q, Index ldq, const T* kk, const T* v, Index ldkv, Index S, Index Tq, Index Tk,
                        Index H, Index dh, T scale, T* scratch, bool set = false) {
    for (Index s = 0; s < S; ++s)
        for (Index h = 0; h < H; ++h) {
            const T* p = P + (s * H + h) * Tq * Tk;
            auto Pm = cmat(p, Tq, Tk, Tk);
            auto dO = cmat(dout + s * Tq * ldo + h * dh, Tq, dh, ldo);
            auto Q = cmat(q + s * Tq * ldq + h * dh, Tq, dh, ldq);
            auto K = cmat(kk + s * Tk * ldkv + h * dh, Tk, dh, ldkv);
            auto V = cmat(v + s * Tk * ldkv + h * dh, Tk, dh, ldkv);
            auto dP = mat(scratch, Tq, Tk, Tk);
            dP.noalias() = dO.lazyProduct(V.transpose());
            auto dV = mat(dv + s * Tk * lddkv + h * dh, Tk, dh, lddkv);
            auto dQ = mat(dq + s * Tq * lddq + h * dh, Tq, dh, lddq);
            auto dK = mat(dk + s * Tk * lddkv + h * dh, Tk, dh, lddkv);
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

// Banded causal attention over S sequences of T tokens (q, k, v all T rows per sequence):
// query j sees keys i with j - W < i <= j. Computed in blocks of W queries, so a long
// sequence costs O(T W), not O(T^2). P (S x H x T x W) stores row j's weights at
// r = i - (j - W + 1) (0 where i < 0).
// [h0, h1) restricts the heads (threads split them); default all.
template <class T>
void band_attention_forward(T* o, Index ldo, T* P, const T* q, Index ldq, const T* kk, const T* v, Index ldkv,
                            Index S, Index Tn, Index H, Index dh, Index W, T scale, T* scratch /* W x 2W */,
                            Index h0 = 0, Index h1 = -1) {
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
template <class T>
void band_attention_backward(T* dq, Index lddq, T* dk, T* dv, Index lddkv, const T* dout, Index ldo, const T* P,
                             const T* q, Index ldq, const T* kk, const T* v, Index ldkv, Index S, Index Tn, Index H,
                             Index dh, Index W, T scale, T* scratch /* 2 x W x 2W */) {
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

}  // namespace fs::flow::k
