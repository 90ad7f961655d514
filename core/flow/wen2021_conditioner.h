// `wen2021` conditioner (Wen et al. 2021, the authors' TransformerModel): one token per
// time step, token j = [a'_j (31); cond_j (cond_width(tau))] + PE((pos0 + j) mod P), no
// input projection, so d_model = wen2021_width(tau) (694 at the paper's tau 10; P =
// FlowConfig::positions, the trainer draws pos0 per step); post-LN encoder layers as
// torch.nn.TransformerEncoderLayer (ReLU FF, no dropout) with banded causal attention
// (query j sees keys j-W < i <= j), and a zero-initialised head d_model -> 64 on every
// token read interleaved: mu = out[0::2], s = out[1::2]. Both encoder layers start equal
// (nn.TransformerEncoder deep-copies).
//
// Synthesis: cached_step() computes one new token per layer against key/value ring
// buffers of the last W tokens, which equals the banded attention of the whole sequence.
#pragma once

#include "core/flow/conditioner.h"
#include "core/flow/kernels.h"

#include <cstring>

namespace fs::flow {

template <class T>
class Wen2021Conditioner final : public Conditioner<T> {
public:
    // context: tau, which fixes the token width (the config's d_model, checked equal).
    // positions: FlowConfig::positions (0 = none: positions are used as they come).
    Wen2021Conditioner(ParamStore<T>& ps, const std::string& prefix, int context, int heads, int layers, int d_ff,
                       int window, int positions = 0)
        : cond_(cond_width(context)), dm_(wen2021_width(context)), H_(heads), L_(layers), F_(d_ff), W_(window),
          P_(positions) {
        const int dm = dm_;
        for (int l = 0; l < L_; ++l) {
            const std::string b = prefix + "encoder.layers." + std::to_string(l) + ".";
            LayerParams y;
            y.in_w = ps.add(b + "self_attn.in_proj_weight", {3 * dm, dm});
            y.in_b = ps.add(b + "self_attn.in_proj_bias", {3 * dm});
            y.out_w = ps.add(b + "self_attn.out_proj.weight", {dm, dm});
            y.out_b = ps.add(b + "self_attn.out_proj.bias", {dm});
            y.l1_w = ps.add(b + "linear1.weight", {F_, dm});
            y.l1_b = ps.add(b + "linear1.bias", {F_});
            y.l2_w = ps.add(b + "linear2.weight", {dm, F_});
            y.l2_b = ps.add(b + "linear2.bias", {dm});
            y.n1_w = ps.add(b + "norm1.weight", {dm});
            y.n1_b = ps.add(b + "norm1.bias", {dm});
            y.n2_w = ps.add(b + "norm2.weight", {dm});
            y.n2_b = ps.add(b + "norm2.bias", {dm});
            layer_params.push_back(y);
        }
        head_w = ps.add(prefix + "head.weight", {2 * kDB, dm});
        head_b = ps.add(prefix + "head.bias", {2 * kDB});
        // PE divisors in float32, as the authors' PositionalEncoding computes them.
        const float c = static_cast<float>(-std::log(10000.0) / dm);
        for (int i = 0; i < dm; i += 2) div_.push_back(std::exp(static_cast<float>(i) * c));
    }

    int window() const { return W_; }
    int layers() const { return L_; }

    // Read-only views of the weights (W out x in, as PyTorch) and the sizes, for batch-1
    // synthesis (wen2021_synthesis.h); pe_row() through `self`.
    struct LayerView {
        const T *in_w, *in_b, *out_w, *out_b, *l1_w, *l1_b, *l2_w, *l2_b, *n1_w, *n1_b, *n2_w, *n2_b;
    };
    struct View {
        int d_model, cond, heads, layers, d_ff, window;   // token width = kDA + cond
        const Wen2021Conditioner* self;
        std::vector<LayerView> blocks;
        const T *head_w, *head_b;                         // 2 kDB x d_model, rows mu_0, s_0, mu_1, ...
    };
    View view(const ParamStore<T>& ps) const {
        View v{dm_, cond_, H_, L_, F_, W_, this, {}, ps.val(head_w), ps.val(head_b)};
        for (const LayerParams& y : layer_params)
            v.blocks.push_back({ps.val(y.in_w), ps.val(y.in_b), ps.val(y.out_w), ps.val(y.out_b), ps.val(y.l1_w),
                                ps.val(y.l1_b), ps.val(y.l2_w), ps.val(y.l2_b), ps.val(y.n1_w), ps.val(y.n1_b),
                                ps.val(y.n2_w), ps.val(y.n2_b)});
        return v;
    }

    void init(Rng& rng, ParamStore<T>& ps) override {
        const int dm = dm_;
        // Layer 0 as torch.nn.TransformerEncoderLayer initialises it; the others copy it.
        const LayerParams& y = layer_params[0];
        const double xb = std::sqrt(6.0 / (dm + 3 * dm));   // xavier_uniform on (3d, d)
        for (int64_t i = 0; i < ps.size(y.in_w); ++i) ps.val(y.in_w)[i] = T((2 * rng.uniform() - 1) * xb);
        init_linear<T>(rng, ps.val(y.out_w), nullptr, dm, dm);   // out_proj bias stays 0
        init_linear(rng, ps.val(y.l1_w), ps.val(y.l1_b), F_, dm);
        init_linear(rng, ps.val(y.l2_w), ps.val(y.l2_b), dm, F_);
        for (int64_t i = 0; i < dm; ++i) ps.val(y.n1_w)[i] = ps.val(y.n2_w)[i] = T(1);
        for (int l = 1; l < L_; ++l) {
            const LayerParams& c = layer_params[static_cast<size_t>(l)];
            const int src[] = {y.in_w, y.in_b, y.out_w, y.out_b, y.l1_w, y.l1_b, y.l2_w, y.l2_b, y.n1_w, y.n1_b, y.n2_w, y.n2_b};
            const int dst[] = {c.in_w, c.in_b, c.out_w, c.out_b, c.l1_w, c.l1_b, c.l2_w, c.l2_b, c.n1_w, c.n1_b, c.n2_w, c.n2_b};
            for (int i = 0; i < 12; ++i)
                std::memcpy(ps.val(dst[i]), ps.val(src[i]), sizeof(T) * static_cast<size_t>(ps.size(src[i])));
        }
    }

    // PE(p) row in float32 arithmetic, stored as T; p modulo the trained positions.
    void pe_row(int64_t p, T* out) const {
        const float pf = static_cast<float>(P_ > 0 ? p % P_ : p);
        for (int i = 0; i < dm_ / 2; ++i) {
            const float a = pf * div_[static_cast<size_t>(i)];
            out[2 * i] = T(std::sin(a));
            out[2 * i + 1] = T(std::cos(a));
        }
    }

    size_t acts_size(const Rows<T>& r) const override { return layout(nullptr, r).c.used; }
    size_t scratch_size(const Rows<T>& r) const override { return scratch_layout(nullptr, r.n).c.used; }

    double flops_per_row(const Rows<T>& r) const override {
        const double d = dm_, dh = double(dm_) / H_, Tn = double(std::max<int64_t>(1, r.len));
        const double keys = std::min<double>(W_, (Tn + 1) / 2);   // mean keys per query (causal, banded)
        return L_ * (2 * d * 3 * d + 2 * d * d + 2 * 2 * d * F_ + H_ * 2 * 2 * keys * dh) + 2 * d * 2 * kDB;
    }

    void forward(T* acts, const T* a, int64_t lda, const Rows<T>& r, T* mus, const ParamStore<T>& ps) const override {
        using namespace kernels;
        const int64_t n = r.n, d = dm_, dh = dm_ / H_, nc = cond_;
        auto A = layout(acts, r);
        ThreadPool* pool = r.pool;
        for_ranges(pool, n, [&](int64_t b0, int64_t b1) {
            for (int64_t i = b0; i < b1; ++i) {
                T* x = A.x0 + i * d;
                pe_row(r.pos0 + i % r.len, x);
                for (int c = 0; c < kDA; ++c) x[c] += a[i * lda + c];
                const T* cd = r.cond + i * nc;
                for (int64_t c = 0; c < nc; ++c) x[kDA + c] += cd[c];
            }
        });
        // Row-split linear and LayerNorm, head-split attention (no-ops without a pool). A
        // blocked product splits its output columns instead (32 at a time, the kernel's
        // panel), so each thread packs only its share of W: one clip's few hundred rows
        // would otherwise pack all of W on every thread. Either split gives the same bits.
        auto lin = [&](T* y, int64_t ldy, const T* x, int64_t ldx, int wi, int bi, int64_t in, int64_t out) {
            if (pool && std::is_same_v<T, float> && blocked_shape(n, out, in, r.precision)) {
                for_ranges(pool, (out + 31) / 32, [&](int64_t b0, int64_t b1) {
                    const int64_t c0 = b0 * 32, c1 = std::min(out, b1 * 32);
                    linear_forward(y + c0, ldy, x, ldx, ps.val(wi) + c0 * in, ps.val(bi) + c0, n, in, c1 - c0, r.precision);
                });
                return;
            }
            for_ranges(pool, n, [&](int64_t b0, int64_t b1) {
                linear_forward(y + b0 * ldy, ldy, x + b0 * ldx, ldx, ps.val(wi), ps.val(bi), b1 - b0, in, out, r.precision);
            });
        };
        auto ln = [&](T* y, T* m, T* s, const T* x, int wi, int bi) {
            for_ranges(pool, n, [&](int64_t b0, int64_t b1) {
                layernorm_forward(y + b0 * d, d, m + b0, s + b0, x + b0 * d, d, ps.val(wi), ps.val(bi), b1 - b0, d);
            });
        };
        const T scale = T(1) / std::sqrt(T(dh));
        const T* x = A.x0;
        for (int l = 0; l < L_; ++l) {
            const LayerParams& y = layer_params[static_cast<size_t>(l)];
            const LActs& X = A.L[static_cast<size_t>(l)];
            lin(X.qkv, 3 * d, x, d, y.in_w, y.in_b, d, 3 * d);
            for_ranges(pool, H_, [&](int64_t h0, int64_t h1) {
                // each head range gets its own band scratch (acts holds H_ of them)
                band_attention_forward(
                    X.o, d, X.P, AttentionInputs<T>{X.qkv, 3 * d, X.qkv + d, X.qkv + 2 * d, 3 * d, r.nseq, r.len, r.len, H_, dh, scale},
                    int64_t(W_), A.att + h0 * 2 * W_ * W_, h0, h1);
            });
            lin(X.r1, d, X.o, d, y.out_w, y.out_b, d, d);
            mat(X.r1, n, d, d) += cmat(x, n, d, d);
            ln(X.h1, X.m1, X.s1, X.r1, y.n1_w, y.n1_b);
            lin(X.f1, F_, X.h1, d, y.l1_w, y.l1_b, d, F_);
            relu_forward(X.g, X.f1, n * F_);
            lin(X.r2, d, X.g, F_, y.l2_w, y.l2_b, F_, d);
            mat(X.r2, n, d, d) += cmat(X.h1, n, d, d);
            ln(X.h2, X.m2, X.s2, X.r2, y.n2_w, y.n2_b);
            x = X.h2;
        }
        lin(A.out, 2 * kDB, x, d, head_w, head_b, d, 2 * kDB);
        for (int64_t i = 0; i < n; ++i)
            for (int c = 0; c < kDB; ++c) {
                mus[i * 2 * kDB + c] = A.out[i * 2 * kDB + 2 * c];
                mus[i * 2 * kDB + kDB + c] = A.out[i * 2 * kDB + 2 * c + 1];
            }
    }

    void backward(T* acts, T* scratch, const T*, int64_t, const Rows<T>& r, const T* dmus, T* da, int64_t ldda, T* g,
                  const ParamStore<T>& ps) const override {
        using namespace kernels;
        const int64_t n = r.n, d = dm_, dh = dm_ / H_;
        auto A = layout(acts, r);
        auto S = scratch_layout(scratch, n);
        const auto G = [&](int id) { return g + ps.offset[static_cast<size_t>(id)]; };
        const T scale = T(1) / std::sqrt(T(dh));
        const Precision pr = r.precision;
        for (int64_t i = 0; i < n; ++i)
            for (int c = 0; c < kDB; ++c) {
                S.dout[i * 2 * kDB + 2 * c] = dmus[i * 2 * kDB + c];
                S.dout[i * 2 * kDB + 2 * c + 1] = dmus[i * 2 * kDB + kDB + c];
            }
        const T* xl = A.L.back().h2;
        linear_backward(S.dx, d, G(head_w), G(head_b), S.dout, 2 * kDB, xl, d, ps.val(head_w), n, d, 2 * kDB, true, pr);
        for (int l = L_ - 1; l >= 0; --l) {
            const LayerParams& y = layer_params[static_cast<size_t>(l)];
            const LActs& X = A.L[static_cast<size_t>(l)];
            const T* x = l == 0 ? A.x0 : A.L[static_cast<size_t>(l - 1)].h2;
            // h2 = LN2(r2), r2 = h1 + l2(relu(l1(h1)))
            std::memset(S.dr, 0, sizeof(T) * static_cast<size_t>(n * d));
            ln_backward(S.dr, G(y.n2_w), G(y.n2_b), S.dx, X.r2, X.m2, X.s2, ps.val(y.n2_w), n);
            std::memcpy(S.dh1, S.dr, sizeof(T) * static_cast<size_t>(n * d));
            linear_backward(S.dg, F_, G(y.l2_w), G(y.l2_b), S.dr, d, X.g, F_, ps.val(y.l2_w), n, F_, d, true, pr);
            relu_backward(S.df1, S.dg, X.g, n * F_, true);
            linear_backward(S.dh1, d, G(y.l1_w), G(y.l1_b), S.df1, F_, X.h1, d, ps.val(y.l1_w), n, d, F_, false, pr);
            // h1 = LN1(r1), r1 = x + out(attn(qkv(x)))
            std::memset(S.dr, 0, sizeof(T) * static_cast<size_t>(n * d));
            ln_backward(S.dr, G(y.n1_w), G(y.n1_b), S.dh1, X.r1, X.m1, X.s1, ps.val(y.n1_w), n);
            linear_backward(S.dob, d, G(y.out_w), G(y.out_b), S.dr, d, X.o, d, ps.val(y.out_w), n, d, d, true, pr);
            std::memset(S.dqkv, 0, sizeof(T) * static_cast<size_t>(n * 3 * d));
            band_attention_backward(
                AttentionGrads<T>{S.dqkv, 3 * d, S.dqkv + d, S.dqkv + 2 * d, 3 * d}, S.dob, d, X.P,
                AttentionInputs<T>{X.qkv, 3 * d, X.qkv + d, X.qkv + 2 * d, 3 * d, r.nseq, r.len, r.len, H_, dh, scale},
                int64_t(W_), S.att);
            if (l > 0) {
                std::memcpy(S.dx, S.dr, sizeof(T) * static_cast<size_t>(n * d));
                linear_backward(S.dx, d, G(y.in_w), G(y.in_b), S.dqkv, 3 * d, x, d, ps.val(y.in_w), n, d, 3 * d, false, pr);
            } else {
                // Only the a' columns of the first layer's input carry a gradient.
                linear_backward<T>(nullptr, 0, G(y.in_w), G(y.in_b), S.dqkv, 3 * d, x, d, ps.val(y.in_w), n, d, 3 * d, false,
                                   pr);
                mat(da, n, kDA, ldda) += cmat(S.dr, n, kDA, d);
                // da += dqkv in_w[:, :kDA]: in_w's rows are d apart.
                linear_dx(da, ldda, S.dqkv, 3 * d, ps.val(y.in_w), n, int64_t(kDA), 3 * d, false, pr, d);
            }
        }
    }

    // ---- synthesis with a key/value cache ----------------------------------------------
    // Cache of one coupling: per layer, K and V rings of W rows x d_model.
    size_t cache_size() const { return size_t(L_) * 2 * size_t(W_) * size_t(dm_); }
    size_t step_scratch_size() const { return size_t(8) * size_t(dm_) + 3 * size_t(dm_) + size_t(F_) + size_t(2 * W_) + 64; }

    // Token j (0-based position) of one sequence: a' (31), cond (cond_width(tau)) -> mus (64), updating
    // the rings (slot j % W).
    void cached_step(T* cache, T* tmp, int64_t j, const T* a, const T* cond, T* mus, const ParamStore<T>& ps,
                     ThreadPool* pool = nullptr) const {
        using namespace kernels;
        // One token: the products are matrix-vector, bound by reading the weights, so the
        // threads split the output features (each reads its share of the rows of W).
        auto gemv = [&](T* y, const T* x, int wi, int bi, int64_t in, int64_t out) {
            for_ranges(pool, out / 16, [&](int64_t b0, int64_t b1) {
                const int64_t o0 = b0 * 16, o1 = b1 * 16 == (out / 16) * 16 ? out : b1 * 16;
                linear_forward(y + o0, out, x, in, ps.val(wi) + o0 * in, ps.val(bi) + o0, 1, in, o1 - o0);
            });
        };
        const int64_t d = dm_, dh = dm_ / H_, nc = cond_;
        T* x = tmp;
        T* qkv = x + d;
        T* o = qkv + 3 * d;
        T* r1 = o + d;
        T* h1 = r1 + d;
        T* f1 = h1 + d;
        T* r2 = f1 + F_;
        T* sc = r2 + d;
        T* out = sc + 2 * W_;
        pe_row(j, x);
        for (int c = 0; c < kDA; ++c) x[c] += a[c];
        for (int64_t c = 0; c < nc; ++c) x[kDA + c] += cond[c];
        const int64_t slot = j % W_, filled = std::min<int64_t>(j + 1, W_);
        const T scale = T(1) / std::sqrt(T(dh));
        for (int l = 0; l < L_; ++l) {
            const LayerParams& y = layer_params[static_cast<size_t>(l)];
            T* Kc = cache + size_t(l) * 2 * size_t(W_) * d;
            T* Vc = Kc + size_t(W_) * d;
            gemv(qkv, x, y.in_w, y.in_b, d, 3 * d);
            std::memcpy(Kc + slot * d, qkv + d, sizeof(T) * size_t(d));
            std::memcpy(Vc + slot * d, qkv + 2 * d, sizeof(T) * size_t(d));
            for (int h = 0; h < H_; ++h) {
                auto Kh = cmat(Kc + h * dh, filled, dh, d);
                auto Vh = cmat(Vc + h * dh, filled, dh, d);
                auto q = cmat(qkv + h * dh, 1, dh, d);
                auto s = mat(sc, 1, filled, filled);
                s.noalias() = scale * (q * Kh.transpose());
                softmax_rows(sc, 1, filled, filled);
                mat(o + h * dh, 1, dh, d).noalias() = s * Vh;
            }
            gemv(r1, o, y.out_w, y.out_b, d, d);
            for (int64_t c = 0; c < d; ++c) r1[c] += x[c];
            T m, rs;
            layernorm_forward(h1, d, &m, &rs, r1, d, ps.val(y.n1_w), ps.val(y.n1_b), 1, d);
            gemv(f1, h1, y.l1_w, y.l1_b, d, F_);
            relu_forward(f1, f1, F_);
            gemv(r2, f1, y.l2_w, y.l2_b, F_, d);
            for (int64_t c = 0; c < d; ++c) r2[c] += h1[c];
            layernorm_forward(x, d, &m, &rs, r2, d, ps.val(y.n2_w), ps.val(y.n2_b), 1, d);
        }
        linear_forward(out, 2 * kDB, x, d, ps.val(head_w), ps.val(head_b), 1, d, 2 * kDB);
        for (int c = 0; c < kDB; ++c) {
            mus[c] = out[2 * c];
            mus[kDB + c] = out[2 * c + 1];
        }
    }

private:
    // LayerNorm backward over n rows of d_model channels (all strides d_model). At the
    // default context the width goes in as a compile-time constant, as it did when tau was
    // fixed: GCC compiles the inlined row sums differently then (the same sums, rounded
    // otherwise by the FMA contraction), and this keeps the default model's training
    // gradients bit-identical to before.
    void ln_backward(T* dx, T* dw, T* db, const T* dy, const T* x, const T* mean, const T* rstd, const T* w,
                     int64_t n) const {
        constexpr int64_t kDefault = wen2021_width(kDefaultContextFrames);
        const int64_t d = dm_;
        if (d == kDefault)
            kernels::layernorm_backward(dx, kDefault, dw, db, dy, kDefault, x, kDefault, mean, rstd, w, n, kDefault);
        else
            kernels::layernorm_backward(dx, d, dw, db, dy, d, x, d, mean, rstd, w, n, d);
    }

    struct LayerParams {
        int in_w, in_b, out_w, out_b, l1_w, l1_b, l2_w, l2_b, n1_w, n1_b, n2_w, n2_b;
    };
    struct LActs {
        T *qkv, *P, *o, *r1, *m1, *s1, *h1, *f1, *g, *r2, *m2, *s2, *h2;
    };
    struct Acts {
        Carve<T> c;
        T *x0, *out, *att;
        std::vector<LActs> L;
    };
    struct Scratch {
        Carve<T> c;
        T *dout, *dx, *dr, *dh1, *dg, *df1, *dob, *dqkv, *att;
    };
    Acts layout(T* base, const Rows<T>& r) const {
        const int64_t n = r.n, d = dm_;
        Acts A{Carve<T>{base}, nullptr, nullptr, nullptr, {}};
        A.x0 = A.c.take(n * d);
        A.out = A.c.take(n * 2 * kDB);
        A.att = A.c.take(int64_t(H_) * 2 * W_ * W_);
        for (int l = 0; l < L_; ++l) {
            LActs x;
            x.qkv = A.c.take(n * 3 * d);
            x.P = A.c.take(n * H_ * W_);
            x.o = A.c.take(n * d);
            x.r1 = A.c.take(n * d);
            x.m1 = A.c.take(n);
            x.s1 = A.c.take(n);
            x.h1 = A.c.take(n * d);
            x.f1 = A.c.take(n * F_);
            x.g = A.c.take(n * F_);
            x.r2 = A.c.take(n * d);
            x.m2 = A.c.take(n);
            x.s2 = A.c.take(n);
            x.h2 = A.c.take(n * d);
            A.L.push_back(x);
        }
        return A;
    }
    Scratch scratch_layout(T* base, int64_t n) const {
        const int64_t d = dm_;
        Scratch S{Carve<T>{base}, nullptr, nullptr, nullptr, nullptr, nullptr, nullptr, nullptr, nullptr, nullptr};
        S.dout = S.c.take(n * 2 * kDB);
        S.dx = S.c.take(n * d);
        S.dr = S.c.take(n * d);
        S.dh1 = S.c.take(n * d);
        S.dg = S.c.take(n * F_);
        S.df1 = S.c.take(n * F_);
        S.dob = S.c.take(n * d);
        S.dqkv = S.c.take(n * 3 * d);
        S.att = S.c.take(int64_t(4) * W_ * W_);
        return S;
    }

    int cond_, dm_;   // flat context width, token width (d_model)
    int H_, L_, F_, W_;
    int P_;   // FlowConfig::positions
    std::vector<LayerParams> layer_params;
    int head_w, head_b;
    std::vector<float> div_;
};

}  // namespace fs::flow
