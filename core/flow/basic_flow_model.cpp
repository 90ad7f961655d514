#include "core/flow/basic_flow_model.h"

#include "core/flow/baseline_conditioner.h"
#include "core/flow/compact_conditioner.h"
#include "core/flow/lstm_conditioner.h"
#include "core/flow/compact_synthesis.h"
#include "core/flow/flow_layers.h"
#include "core/flow/isa.h"
#include "core/flow/wen2021_conditioner.h"
#include "core/flow/wen2021_synthesis.h"

#include <Eigen/Dense>

#include <algorithm>
#include <atomic>
#include <cassert>
#include <cmath>
#include <cstring>
#include <malloc.h>

namespace fs::flow {

namespace {

template <class T>
bool valid_batch(const BasicWindowBatch<T>& b, int tau) {
    return b.batch >= 1 && b.frames > tau && b.poses && b.controls;
}

// Per-thread (per chunk) workspace; buffers only grow.
template <class T>
struct Chunk {
    AlignedVector<T> ctx, ct, cond;        // packed conditioning inputs
    AlignedVector<T> ctx_frames;           // the distinct context frames (Rows::ctx_frames)
    std::vector<int64_t> ctx_first;
    AlignedVector<T> hs, u1, u2, mus;      // (K+1) x n x 63, K x n x 63, K x n x 63, K x n x 64
    AlignedVector<T> acts, scratch;        // conditioner activations (K or 1 slots), backward scratch
    AlignedVector<T> dh, du1, du2, dmus;
    AlignedVector<T> grad;                 // flat trainable gradients
    AlignedVector<T> dW;                   // K x 63 x 63 dense invertible-linear gradients
    std::vector<double> logdet;          // log-det per row
    size_t slot = 0;                     // elements per activation slot
    bool store_all = true;
    template <class V>
    static void grow(V& v, size_t n) {
        if (v.size() < n) v.resize(n);
    }
};

}  // namespace

template <class T>
struct BasicFlowModel<T>::Impl {
    FlowConfig cfg;
    ParamStore<T> ps;
    struct Step {
        int an_b, an_logs, l, u, logabs, sign, perm;   // parameter indices
        std::unique_ptr<Conditioner<T>> cond;
        // derived weights, rebuilt by rebuild() after a parameter change
        InvLinearWeights<T> lin;   // W, W^-1
        AlignedVector<T> an_inv;            // exp(-ActNorm logs): the inverse's per-channel scale
        double logdet_const = 0;       // sum(ActNorm logs) + sum(logabs): the log-det of both
    };
    std::vector<Step> steps;
    int init_flag = -1;
    ThreadPool* pool = nullptr;
    Precision batched = Precision::fp32;   // the batched products' arithmetic (Rows::precision)
    // wen2021 training at batch 100 keeps ~1.4 GB of activations; recomputing them instead
    // costs a third more work (the machines this targets have 24 GB).
    size_t store_budget = size_t(3) << 30;
    mutable std::atomic<bool> recomputed{false};   // the last backward pass recomputed activations (chunks write it concurrently)
    mutable std::vector<Chunk<T>> chunks;
    mutable ThreadPool* single_pool = nullptr;   // the pool, when one chunk does all the rows
    mutable std::vector<double> tmp_logdet;

    // wen2021: windows are causal sequences, chunks split only between them.
    bool causal() const { return cfg.causal_sequences(); }
    // Frames of context of every predicted frame.
    int tau() const { return cfg.context; }
    // compact and lstm read context tokens [x; c] and c_t; wen2021 and baseline the flat
    // context (cond_width(tau), 663 at tau 10).
    bool flat_context() const { return cfg.kind() == ConditionerKind::wen2021 || cfg.kind() == ConditionerKind::baseline; }
    int K() const { return static_cast<int>(steps.size()); }
    int threads() const { return pool ? pool->size() : 1; }

    InvLinearParams<T> lin_params(const Step& s) const {
        return {ps.val(s.l), ps.val(s.u), ps.val(s.logabs), ps.val(s.sign), ps.val(s.perm)};
    }
    T* grad_of(Chunk<T>& c, int param) const { return c.grad.data() + ps.offset[static_cast<size_t>(param)]; }

    // ---------------------------------------------------------------------------------
    void rebuild(Step& s) {
        compact_synth_current = false;
        wen_synth_current = false;
        invlinear_rebuild(s.lin, lin_params(s));
        const T* logs = ps.val(s.an_logs);
        s.an_inv.resize(kD);
        actnorm_inverse_scale(s.an_inv.data(), logs);
        s.logdet_const = s.lin.logdet;
        for (int i = 0; i < kD; ++i) s.logdet_const += double(logs[i]);
    }

    // ---------------------------------------------------------------------------------
    // Frame t of window w as a context token's input row [x; c] (kCtxIn values).
    static void context_frame(T* dst, const BasicWindowBatch<T>& b, int64_t w, int64_t t) {
        std::memcpy(dst, b.poses + (w * b.frames + t) * kD, sizeof(T) * kD);
        std::memcpy(dst + kD, b.controls + (w * b.frames + t) * kDC, sizeof(T) * kDC);
    }

    // Packs rows [r0, r1) of the batch (window-major predicted frames) into c.
    Rows<T> pack(Chunk<T>& c, const BasicWindowBatch<T>& b, int64_t r0, int64_t r1) const {
        const int64_t tau = this->tau(), Tn = b.frames - tau, n = r1 - r0;
        Rows<T> r;
        r.n = n;
        r.len = Tn;
        r.nseq = Tn > 0 ? n / Tn : 0;
        r.pos0 = b.first_position;
        r.pool = single_pool;
        r.precision = batched;
        if (!flat_context()) {
            Chunk<T>::grow(c.ctx, static_cast<size_t>(n * tau * kCtxIn));
            Chunk<T>::grow(c.ct, static_cast<size_t>(n * kDC));
            for (int64_t i = 0; i < n; ++i) {
                const int64_t w = (r0 + i) / Tn, t = tau + (r0 + i) % Tn;
                T* dst = c.ctx.data() + i * tau * kCtxIn;
                for (int64_t j = 0; j < tau; ++j) context_frame(dst + j * kCtxIn, b, w, t - tau + j);
                std::memcpy(c.ct.data() + i * kDC, b.controls + (w * b.frames + t) * kDC, sizeof(T) * kDC);
            }
            r.ctx = c.ctx.data();
            r.ct = c.ct.data();
            if (Tn > 1) pack_context_frames(c, r, b, r0, r1);
        } else {
            const int64_t nc = cond_width(int(tau));
            Chunk<T>::grow(c.cond, static_cast<size_t>(n * nc));
            for (int64_t i = 0; i < n; ++i) {
                const int64_t w = (r0 + i) / Tn, t = tau + (r0 + i) % Tn;
                const T* xp = b.poses + (w * b.frames) * kD;
                const T* cp = b.controls + (w * b.frames) * kDC;
                T* dst = c.cond.data() + i * nc;
                std::memcpy(dst, xp + (t - tau) * kD, sizeof(T) * size_t(tau * kD));
                std::memcpy(dst + tau * kD, cp + (t - tau) * kDC, sizeof(T) * size_t((tau + 1) * kDC));
            }
            r.cond = c.cond.data();
        }
        return r;
    }

    // Rows [r0, r1) of windows that predict Tn > 1 frames: each window's run of rows needs
    // its frames t0 - tau .. t1 - 1 once (t0, t1: the run's first and last predicted frame),
    // not tau times, and the compact conditioner embeds each frame once.
    void pack_context_frames(Chunk<T>& c, Rows<T>& r, const BasicWindowBatch<T>& b, int64_t r0, int64_t r1) const {
        const int64_t tau = this->tau(), Tn = b.frames - tau, n = r1 - r0;
        c.ctx_first.resize(static_cast<size_t>(n));
        int64_t u = 0, prev_w = -1;
        for (int64_t i = 0; i < n; ++i) {   // the number of frames first
            const int64_t w = (r0 + i) / Tn;
            u += w != prev_w ? tau : 1;
            prev_w = w;
        }
        Chunk<T>::grow(c.ctx_frames, static_cast<size_t>(u * kCtxIn));
        int64_t k = 0;
        prev_w = -1;
        const auto put = [&](int64_t w, int64_t t) { context_frame(c.ctx_frames.data() + kCtxIn * k++, b, w, t); };
        for (int64_t i = 0; i < n; ++i) {
            const int64_t w = (r0 + i) / Tn, t = tau + (r0 + i) % Tn;
            if (w != prev_w) {
                c.ctx_first[static_cast<size_t>(i)] = k;
                for (int64_t j = 0; j < tau; ++j) put(w, t - tau + j);
            } else {
                c.ctx_first[static_cast<size_t>(i)] = c.ctx_first[static_cast<size_t>(i - 1)] + 1;
                put(w, t - 1);
            }
            prev_w = w;
        }
        r.ctx_frames = c.ctx_frames.data();
        r.ctx_first = c.ctx_first.data();
        r.ctx_nframes = u;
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
        Chunk<T>::grow(c.logdet, n);
        if (for_backward) {
            Chunk<T>::grow(c.scratch, scr);
            Chunk<T>::grow(c.dh, n * kD);
            Chunk<T>::grow(c.du1, n * kD);
            Chunk<T>::grow(c.du2, n * kD);
            Chunk<T>::grow(c.dmus, n * 2 * kDB);
        }
    }

    void gather_x(Chunk<T>& c, const BasicWindowBatch<T>& b, int64_t r0, int64_t r1) const {
        const int64_t tau = this->tau(), Tn = b.frames - tau;
        for (int64_t i = r0; i < r1; ++i) {
            const int64_t w = i / Tn, t = tau + i % Tn;
            std::memcpy(c.hs.data() + (i - r0) * kD, b.poses + (w * b.frames + t) * kD, sizeof(T) * kD);
        }
    }

    // One step forward on n rows: hs[k] -> hs[k+1], adds each row's log-det of the
    // coupling into c.logdet (the data-independent rest is logdet_const).
    void step_forward(Chunk<T>& c, const Rows<T>& r, int k) const {
        const int64_t n = r.n;
        const Step& s = steps[static_cast<size_t>(k)];
        const T* h = c.hs.data() + k * n * kD;
        T* u1 = c.u1.data() + k * n * kD;
        T* u2 = c.u2.data() + k * n * kD;
        T* mus = c.mus.data() + k * n * 2 * kDB;
        T* y = c.hs.data() + (k + 1) * n * kD;
        actnorm_forward(u1, h, n, ps.val(s.an_b), ps.val(s.an_logs));
        invlinear_forward(u2, u1, n, s.lin);
        T* acts = c.acts.data() + (c.store_all ? size_t(k) * c.slot : 0);
        s.cond->forward(acts, u2, kD, r, mus, ps);
        coupling_forward(y, c.logdet.data(), u2, mus, n);
    }

    void forward_chunk(Chunk<T>& c, const Rows<T>& r) const {
        std::fill(c.logdet.begin(), c.logdet.begin() + r.n, 0.0);
        for (int k = 0; k < K(); ++k) step_forward(c, r, k);
        double logdet_const = 0;
        for (const auto& s : steps) logdet_const += s.logdet_const;
        for (int64_t i = 0; i < r.n; ++i) c.logdet[static_cast<size_t>(i)] += logdet_const;
    }

    // dL/dz = scale * z, dL/dlogdet = -scale per row; adds into c.grad and c.dW.
    void backward_chunk(Chunk<T>& c, const Rows<T>& r, T scale) const {
        const int64_t n = r.n;
        const size_t Kz = static_cast<size_t>(K());
        std::fill(c.grad.begin(), c.grad.end(), T(0));
        std::fill(c.dW.begin(), c.dW.end(), T(0));
        T* dh = c.dh.data();
        const T* z = c.hs.data() + Kz * n * kD;
        for (int64_t i = 0; i < n * kD; ++i) dh[i] = scale * z[i];
        const T dlogdet = -scale;
        for (int k = K() - 1; k >= 0; --k) {
            const Step& s = steps[static_cast<size_t>(k)];
            const T* u1 = c.u1.data() + k * n * kD;
            const T* u2 = c.u2.data() + k * n * kD;
            T* mus = c.mus.data() + k * n * 2 * kDB;
            T* acts = c.acts.data() + (c.store_all ? size_t(k) * c.slot : 0);
            if (!c.store_all) s.cond->forward(acts, u2, kD, r, mus, ps);
            T* du2 = c.du2.data();
            T* du1 = c.du1.data();
            T* dmus = c.dmus.data();
            coupling_backward(du2, dmus, dh, u2, mus, n, dlogdet);
            s.cond->backward(acts, c.scratch.data(), u2, kD, r, dmus, du2, kD, c.grad.data(), ps);
            invlinear_backward(du1, c.dW.data() + size_t(k) * kD * kD, grad_of(c, s.logabs), du2, u1, n, s.lin,
                               dlogdet);
            actnorm_backward(dh, grad_of(c, s.an_b), grad_of(c, s.an_logs), du1, u1, n, ps.val(s.an_logs), dlogdet);
        }
    }

    // Adds the chunks' gradients into the parameters' (element j: chunk 0's, then chunk
    // 1's, ...), then each step's reduced dense dW into its LU parameters' gradients. Both
    // are split over the pool, by ranges of the flat layout and by steps; neither split
    // changes any element's order of sums, so the bits do not depend on it.
    void reduce_grads(const BasicWindowBatch<T>& b) {
        const int P = chunk_count(b);
        for_ranges(pool, ps.total, [&](int64_t r0, int64_t r1) {
            for (size_t pi = 0; pi < ps.list.size(); ++pi) {
                const int64_t off = ps.offset[pi];
                if (off < 0) continue;
                T* g = ps.list[pi].grad.data();
                const int64_t lo = std::max(r0, off), hi = std::min(r1, off + static_cast<int64_t>(ps.list[pi].grad.size()));
                for (int ci = 0; ci < P; ++ci) {
                    const T* src = chunks[static_cast<size_t>(ci)].grad.data();
                    for (int64_t j = lo; j < hi; ++j) g[j - off] += src[j];
                }
            }
        });
        for_ranges(pool, K(), [&](int64_t k0, int64_t k1) {
            std::vector<double> dW(kD * kD);
            for (int64_t k = k0; k < k1; ++k) {
                std::fill(dW.begin(), dW.end(), 0.0);
                for (int ci = 0; ci < P; ++ci) {
                    const T* src = chunks[static_cast<size_t>(ci)].dW.data() + size_t(k) * kD * kD;
                    for (size_t j = 0; j < dW.size(); ++j) dW[j] += double(src[j]);
                }
                lu_grad(steps[static_cast<size_t>(k)], dW);
            }
        });
    }

    // Adds the reduced dense dW (63 x 63) of step s into its LU parameter gradients.
    void lu_grad(Step& s, const std::vector<double>& dW) {
        invlinear_lu_backward(ps.list[static_cast<size_t>(s.l)].grad.data(), ps.list[static_cast<size_t>(s.u)].grad.data(),
                              ps.list[static_cast<size_t>(s.logabs)].grad.data(), dW.data(), lin_params(s), s.lin);
    }

    // wen2021 synthesis: one token per coupling and layer per frame, against the rings.
    mutable AlignedVector<T> syn_cache, syn_tmp, syn_cond;
    void synth_wen(const T* z, int Tn, const T* init, const T* controls, T* out) const {
        if (synth_wen_fast(z, Tn, init, controls, out)) return;
        syn_report = {"eigen", wen_weight_bytes(), {}};
        const int tau = this->tau();
        std::memcpy(out, init, sizeof(T) * size_t(tau) * kD);
        if (Tn <= 0) return;
        const auto* c0 = static_cast<const Wen2021Conditioner<T>*>(steps[0].cond.get());
        const size_t cs = c0->cache_size();
        syn_cache.assign(cs * size_t(K()), T(0));
        if (syn_tmp.size() < c0->step_scratch_size()) syn_tmp.resize(c0->step_scratch_size());
        syn_cond.resize(size_t(cond_width(tau)));
        T h[kD], tmp[kD], mus[2 * kDB];
        for (int j = 0; j < Tn; ++j) {
            const int t = j + tau;
            std::memcpy(syn_cond.data(), out + size_t(t - tau) * kD, sizeof(T) * size_t(tau) * kD);
            std::memcpy(syn_cond.data() + size_t(tau) * kD, controls + size_t(t - tau) * kDC,
                        sizeof(T) * size_t(tau + 1) * kDC);
            std::memcpy(h, z + size_t(j) * kD, sizeof(h));
            for (int k = K() - 1; k >= 0; --k) {
                const Step& s = steps[static_cast<size_t>(k)];
                static_cast<const Wen2021Conditioner<T>*>(s.cond.get())
                    ->cached_step(syn_cache.data() + size_t(k) * cs, syn_tmp.data(), j, h, syn_cond.data(), mus, ps, pool);
                coupling_inverse(h, mus, 1);
                invlinear_inverse(tmp, h, 1, s.lin);
                actnorm_inverse(h, tmp, 1, ps.val(s.an_b), s.an_inv.data());
            }
            std::memcpy(out + size_t(t) * kD, h, sizeof(h));
        }
    }

    SynthesisOptions syn_opts;
    mutable SynthesisReport syn_report;

    // wen2021 synthesis (float): packed weights streamed over the cores, see
    // wen2021_synthesis.h; laid out again after rebuild() or a new precision.
    mutable Wen2021Synthesis wen_synth;
    mutable bool wen_synth_current = false;
    bool synth_wen_fast(const T* z, int Tn, const T* init, const T* controls, T* out) const {
        if constexpr (!std::is_same_v<T, float>) {
            return false;
        } else {
            if (!syn_opts.fast || steps.empty()) return false;
            if (!wen_synth_current) {
                std::vector<Wen2021StepView> views;
                for (const Step& s : steps) {
                    Wen2021StepView v{static_cast<const Wen2021Conditioner<float>*>(s.cond.get())->view(ps), &s.lin,
                                      s.an_inv.data(), ps.val(s.an_b)};
                    if (!Wen2021Synthesis::supports(v.cond, this->tau())) return false;
                    views.push_back(std::move(v));
                }
                wen_synth.pack(views, syn_opts.precision);
                wen_synth_current = true;
            }
            const SynthesisTeam team = wen_synth.run(z, Tn, this->tau(), init, controls, out, pool);
            syn_report = {wen_synth.kernels(), wen_synth.weight_bytes_per_frame(), team};
            return true;
        }
    }
    int64_t wen_weight_bytes() const {
        if constexpr (!std::is_same_v<T, float>) {
            return 0;
        } else {
            int64_t n = 0;
            for (const Step& s : steps)
                n += Wen2021Synthesis::weights_per_step(static_cast<const Wen2021Conditioner<float>*>(s.cond.get())->view(ps));
            return n * int64_t(sizeof(float));
        }
    }

    // compact synthesis (float): the frame split over the cores, see compact_synthesis.h.
    // Its packed weights are derived weights like W^-1: laid out again after rebuild().
    mutable CompactSynthesis compact_synth;
    mutable bool compact_synth_current = false;
    bool synth_compact(const T* z, int Tn, const T* init, const T* controls, T* out) const {
        if constexpr (!std::is_same_v<T, float>) {
            return false;
        } else {
            if (cfg.kind() != ConditionerKind::compact || steps.empty()) return false;
            if (!compact_synth_current) {
                std::vector<CompactStepView> views;
                for (const Step& s : steps) {
                    CompactStepView v{static_cast<const CompactConditioner<float>*>(s.cond.get())->view(ps),
                                      s.lin.Winv.data(), s.an_inv.data(), ps.val(s.an_b)};
                    if (!CompactSynthesis::supports(v.cond)) return false;
                    views.push_back(std::move(v));
                }
                compact_synth.pack(views);
                compact_synth_current = true;
            }
            const SynthesisTeam team = compact_synth.run(z, Tn, init, controls, out, pool);
            syn_report = {std::string("rows-fp32-") + isa_name(kernel_isa()), 0, team};
            return true;
        }
    }

    // Chunks: compact/baseline split rows freely, wen2021 only at window boundaries.
    int64_t units(const BasicWindowBatch<T>& b) const {
        return causal() ? b.batch : int64_t(b.batch) * (b.frames - tau());
    }
    std::pair<int64_t, int64_t> unit_rows(const BasicWindowBatch<T>& b, int64_t u0, int64_t u1) const {
        const int64_t Tn = b.frames - tau();
        return causal() ? std::make_pair(u0 * Tn, u1 * Tn) : std::make_pair(u0, u1);
    }
    // The chunks a batch is cut into: one per thread, never more than its units.
    int chunk_count(const BasicWindowBatch<T>& b) const {
        return static_cast<int>(std::max<int64_t>(1, std::min<int64_t>(threads(), units(b))));
    }
    template <class F>
    void for_chunks(const BasicWindowBatch<T>& b, F&& fn) const {
        const int64_t U = units(b);
        const int P = chunk_count(b);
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
        switch (config.kind()) {
        case ConditionerKind::compact:
            s.cond = std::make_unique<CompactConditioner<T>>(ps, cp, config.context, config.d_model, config.heads,
                                                             config.layers, config.d_ff);
            break;
        case ConditionerKind::wen2021:
            s.cond = std::make_unique<Wen2021Conditioner<T>>(ps, cp, config.context, config.heads, config.layers,
                                                             config.d_ff, config.window, config.positions);
            break;
        case ConditionerKind::baseline:
            s.cond = std::make_unique<BaselineConditioner<T>>(ps, cp, config.context, config.layers, config.d_ff);
            break;
        case ConditionerKind::lstm:
            s.cond = std::make_unique<LstmConditioner<T>>(ps, cp, config.context, config.d_model, config.d_ff);
            break;
        }
        impl->steps.push_back(std::move(s));
    }
    Rng rng(seed);
    for (auto& s : impl->steps) {
        invlinear_init(rng, ps.val(s.l), ps.val(s.u), ps.val(s.logabs), ps.val(s.sign), ps.val(s.perm));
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
    // split over the pool by parameters: 5 MB (compact) to 340 MB (wen2021) of stores
    auto& list = impl_->ps.list;
    for_ranges(impl_->pool, static_cast<int64_t>(list.size()), [&](int64_t b, int64_t e) {
        for (int64_t i = b; i < e; ++i) std::fill(list[size_t(i)].grad.begin(), list[size_t(i)].grad.end(), T(0));
    });
}
template <class T> bool BasicFlowModel<T>::initialized() const { return impl_->ps.val(impl_->init_flag)[0] != T(0); }
template <class T> void BasicFlowModel<T>::set_thread_pool(ThreadPool* pool) {
    impl_->pool = pool;
    impl_->single_pool = nullptr;
}
template <class T> void BasicFlowModel<T>::set_synthesis(const SynthesisOptions& options) {
    impl_->syn_opts = options;
    impl_->wen_synth_current = false;
    impl_->compact_synth_current = false;
}
template <class T> ThreadPool* BasicFlowModel<T>::thread_pool() const { return impl_->pool; }
template <class T> void BasicFlowModel<T>::set_batched_precision(Precision precision) { impl_->batched = precision; }
template <class T> SynthesisReport BasicFlowModel<T>::last_synthesis() const { return impl_->syn_report; }
template <class T> void BasicFlowModel<T>::set_store_budget_bytes(size_t bytes) { impl_->store_budget = bytes; }
template <class T> bool BasicFlowModel<T>::last_backward_recomputed() const { return impl_->recomputed; }

template <class T>
void BasicFlowModel<T>::data_init(const BasicWindowBatch<T>& b) {
    auto& I = *impl_;
    assert(valid_batch(b, I.tau()));
    if (I.chunks.empty()) I.chunks.resize(1);
    Chunk<T>& c = I.chunks[0];
    const int64_t rows = int64_t(b.batch) * (b.frames - I.tau());
    I.single_pool = I.pool;
    Rows<T> r = I.pack(c, b, 0, rows);
    I.prepare(c, r, false);
    I.gather_x(c, b, 0, rows);
    std::fill(c.logdet.begin(), c.logdet.begin() + rows, 0.0);
    for (int k = 0; k < I.K(); ++k) {
        auto& s = I.steps[static_cast<size_t>(k)];
        actnorm_data_init(I.ps.val(s.an_b), I.ps.val(s.an_logs), c.hs.data() + k * rows * kD, rows);
        I.rebuild(s);
        I.step_forward(c, r, k);
    }
    I.ps.val(I.init_flag)[0] = T(1);
}

template <class T>
double BasicFlowModel<T>::nll(const BasicWindowBatch<T>& b, bool accumulate_grad) {
    auto& I = *impl_;
    assert(valid_batch(b, I.tau()));
    const int64_t rows = int64_t(b.batch) * (b.frames - I.tau());
    std::vector<double> part(static_cast<size_t>(std::max(1, I.threads())), 0.0);
    const T scale = T(1.0 / double(rows));
    I.for_chunks(b, [&](int ci, Chunk<T>& c, int64_t r0, int64_t r1) {
        Rows<T> r = I.pack(c, b, r0, r1);
        I.prepare(c, r, accumulate_grad);
        I.gather_x(c, b, r0, r1);
        I.forward_chunk(c, r);
        const T* z = c.hs.data() + size_t(I.K()) * size_t(r.n) * kD;
        double s = 0;
        for (int64_t i = 0; i < r.n; ++i) s -= gaussian_log_density(z + i * kD) + c.logdet[static_cast<size_t>(i)];
        part[static_cast<size_t>(ci)] = s;
        if (accumulate_grad) {
            Chunk<T>::grow(c.grad, static_cast<size_t>(I.ps.total));
            Chunk<T>::grow(c.dW, size_t(I.K()) * kD * kD);
            I.backward_chunk(c, r, scale);
        }
    });
    double total = 0;
    for (double p : part) total += p;
    if (accumulate_grad) I.reduce_grads(b);
    return total / double(rows);
}

template <class T>
void BasicFlowModel<T>::forward_rows(const BasicWindowBatch<T>& b, T* z, double* logdet) const {
    auto& I = *impl_;
    assert(valid_batch(b, I.tau()) && z);
    I.for_chunks(b, [&](int, Chunk<T>& c, int64_t r0, int64_t r1) {
        Rows<T> r = I.pack(c, b, r0, r1);
        I.prepare(c, r, false);
        I.gather_x(c, b, r0, r1);
        I.forward_chunk(c, r);
        std::memcpy(z + r0 * kD, c.hs.data() + size_t(I.K()) * size_t(r.n) * kD, sizeof(T) * size_t(r.n) * kD);
        if (logdet) std::copy(c.logdet.begin(), c.logdet.begin() + r.n, logdet + r0);
    });
}

template <class T>
void BasicFlowModel<T>::inverse_rows(const BasicWindowBatch<T>& b, const T* z, T* x) const {
    auto& I = *impl_;
    assert(valid_batch(b, I.tau()) && z && x);
    I.for_chunks(b, [&](int, Chunk<T>& c, int64_t r0, int64_t r1) {
        Rows<T> r = I.pack(c, b, r0, r1);
        I.prepare(c, r, false);
        T* h = c.hs.data();
        T* tmp = c.u1.data();
        std::memcpy(h, z + r0 * kD, sizeof(T) * size_t(r.n) * kD);
        for (int k = I.K() - 1; k >= 0; --k) {
            const auto& s = I.steps[static_cast<size_t>(k)];
            s.cond->forward(c.acts.data(), h, kD, r, c.mus.data(), I.ps);
            coupling_inverse(h, c.mus.data(), r.n);
            invlinear_inverse(tmp, h, r.n, s.lin);
            actnorm_inverse(h, tmp, r.n, I.ps.val(s.an_b), s.an_inv.data());
        }
        std::memcpy(x + r0 * kD, h, sizeof(T) * size_t(r.n) * kD);
    });
}

template <class T>
void BasicFlowModel<T>::encode(const T* poses, const T* controls, int frames, T* z, T* log_p) const {
    auto& I = *impl_;
    BasicWindowBatch<T> b{1, frames, poses, controls};
    assert(valid_batch(b, I.tau()) && z);
    const size_t rows = size_t(frames - I.tau());
    I.tmp_logdet.resize(rows);
    forward_rows(b, z, I.tmp_logdet.data());
    if (log_p)
        for (size_t i = 0; i < rows; ++i) log_p[i] = T(gaussian_log_density(z + i * kD) + I.tmp_logdet[i]);
}

// Autoregressive inverse without a cache: frame t is inverted with the context of the
// frames generated so far (wen2021: over the whole history, banded; O(T^2)).
template <class T>
void BasicFlowModel<T>::synthesize_uncached(const T* z, int Tn, const T* init_poses, const T* controls,
                                            T* out) const {
    auto& I = *impl_;
    assert(Tn >= 0);
    const int tau = I.tau();
    std::memcpy(out, init_poses, sizeof(T) * size_t(tau) * kD);
    if (Tn <= 0) return;
    const int N = tau + Tn;
    std::vector<T> zs(static_cast<size_t>(Tn) * kD), xs(static_cast<size_t>(Tn) * kD);
    for (int t = tau; t < N; ++t) {
        const int j = t - tau;
        if (!I.causal()) {
            BasicWindowBatch<T> b{1, tau + 1, out + size_t(t - tau) * kD, controls + size_t(t - tau) * kDC};
            // frame t's own pose slot is not read by inverse_rows (only its context)
            inverse_rows(b, z + size_t(j) * kD, out + size_t(t) * kD);
            continue;
        }
        // wen2021: sequence of frames tau..t; rows before j are teacher-forced by the
        // already generated poses, so their z come from a forward pass; row j is inverted.
        BasicWindowBatch<T> b{1, t + 1, out, controls};
        // Frame t's pose is what row j inverts: the forward pass reads it only for row j,
        // whose z is replaced below, so any finite pose does; use the previous one.
        std::memcpy(out + size_t(t) * kD, out + size_t(t - 1) * kD, sizeof(T) * kD);
        if (j > 0) forward_rows(b, zs.data(), nullptr);
        std::memcpy(zs.data() + size_t(j) * kD, z + size_t(j) * kD, sizeof(T) * kD);
        inverse_rows(b, zs.data(), xs.data());
        std::memcpy(out + size_t(t) * kD, xs.data() + size_t(j) * kD, sizeof(T) * kD);
    }
}

template <class T>
void BasicFlowModel<T>::synthesize(const T* z, int Tn, const T* init_poses, const T* controls, T* out) const {
    auto& I = *impl_;
    switch (I.cfg.kind()) {
    case ConditionerKind::wen2021:   // one token per frame against the key/value cache
        I.synth_wen(z, Tn, init_poses, controls, out);
        return;
    case ConditionerKind::compact:   // the frame split over the cores, where the sizes allow
        if (I.syn_opts.fast && I.synth_compact(z, Tn, init_poses, controls, out)) return;
        break;
    case ConditionerKind::baseline:
    case ConditionerKind::lstm:
        break;
    }
    I.syn_report = {"eigen", 0, {}};
    synthesize_uncached(z, Tn, init_poses, controls, out);
}

template <class T>
double BasicFlowModel<T>::flops_per_frame(int frames) const {
    const auto& I = *impl_;
    Rows<T> r;
    r.len = std::max(1, frames - I.tau());
    r.n = r.len;
    r.nseq = 1;
    double f = 0;
    for (const auto& s : I.steps) f += s.cond->flops_per_row(r) + 2.0 * kD * kD;
    return f;
}

template class BasicFlowModel<float>;
template class BasicFlowModel<double>;

}  // namespace fs::flow
