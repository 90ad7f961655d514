#include "core/flow/compact_synthesis.h"

#include "core/common/spin_barrier.h"
#include "core/flow/flow_layers.h"
#include "core/flow/kernels.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstring>

namespace fs::flow {

namespace {

using Buf = AlignedVector<float>;

// Row stride of the attention probabilities over `tokens` keys: whole 64-byte lines
// (16 floats at tau 10).
int key_pad(int tokens) { return (tokens + 15) / 16 * 16; }

// One thread's working rows (at most all tau + 1 tokens).
struct Local {
    Buf ctxin, lnc;                 // phase A: tau x 66 context inputs, tau x d LayerNorm
    Buf qin, e0, ln0;               // the query token, layer 0
    Buf keys;                       // (tau + 1) x 3d: layer-0 Q|K|V of all tokens (row 0 = query)
    Buf o, hm, ln2, f1, g1, hout, lnl, mean, rstd, P;
    Buf lnf, mus, tmp;
    void size(int tau, int d, int F, int H) {
        const size_t tok = size_t(tau) + 1;
        ctxin.resize(size_t(tau) * kCtxIn);
        lnc.resize(size_t(tau) * d);
        qin.resize(kDA + kDC);
        e0.resize(size_t(d));
        ln0.resize(size_t(d));
        keys.resize(tok * 3 * d);
        P.resize(tok * std::max(size_t(key_pad(int(tok))), size_t(H) * tok));   // attend_rows' two layouts
        for (Buf* b : {&o, &hm, &ln2, &hout, &lnl}) b->resize(tok * d);
        f1.resize(tok * F);
        g1.resize(tok * F);
        mean.resize(tok);
        rstd.resize(tok);
        lnf.resize(size_t(d));
        mus.resize(2 * kDB);
        tmp.resize(64);
    }
};

// Attention of nq query rows (ld apart) over the `tokens` keys and values of all heads:
// o = softmax(scale q_h K_h^T) V_h. Each row's bits do not depend on how the rows were
// split over threads: heads of 16 channels over at most 16 keys take AVX-512's attention16
// where it runs (every query row on its own register; P: H x nq x tokens), the others
// Eigen's products with P's rows key_pad(tokens) apart from an aligned base, so its
// vectorised softmax treats every row the same way.
void attend_rows(float* o, int64_t ldo, float* P, const float* q, const float* k, const float* v, int64_t ld, int nq,
                 int tokens, int H, int dh, float scale) {
    // (Only AVX-512's attention16, which transposes the keys in registers: the template one
    // transposes them through memory, which at 1 to 6 query rows costs more than it saves.)
    if (kernels::attention16_fits(dh, tokens) && kernels::attention16_avx512())
        return kernels::attention_forward(o, ldo, P, {q, ld, k, v, ld, 1, nq, tokens, H, dh, scale});
    const int pad = key_pad(tokens);
    for (int h = 0; h < H; ++h) {
        auto Q = kernels::cmat(q + h * dh, nq, dh, ld);
        auto K = kernels::cmat(k + h * dh, tokens, dh, ld);
        auto V = kernels::cmat(v + h * dh, tokens, dh, ld);
        auto S = kernels::mat(P, nq, tokens, pad);
        S.noalias() = scale * Q.lazyProduct(K.transpose());
        kernels::softmax_rows(P, nq, tokens, pad);
        kernels::mat(o + h * dh, nq, dh, ldo).noalias() = S.lazyProduct(V);
    }
}

}  // namespace

bool CompactSynthesis::supports(const CompactConditioner<float>::View& v) {
    return v.d_model % PackedLinear::kColBlock == 0 && v.d_ff % PackedLinear::kColBlock == 0 && v.heads > 0 &&
           v.d_model % v.heads == 0 && v.layers >= 1;
}

void CompactSynthesis::pack(const std::vector<CompactStepView>& steps) {
    steps_.resize(steps.size());
    if (steps.empty()) return;
    const auto& c0 = steps[0].cond;
    tau_ = c0.context;
    d_ = c0.d_model;
    H_ = c0.heads;
    L_ = c0.layers;
    F_ = c0.d_ff;
    const int d = d_;
    for (size_t k = 0; k < steps.size(); ++k) {
        const auto& v = steps[k].cond;
        Step& s = steps_[k];
        s.ctx_in.pack(v.ctx_w, v.ctx_b, kCtxIn, d);
        s.q_in.pack(v.q_w, v.q_b, kDA + kDC, d);
        s.head.pack(v.head_w, v.head_b, d, 2 * kDB);
        s.winv.pack(steps[k].winv, nullptr, kD, kD);
        s.layers.resize(size_t(L_));
        for (int l = 0; l < L_; ++l) {
            const auto& b = v.blocks[size_t(l)];
            Layer& y = s.layers[size_t(l)];
            y.qkv.pack(b.qkv_w, b.qkv_b, d, 3 * d);
            if (l == L_ - 1) {
                y.q.pack(b.qkv_w, b.qkv_b, d, d);
                y.kv.pack(b.qkv_w + size_t(d) * d, b.qkv_b + d, d, 2 * d);
            }
            y.proj.pack(b.proj_w, b.proj_b, d, d);
            y.ff1.pack(b.ff1_w, b.ff1_b, d, F_);
            y.ff2.pack(b.ff2_w, b.ff2_b, F_, d);
            y.ln1_w = b.ln1_w;
            y.ln1_b = b.ln1_b;
            y.ln2_w = b.ln2_w;
            y.ln2_b = b.ln2_b;
        }
        s.pos = v.pos;
        s.lnf_w = v.lnf_w;
        s.lnf_b = v.lnf_b;
        s.an_inv = steps[k].an_inv;
        s.an_b = steps[k].an_b;
        for (int b = 0; b < 2; ++b) {
            s.E[b].resize(size_t(tau_) * d);
            s.qkvc[b].resize(size_t(tau_) * 3 * d);
        }
        s.ring.resize(size_t(tau_) * d);
    }
}

SynthesisTeam CompactSynthesis::run(const float* z, int Tn, const float* init, const float* controls, float* out,
                           ThreadPool* pool) {
    const int tau = tau_, tok = tau + 1;   // tokens: the query (row 0) and tau context frames
    std::memcpy(out, init, sizeof(float) * size_t(tau) * kD);
    if (Tn <= 0 || steps_.empty()) return {};
    const int d = d_, H = H_, L = L_, F = F_, dh = d / H, K = static_cast<int>(steps_.size());
    const int64_t ld3 = 3 * d;
    const float scale = 1.0f / std::sqrt(float(dh));

    // Shared between the threads: the flow state, the layer inputs (each thread touches
    // only its own rows) and two alternating Q|K|V buffers (a layer reads one while the
    // next layer's rows are written into the other).
    alignas(64) float h[64] = {};
    Buf X(size_t(tok) * d), QKV[2] = {Buf(size_t(tok) * ld3), Buf(size_t(tok) * ld3)};

    // Context tokens i in [i0, i1) of the frame at t into step s's buffer b: E = ring + pos
    // (the ring holds frames t - tau .. t - 1), then layer 0's LayerNorm and Q|K|V.
    const auto context_rows = [&](Step& s, int b, int t, int i0, int i1, Local& W) {
        if (i1 <= i0) return;
        const Layer& y = s.layers[0];
        float* E = s.E[b].data();
        for (int i = i0; i < i1; ++i) {
            const float* e = s.ring.data() + size_t((t - tau + i) % tau) * d;
            const float* p = s.pos + size_t(1 + i) * d;
            for (int c = 0; c < d; ++c) E[size_t(i) * d + c] = e[c] + p[c];
        }
        kernels::layernorm_forward(W.lnc.data(), d, W.mean.data(), W.rstd.data(), E + size_t(i0) * d, d, y.ln1_w, y.ln1_b,
                                   i1 - i0, d);
        y.qkv.apply(s.qkvc[b].data() + size_t(i0) * ld3, ld3, W.lnc.data(), d, i1 - i0);
    };

    // Set by thread 0 when the team's barrier had to sleep (a partner descheduled on a busy
    // machine): from the next frame on, thread 0 goes on alone and the helpers leave.
    std::atomic<bool> alone{false};
    int alone_from = -1;   // thread 0's
    SpinBarrier solo(1);
    const auto frame_loop = [&](int P, int tid, SpinBarrier& team_bar, Local& W) {
        SpinBarrier* bar = &team_bar;
        auto [r0, r1] = ThreadPool::chunk(tok, P, tid);
        int nr = static_cast<int>(r1 - r0);
        auto [k0, k1] = ThreadPool::chunk(K, P, tid);
        int64_t slept = 0;             // the barrier's sleeps before this frame
        for (int j = 0; j < Tn; ++j) {
            const int t = j + tau, cur = j & 1;
            // With helpers, context tokens 0 .. tau - 2 of this frame (frames before t - 1)
            // were made during the last frame's couplings; the first frame makes them all.
            // (P is the team's size up to here: a fall-back to thread 0 alone comes below.)
            const int made = P > 1 && j > 0 ? tau - 1 : 0;
            // Phase A: context tokens of this thread's couplings.
            for (int i = 0; i < tau; ++i) {
                std::memcpy(W.ctxin.data() + i * kCtxIn, out + size_t(t - tau + i) * kD, sizeof(float) * kD);
                std::memcpy(W.ctxin.data() + i * kCtxIn + kD, controls + size_t(t - tau + i) * kDC, sizeof(float) * kDC);
            }
            for (int64_t k = k0; k < k1; ++k) {
                Step& s = steps_[size_t(k)];
                // W_ctx [x; c] + b of a frame does not depend on its token position: keep
                // them in a ring (slot = frame % tau) and embed only the newest frame.
                if (j == 0) {
                    for (int i = 0; i < tau; ++i)
                        s.ctx_in.apply(s.ring.data() + size_t((t - tau + i) % tau) * d, d,
                                       W.ctxin.data() + i * kCtxIn, kCtxIn, 1);
                } else {
                    s.ctx_in.apply(s.ring.data() + size_t((t - 1) % tau) * d, d,
                                   W.ctxin.data() + (tau - 1) * kCtxIn, kCtxIn, 1);
                }
                context_rows(s, cur, t, made, tau, W);
            }
            if (tid == 0) {
                std::memcpy(h, z + size_t(j) * kD, sizeof(float) * kD);
                if (P > 1 && team_is_late(team_bar, slept) && j > 1) alone.store(true, std::memory_order_relaxed);
            }
            bar->wait();
            if (P > 1 && alone.load(std::memory_order_relaxed)) {
                if (tid > 0) return;
                P = 1, bar = &solo, r0 = 0, r1 = tok, nr = tok, k0 = 0, k1 = K, alone_from = j;
            }

            // Phase B: the couplings in inverse order.
            for (int k = K - 1; k >= 0; --k) {
                const Step& s = steps_[size_t(k)];
                // The query token's layer 0, on every thread (cheaper than a barrier).
                std::memcpy(W.qin.data(), h, sizeof(float) * kDA);
                std::memcpy(W.qin.data() + kDA, controls + size_t(t) * kDC, sizeof(float) * kDC);
                s.q_in.apply(W.e0.data(), d, W.qin.data(), kDA + kDC, 1);
                for (int c = 0; c < d; ++c) W.e0[size_t(c)] += s.pos[c];
                const Layer& y0 = s.layers[0];
                kernels::layernorm_forward(W.ln0.data(), d, W.mean.data(), W.rstd.data(), W.e0.data(), d, y0.ln1_w,
                                     y0.ln1_b, 1, d);
                y0.qkv.apply(W.keys.data(), ld3, W.ln0.data(), d, 1);
                std::memcpy(W.keys.data() + ld3, s.qkvc[cur].data(), sizeof(float) * size_t(tau) * size_t(ld3));

                const float* keys = W.keys.data();
                const auto xin = [&](int l, int64_t r) -> const float* {
                    if (l > 0) return X.data() + r * d;
                    return r == 0 ? W.e0.data() : s.E[cur].data() + (r - 1) * d;
                };
                for (int l = 0; l + 1 < L; ++l) {
                    const Layer& y = s.layers[size_t(l)];
                    if (nr > 0) {
                        attend_rows(W.o.data(), d, W.P.data(), keys + r0 * ld3, keys + d, keys + 2 * d, ld3, nr, tok, H,
                                    dh, scale);
                        y.proj.apply(W.hm.data(), d, W.o.data(), d, nr);
                        for (int r = 0; r < nr; ++r) {
                            const float* x = xin(l, r0 + r);
                            for (int c = 0; c < d; ++c) W.hm[size_t(r * d + c)] += x[c];
                        }
                        kernels::layernorm_forward(W.ln2.data(), d, W.mean.data(), W.rstd.data(), W.hm.data(), d, y.ln2_w,
                                             y.ln2_b, nr, d);
                        y.ff1.apply(W.f1.data(), F, W.ln2.data(), d, nr);
                        kernels::gelu_forward(W.g1.data(), W.f1.data(), int64_t(nr) * F);
                        float* xo = X.data() + r0 * d;
                        y.ff2.apply(xo, d, W.g1.data(), F, nr);
                        for (int64_t c = 0; c < int64_t(nr) * d; ++c) xo[c] += W.hm[size_t(c)];
                        // The next layer's keys and values for these rows.
                        const Layer& yn = s.layers[size_t(l + 1)];
                        float* q = QKV[(l + 1) & 1].data();
                        kernels::layernorm_forward(W.lnl.data(), d, W.mean.data(), W.rstd.data(), xo, d, yn.ln1_w, yn.ln1_b,
                                             nr, d);
                        if (l + 2 == L) {
                            yn.kv.apply(q + r0 * ld3 + d, ld3, W.lnl.data(), d, nr);
                            if (r0 == 0) yn.q.apply(q, ld3, W.lnl.data(), d, 1);
                        } else {
                            yn.qkv.apply(q + r0 * ld3, ld3, W.lnl.data(), d, nr);
                        }
                    }
                    bar->wait();
                    keys = QKV[(l + 1) & 1].data();
                }
                if (tid > 0 && k % (P - 1) == tid - 1) {
                    // While thread 0 finishes the step: context tokens 0 .. tau - 2 of the
                    // next frame for this step (their frames are all known by now).
                    context_rows(steps_[size_t(k)], cur ^ 1, t + 1, 0, tau - 1, W);
                }
                if (tid == 0) {
                    // Last layer, query row only; then invert the step.
                    const Layer& y = s.layers[size_t(L - 1)];
                    attend_rows(W.o.data(), d, W.P.data(), keys, keys + d, keys + 2 * d, ld3, 1, tok, H, dh, scale);
                    y.proj.apply(W.hm.data(), d, W.o.data(), d, 1);
                    const float* x = xin(L - 1, 0);
                    for (int c = 0; c < d; ++c) W.hm[size_t(c)] += x[c];
                    kernels::layernorm_forward(W.ln2.data(), d, W.mean.data(), W.rstd.data(), W.hm.data(), d, y.ln2_w,
                                         y.ln2_b, 1, d);
                    y.ff1.apply(W.f1.data(), F, W.ln2.data(), d, 1);
                    kernels::gelu_forward(W.g1.data(), W.f1.data(), F);
                    y.ff2.apply(W.hout.data(), d, W.g1.data(), F, 1);
                    for (int c = 0; c < d; ++c) W.hout[size_t(c)] += W.hm[size_t(c)];
                    kernels::layernorm_forward(W.lnf.data(), d, W.mean.data(), W.rstd.data(), W.hout.data(), d, s.lnf_w,
                                         s.lnf_b, 1, d);
                    s.head.apply(W.mus.data(), 2 * kDB, W.lnf.data(), d, 1);
                    coupling_inverse(h, W.mus.data(), 1);
                    s.winv.apply(W.tmp.data(), 64, h, kD, 1);
                    actnorm_inverse(h, W.tmp.data(), 1, s.an_b, s.an_inv);
                    if (k == 0) std::memcpy(out + size_t(t) * kD, h, sizeof(float) * kD);
                }
                bar->wait();
            }
        }
    };

    int P = pool ? std::min(pool->size(), 4) : 1;
    std::vector<Local> locals(size_t(std::max(P, 1)));
    for (auto& w : locals) w.size(tau, d, F, H_);
    const int team = run_spinning_team(
        pool, P, [&](int team, int tid, SpinBarrier& bar) { frame_loop(team, tid, bar, locals[size_t(tid)]); });
    return {team, alone_from};
}

}  // namespace fs::flow
