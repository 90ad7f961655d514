// flowstyle-cli embed [--model M.fsm] FILE.bvh... --out codes.npy [--remove-root-motion | --metric] [--threads N] [--json]
// The style code of every clip (core/style/style_code.h): float32 (files, kStyleCodeDim),
// one row per file in argument order (a folder argument stands for its *.bvh files,
// sorted, at its place). --model defaults to the shipped model. --remove-root-motion
// writes the codes of the library these files make, as the GUI's map uses them: what the
// clips' forward speed and turning explain taken out over them (core/style/style_space.h;
// at least style::kMinRootMotionClips files). --metric maps each code with the model's
// style metric instead (core/style/style_metric.h, fitted over a library by `flowstyle-cli
// metric`): float32 (files, its dims), one clip's row independent of the others. Any file that fails (unreadable, an
// unmappable rig, too short to encode) stops the command with an error naming it, and
// nothing is written. --json prints the model and the file of every row; with --metric,
// and a metric that has style groups, also each clip's group (style::style_groups).
#include "app/cli/command.h"
#include "app/cli/default_model.h"
#include "app/cli/inputs.h"

#include "core/common/npy.h"
#include "core/common/thread_pool.h"
#include "core/features/dataset.h"
#include "core/flow/model_file.h"
#include "core/style/style_code.h"
#include "core/style/style_metric.h"
#include "core/style/style_space.h"

#include <nlohmann/json.hpp>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>

namespace fs::cli {
namespace {

struct Options {
    std::vector<std::string> inputs;
    std::string model_path, out_path;
    int threads = 2;
    bool json = false;
    bool remove_root_motion = false;
    bool metric = false;
};

int run_embed(const Options& o) {
    std::string model_path = o.model_path;
    const std::string& out_path = o.out_path;
    const bool json = o.json;
    if (model_path.empty()) {
        model_path = default_model_path();
        std::error_code ec;
        if (!std::filesystem::is_regular_file(model_path, ec))
            return usage_error("embed: no --model given and the shipped model is not at " + model_path);
    }

    // Folders expand in place, so rows stay in argument order.
    std::vector<std::string> files;
    for (const auto& p : o.inputs) {
        std::error_code ec;
        if (std::filesystem::is_directory(p, ec)) {
            auto found = find_bvh_files({p});
            if (!found) return fail(found.error().str());
            if (found->empty()) return fail(p + ": the folder holds no .bvh files");
            files.insert(files.end(), found->begin(), found->end());
        } else {
            files.push_back(p);
        }
    }

    const auto t0 = std::chrono::steady_clock::now();
    auto loaded = flow::load_model(model_path);
    if (!loaded) return fail(loaded.error().str());
    ThreadPool pool(o.threads);
    loaded->model.set_thread_pool(&pool);

    if (o.metric && loaded->style_metric.empty())
        return fail(model_path + ": embed --metric: the model has no style metric (fit one with `flowstyle-cli metric`)");
    if (o.remove_root_motion && files.size() < static_cast<size_t>(style::kMinRootMotionClips))
        return usage_error("embed: --remove-root-motion needs at least " + std::to_string(style::kMinRootMotionClips) + " files, got " +
                           std::to_string(files.size()));
    std::vector<float> codes;
    codes.reserve(files.size() * style::kStyleCodeDim);
    std::vector<int> frames;
    std::vector<style::RootMotion> roots;
    for (const auto& f : files) {
        auto clip = load_clip(f);
        if (!clip) return fail(clip.error().str());
        auto code = style::embed_clip(loaded->model, loaded->stats, *clip);
        if (!code) return fail(in_file(code.error(), f).str());
        codes.insert(codes.end(), code->begin(), code->end());
        frames.push_back(clip->num_frames);
        roots.push_back(style::root_motion(*clip));
    }
    int dim = style::kStyleCodeDim;
    std::vector<int> groups;
    if (o.metric && loaded->style_metric.has_groups()) {
        auto g = style::style_groups(loaded->style_metric, codes, roots);
        if (!g) return fail(g.error().str());
        groups = std::move(g).value();
    }
    if (o.metric) {
        auto space = style::apply_style_metric(loaded->style_metric, codes, roots);
        if (!space) return fail(space.error().str());
        codes = std::move(space).value();
        dim = loaded->style_metric.dims;
    } else if (o.remove_root_motion) {
        auto space = style::remove_root_motion(codes, roots);
        if (!space) return fail(space.error().str());
        codes = std::move(space).value();
    }
    const int64_t rows = static_cast<int64_t>(files.size());
    if (Status st = write_npy(out_path, {rows, dim}, codes.data()); !st) return fail(st.error().str());
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

    if (json) {
        nlohmann::json j;
        j["model"] = model_path;
        j["config"] = loaded->model.config().name;
        j["out"] = out_path;
        j["rows"] = rows;
        j["dim"] = dim;
        j["root_motion_removed"] = o.remove_root_motion || o.metric;
        j["metric"] = o.metric;
        j["seconds"] = seconds;
        nlohmann::json list = nlohmann::json::array();
        for (size_t i = 0; i < files.size(); ++i) {
            list.push_back({{"row", i}, {"file", files[i]}, {"frames", frames[i]},
                            {"forward_mps", roots[i].forward_mps}, {"turning_radps", roots[i].turning_radps}});
            if (!groups.empty()) list.back()["style_group"] = groups[i];
        }
        j["files"] = list;
        std::cout << j.dump(2) << "\n";
    } else {
        std::printf("model  %s (%s)\n", model_path.c_str(), loaded->model.config().name.c_str());
        std::printf("wrote  %s: %lld codes x %d (%.2f s)\n", out_path.c_str(), static_cast<long long>(rows), dim, seconds);
    }
    return 0;
}

void declare_embed(CLI::App& app, Options& o) {
    app.add_option("FILE.bvh", o.inputs, "clips (a folder stands for its *.bvh files, sorted)")->required();
    add_out(app, o.out_path, "codes.npy: float32 (files, code dim)");
    app.add_option("--model", o.model_path, "M.fsm (default: the shipped model)");
    app.add_flag("--remove-root-motion", o.remove_root_motion,
                 "take out what the clips' forward speed and turning explain, over these files (the GUI map's codes; >= 4 files)");
    app.add_flag("--metric", o.metric,
                 "map the codes with the model's style metric (core/style/style_metric.h; `flowstyle-cli metric` fits one): float32 (files, its dims)")
        ->excludes("--remove-root-motion");
    add_threads(app, o.threads);
    add_json(app, o.json, "the model and the file of every row and its root motion as JSON");
}

const Register reg(command<Options>("embed", "style codes of clips (mean and spread of their latents), one float32 row per file", declare_embed, run_embed));

}  // namespace
}  // namespace fs::cli
