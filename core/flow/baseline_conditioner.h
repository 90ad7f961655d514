// `baseline` conditioner (the paper's Table 1 ablation, no attention): an MLP on
// [a'_t (31); cond_t (cond_width(tau), 663 at tau 10)], cond_t = [x_{t-tau..t-1}, c_{t-tau..t}]
// as wen2021's, with `layers` hidden layers of width d_ff and ReLU, then a zero-initialised head d_ff -> 64
// read as mu = out[0:32], s = out[32:64]. Parameter names: mlp.<l>.{weight,bias}, head.*.
#pragma once

#include "core/flow/conditioner.h"
#include "core/flow/kernels.h"

#include <cstring>

namespace fs::flow {

template <class T>
class BaselineConditioner final : public Conditioner<T> {
public:
    BaselineConditioner(ParamStore<T>& ps, const std::string& prefix, int context, int layers, int d_ff)
        : cond_(cond_width(context)), in_(kDA + cond_), L_(layers), F_(d_ff) {
        for (int l = 0; l < L_; ++l) {
            const std::string b = prefix + "mlp." + std::to_string(l) + ".";
            w.push_back(ps.add(b + "weight", {F_, l == 0 ? in_ : F_}));
            bias.push_back(ps.add(b + "bias", {F_}));
        }
        head_w = ps.add(prefix + "head.weight", {2 * kDB, F_});
        head_b = ps.add(prefix + "head.bias", {2 * kDB});
    }

    void init(Rng& rng, ParamStore<T>& ps) override {
        for (int l = 0; l < L_; ++l)
            init_linear(rng, ps.val(w[static_cast<size_t>(l)]), ps.val(bias[static_cast<size_t>(l)]), F_, l == 0 ? in_ : F_);
    }

    size_t acts_size(const Rows<T>& r) const override { return size_t(r.n) * (in_ + 2 * size_t(L_) * F_) + 64; }
    size_t scratch_size(const Rows<T>& r) const override { return size_t(r.n) * 2 * F_ + 64; }
    double flops_per_row(const Rows<T>&) const override {
        return 2.0 * in_ * F_ + 2.0 * (L_ - 1) * F_ * F_ + 2.0 * F_ * 2 * kDB;
    }

    void forward(T* acts, const T* a, int64_t lda, const Rows<T>& r, T* mus, const ParamStore<T>& ps) const override {
        using namespace kernels;
        const int64_t n = r.n, kin = in_;
        T* in = acts;
        for (int64_t i = 0; i < n; ++i) {
            std::memcpy(in + i * kin, a + i * lda, sizeof(T) * kDA);
            std::memcpy(in + i * kin + kDA, r.cond + i * cond_, sizeof(T) * size_t(cond_));
        }
        const T* x = in;
        int64_t width = kin;
        for (int l = 0; l < L_; ++l) {
            T* pre = acts + n * kin + size_t(2 * l) * n * F_;
            T* post = pre + n * F_;
            linear_forward(pre, F_, x, width, ps.val(w[static_cast<size_t>(l)]), ps.val(bias[static_cast<size_t>(l)]), n, width, F_);
            relu_forward(post, pre, n * F_);
            x = post;
            width = F_;
        }
        linear_forward(mus, 2 * kDB, x, F_, ps.val(head_w), ps.val(head_b), n, F_, 2 * kDB);
    }

    void backward(T* acts, T* scratch, const T*, int64_t, const Rows<T>& r, const T* dmus, T* da, int64_t ldda, T* g,
                  const ParamStore<T>& ps) const override {
        using namespace kernels;
        const int64_t n = r.n, kin = in_;
        const auto G = [&](int id) { return g + ps.offset[static_cast<size_t>(id)]; };
        T* dpost = scratch;
        T* dpre = scratch + n * F_;
        const T* last = acts + n * kin + size_t(2 * (L_ - 1) + 1) * n * F_;
        linear_backward(dpost, F_, G(head_w), G(head_b), dmus, 2 * kDB, last, F_, ps.val(head_w), n, F_, 2 * kDB, true);
        for (int l = L_ - 1; l >= 0; --l) {
            const T* post = acts + n * kin + size_t(2 * l + 1) * n * F_;
            relu_backward(dpre, dpost, post, n * F_, true);
            const int wl = w[static_cast<size_t>(l)], bl = bias[static_cast<size_t>(l)];
            if (l > 0) {
                const T* x = acts + n * kin + size_t(2 * (l - 1) + 1) * n * F_;
                linear_backward(dpost, F_, G(wl), G(bl), dpre, F_, x, F_, ps.val(wl), n, F_, F_, true);
            } else {
                linear_backward<T>(nullptr, 0, G(wl), G(bl), dpre, F_, acts, kin, ps.val(wl), n, kin, F_);
                mat(da, n, kDA, ldda).noalias() += cmat(dpre, n, F_, F_) * cmat(ps.val(wl), F_, kDA, kin);
            }
        }
    }

private:
    int cond_, in_, L_, F_;   // flat context width, MLP input width a' + cond, hidden layers, width
    std::vector<int> w, bias;
    int head_w, head_b;
};

}  // namespace fs::flow
