// flowstyle-cli transfer --style S.bvh[:W] [--style S2.bvh:W2 ...] --content C.bvh --out OUT.bvh
//                        [--model M.fsm] [--strength A] [--latents sequence|statistics|sampled]
//                        [--seed N] [--temperature T] [--zero-init] [--random-style]
//                        [--canonical [--keep-30fps]] [--threads N] [--json]
// Style transfer (core/style/style_transfer.h): the style clip's latents drive the
// content clip's synthesis; the result is written on the content clip's own rig, feet
// planted (core/style/rig_export.h), or with --canonical as a 21-joint BVH in the
// content's units, up axis and frame rate (core/style/canonical_export.h). Atomic writes.
// --model defaults to the shipped model (app/cli/default_model.h). Several --style clips
// with weights blend (style::blend_styles; weights normalised to sum 1). --strength is
// alpha (0 = C's own latents, 1 = the style's); --latents picks the style latents (S's
// sequence, C's latents at S's latent statistics, or draws from S's statistics with
// --seed). --random-style draws the latents from N(0, T^2) with --seed instead of a style clip.
#include "app/cli/command.h"
#include "app/cli/default_model.h"

#include "core/common/thread_pool.h"
#include "core/features/dataset.h"
#include "core/flow/model_file.h"
#include "core/motion/bvh.h"
#include "core/rig/canonical_motion.h"
#include "core/style/canonical_export.h"
#include "core/style/rig_export.h"
#include "core/style/style_transfer.h"

#include <nlohmann/json.hpp>

#include <charconv>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <iostream>

namespace fs::cli {
namespace {

Error named(const std::string& path, const Error& e) {
    Error out = e;
    if (out.file.empty()) out.file = path;
    return out;
}

int run_transfer(const std::vector<std::string>& argv) {
    Args args(argv);
    const std::string model_path = args.value("model", default_model_path());
    const std::vector<std::string> style_args = args.values("style");
    const std::string strength_s = args.value("strength", "1");
    const std::string latents_s = args.value("latents", "sequence");
    const std::string content_path = args.value("content");
    const std::string out_path = args.value("out");
    const bool zero_init = args.flag("zero-init");
    const bool random_style = args.flag("random-style");
    const bool keep30 = args.flag("keep-30fps");
    const bool canonical = args.flag("canonical");
    const bool json = args.flag("json");
    const std::string seed_s = args.value("seed", "0");
    const std::string temp_s = args.value("temperature", "1");
    const std::string threads_s = args.value("threads", "2");
    if (!args.error.empty()) return fail(args.error, 2);
    for (const auto& p : args.positional()) return fail("transfer: unexpected argument '" + p + "'", 2);
    if (args.has("style") && style_args.empty()) return fail("transfer: --style needs a value", 2);
    if (style_args.empty() && !random_style) return fail("transfer: --style S.bvh (or --random-style) is required", 2);
    if (!style_args.empty() && random_style) return fail("transfer: give --style or --random-style, not both", 2);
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
                if (!std::isfinite(v) || v < 0) return fail("--style " + a + ": the weight must be a number >= 0", 2);
                path = a.substr(0, colon);
                w = v;
            }
        }
        style_paths.push_back(path);
        style_weights.push_back(static_cast<float>(w));
    }
    const std::string style_path = style_paths.empty() ? std::string() : style_paths.front();
    style::LatentSource latents = style::LatentSource::sequence;
    if (!style::latent_source_from_name(latents_s, latents)) return fail("--latents must be sequence, statistics or sampled, got '" + latents_s + "'", 2);
    if (random_style && latents != style::LatentSource::sequence) return fail("transfer: --latents needs a --style clip", 2);
    if (content_path.empty()) return fail("transfer: --content C.bvh is required", 2);
    if (out_path.empty()) return fail("transfer: --out OUT.bvh is required", 2);
    if (keep30 && !canonical) return fail("transfer: --keep-30fps applies to --canonical (the content's rig keeps its own frame rate)", 2);
    uint64_t seed = 0;
    int threads = 2;
    {
        auto r = std::from_chars(seed_s.data(), seed_s.data() + seed_s.size(), seed);
        if (r.ec != std::errc() || r.ptr != seed_s.data() + seed_s.size())
            return fail("--seed must be a non-negative integer, got '" + seed_s + "'", 2);
        auto t = std::from_chars(threads_s.data(), threads_s.data() + threads_s.size(), threads);
        if (t.ec != std::errc() || t.ptr != threads_s.data() + threads_s.size() || threads < 1 || threads > 256)
            return fail("--threads must be an integer in [1, 256], got '" + threads_s + "'", 2);
    }
    char* end = nullptr;
    const double temperature = std::strtod(temp_s.c_str(), &end);
    if (temp_s.empty() || *end != '\0' || !std::isfinite(temperature) || temperature < 0)
        return fail("--temperature must be a number >= 0, got '" + temp_s + "'", 2);
    const double strength = std::strtod(strength_s.c_str(), &end);
    if (strength_s.empty() || *end != '\0' || !(strength >= 0 && strength <= 2))
        return fail("--strength must be a number in [0, 2], got '" + strength_s + "'", 2);

    const auto t0 = std::chrono::steady_clock::now();
    auto loaded = flow::load_model(model_path);
    if (!loaded) return fail(loaded.error().str());
    ThreadPool pool(threads);
    loaded->model.set_thread_pool(&pool);
    Clip content_clip;
    auto content = load_canonical(content_path, &content_clip);
    if (!content) return fail(content.error().str());
    const int tau = kContextFrames;

    style::StyleEncoding enc;
    if (random_style) {
        enc = style::sample_latents(std::max(1, content->num_frames - tau), seed, static_cast<float>(temperature));
    } else {
        std::vector<style::StyleEncoding> encs;
        for (const auto& path : style_paths) {
            auto style_clip = load_canonical(path);
            if (!style_clip) return fail(style_clip.error().str());
            auto e = style::encode_style(loaded->model, loaded->stats, *style_clip);
            if (!e) return fail(named(path, e.error()).str());
            encs.push_back(std::move(e).value());
        }
        auto blended = style::blend_styles(encs, style_weights);
        if (!blended) return fail(named(style_paths.size() == 1 ? style_path : std::string(), blended.error()).str());
        enc = std::move(blended).value();
    }
    const auto t1 = std::chrono::steady_clock::now();
    style::TransferOptions opt;
    opt.zero_init = zero_init;
    opt.latents = latents;
    opt.strength = static_cast<float>(strength);
    opt.seed = seed;
    if (!random_style) opt.edit.temperature = static_cast<float>(temperature);
    auto result = style::synthesize_content(loaded->model, loaded->stats, enc, *content, opt);
    if (!result) return fail(named(content_path, result.error()).str());
    const style::ExportOptions eopt = style::export_options_for(*content, !keep30);
    Clip out_clip;
    if (canonical) {
        auto clip = style::export_canonical(result->motion, *content, eopt);
        if (!clip) return fail(named(out_path, clip.error()).str());
        out_clip = std::move(clip).value();
    } else {
        auto clip = style::export_transfer_on_rig(result->motion, content_clip);
        if (!clip) return fail(named(content_path, clip.error()).str());
        out_clip = std::move(clip->clip);
    }
    const Clip* clip = &out_clip;
    if (Status st = write_bvh(out_path, clip->skeleton, clip->motion); !st) return fail(named(out_path, st.error()).str());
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
        j["temperature"] = temperature;
        j["content_frames"] = content->num_frames;
        j["synthesized_frames"] = result->motion.num_frames;
        j["out_frames"] = clip->motion.num_frames;
        j["out_fps"] = clip->motion.fps();
        j["out_rig"] = canonical ? "canonical" : content->mapping.rig;
        j["out_joints"] = clip->skeleton.num_joints_without_end_sites();
        j["up_axis"] = up_axis_name(eopt.units);
        j["unit"] = eopt.units.unit;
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
                    canonical ? "canonical skeleton" : "the content's rig", clip->motion.num_frames, clip->motion.fps(),
                    up_axis_name(eopt.units).c_str(), eopt.units.unit.c_str(), total_s);
    }
    return 0;
}

const Register reg({"transfer",
                    "(--style S.bvh[:W] [--style S2.bvh:W2 ...] | --random-style) --content C.bvh --out OUT.bvh [--model M.fsm] "
                    "[--strength A] [--latents sequence|statistics|sampled] [--seed N] [--temperature T] [--zero-init] "
                    "[--canonical [--keep-30fps]] [--threads N] [--json]",
                    "restyle a content clip with a style clip's latents and export the result as BVH", run_transfer});

}  // namespace
}  // namespace fs::cli
