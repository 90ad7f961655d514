#include "core/flow/basic_flow_model.h"

#include "core/flow/baseline_conditioner.h"
#include "core/flow/compact_conditioner.h"
#include "core/flow/compact_synthesis.h"
#include "core/flow/kernels.h"
#include "core/flow/wen2021_conditioner.h"

#include <Eigen/Dense>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstring>
#include <malloc.h>

namespace fs::flow {

namespace {

constexpr double kLog2Pi = 1.8378770664093453;

// 64-byte aligned buffers: Eigen's vectorised reductions peel by alignment, so equal
// alignment everywhere makes results independent of where the allocator put a buffer.
template <class T>
using AVec = std::vector<T, Eigen::aligned_allocator<T>>;

// Per-thread (per chunk) workspace; buffers only grow.
template <class T>
struct Chunk {
    AVec<T> ctx, ct, cond;        // packed conditioning inputs
    AVec<T> hs, u1, u2, mus;      // (K+1) x n x 63, K x n x 63, K x n x 63, K x n x 64
    AVec<T> acts, scratch;        // conditioner activations (K or 1 slots), backward scratch
    AVec<T> dh, du1, du2, dmus;
    AVec<T> grad;                 // flat trainable gradients
    AVec<T> dW;                   // K x 63 x 63 dense invertible-linear gradients
    std::vector<double> ld;              // log-det per row
    size_t slot = 0;                     // elements per activation slot
    bool store_all = true;
    template <class V>
    static void grow(V& v, size_t n) {
        if (v.size() < n) v.resize(n);
    }
};

template <class T>
T sigmoid(T x) { return T(1) / (T(1) + std::exp(-x)); }

}  // namespace

template <class T>
struct BasicFlowModel<T>::Impl {
    FlowConfig cfg;
    ParamStore<T> ps;
    struct Step {
        int an_b, an_logs, l, u, logabs, sign, perm;
        std::unique_ptr<Conditioner<T>> cond;
        AVec<T> W, Winv;
        AVec<T> an_inv;        // exp(-ActNorm logs): the inverse's per-channel scale
        std::vector<int> permi;
        double ld_const = 0;   // sum(logs) + sum(logabs)
    };
    std::vector<Step> steps;
    int init_flag = -1;
    ThreadPool* pool = nullptr;
    // wen2021 training at batch 100 keeps ~1.4 GB of activations; recomputing them instead
    // costs a third more work (the machines this targets have 24 GB).
    size_t store_budget = size_t(3) << 30;
    mutable std::atomic<bool> recomputed{false};   // the last backward pass recomputed activations (chunks write it concurrently)
    mutable std::vector<Chunk<T>> chunks;
    mutable ThreadPool* single_pool = nullptr;   // the pool, when one chunk does all the rows
    mutable AVec<T> tmp_z, tmp_x;
    mutable std::vector<double> tmp_ld;

    bool wen() const { return cfg.conditioner == "wen2021"; }
    bool needs_cond() const { return cfg.conditioner != "compact"; }
    int K() const { return static_cast<int>(steps.size()); }
    int threads() const { return pool ? pool->size() : 1; }

    // ---------------------------------------------------------------------------------
    void rebuild(Step& s) {
        csyn_current = false;
        using Md = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic>;
        Md L = Md::Identity(kD, kD), U = Md::Zero(kD, kD);
        const T* l = ps.val(s.l);
        const T* u = ps.val(s.u);
        const T* la = ps.val(s.logabs);
        const T* sg = ps.val(s.sign);
        int il = 0, iu = 0;
        for (int i = 0; i < kD; ++i)
            for (int j = 0; j < i; ++j) L(i, j) = double(l[il++]);
        for (int i = 0; i < kD; ++i)
            for (int j = i + 1; j < kD; ++j) U(i, j) = double(u[iu++]);
        double ldc = 0;
        for (int i = 0; i < kD; ++i) {
            U(i, i) = double(sg[i]) * std::exp(double(la[i]));
            ldc += double(la[i]);
        }
        const T* lg = ps.val(s.an_logs);
        for (int i = 0; i < kD; ++i) ldc += double(lg[i]);
        s.an_inv.resize(kD);
        for (int i = 0; i < kD; ++i) s.an_inv[static_cast<size_t>(i)] = std::exp(-lg[i]);
        s.ld_const = ldc;
        const T* pm = ps.val(s.perm);
        s.permi.resize(kD);
        for (int i = 0; i < kD; ++i) s.permi[static_cast<size_t>(i)] = std::clamp(int(std::lround(double(pm[i]))), 0, kD - 1);
        Md M = L * U;
        Md Li = L.triangularView<Eigen::UnitLower>().solve(Md::Identity(kD, kD));
        Md Mi = U.triangularView<Eigen::Upper>().solve(Li);   // (LU)^-1
        s.W.resize(kD * kD);
        s.Winv.resize(kD * kD);
        for (int i = 0; i < kD; ++i)
            for (int j = 0; j < kD; ++j) {
                s.W[static_cast<size_t>(i * kD + j)] = T(M(s.permi[static_cast<size_t>(i)], j));
                // W^-1 = (LU)^-1 [:, perm]: column j of W^-1 is column perm[j] of (LU)^-1
                s.Winv[static_cast<size_t>(i * kD + j)] = T(Mi(i, s.permi[static_cast<size_t>(j)]));
            }
    }

    void init_lu(Step& s, Rng& rng) {
        using Md = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic>;
        Md G(kD, kD);
        for (int i = 0; i < kD; ++i)
            for (int j = 0; j < kD; ++j) G(i, j) = rng.normal();
        Md Q = Eigen::HouseholderQR<Md>(G).householderQ();
        Eigen::PartialPivLU<Md> lu(Q);
        Md LU = lu.matrixLU();
        Md L = Md::Identity(kD, kD), U = Md::Zero(kD, kD);
        for (int i = 0; i < kD; ++i)
            for (int j = 0; j < kD; ++j) (j < i ? L(i, j) : U(i, j)) = LU(i, j);
        // Q = P^-1 L U: find for row i of Q the row of L U that equals it.
        Md M = L * U;
        T* pm = ps.val(s.perm);
        for (int i = 0; i < kD; ++i) {
            int best = 0;
            double bd = 1e300;
            for (int r = 0; r < kD; ++r) {
                const double dd = (M.row(r) - Q.row(i)).squaredNorm();
                if (dd < bd) { bd = dd; best = r; }
            }
            pm[i] = T(best);
        }
        T* l = ps.val(s.l);
        T* u = ps.val(s.u);
        int il = 0, iu = 0;
        for (int i = 0; i < kD; ++i)
            for (int j = 0; j < i; ++j) l[il++] = T(L(i, j));
        for (int i = 0; i < kD; ++i)
            for (int j = i + 1; j < kD; ++j) u[iu++] = T(U(i, j));
        for (int i = 0; i < kD; ++i) {
            ps.val(s.sign)[i] = T(U(i, i) < 0 ? -1 : 1);
            ps.val(s.logabs)[i] = T(std::log(std::abs(U(i, i))));
        }
    }

    // ---------------------------------------------------------------------------------
    // Packs rows [r0, r1) of the batch (window-major predicted frames) into c.
    Rows<T> pack(Chunk<T>& c, const BasicWindowBatch<T>& b, int64_t r0, int64_t r1) const {
        const int64_t Tn = b.frames - kTau, n = r1 - r0;
        Rows<T> r;
        r.n = n;
        r.len = Tn;
        r.nseq = Tn > 0 ? n / Tn : 0;
        r.pool = single_pool;
        if (!needs_cond()) {
            Chunk<T>::grow(c.ctx, static_cast<size_t>(n * kTau * kCtxIn));
            Chunk<T>::grow(c.ct, static_cast<size_t>(n * kDC));
            for (int64_t i = 0; i < n; ++i) {
                const int64_t w = (r0 + i) / Tn, t = kTau + (r0 + i) % Tn;
                const T* xp = b.poses + (w * b.frames) * kD;
                const T* cp = b.controls + (w * b.frames) * kDC;
                T* dst = c.ctx.data() + i * kTau * kCtxIn;
                for (int j = 0; j < kTau; ++j) {
                    std::memcpy(dst + j * kCtxIn, xp + (t - kTau + j) * kD, sizeof(T) * kD);
                    std::memcpy(dst + j * kCtxIn + kD, cp + (t - kTau + j) * kDC, sizeof(T) * kDC);
                }
                std::memcpy(c.ct.data() + i * kDC, cp + t * kDC, sizeof(T) * kDC);
            }
            r.ctx = c.ctx.data();
            r.ct = c.ct.data();
        } else {
            Chunk<T>::grow(c.cond, static_cast<size_t>(n * kCond));
            for (int64_t i = 0; i < n; ++i) {
                const int64_t w = (r0 + i) / Tn, t = kTau + (r0 + i) % Tn;
                const T* xp = b.poses + (w * b.frames) * kD;
                const T* cp = b.controls + (w * b.frames) * kDC;
                T* dst = c.cond.data() + i * kCond;
                std::memcpy(dst, xp + (t - kTau) * kD, sizeof(T) * kTau * kD);
                std::memcpy(dst + kTau * kD, cp + (t - kTau) * kDC, sizeof(T) * (kTau + 1) * kDC);
            }
            r.cond = c.cond.data();
        }
        return r;
    }

    void prepare(Chunk<T>& c, const Rows<T>& r, bool for_backward) const {
        const size_t n = static_cast<size_t>(r.n), Kz = static_cast<size_t>(K());
        size_t slot = 0, scr = 0;
        for (const auto& s : steps) {
            slot = std::max(slot, s.cond->acts_size(r));
            scr = std::max(scr, s.cond->scratch_size(r));
        }
        c.slot = slot;
        c.store_all = for_backward && slot * Kz * sizeof(T) <= store_budget / size_t(std::max(1, threads()));
        if (for_backward) recomputed = !c.store_all;
        Chunk<T>::grow(c.hs, (Kz + 1) * n * kD);
        Chunk<T>::grow(c.u1, Kz * n * kD);
        Chunk<T>::grow(c.u2, Kz * n * kD);
        Chunk<T>::grow(c.mus, Kz * n * 2 * kDB);
        Chunk<T>::grow(c.acts, slot * (c.store_all ? Kz : 1));
        Chunk<T>::grow(c.ld, n);
        if (for_backward) {
            Chunk<T>::grow(c.scratch, scr);
            Chunk<T>::grow(c.dh, n * kD);
            Chunk<T>::grow(c.du1, n * kD);
            Chunk<T>::grow(c.du2, n * kD);
            Chunk<T>::grow(c.dmus, n * 2 * kDB);
        }
    }

    void gather_x(Chunk<T>& c, const BasicWindowBatch<T>& b, int64_t r0, int64_t r1) const {
        const int64_t Tn = b.frames - kTau;
        for (int64_t i = r0; i < r1; ++i) {
            const int64_t w = i / Tn, t = kTau + i % Tn;
            std::memcpy(c.hs.data() + (i - r0) * kD, b.poses + (w * b.frames + t) * kD, sizeof(T) * kD);
        }
    }

    // One step forward on n rows: hs[k] -> hs[k+1], adds sum(log delta) into c.ld.
    void step_forward(Chunk<T>& c, const Rows<T>& r, int k, bool init) {
        step_forward_impl(c, r, k, init);
    }
    void step_forward_impl(Chunk<T>& c, const Rows<T>& r, int k, bool init) const {
        using namespace k;
        const int64_t n = r.n;
        const Step& s = steps[static_cast<size_t>(k)];
        T* h = c.hs.data() + k * n * kD;
        T* u1 = c.u1.data() + k * n * kD;
        T* u2 = c.u2.data() + k * n * kD;
        T* mus = c.mus.data() + k * n * 2 * kDB;
        T* y = c.hs.data() + (k + 1) * n * kD;
        if (init) {
            // ActNorm data init: b = -mean, logs = -log(std + 1e-6), population std.
            T* b = const_cast<T*>(ps.val(s.an_b));
            T* lg = const_cast<T*>(ps.val(s.an_logs));
            for (int j = 0; j < kD; ++j) {
                double m = 0, v = 0;
                for (int64_t i = 0; i < n; ++i) m += double(h[i * kD + j]);
                m /= double(n);
                for (int64_t i = 0; i < n; ++i) v += (double(h[i * kD + j]) - m) * (double(h[i * kD + j]) - m);
                v /= double(n);
                b[j] = T(-m);
                lg[j] = T(-std::log(std::sqrt(v) + 1e-6));
            }
            const_cast<Impl*>(this)->rebuild(const_cast<Step&>(s));
        }
        const T* b = ps.val(s.an_b);
        const T* lg = ps.val(s.an_logs);
        T e[kD];
        for (int j = 0; j < kD; ++j) e[j] = std::exp(lg[j]);
        for (int64_t i = 0; i < n; ++i)
            for (int j = 0; j < kD; ++j) u1[i * kD + j] = (h[i * kD + j] + b[j]) * e[j];
        linear_forward<T>(u2, kD, u1, kD, s.W.data(), nullptr, n, kD, kD);
        T* acts = c.acts.data() + (c.store_all ? size_t(k) * c.slot : 0);
        s.cond->forward(acts, u2, kD, r, mus, ps);
        coupling_apply(u2, mus, y, c.ld.data(), n);
    }

    static void coupling_apply(const T* u2, const T* mus, T* y, double* ld, int64_t n) {
        for (int64_t i = 0; i < n; ++i) {
            const T* a = u2 + i * kD;
            const T* m = mus + i * 2 * kDB;
            T* o = y + i * kD;
            std::memcpy(o, a, sizeof(T) * kDA);
            double sl = 0;
            for (int j = 0; j < kDB; ++j) {
                const T delta = sigmoid(m[kDB + j] + T(2)) + T(1e-6);
                o[kDA + j] = (a[kDA + j] + m[j]) * delta;
                sl += std::log(double(delta));
            }
            ld[i] += sl;
        }
    }

    void forward_chunk(Chunk<T>& c, const Rows<T>& r) const {
        std::fill(c.ld.begin(), c.ld.begin() + r.n, 0.0);
        for (int k = 0; k < K(); ++k) step_forward_impl(c, r, k, false);
        double ldc = 0;
        for (const auto& s : steps) ldc += s.ld_const;
        for (int64_t i = 0; i < r.n; ++i) c.ld[static_cast<size_t>(i)] += ldc;
    }

    // dL/dz = scale * z, dL/dlogdet = -scale per row; adds into c.grad and c.dW.
    void backward_chunk(Chunk<T>& c, const Rows<T>& r, T scale) const {
        using namespace k;
        const int64_t n = r.n;
        const size_t Kz = static_cast<size_t>(K());
        std::fill(c.grad.begin(), c.grad.end(), T(0));
        std::fill(c.dW.begin(), c.dW.end(), T(0));
        T* dh = c.dh.data();
        const T* z = c.hs.data() + Kz * n * kD;
        for (int64_t i = 0; i < n * kD; ++i) dh[i] = scale * z[i];
        const T dld = -scale;
        for (int k = K() - 1; k >= 0; --k) {
            const Step& s = steps[static_cast<size_t>(k)];
            const T* u1 = c.u1.data() + k * n * kD;
            const T* u2 = c.u2.data() + k * n * kD;
            const T* mus = c.mus.data() + k * n * 2 * kDB;
            T* acts = c.acts.data() + (c.store_all ? size_t(k) * c.slot : 0);
            if (!c.store_all) s.cond->forward(acts, u2, kD, r, c.mus.data() + k * n * 2 * kDB, ps);
            T* du2 = c.du2.data();
            T* dm = c.dmus.data();
            for (int64_t i = 0; i < n; ++i) {
                const T* dy = dh + i * kD;
                const T* a = u2 + i * kD;
                const T* m = mus + i * 2 * kDB;
                T* g2 = du2 + i * kD;
                T* gm = dm + i * 2 * kDB;
                std::memcpy(g2, dy, sizeof(T) * kDA);
                for (int j = 0; j < kDB; ++j) {
                    const T sg = sigmoid(m[kDB + j] + T(2)), delta = sg + T(1e-6);
                    const T dyc = dy[kDA + j];
                    g2[kDA + j] = dyc * delta;
                    gm[j] = dyc * delta;
                    gm[kDB + j] = (dyc * (a[kDA + j] + m[j]) + dld / delta) * sg * (T(1) - sg);
                }
            }
            s.cond->backward(acts, c.scratch.data(), u2, kD, r, dm, du2, kD, c.grad.data(), ps);
            // invertible linear: u2 = u1 W^T
            T* du1 = c.du1.data();
            linear_backward<T>(du1, kD, c.dW.data() + size_t(k) * kD * kD, nullptr, du2, kD, u1, kD, s.W.data(), n, kD, kD, true);
            T* gla = c.grad.data() + ps.offset[static_cast<size_t>(s.logabs)];
            for (int j = 0; j < kD; ++j) gla[j] += dld * T(n);
            // ActNorm: u1 = (h + b) e^logs
            const T* lg = ps.val(s.an_logs);
            T* gb = c.grad.data() + ps.offset[static_cast<size_t>(s.an_b)];
            T* gl = c.grad.data() + ps.offset[static_cast<size_t>(s.an_logs)];
            for (int j = 0; j < kD; ++j) {
                const T e = std::exp(lg[j]);
                T sb = 0, sl = 0;
                for (int64_t i = 0; i < n; ++i) {
                    sb += du1[i * kD + j];
                    sl += du1[i * kD + j] * u1[i * kD + j];
                    dh[i * kD + j] = du1[i * kD + j] * e;
                }
                gb[j] += sb * e;
                gl[j] += sl + dld * T(n);
            }
        }
    }

    // Adds the reduced dense dW of step k into the LU parameter gradients.
    void lu_grad(Step& s, const std::vector<double>& dW) {
        using Md = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
        Md L = Md::Identity(kD, kD), U = Md::Zero(kD, kD), dM = Md::Zero(kD, kD);
        const T* l = ps.val(s.l);
        const T* u = ps.val(s.u);
        int il = 0, iu = 0;
        for (int i = 0; i < kD; ++i)
            for (int j = 0; j < i; ++j) L(i, j) = double(l[il++]);
        for (int i = 0; i < kD; ++i)
            for (int j = i + 1; j < kD; ++j) U(i, j) = double(u[iu++]);
        for (int i = 0; i < kD; ++i) U(i, i) = double(ps.val(s.sign)[i]) * std::exp(double(ps.val(s.logabs)[i]));
        for (int i = 0; i < kD; ++i)
            for (int j = 0; j < kD; ++j) dM(s.permi[static_cast<size_t>(i)], j) += dW[static_cast<size_t>(i * kD + j)];
        Md dL = dM * U.transpose(), dU = L.transpose() * dM;
        auto& pl = ps.list[static_cast<size_t>(s.l)].grad;
        auto& pu = ps.list[static_cast<size_t>(s.u)].grad;
        auto& pa = ps.list[static_cast<size_t>(s.logabs)].grad;
        il = 0;
        iu = 0;
        for (int i = 0; i < kD; ++i)
            for (int j = 0; j < i; ++j) pl[static_cast<size_t>(il++)] += T(dL(i, j));
        for (int i = 0; i < kD; ++i)
            for (int j = i + 1; j < kD; ++j) pu[static_cast<size_t>(iu++)] += T(dU(i, j));
        for (int i = 0; i < kD; ++i) pa[static_cast<size_t>(i)] += T(dU(i, i) * U(i, i));
    }

    // wen2021 synthesis: one token per coupling and layer per frame, against the rings.
    mutable AVec<T> syn_cache, syn_tmp, syn_cond;
    void synth_wen(const T* z, int Tn, const T* init, const T* controls, T* out) const {
        std::memcpy(out, init, sizeof(T) * kTau * kD);
        if (Tn <= 0) return;
        const auto* c0 = static_cast<const Wen2021Conditioner<T>*>(steps[0].cond.get());
        const size_t cs = c0->cache_size();
        syn_cache.assign(cs * size_t(K()), T(0));
        if (syn_tmp.size() < c0->step_scratch_size()) syn_tmp.resize(c0->step_scratch_size());
        syn_cond.resize(kCond);
        T h[kD], tmp[kD], mus[2 * kDB];
        for (int j = 0; j < Tn; ++j) {
            const int t = j + kTau;
            std::memcpy(syn_cond.data(), out + size_t(t - kTau) * kD, sizeof(T) * kTau * kD);
            std::memcpy(syn_cond.data() + kTau * kD, controls + size_t(t - kTau) * kDC, sizeof(T) * (kTau + 1) * kDC);
            std::memcpy(h, z + size_t(j) * kD, sizeof(h));
            for (int k = K() - 1; k >= 0; --k) {
                const Step& s = steps[static_cast<size_t>(k)];
                static_cast<const Wen2021Conditioner<T>*>(s.cond.get())
                    ->cached_step(syn_cache.data() + size_t(k) * cs, syn_tmp.data(), j, h, syn_cond.data(), mus, ps, pool);
                for (int c = 0; c < kDB; ++c) h[kDA + c] = h[kDA + c] / (sigmoid(mus[kDB + c] + T(2)) + T(1e-6)) - mus[c];
                k::linear_forward<T>(tmp, kD, h, kD, s.Winv.data(), nullptr, 1, kD, kD);
                const T* bb = ps.val(s.an_b);
                for (int c = 0; c < kD; ++c) h[c] = tmp[c] * s.an_inv[static_cast<size_t>(c)] - bb[c];
            }
            std::memcpy(out + size_t(t) * kD, h, sizeof(h));
        }
    }

    // compact synthesis (float): the frame split over the cores, see compact_synthesis.h.
    // Its packed weights are derived weights like Winv: laid out again after rebuild().
    mutable CompactSynthesis csyn;
    mutable bool csyn_current = false;
    bool synth_compact(const T* z, int Tn, const T* init, const T* controls, T* out) const {
        if constexpr (!std::is_same_v<T, float>) {
            return false;
        } else {
            if (cfg.conditioner != "compact" || steps.empty()) return false;
            if (!csyn_current) {
                std::vector<CompactStepView> views;
                for (const Step& s : steps) {
                    CompactStepView v{static_cast<const CompactConditioner<float>*>(s.cond.get())->view(ps),
                                      s.Winv.data(), s.an_inv.data(), ps.val(s.an_b)};
                    if (!CompactSynthesis::supports(v.cond)) return false;
                    views.push_back(std::move(v));
                }
                csyn.pack(views);
                csyn_current = true;
            }
            csyn.run(z, Tn, init, controls, out, pool);
            return true;
        }
    }

    // Chunks: compact/baseline split rows freely, wen2021 only at window boundaries.
    int64_t units(const BasicWindowBatch<T>& b) const {
        return wen() ? b.batch : int64_t(b.batch) * (b.frames - kTau);
    }
    std::pair<int64_t, int64_t> unit_rows(const BasicWindowBatch<T>& b, int64_t u0, int64_t u1) const {
        const int64_t Tn = b.frames - kTau;
        return wen() ? std::make_pair(u0 * Tn, u1 * Tn) : std::make_pair(u0, u1);
    }
    template <class F>
    void for_chunks(const BasicWindowBatch<T>& b, F&& fn) const {
        const int64_t U = units(b);
        const int P = static_cast<int>(std::max<int64_t>(1, std::min<int64_t>(threads(), U)));
        if (chunks.size() < static_cast<size_t>(P)) chunks.resize(static_cast<size_t>(P));
        auto body = [&](int ci) {
            auto [u0, u1] = ThreadPool::chunk(U, P, ci);
            auto [r0, r1] = unit_rows(b, u0, u1);
            fn(ci, chunks[static_cast<size_t>(ci)], r0, r1);
        };
        single_pool = P == 1 ? pool : nullptr;
        if (P == 1 || !pool) {
            for (int ci = 0; ci < P; ++ci) body(ci);
        } else {
            pool->run(P, body);
        }
    }
};

// -------------------------------------------------------------------------------------
template <class T>
Result<BasicFlowModel<T>> BasicFlowModel<T>::create(const FlowConfig& config, uint64_t seed) {
    // Eigen's GEMM takes its packing buffers from malloc on every product above 128 KB;
    // with glibc's default thresholds those are fresh mmaps, page-faulted on every call.
    // Keep them in the heap (the peer's bench sets the same through the environment).
    static const bool malloc_tuned = [] {
        mallopt(M_MMAP_THRESHOLD, 64 << 20);
        mallopt(M_TRIM_THRESHOLD, 128 << 20);
        return true;
    }();
    (void)malloc_tuned;
    auto chk = FlowConfig::from_json(config.to_json());
    if (!chk) return chk.error();
    auto impl = std::make_unique<Impl>();
    impl->cfg = config;
    auto& ps = impl->ps;
    impl->init_flag = ps.add("initialized", {}, false);
    for (int k = 0; k < config.steps; ++k) {
        const std::string p = "steps." + std::to_string(k) + ".";
        typename Impl::Step s;
        s.an_b = ps.add(p + "actnorm.b", {kD});
        s.an_logs = ps.add(p + "actnorm.logs", {kD});
        s.l = ps.add(p + "invlin.l", {kD * (kD - 1) / 2});
        s.u = ps.add(p + "invlin.u", {kD * (kD - 1) / 2});
        s.logabs = ps.add(p + "invlin.logabs", {kD});
        s.perm = ps.add(p + "invlin.perm", {kD}, false);
        s.sign = ps.add(p + "invlin.sign", {kD}, false);
        const std::string cp = p + "coupling.T.";
        if (config.conditioner == "compact")
            s.cond = std::make_unique<CompactConditioner<T>>(ps, cp, config.d_model, config.heads, config.layers, config.d_ff);
        else if (config.conditioner == "wen2021")
            s.cond = std::make_unique<Wen2021Conditioner<T>>(ps, cp, config.heads, config.layers, config.d_ff, config.window);
        else
            s.cond = std::make_unique<BaselineConditioner<T>>(ps, cp, config.layers, config.d_ff);
        impl->steps.push_back(std::move(s));
    }
    Rng rng(seed);
    for (auto& s : impl->steps) {
        impl->init_lu(s, rng);
        s.cond->init(rng, ps);
        impl->rebuild(s);
    }
    return BasicFlowModel(std::move(impl));
}

template <class T> BasicFlowModel<T>::BasicFlowModel(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
template <class T> BasicFlowModel<T>::BasicFlowModel(BasicFlowModel&&) noexcept = default;
template <class T> BasicFlowModel<T>& BasicFlowModel<T>::operator=(BasicFlowModel&&) noexcept = default;
template <class T> BasicFlowModel<T>::~BasicFlowModel() = default;

template <class T> const FlowConfig& BasicFlowModel<T>::config() const { return impl_->cfg; }
template <class T> int64_t BasicFlowModel<T>::num_trainable() const { return impl_->ps.total; }

template <class T>
std::vector<ParamT<T>*> BasicFlowModel<T>::parameters() {
    std::vector<ParamT<T>*> out;
    for (auto& p : impl_->ps.list) out.push_back(&p);
    return out;
}
template <class T>
ParamT<T>* BasicFlowModel<T>::find(const std::string& name) {
    for (auto& p : impl_->ps.list)
        if (p.name == name) return &p;
    return nullptr;
}
template <class T>
void BasicFlowModel<T>::parameters_changed() {
    for (auto& s : impl_->steps) impl_->rebuild(s);
}
template <class T>
void BasicFlowModel<T>::zero_grad() {
    for (auto& p : impl_->ps.list) std::fill(p.grad.begin(), p.grad.end(), T(0));
}
template <class T> bool BasicFlowModel<T>::initialized() const { return impl_->ps.val(impl_->init_flag)[0] != T(0); }
template <class T> void BasicFlowModel<T>::set_thread_pool(ThreadPool* pool) {
    impl_->pool = pool;
    impl_->single_pool = nullptr;
}
template <class T> void BasicFlowModel<T>::set_store_budget_bytes(size_t bytes) { impl_->store_budget = bytes; }
template <class T> bool BasicFlowModel<T>::last_backward_recomputed() const { return impl_->recomputed; }

template <class T>
void BasicFlowModel<T>::data_init(const BasicWindowBatch<T>& b) {
    auto& I = *impl_;
    if (b.batch <= 0 || b.frames <= kTau) return;
    if (I.chunks.empty()) I.chunks.resize(1);
    Chunk<T>& c = I.chunks[0];
    const int64_t rows = int64_t(b.batch) * (b.frames - kTau);
    I.single_pool = I.pool;
    Rows<T> r = I.pack(c, b, 0, rows);
    I.prepare(c, r, false);
    I.gather_x(c, b, 0, rows);
    std::fill(c.ld.begin(), c.ld.begin() + rows, 0.0);
    for (int k = 0; k < I.K(); ++k) I.step_forward(c, r, k, true);
    I.ps.val(I.init_flag)[0] = T(1);
}

template <class T>
double BasicFlowModel<T>::nll(const BasicWindowBatch<T>& b, bool accumulate_grad) {
    auto& I = *impl_;
    if (b.batch <= 0 || b.frames <= kTau) return 0;
    const int64_t rows = int64_t(b.batch) * (b.frames - kTau);
    std::vector<double> part(static_cast<size_t>(std::max(1, I.threads())), 0.0);
    const T scale = T(1.0 / double(rows));
    I.for_chunks(b, [&](int ci, Chunk<T>& c, int64_t r0, int64_t r1) {
        Rows<T> r = I.pack(c, b, r0, r1);
        I.prepare(c, r, accumulate_grad);
        I.gather_x(c, b, r0, r1);
        I.forward_chunk(c, r);
        const T* z = c.hs.data() + size_t(I.K()) * size_t(r.n) * kD;
        double s = 0;
        for (int64_t i = 0; i < r.n; ++i) {
            double zz = 0;
            for (int j = 0; j < kD; ++j) zz += double(z[i * kD + j]) * double(z[i * kD + j]);
            s += 0.5 * zz + 0.5 * kD * kLog2Pi - c.ld[static_cast<size_t>(i)];
        }
        part[static_cast<size_t>(ci)] = s;
        if (accumulate_grad) {
            Chunk<T>::grow(c.grad, static_cast<size_t>(I.ps.total));
            Chunk<T>::grow(c.dW, size_t(I.K()) * kD * kD);
            I.backward_chunk(c, r, scale);
        }
    });
    double total = 0;
    for (double p : part) total += p;
    if (accumulate_grad) {
        const int P = static_cast<int>(std::max<int64_t>(1, std::min<int64_t>(I.threads(), I.units(b))));
        for (size_t pi = 0; pi < I.ps.list.size(); ++pi) {
            const int64_t off = I.ps.offset[pi];
            if (off < 0) continue;
            auto& g = I.ps.list[pi].grad;
            for (int ci = 0; ci < P; ++ci) {
                const T* src = I.chunks[static_cast<size_t>(ci)].grad.data() + off;
                for (size_t j = 0; j < g.size(); ++j) g[j] += src[j];
            }
        }
        std::vector<double> dW(kD * kD);
        for (int k = 0; k < I.K(); ++k) {
            std::fill(dW.begin(), dW.end(), 0.0);
            for (int ci = 0; ci < P; ++ci) {
                const T* src = I.chunks[static_cast<size_t>(ci)].dW.data() + size_t(k) * kD * kD;
                for (size_t j = 0; j < dW.size(); ++j) dW[j] += double(src[j]);
            }
            I.lu_grad(I.steps[static_cast<size_t>(k)], dW);
        }
    }
    return total / double(rows);
}

template <class T>
void BasicFlowModel<T>::forward_rows(const BasicWindowBatch<T>& b, T* z, double* logdet) const {
    auto& I = *impl_;
    if (b.batch <= 0 || b.frames <= kTau) return;
    I.for_chunks(b, [&](int, Chunk<T>& c, int64_t r0, int64_t r1) {
        Rows<T> r = I.pack(c, b, r0, r1);
        I.prepare(c, r, false);
        I.gather_x(c, b, r0, r1);
        I.forward_chunk(c, r);
        std::memcpy(z + r0 * kD, c.hs.data() + size_t(I.K()) * size_t(r.n) * kD, sizeof(T) * size_t(r.n) * kD);
        if (logdet) std::copy(c.ld.begin(), c.ld.begin() + r.n, logdet + r0);
    });
}

template <class T>
void BasicFlowModel<T>::inverse_rows(const BasicWindowBatch<T>& b, const T* z, T* x) const {
    auto& I = *impl_;
    if (b.batch <= 0 || b.frames <= kTau) return;
    I.for_chunks(b, [&](int, Chunk<T>& c, int64_t r0, int64_t r1) {
        Rows<T> r = I.pack(c, b, r0, r1);
        I.prepare(c, r, false);
        T* h = c.hs.data();
        T* tmp = c.u1.data();
        std::memcpy(h, z + r0 * kD, sizeof(T) * size_t(r.n) * kD);
        for (int k = I.K() - 1; k >= 0; --k) {
            const auto& s = I.steps[static_cast<size_t>(k)];
            s.cond->forward(c.acts.data(), h, kD, r, c.mus.data(), I.ps);
            for (int64_t i = 0; i < r.n; ++i) {
                const T* m = c.mus.data() + i * 2 * kDB;
                T* hi = h + i * kD;
                for (int j = 0; j < kDB; ++j)
                    hi[kDA + j] = hi[kDA + j] / (sigmoid(m[kDB + j] + T(2)) + T(1e-6)) - m[j];
            }
            k::linear_forward<T>(tmp, kD, h, kD, s.Winv.data(), nullptr, r.n, kD, kD);
            const T* bb = I.ps.val(s.an_b);
            for (int j = 0; j < kD; ++j) {
                const T e = s.an_inv[static_cast<size_t>(j)];
                for (int64_t i = 0; i < r.n; ++i) h[i * kD + j] = tmp[i * kD + j] * e - bb[j];
            }
        }
        std::memcpy(x + r0 * kD, h, sizeof(T) * size_t(r.n) * kD);
    });
}

template <class T>
void BasicFlowModel<T>::encode(const T* poses, const T* controls, int frames, T* z, T* log_p) const {
    auto& I = *impl_;
    if (frames <= kTau) return;
    BasicWindowBatch<T> b{1, frames, poses, controls};
    const size_t rows = size_t(frames - kTau);
    I.tmp_ld.resize(rows);
    forward_rows(b, z, I.tmp_ld.data());
    if (log_p)
        for (size_t i = 0; i < rows; ++i) {
            double zz = 0;
            for (int j = 0; j < kD; ++j) zz += double(z[i * kD + j]) * double(z[i * kD + j]);
            log_p[i] = T(-0.5 * zz - 0.5 * kD * kLog2Pi + I.tmp_ld[i]);
        }
}

// Autoregressive inverse without a cache: frame t is inverted with the context of the
// frames generated so far (wen2021: over the whole history, banded; O(T^2)).
template <class T>
void BasicFlowModel<T>::synthesize_uncached(const T* z, int Tn, const T* init_poses, const T* controls,
                                            T* out) const {
    auto& I = *impl_;
    if (Tn <= 0) return;
    std::memcpy(out, init_poses, sizeof(T) * kTau * kD);
    const int N = kTau + Tn;
    std::vector<T> zs(static_cast<size_t>(Tn) * kD), xs(static_cast<size_t>(Tn) * kD);
    for (int t = kTau; t < N; ++t) {
        const int j = t - kTau;
        if (!I.wen()) {
            BasicWindowBatch<T> b{1, kTau + 1, out + (t - kTau) * kD, controls + (t - kTau) * kDC};
            // frame t's own pose slot is not read by inverse_rows (only its context)
            inverse_rows(b, z + size_t(j) * kD, out + size_t(t) * kD);
            continue;
        }
        // wen2021: sequence of frames 10..t; rows before j are teacher-forced by the
        // already generated poses, so their z come from a forward pass; row j is inverted.
        BasicWindowBatch<T> b{1, t + 1, out, controls};
        std::memcpy(out + size_t(t) * kD, out + size_t(t - 1) * kD, sizeof(T) * kD);   // placeholder, see below
        if (j > 0) forward_rows(b, zs.data(), nullptr);
        std::memcpy(zs.data() + size_t(j) * kD, z + size_t(j) * kD, sizeof(T) * kD);
        inverse_rows(b, zs.data(), xs.data());
        std::memcpy(out + size_t(t) * kD, xs.data() + size_t(j) * kD, sizeof(T) * kD);
    }
}

template <class T>
void BasicFlowModel<T>::synthesize(const T* z, int Tn, const T* init_poses, const T* controls, T* out) const {
    auto& I = *impl_;
    if (I.wen()) {
        I.synth_wen(z, Tn, init_poses, controls, out);
        return;
    }
    if (I.synth_compact(z, Tn, init_poses, controls, out)) return;
    synthesize_uncached(z, Tn, init_poses, controls, out);
}

template <class T>
double BasicFlowModel<T>::flops_per_frame(int frames) const {
    const auto& I = *impl_;
    Rows<T> r;
    r.len = std::max(1, frames - kTau);
    r.n = r.len;
    r.nseq = 1;
    double f = 0;
    for (const auto& s : I.steps) f += s.cond->flops_per_row(r) + 2.0 * kD * kD;
    return f;
}

template class BasicFlowModel<float>;
template class BasicFlowModel<double>;

}  // namespace fs::flow
