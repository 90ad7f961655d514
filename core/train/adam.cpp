#include "core/train/adam.h"

#include <algorithm>
#include <cmath>

namespace fs::train {

Adam::Adam(std::vector<flow::Parameter*> params, AdamOptions options) : opt_(options) {
    for (flow::Parameter* p : params) {
        if (!p->trainable) continue;
        params_.push_back(p);
        m.emplace_back(p->value.size(), 0.0f);
        v.emplace_back(p->value.size(), 0.0f);
    }
}

void Adam::step(double lr) {
    ++t_;
    const double bc1 = 1.0 - std::pow(opt_.beta1, static_cast<double>(t_));
    const double bc2 = 1.0 - std::pow(opt_.beta2, static_cast<double>(t_));
    // Coefficients rounded to float from double (as torch does with its scalar
    // arguments), not computed in float: 1.0f - 0.999f is 5e-5 off.
    const float b1 = static_cast<float>(opt_.beta1), b2 = static_cast<float>(opt_.beta2);
    const float c1 = static_cast<float>(1.0 - opt_.beta1), c2 = static_cast<float>(1.0 - opt_.beta2);
    const float step_size = static_cast<float>(lr / bc1);
    const float sqrt_bc2 = static_cast<float>(std::sqrt(bc2));
    const float eps = static_cast<float>(opt_.eps);
    for (size_t i = 0; i < params_.size(); ++i) {
        flow::Parameter& p = *params_[i];
        float* mi = m[i].data();
        float* vi = v[i].data();
        const float* g = p.grad.data();
        float* x = p.value.data();
        const size_t n = p.value.size();
        for (size_t k = 0; k < n; ++k) {
            mi[k] = b1 * mi[k] + c1 * g[k];
            vi[k] = b2 * vi[k] + c2 * g[k] * g[k];
            const float denom = std::sqrt(vi[k]) / sqrt_bc2 + eps;
            x[k] -= step_size * (mi[k] / denom);
        }
    }
}

double grad_norm(const std::vector<flow::Parameter*>& params) {
    double s = 0;
    for (const flow::Parameter* p : params) {
        if (!p->trainable) continue;
        for (float g : p->grad) s += static_cast<double>(g) * g;
    }
    return std::sqrt(s);
}

double clip_gradients(const std::vector<flow::Parameter*>& params, double clip_value, double clip_norm) {
    if (clip_value > 0) {
        const float c = static_cast<float>(clip_value);
        for (flow::Parameter* p : params) {
            if (!p->trainable) continue;
            // NaN stays NaN (std::clamp would keep it too, but be explicit): the caller
            // sees a non-finite norm and skips the batch.
            for (float& g : p->grad)
                if (!std::isnan(g)) g = std::clamp(g, -c, c);
        }
    }
    const double norm = grad_norm(params);
    if (!std::isfinite(norm)) return norm;
    if (clip_norm > 0) {
        const double coef = clip_norm / (norm + 1e-6);
        if (coef < 1) {
            const float f = static_cast<float>(coef);
            for (flow::Parameter* p : params) {
                if (!p->trainable) continue;
                for (float& g : p->grad) g *= f;
            }
        }
    }
    return norm;
}

}  // namespace fs::train
