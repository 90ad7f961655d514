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

namespace {

// Elements per block of the passes below.
constexpr size_t kBlock = size_t(1) << 16;

struct Block {
    size_t param, begin, end;
};
// The trainable parameters cut into blocks of at most kBlock elements, in order.
std::vector<Block> blocks_of(const std::vector<flow::Parameter*>& params) {
    std::vector<Block> b;
    for (size_t i = 0; i < params.size(); ++i) {
        if (!params[i]->trainable) continue;
        const size_t n = params[i]->grad.size();
        for (size_t k = 0; k < n; k += kBlock) b.push_back({i, k, std::min(n, k + kBlock)});
    }
    return b;
}
// fn(block index, block) for every block, split over the pool when there is one.
template <class F>
void for_blocks(const std::vector<Block>& blocks, ThreadPool* pool, F&& fn) {
    for_ranges(pool, static_cast<int64_t>(blocks.size()), [&](int64_t b, int64_t e) {
        for (int64_t i = b; i < e; ++i) fn(size_t(i), blocks[size_t(i)]);
    });
}
// x clipped into [-c, c]; NaN stays NaN (both comparisons are false), so the caller sees a
// non-finite norm and skips the batch.
inline float clip(float x, float c) {
    const float lo = x < -c ? -c : x;
    return c < lo ? c : lo;
}
// The sum of squares of n grads, after clipping each into [-c, c] in place when Clip.
// Eight partial sums, added as a tree at the end, so that GCC vectorises the loop; one
// running sum was a chain of dependent double additions, four cycles an element. Each
// square is exact in double; only the order of the sum is fixed here.
template <bool Clip>
double clip_and_square_block(float* __restrict g, size_t n, float c) {
    const auto square = [&](size_t i) {
        float x = g[i];
        if constexpr (Clip) g[i] = x = clip(x, c);
        return static_cast<double>(x) * x;
    };
    double acc[8] = {};
    size_t k = 0;
    for (; k + 8 <= n; k += 8)
        for (size_t l = 0; l < 8; ++l) acc[l] += square(k + l);
    double s = ((acc[0] + acc[4]) + (acc[2] + acc[6])) + ((acc[1] + acc[5]) + (acc[3] + acc[7]));
    for (; k < n; ++k) s += square(k);
    return s;
}
// Each block's sum of squared grads, after clipping them into [-c, c] in place when c > 0.
std::vector<double> clip_and_square(const std::vector<flow::Parameter*>& params, const std::vector<Block>& blocks,
                                    float c, ThreadPool* pool) {
    std::vector<double> part(blocks.size(), 0.0);
    for_blocks(blocks, pool, [&](size_t i, const Block& b) {
        float* g = params[b.param]->grad.data() + b.begin;
        part[i] = c > 0 ? clip_and_square_block<true>(g, b.end - b.begin, c) : clip_and_square_block<false>(g, b.end - b.begin, c);
    });
    return part;
}
struct Coefficients {
    float b1, b2, c1, c2, step_size, sqrt_bc2, eps;
};
// One block of the update. GCC vectorises it because the buffers are distinct, the
// coefficients plain values and sqrt sets no errno (-fno-math-errno, core/CMakeLists.txt);
// in the lambda, as before, it stayed scalar at ~10 cycles an element. Vector and scalar
// forms do the same operations per element (sqrt and division are exact), so the same bits.
void update(float* __restrict m, float* __restrict v, const float* __restrict g, float* __restrict x, size_t n,
            Coefficients k) {
    for (size_t i = 0; i < n; ++i) {
        m[i] = k.b1 * m[i] + k.c1 * g[i];
        v[i] = k.b2 * v[i] + k.c2 * g[i] * g[i];
        const float denom = std::sqrt(v[i]) / k.sqrt_bc2 + k.eps;
        x[i] -= k.step_size * (m[i] / denom);
    }
}
double root_of_sum(const std::vector<double>& part) {
    double s = 0;
    for (double x : part) s += x;
    return std::sqrt(s);
}

}  // namespace

void Adam::step(double lr, ThreadPool* pool) {
    ++t_;
    const double bc1 = 1.0 - std::pow(opt_.beta1, static_cast<double>(t_));
    const double bc2 = 1.0 - std::pow(opt_.beta2, static_cast<double>(t_));
    // Coefficients rounded to float from double (as torch does with its scalar
    // arguments), not computed in float: 1.0f - 0.999f is 5e-5 off.
    const Coefficients k{.b1 = static_cast<float>(opt_.beta1),
                         .b2 = static_cast<float>(opt_.beta2),
                         .c1 = static_cast<float>(1.0 - opt_.beta1),
                         .c2 = static_cast<float>(1.0 - opt_.beta2),
                         .step_size = static_cast<float>(lr / bc1),
                         .sqrt_bc2 = static_cast<float>(std::sqrt(bc2)),
                         .eps = static_cast<float>(opt_.eps)};
    for_blocks(blocks_of(params_), pool, [&](size_t, const Block& b) {
        flow::Parameter& p = *params_[b.param];
        update(m[b.param].data() + b.begin, v[b.param].data() + b.begin, p.grad.data() + b.begin,
               p.value.data() + b.begin, b.end - b.begin, k);
    });
}

double grad_norm(const std::vector<flow::Parameter*>& params, ThreadPool* pool) {
    return root_of_sum(clip_and_square(params, blocks_of(params), 0.0f, pool));
}

double clip_gradients(const std::vector<flow::Parameter*>& params, double clip_value, double clip_norm,
                      ThreadPool* pool) {
    const std::vector<Block> blocks = blocks_of(params);
    const double norm = root_of_sum(clip_and_square(params, blocks, clip_value > 0 ? float(clip_value) : 0.0f, pool));
    if (!std::isfinite(norm)) return norm;
    if (clip_norm > 0) {
        const double coef = clip_norm / (norm + 1e-6);
        if (coef < 1) {
            const float f = static_cast<float>(coef);
            for_blocks(blocks, pool, [&](size_t, const Block& b) {
                float* g = params[b.param]->grad.data();
                for (size_t k = b.begin; k < b.end; ++k) g[k] *= f;
            });
        }
    }
    return norm;
}

}  // namespace fs::train
