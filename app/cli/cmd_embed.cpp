// flowstyle-cli embed [--model M.fsm] FILE.bvh... --out codes.npy [--remove-root-motion] [--threads N] [--json]
// The style code of every clip (core/style/style_code.h): float32 (files, kStyleCodeDim),
// one row per file in argument order (a folder argument stands for its *.bvh files,
// sorted, at its place). --model defaults to the shipped model. --remove-root-motion
// writes the codes of the library these files make, as the GUI's map uses them: what the
// clips' forward speed and turning explain taken out over them (core/style/style_space.h;
// at least style::kMinRootMotionClips files). Any file that fails (unreadable, an
// unmappable rig, too short to encode) stops the command with an error naming it, and
// nothing is written. --json prints the model and the file of every row.
#include "app/cli/command.h"
#include "app/cli/default_model.h"
#include "app/cli/inputs.h"

#include "core/common/npy.h"
#include "core/common/thread_pool.h"
#include "core/features/dataset.h"
#include "core/flow/model_file.h"
#include "core/style/style_code.h"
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
    if (o.remove_root_motion) {
        auto space = style::remove_root_motion(codes, roots);
        if (!space) return fail(space.error().str());
        codes = std::move(space).value();
    }
    const int64_t rows = static_cast<int64_t>(files.size());
    if (Status st = write_npy(out_path, {rows, style::kStyleCodeDim}, codes.data()); !st) return fail(st.error().str());
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

    if (json) {
        nlohmann::json j;
        j["model"] = model_path;
        j["config"] = loaded->model.config().name;
        j["out"] = out_path;
        j["rows"] = rows;
        j["dim"] = style::kStyleCodeDim;
        j["root_motion_removed"] = o.remove_root_motion;
        j["seconds"] = seconds;
        nlohmann::json list = nlohmann::json::array();
        for (size_t i = 0; i < files.size(); ++i)
            list.push_back({{"row", i}, {"file", files[i]}, {"frames", frames[i]},
                            {"forward_mps", roots[i].forward_mps}, {"turning_radps", roots[i].turning_radps}});
        j["files"] = list;
        std::cout << j.dump(2) << "\n";
    } else {
        std::printf("model  %s (%s)\n", model_path.c_str(), loaded->model.config().name.c_str());
        std::printf("wrote  %s: %lld codes x %d (%.2f s)\n", out_path.c_str(), static_cast<long long>(rows), style::kStyleCodeDim, seconds);
    }
    return 0;
}

void declare_embed(CLI::App& app, Options& o) {
    app.add_option("FILE.bvh", o.inputs, "clips (a folder stands for its *.bvh files, sorted)")->required();
    add_out(app, o.out_path, "codes.npy: float32 (files, code dim)");
    app.add_option("--model", o.model_path, "M.fsm (default: the shipped model)");
    app.add_flag("--remove-root-motion", o.remove_root_motion,
                 "take out what the clips' forward speed and turning explain, over these files (the GUI map's codes; >= 4 files)");
    add_threads(app, o.threads);
    add_json(app, o.json, "the model and the file of every row and its root motion as JSON");
}

const Register reg(command<Options>("embed", "style codes of clips (mean and spread of their latents), one float32 row per file", declare_embed, run_embed));

}  // namespace
}  // namespace fs::cli
