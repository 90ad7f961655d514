// flowstyle-cli train --data PATH... --out model.fsm [--config NAME|FILE.json]
//     [--minutes M | --epochs E | --steps S] [--resume] [--seed S] [--threads N] [--log train.csv]
// Trains a flow by maximum likelihood (core/train/trainer.h). PATH is a features directory
// (poses.npy ...) or BVH files/folders, whose features are cached in <out>.features/.
// Checkpoints go to <out>.ckpt every --checkpoint-every seconds (300; 0 = only at the end),
// at the end and on Ctrl+C (exit status 130). Budgets are totals over a run and its
// resumptions; --minutes counts time in training steps (default: 10 minutes, as train.py).
// Under `mpirun -np N` (a build with MPI) the N processes train one model data-parallel:
// --batch is the global batch, split over the ranks; rank 0 writes and reports.
// --grad-shards R fixes the gradient's summation order (core/train/data_parallel.h): one
// process with --grad-shards 2 and 2 ranks train bit-identical weights.
#include "app/cli/command.h"
#include "app/cli/mpi_communicator.h"
#include "core/common/thread_pool.h"
#include "core/train/data_source.h"
#include "core/train/trainer.h"

#include <nlohmann/json.hpp>

#include <atomic>
#include <charconv>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <filesystem>

namespace fs::cli {
namespace {

std::atomic<bool> g_interrupt{false};

extern "C" void on_sigint(int) {
    g_interrupt.store(true);
    std::signal(SIGINT, SIG_DFL);   // a second Ctrl+C kills at once
}

template <class T>
bool parse(const std::string& s, T& out) {
    const char* end = s.data() + s.size();
    auto r = std::from_chars(s.data(), end, out);
    return !s.empty() && r.ec == std::errc() && r.ptr == end;
}

nlohmann::json finite_or_null(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

int train_ranks(const std::vector<std::string>& argv, MpiCommunicator* mpi);

int run_train(const std::vector<std::string>& argv) {
    auto mpi = start_mpi();
    if (!mpi) return fail("train: " + mpi.error().str());
    MpiCommunicator* comm = mpi->get();
    const int status = train_ranks(argv, comm);
    // One rank's failure must not leave the others waiting in an all-reduce.
    if (status != 0 && status != 130 && comm && comm->size() > 1) comm->abort_all(status);
    return status;
}

int train_ranks(const std::vector<std::string>& argv, MpiCommunicator* comm) {
    Args args(argv);
    const std::vector<std::string> data_paths = args.values("data");
    const std::string out = args.value("out");
    const std::string config_name = args.value("config", "compact");
    const std::string minutes_s = args.value("minutes"), epochs_s = args.value("epochs"), steps_s = args.value("steps");
    const bool resume = args.flag("resume");
    const std::string seed_s = args.value("seed", "0");
    const std::string threads_s = args.value("threads", "2");
    const std::string log_path = args.value("log");
    const std::string ckpt_arg = args.value("checkpoint");
    const std::string ckpt_every_s = args.value("checkpoint-every", "300");
    const std::string batch_s = args.value("batch"), lr_s = args.value("lr"), warmup_s = args.value("warmup");
    const bool noam_decay = args.flag("noam-decay");
    const std::string eval_every_s = args.value("eval-every", "1");
    const std::string cache_arg = args.value("features-cache");
    const std::string test_fraction_s = args.value("test-fraction", "0.1");
    const std::string grad_shards_s = args.value("grad-shards", "0");
    const std::string pose_noise_s = args.value("pose-noise-mm", "0");
    const bool json = args.flag("json");
    const bool quiet = args.flag("quiet") || (comm && comm->rank() != 0);
    if (!args.error.empty()) return fail(args.error, 2);
    for (const auto& p : args.positional()) return fail("train: unexpected argument '" + p + "'", 2);
    if (data_paths.empty()) return fail("train: --data PATH... is required", 2);
    if (out.empty()) return fail("train: --out model.fsm is required", 2);

    train::TrainOptions opt;
    uint64_t seed = 0;
    int threads = 2;
    if (!parse(seed_s, seed)) return fail("--seed must be a non-negative integer, got '" + seed_s + "'", 2);
    if (!parse(threads_s, threads) || threads < 1 || threads > 256)
        return fail("--threads must be an integer in [1, 256], got '" + threads_s + "'", 2);
    if (!minutes_s.empty() && (!parse(minutes_s, opt.max_minutes) || !(opt.max_minutes > 0)))
        return fail("--minutes must be a positive number, got '" + minutes_s + "'", 2);
    if (!epochs_s.empty() && (!parse(epochs_s, opt.max_epochs) || !(opt.max_epochs > 0)))
        return fail("--epochs must be a positive number, got '" + epochs_s + "'", 2);
    if (!steps_s.empty() && (!parse(steps_s, opt.max_steps) || opt.max_steps < 1))
        return fail("--steps must be a positive integer, got '" + steps_s + "'", 2);
    if (minutes_s.empty() && epochs_s.empty() && steps_s.empty()) opt.max_minutes = 10;   // the peer's default
    if (!parse(ckpt_every_s, opt.checkpoint_every_s) || opt.checkpoint_every_s < 0)
        return fail("--checkpoint-every must be seconds >= 0, got '" + ckpt_every_s + "'", 2);
    if (!batch_s.empty() && (!parse(batch_s, opt.batch) || opt.batch < 1))
        return fail("--batch must be a positive integer, got '" + batch_s + "'", 2);
    if (!lr_s.empty() && (!parse(lr_s, opt.lr) || !(opt.lr > 0)))
        return fail("--lr must be a positive number, got '" + lr_s + "'", 2);
    if (!warmup_s.empty() && (!parse(warmup_s, opt.warmup) || opt.warmup < 0))
        return fail("--warmup must be an integer >= 0, got '" + warmup_s + "'", 2);
    if (!parse(eval_every_s, opt.eval_every_epochs) || opt.eval_every_epochs < 0)
        return fail("--eval-every must be epochs >= 0, got '" + eval_every_s + "'", 2);
    if (!parse(grad_shards_s, opt.grad_shards) || opt.grad_shards < 0)
        return fail("--grad-shards must be an integer >= 0, got '" + grad_shards_s + "'", 2);
    double pose_noise_mm = 0;
    if (!parse(pose_noise_s, pose_noise_mm) || pose_noise_mm < 0 || pose_noise_mm > 100)
        return fail("--pose-noise-mm must be a number in [0, 100], got '" + pose_noise_s + "'", 2);
    opt.pose_noise_m = pose_noise_mm / 1000.0;
    DatasetOptions dopt;
    dopt.threads = threads;
    if (!parse(test_fraction_s, dopt.test_fraction) || !(dopt.test_fraction >= 0 && dopt.test_fraction < 1))
        return fail("--test-fraction must be in [0, 1), got '" + test_fraction_s + "'", 2);
    opt.noam_decay = noam_decay;
    opt.seed = seed;
    opt.model_out = out;
    opt.checkpoint = ckpt_arg.empty() ? out + ".ckpt" : ckpt_arg;
    opt.log_csv = log_path;
    opt.progress = !quiet;
    opt.interrupt = &g_interrupt;
    if (comm && comm->size() > 1) opt.comm = comm;

    auto config = flow::FlowConfig::named(config_name);
    if (!config) return fail(config.error().str(), 2);

    // Data.
    const std::string cache = cache_arg.empty() ? out + ".features" : cache_arg;
    train::DataSourceInfo info;
    auto data = train::load_data(data_paths, cache, dopt, &info);
    if (!data) return fail(data.error().str());
    if (!quiet) {
        if (info.from_features_dir)
            std::fprintf(stderr, "data: features directory %s\n", data_paths[0].c_str());
        else
            std::fprintf(stderr, "data: %d BVH files, features %s %s\n", info.files,
                         info.cache_hit ? "from the cache" : "computed and cached in", info.cache_dir.c_str());
        std::fprintf(stderr, "data: %d clips, %lld frames, %zu skipped\n", data->num_clips(),
                     static_cast<long long>(data->num_frames()), data->skipped.size());
        for (size_t i = 0; i < data->skipped.size() && i < 5; ++i)
            std::fprintf(stderr, "  skipped %s\n", data->skipped[i].c_str());
    }
    opt.note = "flowstyle-cli train --config " + config_name + " --data";
    for (const auto& p : data_paths) opt.note += " " + p;

    // Model and trainer.
    ThreadPool pool(threads);
    Result<train::Trainer> trainer = [&]() -> Result<train::Trainer> {
        if (resume) {
            if (!std::filesystem::exists(opt.checkpoint))
                return file_error(opt.checkpoint, "no checkpoint to --resume from");
            return train::Trainer::resume(opt.checkpoint, *data, opt);
        }
        auto model = flow::FlowModel::create(*config, seed);
        if (!model) return model.error();
        return train::Trainer::create(std::move(model).value(), *data, opt);
    }();
    if (!trainer) return fail(trainer.error().str());
    if (resume && args.has("config") && trainer->model().config().to_json() != config->to_json() && !quiet)
        std::fprintf(stderr, "note: --resume continues the checkpoint's configuration '%s'; --config is ignored\n",
                     trainer->model().config().name.c_str());
    trainer->model().set_thread_pool(&pool);

    std::signal(SIGINT, on_sigint);
    auto report = trainer->run();
    std::signal(SIGINT, SIG_DFL);
    if (!report) return fail(report.error().str());

    const auto& r = *report;
    if (comm && comm->rank() != 0) return r.interrupted ? 130 : 0;
    if (json) {
        nlohmann::json j = {{"event", "final"},
                            {"config", trainer->model().config().name},
                            {"steps", r.steps},
                            {"epochs", r.epochs},
                            {"train_s", r.train_seconds},
                            {"train_nll_per_dim", finite_or_null(r.train_nll_per_dim)},
                            {"test_nll_per_dim", finite_or_null(r.test.nll_per_dim)},
                            {"test_frames", r.test.frames},
                            {"skipped_batches", r.skipped},
                            {"samples_per_s", r.samples_per_s},
                            {"frames_per_s", r.frames_per_s},
                            {"threads", threads},
                            {"ranks", comm ? comm->size() : 1},
                            {"seed", trainer->state().seed},
                            {"interrupted", r.interrupted},
                            {"model", out},
                            {"checkpoint", opt.checkpoint}};
        std::printf("%s\n", j.dump().c_str());
    } else {
        std::printf("%s %s after %lld steps (%.2f epochs, %.1f s): held-out NLL %s nats/dim over %lld frames\n",
                    r.interrupted ? "interrupted; saved" : "saved", out.c_str(), static_cast<long long>(r.steps), r.epochs,
                    r.train_seconds,
                    std::isfinite(r.test.nll_per_dim) ? std::to_string(r.test.nll_per_dim).c_str() : "n/a",
                    static_cast<long long>(r.test.frames));
    }
    std::fflush(stdout);
    return r.interrupted ? 130 : 0;
}

const Register reg({"train",
                    "--data PATH... --out model.fsm [--config compact|wen2021|baseline|lstm|FILE.json] "
                    "[--minutes M | --epochs E | --steps S] [--resume] [--seed S] [--threads N] [--log train.csv] "
                    "[--checkpoint PATH] [--checkpoint-every SEC] [--batch B] [--lr X] [--warmup N] [--noam-decay] "
                    "[--eval-every EPOCHS] [--features-cache DIR] [--test-fraction F] [--grad-shards R] [--pose-noise-mm MM] [--json] [--quiet]",
                    "train a flow model on BVH folders/files or a features directory (Ctrl+C saves a checkpoint)",
                    run_train});

}  // namespace
}  // namespace fs::cli
