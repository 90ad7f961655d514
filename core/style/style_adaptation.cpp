#include "core/style/style_adaptation.h"

#include "core/common/finite.h"
#include "core/common/rng.h"
#include "core/features/pose_features.h"
#include "core/style/style_transfer.h"
#include "core/train/adam.h"

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

namespace fs::style {

bool adapted_tensors_from_name(const std::string& name, AdaptedTensors& out) {
    if (name == "all") out = AdaptedTensors::all;
    else if (name == "biases") out = AdaptedTensors::biases;
    else return false;
    return true;
}

bool is_adapted(const std::string& name, AdaptedTensors which) {
    if (which == AdaptedTensors::all) return true;
    // "<...>.<layer>.<leaf>": biases end in "bias" (wen2021's in_proj_bias too); LayerNorm
    // gains are the "weight" of a layer named ln* (compact) or norm* (wen2021).
    const size_t dot = name.rfind('.');
    if (dot == std::string::npos) return false;   // "initialized" and other top-level buffers
    const std::string leaf = name.substr(dot + 1);
    const size_t start = dot == 0 ? std::string::npos : name.rfind('.', dot - 1);
    const std::string layer = name.substr(start == std::string::npos ? 0 : start + 1, dot - (start == std::string::npos ? 0 : start + 1));
    const bool bias = leaf.size() >= 4 && leaf.compare(leaf.size() - 4, 4, "bias") == 0;
    const bool norm_gain = leaf == "weight" && (layer.rfind("ln", 0) == 0 || layer.rfind("norm", 0) == 0);
    const bool actnorm = layer == "actnorm" && (leaf == "b" || leaf == "logs");
    return bias || norm_gain || actnorm;
}

namespace {

// One weight matrix W (out x in, row-major) adapted as W0 + B A: W0 the base values,
// B out x rank, A rank x in. The factors are Parameters of their own, so that Adam and the
// gradient clipping treat them as any tensor.
struct LowRank {
    using Matrix = Eigen::Map<Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>;
    flow::Parameter* w = nullptr;
    std::vector<float> w0;
    flow::Parameter a, b;
    Eigen::Index out() const { return static_cast<Eigen::Index>(w->shape[0]); }
    Eigen::Index in() const { return static_cast<Eigen::Index>(w->shape[1]); }
    Eigen::Index rank() const { return static_cast<Eigen::Index>(a.shape[0]); }
    // W = W0 + B A.
    void forward() {
        Matrix(w->value.data(), out(), in()) =
            Matrix(w0.data(), out(), in()) + Matrix(b.value.data(), out(), rank()) * Matrix(a.value.data(), rank(), in());
    }
    // From dL/dW (in w->grad): dL/dA = B^T dL/dW (rank x in), dL/dB = dL/dW A^T (out x rank).
    void backward() {
        const Matrix g(w->grad.data(), out(), in());
        Matrix(a.grad.data(), rank(), in()).noalias() = Matrix(b.value.data(), out(), rank()).transpose() * g;
        Matrix(b.grad.data(), out(), rank()).noalias() = g * Matrix(a.value.data(), rank(), in()).transpose();
    }
};

// A as LoRA's reference initialises it (Kaiming-uniform with a = sqrt(5): U(-1/sqrt(in),
// 1/sqrt(in))), B = 0: the adapted model starts as the base model.
LowRank make_low_rank(flow::Parameter& w, int rank, Rng& rng) {
    LowRank l;
    l.w = &w;
    l.w0 = w.value;
    const int64_t out = w.shape[0], in = w.shape[1];
    l.a.name = w.name + ".lora_a";
    l.a.shape = {rank, in};
    l.a.value.resize(static_cast<size_t>(rank * in));
    const double bound = 1.0 / std::sqrt(static_cast<double>(in));
    for (float& v : l.a.value) v = static_cast<float>((2.0 * rng.uniform() - 1.0) * bound);
    l.a.grad.assign(l.a.value.size(), 0.0f);
    l.b.name = w.name + ".lora_b";
    l.b.shape = {out, rank};
    l.b.value.assign(static_cast<size_t>(out * rank), 0.0f);
    l.b.grad.assign(l.b.value.size(), 0.0f);
    return l;
}

// adapt_to_style's fine-tuning on one clip, without the neutral reference; its progress
// runs over [from, from + span] of options.progress.
Result<flow::FlowModel> fine_tune(const flow::FlowModel& base, const Standardization& stats, const CanonicalMotion& style,
                                  const AdaptOptions& options, float from, float span) {
    if (options.steps < 0) return make_error("style adaptation: steps must be >= 0");
    if (options.rank < 0) return make_error("style adaptation: the rank must be >= 0");
    if (!(std::isfinite(options.neutral_reference) && options.neutral_reference >= 0.0f && options.neutral_reference <= 2.0f))
        return make_error("style adaptation: the neutral reference's weight must be in [0, 2]");
    if (options.batch < 1) return make_error("style adaptation: the batch must be >= 1 window");
    if (!(std::isfinite(options.lr) && options.lr > 0)) return make_error("style adaptation: the learning rate must be finite and > 0");
    if (Status st = stats.validate(); !st) return st.error();
    const flow::FlowConfig& cfg = base.config();
    const int length = cfg.frames_per_sample();

    // The clip (and its mirror image), standardized; a window lies inside one of them.
    std::vector<CanonicalMotion> sources{style};
    if (options.mirror) sources.push_back(mirror_left_right(style));
    std::vector<PoseFeatures> versions;
    for (const CanonicalMotion& m : sources) {
        PoseFeatures f = compute_features(m);
        if (f.num_frames < length)
            return make_error("the style clip has " + std::to_string(f.num_frames) + " frames at 30 fps; adapting the model needs " +
                              std::to_string(length));
        if (!all_finite(f.poses) || !all_finite(f.controls)) return make_error("the style clip's features are not finite");
        stats.standardize(f.poses.data(), f.controls.data(), f.num_frames);
        versions.push_back(std::move(f));
    }

    auto model = base.clone();
    if (!model) return model.error();
    model->set_thread_pool(base.thread_pool());
    if (options.steps == 0) return model;
    Rng rng(options.seed);
    // What Adam steps: the tensors themselves, or for a low-rank matrix its factors.
    std::vector<flow::Parameter*> params;
    std::vector<LowRank> low_rank;
    low_rank.reserve(model->parameters().size());
    for (flow::Parameter* p : model->parameters()) {
        if (!p->trainable || !is_adapted(p->name, options.tensors)) continue;
        if (options.rank > 0 && p->shape.size() == 2 && std::min(p->shape[0], p->shape[1]) > options.rank) {
            low_rank.push_back(make_low_rank(*p, options.rank, rng));
            params.push_back(&low_rank.back().a);
            params.push_back(&low_rank.back().b);
        } else {
            params.push_back(p);
        }
    }
    train::Adam adam(params);

    // B windows of `length` frames: B x length x 63 poses, B x length x 3 controls.
    const size_t b = static_cast<size_t>(options.batch), len = static_cast<size_t>(length);
    std::vector<float> poses(b * len * kPoseDim), controls(b * len * kControlDim);
    const uint64_t per_version = static_cast<uint64_t>(versions[0].num_frames - length + 1);
    int good = 0;
    for (int step = 0; step < options.steps; ++step) {
        if (options.cancel && options.cancel->load(std::memory_order_relaxed)) return cancelled_error();
        for (size_t w = 0; w < b; ++w) {
            const uint64_t i = rng.below(per_version * versions.size());
            const PoseFeatures& f = versions[static_cast<size_t>(i / per_version)];
            const size_t s = static_cast<size_t>(i % per_version);
            std::copy_n(f.poses.data() + s * kPoseDim, len * kPoseDim, poses.data() + w * len * kPoseDim);
            std::copy_n(f.controls.data() + s * kControlDim, len * kControlDim, controls.data() + w * len * kControlDim);
        }
        // wen2021 is trained at every position of its encoding (FlowConfig::positions).
        int64_t first_position = 0;
        if (cfg.causal_sequences() && cfg.positions > 0)
            first_position = static_cast<int64_t>(rng.below(static_cast<uint64_t>(cfg.positions - (length - cfg.context) + 1)));
        model->zero_grad();
        const double loss = model->nll({options.batch, length, poses.data(), controls.data(), first_position}, true);
        for (LowRank& l : low_rank) l.backward();
        const double norm = std::isfinite(loss) ? train::clip_gradients(params, cfg.clip_value, cfg.clip_norm, model->thread_pool())
                                                : loss;
        if (std::isfinite(norm)) {   // a non-finite batch is skipped, as in training
            adam.step(options.lr, model->thread_pool());
            for (LowRank& l : low_rank) l.forward();
            model->parameters_changed();
            ++good;
        }
        if (options.progress)
            options.progress->store(from + span * static_cast<float>(step + 1) / static_cast<float>(options.steps), std::memory_order_relaxed);
    }
    model->zero_grad();
    if (good == 0) return make_error("style adaptation: every step's loss or gradient was non-finite");
    return model;
}

}  // namespace

Result<flow::FlowModel> adapt_to_style(const flow::FlowModel& base, const Standardization& stats,
                                       const CanonicalMotion& style, const AdaptOptions& options) {
    // With a neutral reference there are two fine-tunings of the same length: each is half
    // of the progress.
    const bool neutral_too = options.neutral_reference > 0.0f;
    auto model = fine_tune(base, stats, style, options, 0.0f, neutral_too ? 0.5f : 1.0f);
    if (!model || !neutral_too || !options.active()) return model;
    TransferOptions t;
    t.zero_init = true;
    t.edit.temperature = kRecommendedTemperature;
    auto neutral_clip = transfer_style(base, stats, style, style, t);
    if (!neutral_clip) return neutral_clip.error();
    auto neutral = fine_tune(base, stats, neutral_clip->motion, options, 0.5f, 0.5f);
    if (!neutral) return neutral.error();
    const auto bp = base.parameters();
    const auto np = neutral->parameters(), mp = model->parameters();
    const float beta = options.neutral_reference;
    for (size_t k = 0; k < mp.size(); ++k) {
        if (!mp[k]->trainable) continue;
        std::vector<float>& v = mp[k]->value;
        for (size_t i = 0; i < v.size(); ++i) v[i] -= beta * (np[k]->value[i] - bp[k]->value[i]);
    }
    model->parameters_changed();
    return model;
}

Status combine_adaptations(const flow::FlowModel& base, const std::vector<const flow::FlowModel*>& adapted,
                           const std::vector<float>& weights, float alpha, flow::FlowModel& out) {
    if (!(std::isfinite(alpha) && alpha >= 0.0f && alpha <= 2.0f)) return make_error("style strength must be in [0, 2]");
    if (adapted.empty()) return make_error("style adaptation: no adapted model to combine");
    if (weights.size() != adapted.size())
        return make_error("style adaptation: " + std::to_string(adapted.size()) + " adapted models but " + std::to_string(weights.size()) + " weights");
    double total = 0;
    for (float w : weights) {
        if (!std::isfinite(w) || w < 0) return make_error("style blend weights must be finite and >= 0");
        total += w;
    }
    if (!(total > 0)) return make_error("style blend weights must not all be 0");
    const nlohmann::json cfg = base.config().to_json();
    if (out.config().to_json() != cfg) return make_error("style adaptation: the models' configurations differ");
    for (const flow::FlowModel* m : adapted)
        if (!m || m->config().to_json() != cfg) return make_error("style adaptation: the models' configurations differ");

    const auto bp = base.parameters();
    std::vector<std::vector<const flow::Parameter*>> ap;
    for (const flow::FlowModel* m : adapted) ap.push_back(m->parameters());
    std::vector<float> w(weights.size());
    for (size_t i = 0; i < w.size(); ++i) w[i] = static_cast<float>(weights[i] / total);
    const auto op = out.parameters();
    std::vector<float> v;
    for (size_t k = 0; k < op.size(); ++k) {
        const std::vector<float>& b = bp[k]->value;
        if (!op[k]->trainable) {
            op[k]->value = b;
            continue;
        }
        // Into a temporary first: `out` may be one of the adapted models.
        v = b;
        if (alpha != 0.0f)
            for (size_t m = 0; m < ap.size(); ++m) {
                if (w[m] == 0.0f) continue;
                const std::vector<float>& a = ap[m][k]->value;
                const float s = alpha * w[m];
                // s = 1 (one model of the blend at full strength, the others at weight 0):
                // exactly the adapted values.
                if (s == 1.0f) v = a;
                else
                    for (size_t i = 0; i < v.size(); ++i) v[i] += s * (a[i] - b[i]);
            }
        op[k]->value.swap(v);
    }
    out.parameters_changed();
    return ok_status();
}

}  // namespace fs::style
