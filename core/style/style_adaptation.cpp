#include "core/style/style_adaptation.h"

#include "core/common/rng.h"
#include "core/features/pose_features.h"
#include "core/train/adam.h"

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

Result<flow::FlowModel> adapt_to_style(const flow::FlowModel& base, const Standardization& stats,
                                       const CanonicalMotion& style, const AdaptOptions& options) {
    if (options.steps < 0) return make_error("style adaptation: steps must be >= 0");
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
        auto finite = [](const std::vector<float>& v) { return std::all_of(v.begin(), v.end(), [](float x) { return std::isfinite(x); }); };
        if (!finite(f.poses) || !finite(f.controls)) return make_error("the style clip's features are not finite");
        stats.standardize(f.poses.data(), f.controls.data(), f.num_frames);
        versions.push_back(std::move(f));
    }

    auto model = base.clone();
    if (!model) return model.error();
    model->set_thread_pool(base.thread_pool());
    if (options.steps == 0) return model;
    std::vector<flow::Parameter*> params;
    for (flow::Parameter* p : model->parameters())
        if (p->trainable && is_adapted(p->name, options.tensors)) params.push_back(p);
    train::Adam adam(params);

    // B windows of `length` frames: B x length x 63 poses, B x length x 3 controls.
    const size_t b = static_cast<size_t>(options.batch), len = static_cast<size_t>(length);
    std::vector<float> poses(b * len * kPoseDim), controls(b * len * kControlDim);
    const uint64_t per_version = static_cast<uint64_t>(versions[0].num_frames - length + 1);
    Rng rng(options.seed);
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
        const double norm = std::isfinite(loss) ? train::clip_gradients(params, cfg.clip_value, cfg.clip_norm, model->thread_pool())
                                                : loss;
        if (std::isfinite(norm)) {   // a non-finite batch is skipped, as in training
            adam.step(options.lr, model->thread_pool());
            model->parameters_changed();
            ++good;
        }
        if (options.progress) options.progress->store(static_cast<float>(step + 1) / static_cast<float>(options.steps), std::memory_order_relaxed);
    }
    model->zero_grad();
    if (good == 0) return make_error("style adaptation: every step's loss or gradient was non-finite");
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
