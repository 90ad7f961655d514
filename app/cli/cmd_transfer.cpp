// flowstyle-cli transfer --style S.bvh[:W] [--style S2.bvh:W2 ...] --content C.bvh --out OUT.bvh
//                        [--model M.fsm] [--strength A] [--latents sequence|statistics|sampled]
//                        [--seed N] [--temperature T] [--style-start W] [--zero-init] [--random-style]
//                        [--canonical [--keep-30fps] | --rig RIG.bvh] [--threads N] [--precision fp32|bf16] [--json]
//                        [--adapt-steps N] [--adapt-batch B] [--adapt-lr R] [--adapt-tensors all|biases] [--adapt-mirror]
//                        [--analogy auto|on|off] [--analogy-groups auto|off]
// Style transfer (core/style/style_transfer.h): the style clip's latents drive the
// content clip's synthesis; the result is written on the content clip's own rig, feet
// planted (core/style/rig_export.h), or with --canonical as a 21-joint BVH in the
// content's units, up axis and frame rate (core/style/canonical_export.h), or with --rig
// on another character's rig (the export on C's rig, then core/style/retarget.h: RIG's
// joints, units, bone lengths and frame rate). Atomic writes.
// --model defaults to the shipped model (app/cli/default_model.h). Several --style clips
// with weights blend (style::blend_styles; weights normalised to sum 1). --strength is
// alpha (0 = C's own latents, 1 = the style's); --latents picks the style latents (S's
// sequence, C's latents at S's latent statistics, or draws from S's statistics with
// --seed). --random-style draws the latents from N(0, T^2) with --seed instead of a style clip.
// By default each style clip first fine-tunes a copy of the model (core/style/
// style_adaptation.h; blends and --strength then act in weight space, combine_adaptations);
// --adapt-steps 0 turns that off.
// Then the posture analogy (core/style/posture_prior.h) gives the synthesis the style clips'
// posture statistics against the model's posture prior, at --strength: --analogy auto (the
// default) applies it when the model file has a prior, on requires one, off skips it. Where
// the model's style metric carries style groups, the analogy is the group analogy (the
// style's change taken between groups at C's own root motion); --analogy-groups off keeps
// the plain one.
// --precision bf16 synthesizes with bf16 weights (core/flow/synthesis_options.h; wen2021
// models on AVX512_BF16 CPUs, refused elsewhere); the model file is not changed.
#include "app/cli/command.h"
#include "app/cli/default_model.h"
#include "app/cli/inputs.h"

#include "core/common/thread_pool.h"
#include "core/features/dataset.h"
#include "core/flow/model_file.h"
#include "core/motion/bvh.h"
#include "core/rig/canonical_motion.h"
#include "core/style/canonical_export.h"
#include "core/style/retarget.h"
#include "core/style/posture_prior.h"
#include "core/style/rig_export.h"
#include "core/style/style_metric.h"
#include "core/style/style_transfer.h"

#include <nlohmann/json.hpp>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <limits>
#include <optional>

namespace fs::cli {
namespace {

struct Options {
    std::string model_path = default_model_path(), content_path, out_path, latents_s = "sequence", precision = "fp32";
    std::string rig_path;   // --rig: write on this file's rig instead of C's
    std::string analogy = "auto", analogy_groups = "auto";
    std::vector<std::string> style_args;
    // Defaults: the model adapted to the style clip (kRecommendedAdaptSteps), C's own start
    // and temperature kRecommendedTemperature (0.7) measured best for style and content recognition on held-out
    // pairs (bench/results/style-adaptation.md). Without adaptation (--adapt-steps 0) the
    // best was the start from S's first poses (--style-start 1, bench/results/style-start.md);
    // --adapt-steps 0 --style-start 0 --temperature 1 is the reference transfer
    // (../shared/spec/reference-model.md).
    double strength = 1, temperature = style::kRecommendedTemperature, style_start = 0;
    bool zero_init = false, random_style = false, keep30 = false, canonical = false, json = false;
    uint64_t seed = 0;
    int threads = 2;
    AdaptArgs adapt = AdaptArgs::recommended();
};

int run_transfer(const Options& o) {
    const std::string& model_path = o.model_path;
    const std::vector<std::string>& style_args = o.style_args;
    const std::string& latents_s = o.latents_s;
    const std::string& content_path = o.content_path;
    const std::string& out_path = o.out_path;
    const bool zero_init = o.zero_init, random_style = o.random_style, keep30 = o.keep30, canonical = o.canonical, json = o.json;
    const uint64_t seed = o.seed;
    const double strength = o.strength, temperature = o.temperature;
    if (style_args.empty() && !random_style) return usage_error("transfer: --style S.bvh (or --random-style) is required");
    if (!style_args.empty() && random_style) return usage_error("transfer: give --style or --random-style, not both");
    // --style PATH or PATH:WEIGHT (the weight is the text after the last ':', when it is a number).
    std::vector<std::string> style_paths;
    std::vector<float> style_weights;
    for (const auto& a : style_args) {
        const size_t colon = a.rfind(':');
        std::string path = a;
        double w = 1.0;
        if (colon != std::string::npos && colon + 1 < a.size()) {
            const std::string ws = a.substr(colon + 1);
            char* wend = nullptr;
            const double v = std::strtod(ws.c_str(), &wend);
            if (*wend == '\0') {
                if (!std::isfinite(v) || v < 0) return usage_error("--style " + a + ": the weight must be a number >= 0");
                path = a.substr(0, colon);
                w = v;
            }
        }
        style_paths.push_back(path);
        style_weights.push_back(static_cast<float>(w));
    }
    const std::string style_path = style_paths.empty() ? std::string() : style_paths.front();
    style::LatentSource latents = style::LatentSource::sequence;
    style::latent_source_from_name(latents_s, latents);   // the option admits only the names
    if (random_style && latents != style::LatentSource::sequence) return usage_error("transfer: --latents needs a --style clip");
    if (keep30 && !canonical) return usage_error("transfer: --keep-30fps applies to --canonical (the content's rig keeps its own frame rate)");

    const auto t0 = std::chrono::steady_clock::now();
    auto loaded = flow::load_model(model_path);
    if (!loaded) return fail(loaded.error().str());
    ThreadPool pool(o.threads);
    loaded->model.set_thread_pool(&pool);
    if (Status st = loaded->model.set_synthesis({*flow::parse_precision(o.precision)}); !st)
        return fail(model_path + ": " + st.error().str());
    Clip content_clip;
    auto content = load_clip(content_path, &content_clip);
    if (!content) return fail(content.error().str());
    Clip rig_clip;   // --rig: read and mapped before any synthesis, so a bad rig fails at once
    std::optional<CanonicalMotion> rig;
    if (!o.rig_path.empty()) {
        auto r = load_clip(o.rig_path, &rig_clip);
        if (!r) return fail(r.error().str());
        rig = std::move(r).value();
    }
    const int tau = loaded->model.context();

    // With adaptation the style clips' latents and the synthesis come from a copy of the
    // model fine-tuned on them (core/style/style_adaptation.h); C's own latents, where the
    // options use them, from the model as loaded.
    style::AdaptOptions adapt = o.adapt.resolved();
    if (random_style) adapt.steps = 0;   // no clip to adapt to
    std::vector<CanonicalMotion> style_clips;
    for (const auto& path : style_paths) {
        auto style_clip = load_clip(path);
        if (!style_clip) return fail(style_clip.error().str());
        style_clips.push_back(std::move(style_clip).value());
    }
    // Each style clip adapted on its own, then blended with the strength in weight space
    // (combine_adaptations), as the editor does.
    std::optional<flow::FlowModel> adapted;
    double adapt_s = 0;
    if (adapt.active()) {
        const auto a0 = std::chrono::steady_clock::now();
        std::vector<flow::FlowModel> per_clip;
        for (size_t i = 0; i < style_clips.size(); ++i) {
            auto m = style::adapt_to_style(loaded->model, loaded->stats, style_clips[i], adapt);
            if (!m) return fail(in_file(m.error(), style_paths[i]).str());
            per_clip.push_back(std::move(m).value());
        }
        std::vector<const flow::FlowModel*> models;
        for (const auto& m : per_clip) models.push_back(&m);
        if (Status st = style::combine_adaptations(loaded->model, models, style_weights, static_cast<float>(strength), per_clip[0]); !st)
            return fail(st.error().str());
        adapted = std::move(per_clip[0]);
        if (Status st = adapted->set_synthesis({*flow::parse_precision(o.precision)}); !st)
            return fail(model_path + ": " + st.error().str());
        adapt_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - a0).count();
    }
    const flow::FlowModel& synthesis_model = adapted ? *adapted : loaded->model;

    style::StyleEncoding enc;
    if (random_style) {
        enc = style::sample_latents(std::max(1, content->num_frames - tau), seed, static_cast<float>(temperature));
    } else {
        std::vector<style::StyleEncoding> encs;
        for (size_t i = 0; i < style_clips.size(); ++i) {
            auto e = style::encode_style(synthesis_model, loaded->stats, style_clips[i]);
            if (!e) return fail(in_file(e.error(), style_paths[i]).str());
            encs.push_back(std::move(e).value());
        }
        auto blended = style::blend_styles(encs, style_weights);
        if (!blended) return fail(in_file(blended.error(), style_paths.size() == 1 ? style_path : std::string()).str());
        enc = std::move(blended).value();
    }
    const auto t1 = std::chrono::steady_clock::now();
    style::TransferOptions opt;
    opt.zero_init = zero_init;
    opt.style_start = random_style ? 0.0f : static_cast<float>(o.style_start);   // random latents have no start poses
    opt.latents = latents;
    opt.strength = static_cast<float>(strength);
    opt.seed = seed;
    if (!random_style) opt.edit.temperature = static_cast<float>(temperature);
    if (adapted) opt.content_model = &loaded->model;   // C's own latents under its own style
    auto result = style::synthesize_content(synthesis_model, loaded->stats, enc, *content, opt);
    if (!result) return fail(in_file(result.error(), content_path).str());
    // The posture analogy, measured best with the adapted synthesis (bench/results/posture-analogy.md).
    const bool analogy = !random_style && (o.analogy == "on" || (o.analogy == "auto" && !loaded->posture_prior.empty()));
    bool group_analogy = false;
    if (analogy) {
        auto prior = style::posture_prior_of(*loaded, model_path);
        if (!prior) return fail(prior.error().str());
        std::vector<const CanonicalMotion*> styles;
        for (const auto& c : style_clips) styles.push_back(&c);
        std::optional<style::AnalogyGroups> groups;
        if (o.analogy_groups == "auto" && loaded->style_metric.has_groups()) {
            auto g = style::analogy_groups(loaded->model, loaded->stats, loaded->style_metric, *content, styles);
            if (!g) return fail(in_file(g.error(), content_path).str());
            groups = std::move(g).value();
        }
        group_analogy = groups.has_value();
        auto moved = style::posture_analogy(result->motion, styles, style_weights, *prior, static_cast<float>(strength),
                                            groups ? &*groups : nullptr);
        if (!moved) return fail(in_file(moved.error(), content_path).str());
        result->motion = std::move(moved).value();
    }
    const style::ExportOptions eopt = style::export_options_for(*content, !keep30);
    Clip out_clip;
    if (canonical) {
        auto clip = style::export_canonical(result->motion, *content, eopt);
        if (!clip) return fail(in_file(clip.error(), out_path).str());
        out_clip = std::move(clip).value();
    } else if (rig) {
        auto clip = style::export_transfer_onto(result->motion, content_clip, rig_clip);
        if (!clip) return fail(clip.error().str());
        out_clip = std::move(clip).value();
    } else {
        auto clip = style::export_transfer_on_rig(result->motion, content_clip);
        if (!clip) return fail(in_file(clip.error(), content_path).str());
        out_clip = std::move(clip->clip);
    }
    const UnitsAxes& out_units = rig ? rig->units : eopt.units;
    const std::string out_rig = canonical ? "canonical" : rig ? rig->mapping.rig : content->mapping.rig;
    const Clip* clip = &out_clip;
    if (Status st = write_bvh(out_path, clip->skeleton, clip->motion); !st) return fail(in_file(st.error(), out_path).str());
    const auto t2 = std::chrono::steady_clock::now();
    const double encode_s = std::chrono::duration<double>(t1 - t0).count();
    const double total_s = std::chrono::duration<double>(t2 - t0).count();

    if (json) {
        nlohmann::json j;
        j["model"] = model_path;
        j["config"] = loaded->model.config().name;
        j["style"] = random_style ? nlohmann::json(nullptr) : nlohmann::json(style_path);
        j["styles"] = nlohmann::json::array();
        for (size_t i = 0; i < style_paths.size(); ++i) j["styles"].push_back({{"path", style_paths[i]}, {"weight", style_weights[i]}});
        j["strength"] = strength;
        j["latents"] = latents_s;
        j["seed"] = seed;
        j["content"] = content_path;
        j["out"] = out_path;
        j["style_latent_frames"] = enc.frames;
        j["style_nll_per_dim"] = enc.nll_per_dim;
        j["style_log_p_per_dim"] = -enc.nll_per_dim;
        j["cycled"] = result->cycled;
        j["zero_init"] = zero_init;
        j["posture_analogy"] = analogy;
        j["group_analogy"] = group_analogy;
        j["style_start"] = opt.style_start;
        j["temperature"] = temperature;
        j["content_frames"] = content->num_frames;
        j["synthesized_frames"] = result->motion.num_frames;
        j["out_frames"] = clip->motion.num_frames;
        j["out_fps"] = clip->motion.fps();
        j["out_rig"] = out_rig;
        j["out_rig_file"] = rig ? o.rig_path : canonical ? std::string() : content_path;
        j["out_joints"] = clip->skeleton.num_joints_without_end_sites();
        j["up_axis"] = up_axis_name(out_units);
        j["unit"] = out_units.unit;
        j["adapt"] = o.adapt.to_json();
        j["adapt"]["steps"] = adapt.steps;
        j["adapt_seconds"] = adapt_s;
        j["load_encode_seconds"] = encode_s;
        j["synthesis_seconds"] = result->seconds;
        j["synthesis_fps"] = result->seconds > 0 ? (result->motion.num_frames - tau) / result->seconds : 0.0;
        j["total_seconds"] = total_s;
        std::cout << j.dump(2) << "\n";
    } else {
        std::printf("model      %s (%s)\n", model_path.c_str(), loaded->model.config().name.c_str());
        if (random_style)
            std::printf("style      random latents, seed %llu, temperature %g\n", static_cast<unsigned long long>(seed), temperature);
        else
            std::printf("style      %s: %d latent frames, log p %.4f nats/dim%s\n", style_path.c_str(), enc.frames,
                        -enc.nll_per_dim, result->cycled ? " (cycled)" : "");
        std::printf("content    %s: %d frames at 30 fps%s\n", content_path.c_str(), content->num_frames,
                    zero_init ? ", zero initialised" : "");
        std::printf("synthesis  %.3f s (%.0f frames/s)\n", result->seconds,
                    result->seconds > 0 ? (result->motion.num_frames - tau) / result->seconds : 0.0);
        std::printf("wrote      %s: %s, %d frames at %.4g fps, %s up, %s (total %.2f s)\n", out_path.c_str(),
                    canonical ? "canonical skeleton" : rig ? ("the rig of " + o.rig_path).c_str() : "the content's rig",
                    clip->motion.num_frames, clip->motion.fps(), up_axis_name(out_units).c_str(), out_units.unit.c_str(), total_s);
    }
    return 0;
}

void declare_transfer(CLI::App& app, Options& o) {
    const double inf = std::numeric_limits<double>::infinity();
    app.add_option("--style", o.style_args, "S.bvh[:W]: style clips, blended with weights W (default 1)");
    app.add_flag("--random-style", o.random_style, "latents drawn from N(0, T^2) with --seed instead of a style clip");
    app.add_option("--content", o.content_path, "C.bvh: the clip to restyle")->required();
    add_out(app, o.out_path, "OUT.bvh (atomic)");
    app.add_option("--model", o.model_path, "M.fsm")->capture_default_str();
    app.add_option("--strength", o.strength, "alpha: 0 = C's own latents, 1 = the style's")
        ->check(number_in(0, 2))->capture_default_str();
    app.add_option("--latents", o.latents_s, "the style latents: S's sequence, C's at S's statistics, or drawn")
        ->check(CLI::IsMember({"sequence", "statistics", "sampled"}))->capture_default_str();
    add_seed(app, o.seed, "seed of --latents sampled and --random-style");
    app.add_option("--temperature", o.temperature, "T: latent temperature")
        ->check(number_in(0, inf, false, true))->capture_default_str();
    app.add_flag("--zero-init", o.zero_init, "start from zero poses, not C's first frames");
    app.add_option("--style-start", o.style_start, "W: start from W x S's first poses + (1 - W) x C's (or zero's)")
        ->check(number_in(0, 1))->capture_default_str();
    app.add_option("--analogy", o.analogy,
                   "the posture analogy at --strength (the style clips' posture against the model's prior): auto = when the "
                   "model has a prior, on, off")
        ->check(CLI::IsMember({"auto", "on", "off"}))->capture_default_str();
    add_analogy_groups(app, o.analogy_groups);
    app.add_flag("--canonical", o.canonical, "write the 21-joint canonical skeleton, not the content's rig");
    app.add_flag("--keep-30fps", o.keep30, "with --canonical: keep the model's 30 fps");
    app.add_option("--rig", o.rig_path, "RIG.bvh: write on this file's rig (your character) instead of the content's")
        ->check(CLI::ExistingFile)->excludes("--canonical");
    add_adapt_options(app, o.adapt);
    add_threads(app, o.threads);
    app.add_option("--precision", o.precision, "synthesis weights: fp32, or bf16 (wen2021 models, AVX512_BF16 CPUs)")
        ->check(CLI::IsMember({"fp32", "bf16"}))->capture_default_str();
    add_json(app, o.json);
}

const Register reg(command<Options>("transfer", "restyle a content clip with a style clip's latents and export the result as BVH", declare_transfer, run_transfer));

}  // namespace
}  // namespace fs::cli
