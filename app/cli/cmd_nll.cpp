// flowstyle-cli nll --model M --data PATH... [--all] [--json] [--threads N]
// Held-out negative log-likelihood of a model file, nats per dimension, over every frame
// with >= 10 earlier frames of the test clips (or of all clips with --all). The data is
// standardized with the MODEL's statistics: features are un-standardized with their own
// statistics and re-standardized with the model's.
#include "app/cli/command.h"
#include "core/common/thread_pool.h"
#include "core/flow/model_file.h"
#include "core/train/data_source.h"
#include "core/train/evaluate.h"

#include <nlohmann/json.hpp>

#include <charconv>
#include <cmath>
#include <chrono>
#include <cstdio>
#include <cstdlib>

namespace fs::cli {
namespace {

int run_nll(const std::vector<std::string>& argv) {
    Args args(argv);
    const std::string model_path = args.value("model");
    std::vector<std::string> data_paths = args.values("data");
    const bool all = args.flag("all");
    const bool json = args.flag("json");
    const std::string threads_s = args.value("threads", "2");
    const std::string batch_s = args.value("batch", "1024");
    const std::string cache = args.value("features-cache");
    const std::string test_fraction_s = args.value("test-fraction", "0.1");
    if (!args.error.empty()) return fail(args.error, 2);
    for (const auto& p : args.positional()) return fail("nll: unexpected argument '" + p + "'", 2);
    if (model_path.empty()) return fail("nll: --model M is required", 2);
    if (data_paths.empty()) return fail("nll: --data PATH... is required", 2);
    int threads = 2, batch = 1024;
    {
        auto r = std::from_chars(threads_s.data(), threads_s.data() + threads_s.size(), threads);
        if (r.ec != std::errc() || r.ptr != threads_s.data() + threads_s.size() || threads < 1 || threads > 256)
            return fail("--threads must be an integer in [1, 256], got '" + threads_s + "'", 2);
        auto b = std::from_chars(batch_s.data(), batch_s.data() + batch_s.size(), batch);
        if (b.ec != std::errc() || b.ptr != batch_s.data() + batch_s.size() || batch < 1)
            return fail("--batch must be a positive integer, got '" + batch_s + "'", 2);
    }

    auto loaded = flow::load_model(model_path);
    if (!loaded) return fail(loaded.error().str());
    DatasetOptions dopt;
    dopt.threads = threads;
    {
        char* end = nullptr;
        dopt.test_fraction = std::strtod(test_fraction_s.c_str(), &end);
        if (test_fraction_s.empty() || *end != '\0' || !(dopt.test_fraction >= 0 && dopt.test_fraction < 1))
            return fail("--test-fraction must be in [0, 1), got '" + test_fraction_s + "'", 2);
    }
    auto data = train::load_data(data_paths, cache, dopt);
    if (!data) return fail(data.error().str());
    restandardize(data->poses, data->controls, data->stats, loaded->stats);

    const auto clips = train::clips_of_split(data->clip_starts, data->num_frames(), data->split, all ? -1 : 1);
    if (clips.empty()) return fail("nll: the data has no held-out (test) clips; use --all to evaluate every clip");
    ThreadPool pool(threads);
    loaded->model.set_thread_pool(&pool);
    const auto t0 = std::chrono::steady_clock::now();
    const train::NllResult r =
        train::mean_nll_per_dim(loaded->model, data->poses.data(), data->controls.data(), clips, batch);
    const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (r.frames == 0) return fail("nll: no clip is longer than the model's context of " +
                                   std::to_string(kContextFrames) + " frames");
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

const Register reg({"nll", "--model M --data PATH... [--all] [--json] [--threads N] [--batch N] [--features-cache DIR] [--test-fraction F (BVH input)]",
                    "held-out negative log-likelihood (nats/dim) of a model on BVH files or a features directory",
                    run_nll});

}  // namespace
}  // namespace fs::cli
