#include "core/flow/wen2021_synthesis.h"

#include "core/common/spin_barrier.h"
#include "core/flow/isa.h"
#include "core/flow/kernels.h"

#include <algorithm>
#include <cmath>
#include <cstring>

namespace fs::flow {

bool Wen2021Synthesis::supports(const Wen2021Conditioner<float>::View& v, int tau) {
    return tau >= 1 && v.cond == cond_width(tau) && v.d_model == wen2021_width(tau) && v.heads > 0 &&
           v.d_model % v.heads == 0 && v.layers >= 1 && v.window >= 1 && v.d_ff >= 1;
}

int64_t Wen2021Synthesis::weights_per_step(const Wen2021Conditioner<float>::View& v) {
    const int64_t d = v.d_model, F = v.d_ff;
    return v.layers * (4 * d * d + 2 * d * F) + 2 * kDB * d;
}

void Wen2021Synthesis::pack(const std::vector<Wen2021StepView>& steps, Precision p) {
    if (p == Precision::bf16 && !bf16_available()) p = Precision::fp32;   // FlowModel::set_synthesis refuses first
    precision_ = p;
    steps_.resize(steps.size());
    if (steps.empty()) return;
    const auto& c0 = steps[0].cond;
    d_ = c0.d_model;
    cond_ = c0.cond;
    H_ = c0.heads;
    L_ = c0.layers;
    F_ = c0.d_ff;
    W_ = c0.window;
    pe_ = c0.self;
    const int d = d_;
    // The head's output rows interleave mu and s (mu = out[0::2]); packed as [mu; s].
    std::vector<int> head_rows(2 * kDB);
    for (int c = 0; c < kDB; ++c) {
        head_rows[size_t(c)] = 2 * c;
        head_rows[size_t(kDB + c)] = 2 * c + 1;
    }
    for (size_t k = 0; k < steps.size(); ++k) {
        const auto& v = steps[k].cond;
        Step& s = steps_[k];
        s.layers.resize(size_t(L_));
        for (int l = 0; l < L_; ++l) {
            const auto& b = v.blocks[size_t(l)];
            Layer& y = s.layers[size_t(l)];
            y.qkv.pack(b.in_w, b.in_b, d, 3 * d, p);
            y.proj.pack(b.out_w, b.out_b, d, d, p);
            y.ff1.pack(b.l1_w, b.l1_b, d, F_, p);
            y.ff2.pack(b.l2_w, b.l2_b, F_, d, p);
            y.n1_w = b.n1_w;
            y.n1_b = b.n1_b;
            y.n2_w = b.n2_w;
            y.n2_b = b.n2_b;
        }
        s.head.pack(v.head_w, v.head_b, d, 2 * kDB, p, head_rows.data());
        s.lin = steps[k].lin;
        s.an_inv = steps[k].an_inv;
        s.an_b = steps[k].an_b;
        s.ring.assign(size_t(L_) * 2 * size_t(W_) * size_t(d), 0.0f);
    }
    const Layer& y0 = steps_[0].layers[0];
    qkv_.assign(size_t(y0.qkv.blocks) * PackedGemv::kBlock, 0.0f);
    r1_.assign(size_t(y0.proj.blocks) * PackedGemv::kBlock, 0.0f);
    f1_.assign(size_t(y0.ff1.blocks) * PackedGemv::kBlock, 0.0f);
    r2_.assign(size_t(y0.ff2.blocks) * PackedGemv::kBlock, 0.0f);
    mus_.assign(size_t(steps_[0].head.blocks) * PackedGemv::kBlock, 0.0f);
}

std::string Wen2021Synthesis::kernels() const {
    if (precision_ == Precision::bf16) return "gemv-bf16-avx512bf16";
    return std::string("gemv-fp32-") + isa_name(kernel_isa());
}

int64_t Wen2021Synthesis::weight_bytes_per_frame() const {
    int64_t n = 0;
    for (const Step& s : steps_) {
        for (const Layer& y : s.layers)
            n += y.qkv.weight_bytes() + y.proj.weight_bytes() + y.ff1.weight_bytes() + y.ff2.weight_bytes();
        n += s.head.weight_bytes();
    }
    return n;
}

SynthesisTeam Wen2021Synthesis::run(const float* z, int Tn, int tau, const float* init, const float* controls,
                                   float* out, ThreadPool* pool) {
    std::memcpy(out, init, sizeof(float) * size_t(tau) * kD);
    if (Tn <= 0 || steps_.empty()) return {};
    const int d = d_, H = H_, L = L_, F = F_, W = W_, dh = d / H, K = static_cast<int>(steps_.size());
    const float scale = 1.0f / std::sqrt(float(dh));
    const bool bf = precision_ == Precision::bf16;
    for (Step& s : steps_) std::fill(s.ring.begin(), s.ring.end(), 0.0f);
    const int P = pool ? std::max(1, pool->size()) : 1;
    if (locals_.size() < size_t(P)) locals_.resize(size_t(P));
    for (Local& w : locals_) {
        for (auto* b : {&w.pe, &w.x, &w.o, &w.r, &w.h1}) b->resize(size_t(d));
        w.cond.resize(size_t(cond_));
        w.sc.resize(size_t(W));
        w.hist.resize(size_t(tau) * kD);
        w.xp.resize(size_t(std::max(d, F) + 1) / 2);
    }

    const auto frame_loop = [&](int team, int tid, SpinBarrier& bar, Local& w) {
        // This thread's column blocks of a product, and the product on them.
        const auto mine = [&](const PackedGemv& g) {
            const auto [b0, b1] = ThreadPool::chunk(g.blocks, team, tid);
            return std::make_pair(int(b0), int(b1));
        };
        const auto product = [&](const PackedGemv& g, float* y, const float* x) {
            const auto [b0, b1] = mine(g);
            if (b0 == b1) return;
            if (bf) bf16_pairs(w.xp.data(), x, g.in);
            g.apply(y, x, w.xp.data(), b0, b1);
        };
        std::memcpy(w.hist.data(), init, sizeof(float) * size_t(tau) * kD);
        float* x = w.x.data();
        for (int j = 0; j < Tn; ++j) {
            const int t = tau + j;
            pe_->pe_row(j, w.pe.data());
            // cond = [x_{t-tau..t-1}; c_{t-tau..t}], the poses from this thread's history.
            for (int i = 0; i < tau; ++i)
                std::memcpy(w.cond.data() + size_t(i) * kD, w.hist.data() + size_t((t - tau + i) % tau) * kD,
                            sizeof(float) * kD);
            std::memcpy(w.cond.data() + size_t(tau) * kD, controls + size_t(t - tau) * kDC,
                        sizeof(float) * size_t(tau + 1) * kDC);
            std::memcpy(w.h, z + size_t(j) * kD, sizeof(float) * kD);
            const int64_t slot = j % W, filled = std::min<int64_t>(j + 1, W);
            for (int k = K - 1; k >= 0; --k) {
                Step& s = steps_[size_t(k)];
                for (int c = 0; c < d; ++c) x[c] = w.pe[size_t(c)];
                for (int c = 0; c < kDA; ++c) x[c] += w.h[c];
                for (int c = 0; c < cond_; ++c) x[kDA + c] += w.cond[size_t(c)];
                for (int l = 0; l < L; ++l) {
                    const Layer& y = s.layers[size_t(l)];
                    float* Kc = s.ring.data() + size_t(l) * 2 * size_t(W) * size_t(d);
                    float* Vc = Kc + size_t(W) * size_t(d);
                    product(y.qkv, qkv_.data(), x);
                    {   // this thread's columns of the new key and value into the rings
                        const auto [b0, b1] = mine(y.qkv);
                        const int c0 = b0 * PackedGemv::kBlock, c1 = std::min(b1 * PackedGemv::kBlock, 3 * d);
                        for (int c = std::max(c0, d); c < std::min(c1, 2 * d); ++c) Kc[slot * d + c - d] = qkv_[size_t(c)];
                        for (int c = std::max(c0, 2 * d); c < c1; ++c) Vc[slot * d + c - 2 * d] = qkv_[size_t(c)];
                    }
                    bar.wait();
                    for (int hd = 0; hd < H; ++hd) {
                        auto Kh = kernels::cmat(Kc + hd * dh, filled, dh, d);
                        auto Vh = kernels::cmat(Vc + hd * dh, filled, dh, d);
                        auto q = kernels::cmat(qkv_.data() + hd * dh, 1, dh, d);
                        auto sc = kernels::mat(w.sc.data(), 1, filled, filled);
                        sc.noalias() = scale * (q * Kh.transpose());
                        kernels::softmax_rows(w.sc.data(), 1, filled, filled);
                        kernels::mat(w.o.data() + hd * dh, 1, dh, d).noalias() = sc * Vh;
                    }
                    product(y.proj, r1_.data(), w.o.data());
                    bar.wait();
                    float m, rs;
                    for (int c = 0; c < d; ++c) w.r[size_t(c)] = r1_[size_t(c)] + x[c];
                    kernels::layernorm_forward(w.h1.data(), d, &m, &rs, w.r.data(), d, y.n1_w, y.n1_b, 1, d);
                    product(y.ff1, f1_.data(), w.h1.data());
                    {   // ReLU on this thread's columns
                        const auto [b0, b1] = mine(y.ff1);
                        for (int c = b0 * PackedGemv::kBlock; c < std::min(b1 * PackedGemv::kBlock, F); ++c)
                            f1_[size_t(c)] = std::max(f1_[size_t(c)], 0.0f);
                    }
                    bar.wait();
                    product(y.ff2, r2_.data(), f1_.data());
                    bar.wait();
                    for (int c = 0; c < d; ++c) w.r[size_t(c)] = r2_[size_t(c)] + w.h1[size_t(c)];
                    kernels::layernorm_forward(x, d, &m, &rs, w.r.data(), d, y.n2_w, y.n2_b, 1, d);
                }
                product(s.head, mus_.data(), x);
                bar.wait();
                coupling_inverse(w.h, mus_.data(), 1);
                invlinear_inverse(w.tmp, w.h, 1, *s.lin);
                actnorm_inverse(w.h, w.tmp, 1, s.an_b, s.an_inv);
            }
            std::memcpy(w.hist.data() + size_t(t % tau) * kD, w.h, sizeof(float) * kD);
            if (tid == 0) std::memcpy(out + size_t(t) * kD, w.h, sizeof(float) * kD);
        }
    };

    const int team = run_spinning_team(
        pool, P, [&](int team, int tid, SpinBarrier& bar) { frame_loop(team, tid, bar, locals_[size_t(tid)]); });
    return {team, -1};
}

}  // namespace fs::flow
