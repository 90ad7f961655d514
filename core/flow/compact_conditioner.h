// `compact` conditioner (../shared/spec/reference-model.md): tau context-frame tokens
// (tau = the config's context, 10 in the spec) and one query token, d_model 64, pre-LN
// encoder layers with GELU(tanh) feed-forward, final LayerNorm and a zero-initialised head
// on the query token (mu = out[0:32], s = out[32:64]).
//
// Tokens per row (query first): e_0 = W_q [a'_t; c_t] + p_0,
// e_i = W_ctx [x; c]_{t-tau-1+i} + p_i (i = 1..tau); pos is (tau + 1) x d_model.
// The last layer computes only the query row (K and V from all tau + 1 tokens): the other
// rows are never read, and skipping them gives the same numbers.
#pragma once

#include "core/flow/conditioner.h"
#include "core/flow/kernels.h"

#include <cstring>
#include <type_traits>

namespace fs::flow {

template <class T>
class CompactConditioner final : public Conditioner<T> {
public:
    CompactConditioner(ParamStore<T>& ps, const std::string& prefix, int context, int d_model, int heads, int layers,
                       int d_ff)
        : tau_(context), d_(d_model), H_(heads), L_(layers), F_(d_ff) {
        ctx_w = ps.add(prefix + "ctx_in.weight", {d_, kCtxIn});
        ctx_b = ps.add(prefix + "ctx_in.bias", {d_});
        q_w = ps.add(prefix + "q_in.weight", {d_, kDA + kDC});
        q_b = ps.add(prefix + "q_in.bias", {d_});
        pos = ps.add(prefix + "pos", {tau_ + 1, d_});
        for (int l = 0; l < L_; ++l) {
            const std::string b = prefix + "blocks." + std::to_string(l) + ".";
            BlockParams bp;
            bp.ln1_w = ps.add(b + "ln1.weight", {d_});
            bp.ln1_b = ps.add(b + "ln1.bias", {d_});
            bp.qkv_w = ps.add(b + "qkv.weight", {3 * d_, d_});
            bp.qkv_b = ps.add(b + "qkv.bias", {3 * d_});
            bp.proj_w = ps.add(b + "proj.weight", {d_, d_});
            bp.proj_b = ps.add(b + "proj.bias", {d_});
            bp.ln2_w = ps.add(b + "ln2.weight", {d_});
            bp.ln2_b = ps.add(b + "ln2.bias", {d_});
            bp.ff1_w = ps.add(b + "ff1.weight", {F_, d_});
            bp.ff1_b = ps.add(b + "ff1.bias", {F_});
            bp.ff2_w = ps.add(b + "ff2.weight", {d_, F_});
            bp.ff2_b = ps.add(b + "ff2.bias", {d_});
            block_params.push_back(bp);
        }
        lnf_w = ps.add(prefix + "ln_f.weight", {d_});
        lnf_b = ps.add(prefix + "ln_f.bias", {d_});
        head_w = ps.add(prefix + "head.weight", {2 * kDB, d_});
        head_b = ps.add(prefix + "head.bias", {2 * kDB});
    }

    void init(Rng& rng, ParamStore<T>& ps) override {
        init_linear(rng, ps.val(ctx_w), ps.val(ctx_b), d_, kCtxIn);
        init_linear(rng, ps.val(q_w), ps.val(q_b), d_, kDA + kDC);
        for (int64_t i = 0; i < ps.size(pos); ++i) ps.val(pos)[i] = T(0.02 * rng.normal());
        for (const BlockParams& bp : block_params) {
            fill(ps, bp.ln1_w, 1);
            fill(ps, bp.ln2_w, 1);
            init_linear(rng, ps.val(bp.qkv_w), ps.val(bp.qkv_b), 3 * d_, d_);
            init_linear(rng, ps.val(bp.proj_w), ps.val(bp.proj_b), d_, d_);
            init_linear(rng, ps.val(bp.ff1_w), ps.val(bp.ff1_b), F_, d_);
            init_linear(rng, ps.val(bp.ff2_w), ps.val(bp.ff2_b), d_, F_);
        }
        fill(ps, lnf_w, 1);
        // head stays zero: every coupling starts as the identity up to sigmoid(2).
    }

    size_t acts_size(const Rows<T>& r) const override { return layout(nullptr, r.n).c.used; }
    size_t scratch_size(const Rows<T>& r) const override { return scratch_layout(nullptr, r.n).c.used; }

    double flops_per_row(const Rows<T>&) const override {
        const double d = d_, F = F_, Tt = tau_ + 1, dh = double(d_) / H_;
        double f = 2 * (tau_ * kCtxIn * d + (kDA + kDC) * d);
        for (int l = 0; l < L_; ++l) {
            const bool last = l == L_ - 1;
            const double tq = last ? 1 : Tt;
            f += 2 * (Tt * d * (last ? 2 * d : 3 * d) + tq * d * d) + 2 * H_ * 2 * tq * Tt * dh + 2 * tq * 2 * d * F;
        }
        return f + 2 * d * 2 * kDB;
    }

    void forward(T* acts, const T* a, int64_t lda, const Rows<T>& r, T* mus, const ParamStore<T>& ps) const override {
        using namespace kernels;
        const int64_t n = r.n, tau = tau_, Tt = tau + 1, d = d_;
        auto A = layout(acts, n);
        // tokens: query row 0, context rows 1..tau of every row's (tau + 1)-token group
        for (int64_t i = 0; i < n; ++i) {
            std::memcpy(A.qin + i * (kDA + kDC), a + i * lda, sizeof(T) * kDA);
            std::memcpy(A.qin + i * (kDA + kDC) + kDA, r.ct + i * kDC, sizeof(T) * kDC);
        }
        linear_forward(A.tok, Tt * d, A.qin, kDA + kDC, ps.val(q_w), ps.val(q_b), n, kDA + kDC, d);
        // W_ctx [x; c] + b does not depend on the token's position: where rows share context
        // frames (r.ctx_frames), each frame is embedded once (encode: tau times fewer rows).
        // Only where the n tau rows would take the row kernel, whose rows do not depend on
        // which rows they run with, so the tokens are the same bits either way.
        bool shared = false;
        if constexpr (std::is_same_v<T, float>) shared = r.ctx_frames && packed_shape(n * tau, d);
        if (shared) {
            if constexpr (std::is_same_v<T, float>)
                linear_forward_rows(A.ectx, d, r.ctx_frames, kCtxIn, ps.val(ctx_w), ps.val(ctx_b), r.ctx_nframes, kCtxIn, d);
        } else {
            linear_forward(A.ectx, d, r.ctx, kCtxIn, ps.val(ctx_w), ps.val(ctx_b), n * tau, kCtxIn, d);
        }
        const T* P = ps.val(pos);
        for (int64_t i = 0; i < n; ++i) {
            T* t = A.tok + i * Tt * d;
            for (int64_t c = 0; c < d; ++c) t[c] += P[c];
            const T* e = A.ectx + (shared ? r.ctx_first[i] : i * tau) * d;   // its tau frames' embeddings, in order
            for (int64_t j = 0; j < tau * d; ++j) t[d + j] = e[j] + P[d + j];
        }
        const T* x = A.tok;
        for (int l = 0; l < L_; ++l) {
            block_forward(A.L[static_cast<size_t>(l)], block_params[static_cast<size_t>(l)], x, n, l == L_ - 1, ps);
            x = A.L[static_cast<size_t>(l)].hout;
        }
        // x: n x d (the query rows of the last layer)
        layernorm_forward(A.lnf, d, A.lnf_m, A.lnf_r, x, d, ps.val(lnf_w), ps.val(lnf_b), n, d);
        linear_forward(mus, 2 * kDB, A.lnf, d, ps.val(head_w), ps.val(head_b), n, d, 2 * kDB);
    }

    void backward(T* acts, T* scratch, const T*, int64_t, const Rows<T>& r, const T* dmus, T* da, int64_t ldda, T* g,
                  const ParamStore<T>& ps) const override {
        using namespace kernels;
        const int64_t n = r.n, tau = tau_, Tt = tau + 1, d = d_;
        auto A = layout(acts, n);
        auto S = scratch_layout(scratch, n);
        const auto G = [&](int id) { return g + ps.offset[static_cast<size_t>(id)]; };
        // head and final LayerNorm
        const T* xlast = A.L.back().hout;
        linear_backward(S.dlnf, d, G(head_w), G(head_b), dmus, 2 * kDB, A.lnf, d, ps.val(head_w), n, d, 2 * kDB, true);
        // dL/d(last layer's output) (n x d, stride d) goes to S.dxa; the layers below
        // alternate between S.dxa and S.dxb
        T* dout = S.dxa;
        std::memset(dout, 0, sizeof(T) * static_cast<size_t>(n * d));
        layernorm_backward(dout, d, G(lnf_w), G(lnf_b), S.dlnf, d, xlast, d, A.lnf_m, A.lnf_r, ps.val(lnf_w), n, d);
        T* dnext = S.dxb;
        for (int l = L_ - 1; l >= 0; --l) {
            const T* x = l == 0 ? A.tok : A.L[static_cast<size_t>(l - 1)].hout;
            std::memset(dnext, 0, sizeof(T) * static_cast<size_t>(n * Tt * d));
            block_backward(A.L[static_cast<size_t>(l)], block_params[static_cast<size_t>(l)], S, x, dout, dnext, n,
                           l == L_ - 1, g, ps);
            std::swap(dout, dnext);
        }
        // dout: d tokens (n x (tau + 1) x d). Query rows -> q_in, a'; context rows -> ctx_in; pos.
        T* dP = G(pos);
        for (int64_t i = 0; i < n; ++i) {
            const T* t = dout + i * Tt * d;
            for (int64_t j = 0; j < Tt * d; ++j) dP[j] += t[j];
            std::memcpy(S.dectx + i * tau * d, t + d, sizeof(T) * static_cast<size_t>(tau * d));
        }
        linear_backward<T>(nullptr, 0, G(ctx_w), G(ctx_b), S.dectx, d, r.ctx, kCtxIn, ps.val(ctx_w), n * tau, kCtxIn, d);
        linear_backward(S.dqin, kDA + kDC, G(q_w), G(q_b), dout, Tt * d, A.qin, kDA + kDC, ps.val(q_w), n, kDA + kDC, d, true);
        mat(da, n, kDA, ldda) += cmat(S.dqin, n, kDA, kDA + kDC);
    }

    // Read-only views of the weights (W out x in, as PyTorch), for batch-1 synthesis
    // (compact_synthesis.h), which lays them out its own way.
    struct BlockView {
        const T *ln1_w, *ln1_b, *qkv_w, *qkv_b, *proj_w, *proj_b, *ln2_w, *ln2_b, *ff1_w, *ff1_b, *ff2_w, *ff2_b;
    };
    struct View {
        int context, d_model, heads, layers, d_ff;
        const T *ctx_w, *ctx_b, *q_w, *q_b, *pos, *lnf_w, *lnf_b, *head_w, *head_b;
        std::vector<BlockView> blocks;
    };
    View view(const ParamStore<T>& ps) const {
        View v{tau_, d_, H_, L_, F_, ps.val(ctx_w), ps.val(ctx_b), ps.val(q_w), ps.val(q_b), ps.val(pos),
               ps.val(lnf_w), ps.val(lnf_b), ps.val(head_w), ps.val(head_b), {}};
        for (const BlockParams& bp : block_params)
            v.blocks.push_back({ps.val(bp.ln1_w), ps.val(bp.ln1_b), ps.val(bp.qkv_w), ps.val(bp.qkv_b), ps.val(bp.proj_w),
                                ps.val(bp.proj_b), ps.val(bp.ln2_w), ps.val(bp.ln2_b), ps.val(bp.ff1_w), ps.val(bp.ff1_b),
                                ps.val(bp.ff2_w), ps.val(bp.ff2_b)});
        return v;
    }

private:
    struct BlockParams {
        int ln1_w, ln1_b, qkv_w, qkv_b, proj_w, proj_b, ln2_w, ln2_b, ff1_w, ff1_b, ff2_w, ff2_b;
    };
    struct LayerActs {
        T *ln1, *m1, *r1, *qkv, *q, *P, *o, *hmid, *ln2, *m2, *r2, *f1, *gl, *hout;
    };
    struct Acts {
        Carve<T> c;
        T *qin, *tok, *ectx, *lnf, *lnf_m, *lnf_r;
        std::vector<LayerActs> L;
    };
    struct Scratch {
        Carve<T> c;
        T *dlnf, *dxa, *dxb, *dhmid, *dg, *df1, *dln2, *dob, *dqkv, *dq, *dln1, *att, *dectx, *dqin;
    };

    static void fill(ParamStore<T>& ps, int id, double v) {
        for (int64_t i = 0; i < ps.size(id); ++i) ps.val(id)[i] = T(v);
    }

    Acts layout(T* base, int64_t n) const {
        const int64_t Tt = tau_ + 1, d = d_;
        Acts A{Carve<T>{base}, nullptr, nullptr, nullptr, nullptr, nullptr, nullptr, {}};
        A.qin = A.c.take(n * (kDA + kDC));
        A.tok = A.c.take(n * Tt * d);
        A.ectx = A.c.take(n * tau_ * d);
        for (int l = 0; l < L_; ++l) {
            const bool last = l == L_ - 1;
            const int64_t rq = last ? n : n * Tt;   // rows carried to the layer's output
            LayerActs x;
            x.ln1 = A.c.take(n * Tt * d);
            x.m1 = A.c.take(n * Tt);
            x.r1 = A.c.take(n * Tt);
            x.qkv = A.c.take(n * Tt * (last ? 2 : 3) * d);
            x.q = last ? A.c.take(n * d) : nullptr;
            x.P = A.c.take(n * H_ * (last ? 1 : Tt) * Tt);
            x.o = A.c.take(rq * d);
            x.hmid = A.c.take(rq * d);
            x.ln2 = A.c.take(rq * d);
            x.m2 = A.c.take(rq);
            x.r2 = A.c.take(rq);
            x.f1 = A.c.take(rq * F_);
            x.gl = A.c.take(rq * F_);
            x.hout = A.c.take(rq * d);
            A.L.push_back(x);
        }
        A.lnf = A.c.take(n * d);
        A.lnf_m = A.c.take(n);
        A.lnf_r = A.c.take(n);
        return A;
    }
    Scratch scratch_layout(T* base, int64_t n) const {
        const int64_t Tt = tau_ + 1, d = d_;
        Scratch S{Carve<T>{base}, nullptr, nullptr, nullptr, nullptr, nullptr, nullptr, nullptr, nullptr, nullptr,
                  nullptr, nullptr, nullptr, nullptr, nullptr};
        S.dlnf = S.c.take(n * d);
        S.dxa = S.c.take(n * Tt * d);
        S.dxb = S.c.take(n * Tt * d);
        S.dhmid = S.c.take(n * Tt * d);
        S.dg = S.c.take(n * Tt * F_);
        S.df1 = S.c.take(n * Tt * F_);
        S.dln2 = S.c.take(n * Tt * d);
        S.dob = S.c.take(n * Tt * d);
        S.dqkv = S.c.take(n * Tt * 3 * d);
        S.dq = S.c.take(n * d);
        S.dln1 = S.c.take(n * Tt * d);
        S.att = S.c.take(Tt * Tt);
        S.dectx = S.c.take(n * tau_ * d);
        S.dqin = S.c.take(n * (kDA + kDC));
        return S;
    }

    // x: n x (tau + 1) x d input tokens. Output rows: all tau + 1 tokens, or (last) only the query.
    void block_forward(const LayerActs& X, const BlockParams& b, const T* x, int64_t n, bool last, const ParamStore<T>& ps) const {
        using namespace kernels;
        const int64_t Tt = tau_ + 1, d = d_, dh = d_ / H_;
        const int64_t tq = last ? 1 : Tt, rq = n * tq, ldxq = last ? Tt * d : d;
        const T scale = T(1) / std::sqrt(T(dh));
        layernorm_forward(X.ln1, d, X.m1, X.r1, x, d, ps.val(b.ln1_w), ps.val(b.ln1_b), n * Tt, d);
        const T *qp, *kp, *vp;
        int64_t ldq, ldkv;
        if (!last) {
            linear_forward(X.qkv, 3 * d, X.ln1, d, ps.val(b.qkv_w), ps.val(b.qkv_b), n * Tt, d, 3 * d);
            qp = X.qkv; kp = X.qkv + d; vp = X.qkv + 2 * d; ldq = 3 * d; ldkv = 3 * d;
        } else {
            linear_forward(X.q, d, X.ln1, Tt * d, ps.val(b.qkv_w), ps.val(b.qkv_b), n, d, d);
            linear_forward(X.qkv, 2 * d, X.ln1, d, ps.val(b.qkv_w) + d * d, ps.val(b.qkv_b) + d, n * Tt, d, 2 * d);
            qp = X.q; kp = X.qkv; vp = X.qkv + d; ldq = d; ldkv = 2 * d;
        }
        attention_forward(X.o, d, X.P, AttentionInputs<T>{qp, ldq, kp, vp, ldkv, n, tq, Tt, H_, dh, scale});
        linear_forward(X.hmid, d, X.o, d, ps.val(b.proj_w), ps.val(b.proj_b), rq, d, d);
        mat(X.hmid, rq, d, d) += cmat(x, rq, d, ldxq);
        layernorm_forward(X.ln2, d, X.m2, X.r2, X.hmid, d, ps.val(b.ln2_w), ps.val(b.ln2_b), rq, d);
        linear_forward(X.f1, F_, X.ln2, d, ps.val(b.ff1_w), ps.val(b.ff1_b), rq, d, F_);
        gelu_forward(X.gl, X.f1, rq * F_);
        linear_forward(X.hout, d, X.gl, F_, ps.val(b.ff2_w), ps.val(b.ff2_b), rq, F_, d);
        mat(X.hout, rq, d, d) += cmat(X.hmid, rq, d, d);
    }

    // dout: rq x d (contiguous); adds into dx (n x (tau + 1) x d, zeroed by the caller).
    void block_backward(const LayerActs& X, const BlockParams& b, const Scratch& S, const T* x, const T* dout, T* dx, int64_t n,
                        bool last, T* g, const ParamStore<T>& ps) const {
        using namespace kernels;
        const int64_t Tt = tau_ + 1, d = d_, dh = d_ / H_;
        const int64_t tq = last ? 1 : Tt, rq = n * tq, ldxq = last ? Tt * d : d;
        const T scale = T(1) / std::sqrt(T(dh));
        const auto G = [&](int id) { return g + ps.offset[static_cast<size_t>(id)]; };
        // h_out = h_mid + ff2(gelu(ff1(ln2(h_mid))))
        std::memcpy(S.dhmid, dout, sizeof(T) * static_cast<size_t>(rq * d));
        linear_backward(S.dg, F_, G(b.ff2_w), G(b.ff2_b), dout, d, X.gl, F_, ps.val(b.ff2_w), rq, F_, d, true);
        gelu_backward(S.df1, S.dg, X.f1, X.gl, rq * F_, true);
        linear_backward(S.dln2, d, G(b.ff1_w), G(b.ff1_b), S.df1, F_, X.ln2, d, ps.val(b.ff1_w), rq, d, F_, true);
        layernorm_backward(S.dhmid, d, G(b.ln2_w), G(b.ln2_b), S.dln2, d, X.hmid, d, X.m2, X.r2, ps.val(b.ln2_w), rq, d);
        // h_mid = x_q + proj(o)
        mat(dx, rq, d, ldxq) += cmat(S.dhmid, rq, d, d);
        linear_backward(S.dob, d, G(b.proj_w), G(b.proj_b), S.dhmid, d, X.o, d, ps.val(b.proj_w), rq, d, d, true);
        if (!last) {
            attention_backward(AttentionGrads<T>{S.dqkv, 3 * d, S.dqkv + d, S.dqkv + 2 * d, 3 * d}, S.dob, d, X.P,
                               AttentionInputs<T>{X.qkv, 3 * d, X.qkv + d, X.qkv + 2 * d, 3 * d, n, Tt, Tt, H_, dh, scale},
                               S.att, true);
            linear_backward(S.dln1, d, G(b.qkv_w), G(b.qkv_b), S.dqkv, 3 * d, X.ln1, d, ps.val(b.qkv_w), n * Tt, d, 3 * d, true);
        } else {
            attention_backward(AttentionGrads<T>{S.dq, d, S.dqkv, S.dqkv + d, 2 * d}, S.dob, d, X.P,
                               AttentionInputs<T>{X.q, d, X.qkv, X.qkv + d, 2 * d, n, 1, Tt, H_, dh, scale}, S.att, true);
            linear_backward(S.dln1, d, G(b.qkv_w) + d * d, G(b.qkv_b) + d, S.dqkv, 2 * d, X.ln1, d,
                            ps.val(b.qkv_w) + d * d, n * Tt, d, 2 * d, true);
            linear_backward(S.dln1, Tt * d, G(b.qkv_w), G(b.qkv_b), S.dq, d, X.ln1, Tt * d, ps.val(b.qkv_w), n, d, d);
        }
        layernorm_backward(dx, d, G(b.ln1_w), G(b.ln1_b), S.dln1, d, x, d, X.m1, X.r1, ps.val(b.ln1_w), n * Tt, d);
    }

    int tau_, d_, H_, L_, F_;
    int ctx_w, ctx_b, q_w, q_b, pos, lnf_w, lnf_b, head_w, head_b;
    std::vector<BlockParams> block_params;
};

}  // namespace fs::flow
