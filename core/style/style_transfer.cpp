#include "core/style/style_transfer.h"

#include "core/common/finite.h"
#include "core/common/rng.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numbers>
#include <string>

namespace fs::style {
namespace {

// Per-dimension mean and population std of `frames` rows of 63.
void row_statistics(const float* z, int frames, std::vector<float>& mean, std::vector<float>& spread) {
    mean.assign(kPoseDim, 0.0f);
    spread.assign(kPoseDim, 0.0f);
    if (frames < 1) return;
    for (int d = 0; d < kPoseDim; ++d) {
        double m = 0, v = 0;
        for (int t = 0; t < frames; ++t) m += z[static_cast<size_t>(t) * kPoseDim + d];
        m /= frames;
        for (int t = 0; t < frames; ++t) {
            const double e = z[static_cast<size_t>(t) * kPoseDim + d] - m;
            v += e * e;
        }
        mean[d] = static_cast<float>(m);
        spread[d] = static_cast<float>(std::sqrt(v / frames));
    }
}

// The first `frames` frames of a result's features: C's raw controls and start state (the
// content's root trajectory) with the synthesized poses un-standardized.
PoseFeatures result_features(const Standardization& stats, const PoseFeatures& raw, const std::vector<float>& poses_std,
                             int frames) {
    PoseFeatures f;
    f.num_frames = frames;
    f.fps = raw.fps;
    f.start = raw.start;
    f.poses.assign(poses_std.begin(), poses_std.begin() + static_cast<ptrdiff_t>(frames) * kPoseDim);
    f.controls.assign(raw.controls.begin(), raw.controls.begin() + static_cast<ptrdiff_t>(frames) * kControlDim);
    stats.destandardize(f.poses.data(), nullptr, frames);
    return f;
}

}  // namespace

bool latent_source_from_name(const std::string& name, LatentSource& out) {
    if (name == "sequence") out = LatentSource::sequence;
    else if (name == "statistics") out = LatentSource::statistics;
    else if (name == "sampled") out = LatentSource::sampled;
    else return false;
    return true;
}

void set_latent_statistics(StyleEncoding& enc) { row_statistics(enc.z.data(), enc.frames, enc.mean, enc.spread); }

Result<StyleEncoding> encode_style(const flow::FlowModel& model, const Standardization& stats,
                                   const CanonicalMotion& style) {
    if (Status st = stats.validate(); !st) return st.error();
    const int tau = model.context();
    PoseFeatures f = compute_features(style);
    if (f.num_frames <= tau)
        return make_error("the style clip has " + std::to_string(f.num_frames) + " frames at 30 fps; the model needs more than " +
                          std::to_string(tau));
    if (!all_finite(f.poses) || !all_finite(f.controls)) return make_error("the style clip's features are not finite");
    stats.standardize(f.poses.data(), f.controls.data(), f.num_frames);

    StyleEncoding enc;
    enc.frames = f.num_frames - tau;
    enc.z.resize(static_cast<size_t>(enc.frames) * kPoseDim);
    enc.log_p.resize(static_cast<size_t>(enc.frames));
    if (Status st = model.encode(f.poses.data(), f.controls.data(), f.num_frames, enc.z.data(), enc.log_p.data()); !st)
        return st.error();
    double sum = 0;
    for (float lp : enc.log_p) sum += lp;
    enc.nll_per_dim = -sum / (static_cast<double>(enc.frames) * kPoseDim);
    if (!all_finite(enc.z)) return make_error("the model's encoding of the style clip is not finite");
    set_latent_statistics(enc);
    enc.context.assign(f.poses.begin(), f.poses.begin() + static_cast<ptrdiff_t>(tau) * kPoseDim);
    return enc;
}

bool needs_content_latents(const TransferOptions& options) {
    return options.strength != 1.0f || options.latents == LatentSource::statistics;
}

Result<StyleResult> synthesize_content(const flow::FlowModel& model, const Standardization& stats,
                                       const StyleEncoding& style, const CanonicalMotion& content,
                                       const TransferOptions& options) {
    const auto t0 = std::chrono::steady_clock::now();
    if (Status st = stats.validate(); !st) return st.error();
    const int tau = model.context();
    if (style.frames <= 0 || style.z.size() != static_cast<size_t>(style.frames) * kPoseDim)
        return make_error("the style encoding is empty");
    const LatentEdit& edit = options.edit;
    if (!edit.offset.empty() && edit.offset.size() != kPoseDim) return make_error("latent offset must have 63 values");
    if (!edit.scale.empty() && edit.scale.size() != kPoseDim) return make_error("latent scale must have 63 values");
    if (!std::isfinite(edit.temperature)) return make_error("latent temperature must be finite");
    if (!(options.strength >= 0.0f && options.strength <= 2.0f)) return make_error("style strength must be in [0, 2]");
    if (!(options.style_start >= 0.0f && options.style_start <= 1.0f)) return make_error("the style start weight must be in [0, 1]");
    const bool has_stats = style.mean.size() == kPoseDim && style.spread.size() == kPoseDim;
    if (options.latents != LatentSource::sequence && !has_stats && !(style.mean.empty() && style.spread.empty()))
        return make_error("the style encoding's latent statistics must have 63 values");

    PoseFeatures raw = compute_features(content);
    const int n = raw.num_frames;
    if (n <= tau)
        return make_error("the content clip has " + std::to_string(n) + " frames at 30 fps; the model needs more than " +
                          std::to_string(tau));
    if (!all_finite(raw.poses) || !all_finite(raw.controls)) return make_error("the content clip's features are not finite");
    std::vector<float> poses_in = raw.poses, controls = raw.controls;
    stats.standardize(poses_in.data(), controls.data(), n);

    // Latents for frames tau..n-1 (see the header), then edited.
    const int steps = n - tau;
    const size_t zn = static_cast<size_t>(steps) * kPoseDim;
    const float alpha = options.strength;
    std::vector<float> zc;   // C's own latents, when the mode or strength needs them
    const StyleEncoding* ce = needs_content_latents(options) ? options.content_encoding : nullptr;
    if (ce) {
        if (ce->frames != steps || ce->z.size() != zn)
            return make_error("the content encoding has " + std::to_string(ce->frames) + " latent frames; the content clip needs " +
                              std::to_string(steps));
        zc = ce->z;
    } else if (needs_content_latents(options)) {
        zc.resize(zn);
        std::vector<float> lp(static_cast<size_t>(steps));
        const flow::FlowModel& encoder = options.content_model ? *options.content_model : model;
        if (Status st = encoder.encode(poses_in.data(), controls.data(), n, zc.data(), lp.data()); !st) return st.error();
        if (!all_finite(zc)) return make_error("the model's encoding of the content clip is not finite");
    }
    std::vector<float> mu_s, sd_s;
    if (options.latents != LatentSource::sequence) {
        if (has_stats) {
            mu_s = style.mean;
            sd_s = style.spread;
        } else {
            row_statistics(style.z.data(), style.frames, mu_s, sd_s);
        }
    }
    std::vector<float> z(zn);
    switch (options.latents) {
    case LatentSource::sequence:
        for (int t = 0; t < steps; ++t)
            std::copy_n(style.z.data() + static_cast<size_t>(t % style.frames) * kPoseDim, kPoseDim,
                        z.data() + static_cast<size_t>(t) * kPoseDim);
        break;
    case LatentSource::statistics: {
        std::vector<float> mu_c, sd_c;
        row_statistics(zc.data(), steps, mu_c, sd_c);
        for (int t = 0; t < steps; ++t)
            for (int d = 0; d < kPoseDim; ++d) {
                const size_t i = static_cast<size_t>(t) * kPoseDim + d;
                z[i] = mu_s[d] + sd_s[d] * (zc[i] - mu_c[d]) / std::max(sd_c[d], 1e-6f);
            }
        break;
    }
    case LatentSource::sampled: {
        Rng rng(options.seed);
        for (int t = 0; t < steps; ++t)
            for (int d = 0; d < kPoseDim; ++d)
                z[static_cast<size_t>(t) * kPoseDim + d] = mu_s[d] + sd_s[d] * static_cast<float>(rng.normal());
        break;
    }
    }
    if (alpha != 1.0f)
        for (size_t i = 0; i < zn; ++i) z[i] = (1.0f - alpha) * zc[i] + alpha * z[i];
    if (!edit.identity())
        for (int t = 0; t < steps; ++t)
            for (int d = 0; d < kPoseDim; ++d) {
                float& v = z[static_cast<size_t>(t) * kPoseDim + d];
                const float sc = edit.scale.empty() ? 1.0f : edit.scale[d];
                const float off = edit.offset.empty() ? 0.0f : edit.offset[d];
                v = edit.temperature * sc * v + off;
            }

    StyleResult out;
    out.poses_std.assign(static_cast<size_t>(n) * kPoseDim, 0.0f);
    if (!options.zero_init) std::copy(poses_in.begin(), poses_in.begin() + static_cast<ptrdiff_t>(tau) * kPoseDim, out.poses_std.begin());
    const float w = options.style_start * std::min(alpha, 1.0f);
    if (w > 0.0f) {
        if (style.context.size() != static_cast<size_t>(tau) * kPoseDim)
            return make_error("the style encoding carries no start poses to initialise from");
        for (size_t i = 0; i < style.context.size(); ++i) out.poses_std[i] = (1.0f - w) * out.poses_std[i] + w * style.context[i];
    }

    // compact / baseline condition on the last tau frames only, so synthesis in chunks
    // (each seeded with the previous chunk's last tau poses) is the same computation and
    // gives progress and cancel points. wen2021 attends over its whole band through a
    // key/value cache: one call.
    const bool chunked = model.config().synthesis_chunkable();
    const int chunk = chunked ? std::max(1, options.chunk_frames) : steps;
    std::vector<float> buf;
    for (int done = 0; done < steps;) {
        if (options.cancel && options.cancel->load(std::memory_order_relaxed)) return cancelled_error();
        const int len = std::min(chunk, steps - done);
        buf.resize(static_cast<size_t>(tau + len) * kPoseDim);
        // Frame done + tau is predicted from frames done..done+tau-1 and controls done..done+tau+len-1.
        if (Status st = model.synthesize(z.data() + static_cast<size_t>(done) * kPoseDim, len,
                                         out.poses_std.data() + static_cast<size_t>(done) * kPoseDim,
                                         controls.data() + static_cast<size_t>(done) * kControlDim, buf.data());
            !st)
            return st.error();
        std::copy(buf.begin() + static_cast<ptrdiff_t>(tau) * kPoseDim, buf.end(),
                  out.poses_std.begin() + static_cast<ptrdiff_t>(done + tau) * kPoseDim);
        done += len;
        if (options.progress) options.progress->store(static_cast<float>(done) / static_cast<float>(steps), std::memory_order_relaxed);
        if (options.on_frames && done < steps) options.on_frames(features_to_motion(result_features(stats, raw, out.poses_std, tau + done), content));
    }
    if (!all_finite(out.poses_std)) return make_error("synthesis produced non-finite poses (the latents or model are out of range)");

    out.features = result_features(stats, raw, out.poses_std, n);
    out.motion = features_to_motion(out.features, content);
    const bool from_sequence = options.latents == LatentSource::sequence && alpha != 0.0f;
    out.style_frames_used = from_sequence ? std::min(style.frames, steps) : 0;
    out.cycled = from_sequence && style.frames < steps;
    out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return out;
}

Result<StyleResult> transfer_style(const flow::FlowModel& model, const Standardization& stats,
                                   const CanonicalMotion& style, const CanonicalMotion& content,
                                   const TransferOptions& options) {
    auto enc = encode_style(model, stats, style);
    if (!enc) return enc.error();
    return synthesize_content(model, stats, *enc, content, options);
}

StyleEncoding sample_latents(int frames, uint64_t seed, float temperature) {
    StyleEncoding enc;
    enc.frames = std::max(0, frames);
    Rng rng(seed);
    enc.z.resize(static_cast<size_t>(enc.frames) * kPoseDim);
    for (float& v : enc.z) v = temperature * static_cast<float>(rng.normal());
    set_latent_statistics(enc);
    // log N(z; 0, I) per frame, for the summary (no model involved).
    enc.log_p.resize(static_cast<size_t>(enc.frames));
    for (int t = 0; t < enc.frames; ++t) {
        double s = 0;
        for (int d = 0; d < kPoseDim; ++d) {
            const double v = enc.z[static_cast<size_t>(t) * kPoseDim + d];
            s += v * v;
        }
        enc.log_p[static_cast<size_t>(t)] = static_cast<float>(-0.5 * s - 0.5 * kPoseDim * std::log(2.0 * std::numbers::pi));
    }
    enc.nll_per_dim = 0;
    for (float lp : enc.log_p) enc.nll_per_dim -= lp;
    if (enc.frames > 0) enc.nll_per_dim /= static_cast<double>(enc.frames) * kPoseDim;
    return enc;
}

Result<StyleEncoding> blend_styles(const std::vector<StyleEncoding>& styles, const std::vector<float>& weights) {
    if (styles.empty()) return make_error("a style blend needs at least one style");
    if (weights.size() != styles.size())
        return make_error("a style blend has " + std::to_string(styles.size()) + " styles but " + std::to_string(weights.size()) +
                          " weights");
    double total = 0;
    for (float w : weights) {
        if (!std::isfinite(w) || w < 0) return make_error("style blend weights must be finite and >= 0");
        total += w;
    }
    if (!(total > 0)) return make_error("style blend weights must not all be 0");
    StyleEncoding out;
    for (const auto& s : styles) {
        if (s.frames <= 0 || s.z.size() != static_cast<size_t>(s.frames) * kPoseDim ||
            s.log_p.size() != static_cast<size_t>(s.frames))
            return make_error("a style in the blend has an empty or malformed encoding");
        out.frames = std::max(out.frames, s.frames);
    }
    out.z.assign(static_cast<size_t>(out.frames) * kPoseDim, 0.0f);
    out.log_p.assign(static_cast<size_t>(out.frames), 0.0f);
    out.mean.assign(kPoseDim, 0.0f);
    out.spread.assign(kPoseDim, 0.0f);
    for (size_t i = 0; i < styles.size(); ++i) {
        const float w = static_cast<float>(weights[i] / total);
        if (w == 0.0f) continue;
        StyleEncoding s = styles[i];
        if (s.mean.size() != kPoseDim || s.spread.size() != kPoseDim) set_latent_statistics(s);
        for (int t = 0; t < out.frames; ++t) {
            const int src = t % s.frames;
            for (int d = 0; d < kPoseDim; ++d)
                out.z[static_cast<size_t>(t) * kPoseDim + d] += w * s.z[static_cast<size_t>(src) * kPoseDim + d];
            out.log_p[static_cast<size_t>(t)] += w * s.log_p[static_cast<size_t>(src)];
        }
        for (int d = 0; d < kPoseDim; ++d) {
            out.mean[d] += w * s.mean[d];
            out.spread[d] += w * s.spread[d];
        }
    }
    // Start poses: the weighted mean of the styles' own (a blend moves continuously with
    // its weights); none when any style has none or they disagree in length.
    bool contexts = true;
    for (const auto& s : styles) contexts = contexts && !s.context.empty() && s.context.size() == styles[0].context.size();
    if (contexts) {
        out.context.assign(styles[0].context.size(), 0.0f);
        for (size_t i = 0; i < styles.size(); ++i) {
            const float w = static_cast<float>(weights[i] / total);
            for (size_t k = 0; k < out.context.size(); ++k) out.context[k] += w * styles[i].context[k];
        }
    }
    double sum = 0;
    for (float lp : out.log_p) sum += lp;
    out.nll_per_dim = -sum / (static_cast<double>(out.frames) * kPoseDim);
    return out;
}

Result<double> motion_nll_per_dim(const flow::FlowModel& model, const Standardization& stats, const CanonicalMotion& motion) {
    auto enc = encode_style(model, stats, motion);
    if (!enc) return enc.error();
    return enc->nll_per_dim;
}

}  // namespace fs::style
