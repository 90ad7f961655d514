// flowstyle-cli nll --model M --data PATH... [--all] [--json] [--threads N]
// Held-out negative log-likelihood of a model file, nats per dimension, over every frame
// with >= tau (the model's context) earlier frames of the test clips (or of all clips with
// --all). The data is standardized with the MODEL's statistics: features are
// un-standardized with their own statistics and re-standardized with the model's.
#include "app/cli/command.h"
#include "core/common/thread_pool.h"
#include "core/flow/model_file.h"
#include "core/train/data_source.h"
#include "core/train/evaluate.h"

#include <nlohmann/json.hpp>

#include <cmath>
#include <chrono>
#include <cstdio>

namespace fs::cli {
namespace {

struct Options {
    std::string model_path;
    std::vector<std::string> data_paths;
    bool all = false, json = false;
    int batch = 1024;
    std::string cache;
    DatasetOptions dataset;
};

int run_nll(const Options& o) {
    const std::string& model_path = o.model_path;
    const bool all = o.all, json = o.json;
    const int threads = o.dataset.threads;
    auto loaded = flow::load_model(model_path);
    if (!loaded) return fail(loaded.error().str());
    auto data = train::load_data(o.data_paths, o.cache, o.dataset);
    if (!data) return fail(data.error().str());
    restandardize(data->poses, data->controls, data->stats, loaded->stats);

    const auto clips = train::clips_of_split(data->clip_starts, data->num_frames(), data->split, all ? -1 : 1);
    if (clips.empty()) return fail("nll: the data has no held-out (test) clips; use --all to evaluate every clip");
    ThreadPool pool(threads);
    loaded->model.set_thread_pool(&pool);
    const auto t0 = std::chrono::steady_clock::now();
    const train::NllResult r =
        train::mean_nll_per_dim(loaded->model, data->poses.data(), data->controls.data(), clips, o.batch);
    const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (r.frames == 0) return fail("nll: no clip is longer than the model's context of " +
                                   std::to_string(loaded->model.context()) + " frames");
    if (!std::isfinite(r.nll_per_dim)) return fail("nll: the likelihood is not finite on this data");
    if (json) {
        nlohmann::json j = {{"nll_per_dim", r.nll_per_dim}, {"frames", r.frames},        {"clips", r.clips},
                            {"split", all ? "all" : "test"}, {"model", model_path},     {"config", loaded->model.config().name},
                            {"seconds", secs},               {"frames_per_s", r.frames / std::max(secs, 1e-9)}};
        std::printf("%s\n", j.dump().c_str());
    } else {
        std::printf("%s NLL %.6f nats/dim over %lld frames of %d clips (%s)\n", all ? "all-clip" : "held-out",
                    r.nll_per_dim, static_cast<long long>(r.frames), r.clips, model_path.c_str());
    }
    return 0;
}

void declare_nll(CLI::App& app, Options& o) {
    app.add_option("--model", o.model_path, "M.fsm: the model file")->required();
    app.add_option("--data", o.data_paths, "BVH files or folders, or one features directory")->required();
    app.add_flag("--all", o.all, "evaluate every clip, not only the held-out (test) ones");
    add_json(app, o.json, "one JSON object on stdout");
    add_threads(app, o.dataset.threads);
    app.add_option("--batch", o.batch, "frames per batch")->check(integer_in(1, 1 << 30))->capture_default_str();
    app.add_option("--features-cache", o.cache, "DIR: cache of the BVH input's features");
    app.add_option("--test-fraction", o.dataset.test_fraction, "held-out fraction of BVH input")
        ->check(number_in(0, 1, false, true))->capture_default_str();
}

const Register reg(command<Options>("nll", "held-out negative log-likelihood (nats/dim) of a model on BVH files or a features directory", declare_nll, run_nll));

}  // namespace
}  // namespace fs::cli
