// The coupling conditioner interface: (mu, s) = T(a', context), forward and backward, on a
// chunk of rows, plus the parameter store and the random generator shared by the model.
//
// Fixed layout (the canonical features): pose 63 = a' (31) | a'' (32), control 3; the
// context tau is the model's (FlowConfig::context), given to each conditioner when it is
// made. A chunk is n rows = nseq sequences x len consecutive predicted frames; compact
// and baseline treat rows independently, wen2021 runs each sequence causally.
#pragma once

#include "core/common/feature_layout.h"
#include "core/common/thread_pool.h"
#include "core/flow/flow_model.h"

#include <cmath>
#include <cstdint>
#include <deque>
#include <string>
#include <type_traits>
#include <vector>

namespace fs::flow {

// Short names for the layout's widths (core/common/feature_layout.h) in the flow's
// formulas, and the coupling's split of the pose (kDA: flow_config.h). The widths that
// follow from tau are cond_width() and wen2021_width() (flow_config.h).
constexpr int kD = kPoseDim, kDC = kControlDim, kDB = kD - kDA;
constexpr int kCtxIn = kD + kDC;                 // 66: compact context token input [x; c]

// Parameters of a BasicFlowModel<T>: Parameter itself for float (the public contract),
// the same fields in T otherwise (double, gradient checks).
template <class T>
struct BasicParameter {
    std::string name;
    std::vector<int64_t> shape;
    std::vector<T> value;
    std::vector<T> grad;
    bool trainable = true;
};
template <class T>
using ParamT = std::conditional_t<std::is_same_v<T, float>, Parameter, BasicParameter<T>>;

// Owns every parameter (stable addresses) and the offsets of the trainable ones in a
// flat per-thread gradient buffer.
template <class T>
struct ParamStore {
    std::deque<ParamT<T>> list;
    std::vector<int64_t> offset;     // -1 for buffers
    int64_t total = 0;               // trainable values

    int add(const std::string& name, std::vector<int64_t> shape, bool trainable = true) {
        int64_t n = 1;
        for (auto s : shape) n *= s;
        ParamT<T> p;
        p.name = name;
        p.shape = std::move(shape);
        p.value.assign(static_cast<size_t>(n), T(0));
        p.trainable = trainable;
        if (trainable) p.grad.assign(static_cast<size_t>(n), T(0));
        offset.push_back(trainable ? total : -1);
        if (trainable) total += n;
        list.push_back(std::move(p));
        return static_cast<int>(list.size()) - 1;
    }
    T* val(int i) { return list[static_cast<size_t>(i)].value.data(); }
    const T* val(int i) const { return list[static_cast<size_t>(i)].value.data(); }
    int64_t size(int i) const { return static_cast<int64_t>(list[static_cast<size_t>(i)].value.size()); }
};

// splitmix64 + Box-Muller: reproducible on every platform (std distributions are not).
struct Rng {
    uint64_t s;
    explicit Rng(uint64_t seed) : s(seed * 0x9E3779B97F4A7C15ull + 0x632BE59BD9B4E019ull) {}
    uint64_t next() {
        uint64_t z = (s += 0x9E3779B97F4A7C15ull);
        z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
        z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
        return z ^ (z >> 31);
    }
    double uniform() { return (static_cast<double>(next() >> 11) + 0.5) * (1.0 / 9007199254740992.0); }
    double normal() {
        const double u1 = uniform(), u2 = uniform();
        return std::sqrt(-2.0 * std::log(u1)) * std::cos(6.283185307179586 * u2);
    }
};

// One chunk's conditioning inputs, packed once per call and shared by all K steps.
template <class T>
struct Rows {
    int64_t n = 0;        // rows
    int64_t nseq = 0;     // sequences (wen2021); n = nseq * len
    int64_t len = 0;
    int64_t pos0 = 0;     // wen2021: position of each sequence's first row
    const T* ctx = nullptr;   // compact, lstm: n x tau x 66, row i = [x_{t-tau+i}; c_{t-tau+i}]
    // compact, lstm, where the chunk's windows predict more than one frame each (encode: one
    // long window), so that a row shares tau - 1 of its context frames with the next: the
    // chunk's distinct context frames (ctx_nframes x 66, the same [x; c] rows as ctx) and
    // each row's first, so that row i's context j is frame ctx_first[i] + j. Null otherwise.
    const T* ctx_frames = nullptr;
    const int64_t* ctx_first = nullptr;
    int64_t ctx_nframes = 0;
    const T* ct = nullptr;    // compact, lstm: n x 3 (c_t)
    const T* cond = nullptr;  // wen2021, baseline: n x cond_width(tau)
    // Set when this chunk is the only one (one long sequence): the conditioner may then
    // split its own row ranges over the pool. Deterministic: fixed ranges per thread count.
    ThreadPool* pool = nullptr;
    // The large products' arithmetic (gemm.h); bf16 only reaches conditioners with a bf16
    // path (FlowModel::set_batched_precision checks).
    Precision precision = Precision::fp32;
};

// Bump allocator over a caller's buffer; with base == nullptr it only counts, so one
// layout function gives both the size and the pointers.
template <class T>
struct Carve {
    T* base;
    size_t used = 0;
    T* take(int64_t count) {
        T* p = base ? base + used : nullptr;
        used += static_cast<size_t>((count + 15) / 16 * 16);   // 64-byte steps for floats
        return p;
    }
};

template <class T>
class Conditioner {
public:
    virtual ~Conditioner() = default;
    virtual void init(Rng& rng, ParamStore<T>& ps) = 0;
    // Elements of the activations kept for backward, and of the backward scratch, for r.
    virtual size_t acts_size(const Rows<T>& r) const = 0;
    virtual size_t scratch_size(const Rows<T>& r) const = 0;
    // a' (n x 31, row stride lda) -> mus (n x 64): mu = mus[:, 0:32], s = mus[:, 32:64].
    virtual void forward(T* acts, const T* a, int64_t lda, const Rows<T>& r, T* mus, const ParamStore<T>& ps) const = 0;
    // With acts from forward(): adds dL/da' into da and dL/dparams into g (flat buffer,
    // ParamStore offsets).
    virtual void backward(T* acts, T* scratch, const T* a, int64_t lda, const Rows<T>& r, const T* dmus, T* da,
                          int64_t ldda, T* g, const ParamStore<T>& ps) const = 0;
    // Forward FLOPs per row (multiply-add = 2), for the benchmark's GFLOP/s.
    virtual double flops_per_row(const Rows<T>& r) const = 0;
};

// PyTorch's default Linear init: U(-1/sqrt(fan_in), 1/sqrt(fan_in)) for weight and bias.
template <class T>
inline void init_linear(Rng& rng, T* w, T* b, int64_t out, int64_t in) {
    const double bound = 1.0 / std::sqrt(static_cast<double>(in));
    for (int64_t i = 0; i < out * in; ++i) w[i] = T((2 * rng.uniform() - 1) * bound);
    if (b)
        for (int64_t i = 0; i < out; ++i) b[i] = T((2 * rng.uniform() - 1) * bound);
}

}  // namespace fs::flow
