// `lstm` conditioner (the paper's Table 1 middle row, MoGlow's recurrent coupling): a
// one-layer LSTM reads the tau context frames u_j = [x_{t-tau+j}; c_{t-tau+j}] (66 each,
// j = 0..tau-1, the compact conditioner's context tokens; tau = the config's context, 10
// by default), from a zero state; its last hidden state h_{tau-1} (H) and the query
// [a'_t; c_t] (34) feed the coupling head, one ReLU layer of width F and a
// zero-initialised linear layer F -> 64 (mu = out[0:32], s = out[32:64]).
//
//   gates_j = u_j W_ih^T + h_{j-1} W_hh^T + b      (4H, PyTorch's order i | f | g | o)
//   c_j = sigmoid(f) * c_{j-1} + sigmoid(i) * tanh(g),  h_j = sigmoid(o) * tanh(c_j)
//   mus = head(relu(mlp([h_{tau-1}; a'_t; c_t])))
//
// Rows are independent (every row carries its own tau frames), so training samples and
// synthesis are as compact's. One bias per gate (PyTorch's b_ih + b_hh). H = d_model,
// F = d_ff. Parameter names: lstm.{weight_ih,weight_hh,bias}, mlp.{weight,bias}, head.{weight,bias}.
//
// Activations (per row, row-major, the tau steps of a row consecutive): the gates after
// their nonlinearities (tau x 4H), c_j and h_j (tau x H each); then the head's input, its
// hidden layer before and after ReLU. The backward pass runs through time by hand.
#pragma once

#include "core/flow/conditioner.h"
#include "core/flow/kernels.h"

#include <cstring>

namespace fs::flow {

template <class T>
class LstmConditioner final : public Conditioner<T> {
public:
    static constexpr int kQuery = kDA + kDC;     // 34: [a'_t; c_t]

    // context: the LSTM's time steps (the context frames).
    LstmConditioner(ParamStore<T>& ps, const std::string& prefix, int context, int hidden, int d_ff)
        : S_(context), H_(hidden), F_(d_ff) {
        w_ih = ps.add(prefix + "lstm.weight_ih", {4 * H_, kCtxIn});
        w_hh = ps.add(prefix + "lstm.weight_hh", {4 * H_, H_});
        b = ps.add(prefix + "lstm.bias", {4 * H_});
        h0_w = ps.add(prefix + "mlp.weight", {F_, H_ + kQuery});
        h0_b = ps.add(prefix + "mlp.bias", {F_});
        h1_w = ps.add(prefix + "head.weight", {2 * kDB, F_});
        h1_b = ps.add(prefix + "head.bias", {2 * kDB});
    }

    void init(Rng& rng, ParamStore<T>& ps) override {
        // PyTorch's LSTM init: every weight and bias U(-1/sqrt(H), 1/sqrt(H)).
        const double bound = 1.0 / std::sqrt(static_cast<double>(H_));
        for (int id : {w_ih, w_hh, b})
            for (int64_t i = 0; i < ps.size(id); ++i) ps.val(id)[i] = T((2 * rng.uniform() - 1) * bound);
        init_linear(rng, ps.val(h0_w), ps.val(h0_b), F_, H_ + kQuery);
        // head stays zero: every coupling starts as the identity up to sigmoid(2).
    }

    size_t acts_size(const Rows<T>& r) const override { return layout(nullptr, r.n).c.used; }
    size_t scratch_size(const Rows<T>& r) const override { return scratch_layout(nullptr, r.n).c.used; }
    double flops_per_row(const Rows<T>&) const override {
        const double H = H_, F = F_;
        // input projection of tau steps, recurrence of tau - 1 (h_{-1} = 0), head
        return 2.0 * S_ * kCtxIn * 4 * H + 2.0 * (S_ - 1) * H * 4 * H + 2.0 * (H + kQuery) * F + 2.0 * F * 2 * kDB;
    }

    void forward(T* acts, const T* a, int64_t lda, const Rows<T>& r, T* mus, const ParamStore<T>& ps) const override {
        using namespace kernels;
        const int64_t n = r.n, H = H_, G4 = 4 * H_, S = S_;
        auto A = layout(acts, n);
        // every step's input projection in one product: gates (n*tau x 4H) = u W_ih^T + b
        linear_forward(A.gates, G4, r.ctx, kCtxIn, ps.val(w_ih), ps.val(b), n * S, kCtxIn, G4);
        for (int64_t j = 0; j < S; ++j) {
            T* gj = A.gates + j * G4;   // rows i at i*S*4H
            if (j > 0)
                mat(gj, n, G4, S * G4).noalias() +=
                    cmat(A.h + (j - 1) * H, n, H, S * H) * cmat(ps.val(w_hh), G4, H, H).transpose();
            for (int64_t i = 0; i < n; ++i) {
                T* g = gj + i * S * G4;
                const T* cprev = j > 0 ? A.cell + (i * S + j - 1) * H : nullptr;
                T* c = A.cell + (i * S + j) * H;
                T* h = A.h + (i * S + j) * H;
                for (int64_t k = 0; k < H; ++k) {
                    const T ig = sigmoid(g[k]), fg = sigmoid(g[H + k]), gg = std::tanh(g[2 * H + k]), og = sigmoid(g[3 * H + k]);
                    g[k] = ig;
                    g[H + k] = fg;
                    g[2 * H + k] = gg;
                    g[3 * H + k] = og;
                    c[k] = (cprev ? fg * cprev[k] : T(0)) + ig * gg;
                    h[k] = og * std::tanh(c[k]);
                }
            }
        }
        // head input [h_{tau-1}; a'_t; c_t]
        const int64_t Q = H + kQuery;
        for (int64_t i = 0; i < n; ++i) {
            T* q = A.q + i * Q;
            std::memcpy(q, A.h + (i * S + S - 1) * H, sizeof(T) * static_cast<size_t>(H));
            std::memcpy(q + H, a + i * lda, sizeof(T) * kDA);
            std::memcpy(q + H + kDA, r.ct + i * kDC, sizeof(T) * kDC);
        }
        linear_forward(A.pre, F_, A.q, Q, ps.val(h0_w), ps.val(h0_b), n, Q, F_);
        relu_forward(A.post, A.pre, n * F_);
        linear_forward(mus, 2 * kDB, A.post, F_, ps.val(h1_w), ps.val(h1_b), n, F_, 2 * kDB);
    }

    void backward(T* acts, T* scratch, const T*, int64_t, const Rows<T>& r, const T* dmus, T* da, int64_t ldda, T* g,
                  const ParamStore<T>& ps) const override {
        using namespace kernels;
        const int64_t n = r.n, H = H_, G4 = 4 * H_, S = S_, Q = H + kQuery;
        auto A = layout(acts, n);
        auto D = scratch_layout(scratch, n);
        const auto Gr = [&](int id) { return g + ps.offset[static_cast<size_t>(id)]; };
        // head
        linear_backward(D.dpost, F_, Gr(h1_w), Gr(h1_b), dmus, 2 * kDB, A.post, F_, ps.val(h1_w), n, F_, 2 * kDB, true);
        relu_backward(D.dpre, D.dpost, A.post, n * F_, true);
        linear_backward(D.dq, Q, Gr(h0_w), Gr(h0_b), D.dpre, F_, A.q, Q, ps.val(h0_w), n, Q, F_, true);
        mat(da, n, kDA, ldda) += cmat(D.dq + H, n, kDA, Q);
        // through time: dh (n x H) starts as dL/dh_{tau-1}, dc (n x H) at zero
        for (int64_t i = 0; i < n; ++i) std::memcpy(D.dh + i * H, D.dq + i * Q, sizeof(T) * static_cast<size_t>(H));
        std::memset(D.dc, 0, sizeof(T) * static_cast<size_t>(n * H));
        for (int64_t j = S - 1; j >= 0; --j) {
            for (int64_t i = 0; i < n; ++i) {
                const T* gt = A.gates + (i * S + j) * G4;   // i, f, g, o after their nonlinearities
                const T* c = A.cell + (i * S + j) * H;
                const T* cprev = j > 0 ? A.cell + (i * S + j - 1) * H : nullptr;
                T* dG = D.dgates + (i * S + j) * G4;        // dL/d(pre-activation gates)
                T* dh = D.dh + i * H;
                T* dc = D.dc + i * H;
                for (int64_t k = 0; k < H; ++k) {
                    const T ig = gt[k], fg = gt[H + k], gg = gt[2 * H + k], og = gt[3 * H + k];
                    const T tc = std::tanh(c[k]);
                    const T dck = dc[k] + dh[k] * og * (T(1) - tc * tc);
                    const T cp = cprev ? cprev[k] : T(0);
                    dG[k] = dck * gg * ig * (T(1) - ig);
                    dG[H + k] = dck * cp * fg * (T(1) - fg);
                    dG[2 * H + k] = dck * ig * (T(1) - gg * gg);
                    dG[3 * H + k] = dh[k] * tc * og * (T(1) - og);
                    dc[k] = dck * fg;   // dL/dc_{j-1}
                }
            }
            if (j > 0) {
                // dL/dh_{j-1} = dG_j W_hh; dW_hh += dG_j^T h_{j-1}
                const auto dGj = cmat(D.dgates + j * G4, n, G4, S * G4);
                mat(D.dh, n, H, H).noalias() = dGj * cmat(ps.val(w_hh), G4, H, H);
                mat(Gr(w_hh), G4, H, H).noalias() += dGj.transpose() * cmat(A.h + (j - 1) * H, n, H, S * H);
            }
        }
        // input projection of every step at once (the context is data: no dL/du)
        linear_backward<T>(nullptr, 0, Gr(w_ih), Gr(b), D.dgates, G4, r.ctx, kCtxIn, ps.val(w_ih), n * S, kCtxIn, G4);
    }

private:
    struct Acts {
        Carve<T> c;
        T *gates = nullptr;   // n x tau x 4H: i, f, g, o after sigmoid / tanh
        T *cell = nullptr;    // n x tau x H: c_j
        T *h = nullptr;       // n x tau x H: h_j
        T *q = nullptr;       // n x (H + 34): the head's input
        T *pre = nullptr, *post = nullptr;   // n x F: the head's hidden layer before and after ReLU
    };
    struct Scratch {
        Carve<T> c;
        T *dpost = nullptr, *dpre = nullptr, *dq = nullptr, *dh = nullptr, *dc = nullptr, *dgates = nullptr;
    };

    static T sigmoid(T x) { return T(1) / (T(1) + std::exp(-x)); }

    Acts layout(T* base, int64_t n) const {
        const int64_t H = H_, S = S_;
        Acts A{Carve<T>{base}};
        A.gates = A.c.take(n * S * 4 * H);
        A.cell = A.c.take(n * S * H);
        A.h = A.c.take(n * S * H);
        A.q = A.c.take(n * (H + kQuery));
        A.pre = A.c.take(n * F_);
        A.post = A.c.take(n * F_);
        return A;
    }
    Scratch scratch_layout(T* base, int64_t n) const {
        const int64_t H = H_, S = S_;
        Scratch D{Carve<T>{base}};
        D.dpost = D.c.take(n * F_);
        D.dpre = D.c.take(n * F_);
        D.dq = D.c.take(n * (H + kQuery));
        D.dh = D.c.take(n * H);
        D.dc = D.c.take(n * H);
        D.dgates = D.c.take(n * S * 4 * H);
        return D;
    }

    int S_, H_, F_;   // time steps (the context), hidden size, head width
    int w_ih, w_hh, b, h0_w, h0_b, h1_w, h1_b;
};

}  // namespace fs::flow
