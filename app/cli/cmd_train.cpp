// flowstyle-cli train --data PATH... --out model.fsm [--config NAME|FILE.json] [--context N]
//     [--minutes M | --epochs E | --steps S] [--resume] [--seed S] [--threads N] [--log train.csv]
// Trains a flow by maximum likelihood (core/train/trainer.h). PATH is a features directory
// (poses.npy ...) or BVH files/folders, whose features are cached in <out>.features/.
// Checkpoints go to <out>.ckpt every --checkpoint-every seconds (300; 0 = only at the end),
// at the end and on Ctrl+C (exit status 130). Budgets are totals over a run and its
// resumptions; --minutes counts time in training steps (default: 10 minutes, as train.py).
// --context N gives the model N frames of context instead of the configuration's (it fixes
// the model's shapes: --resume continues the checkpoint's and refuses another).
// Under `mpirun -np N` (a build with MPI) the N processes train one model data-parallel:
// --batch is the global batch, split over the ranks; rank 0 writes and reports.
// --grad-shards R fixes the gradient's summation order (core/train/data_parallel.h): one
// process with --grad-shards 2 and 2 ranks train bit-identical weights.
#include "app/cli/command.h"
#include "app/cli/inputs.h"
#include "app/cli/mpi_communicator.h"
#include "core/common/thread_pool.h"
#include "core/style/posture_prior.h"
#include "core/train/data_source.h"
#include "core/train/trainer.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <limits>

namespace fs::cli {
namespace {

std::atomic<bool> g_interrupt{false};

extern "C" void on_sigint(int) {
    g_interrupt.store(true);
    std::signal(SIGINT, SIG_DFL);   // a second Ctrl+C kills at once
}

nlohmann::json finite_or_null(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

struct Options {
    std::vector<std::string> data_paths;
    std::string out, config_name = "compact", log_path, checkpoint, cache, precision = "fp32";
    // Set by the declarations: whether --config and a budget (--minutes, --epochs, --steps) were given.
    const CLI::Option* config_option = nullptr;
    std::vector<const CLI::Option*> budget_options;
    bool resume = false, json = false, quiet = false;
    int threads = 2;
    int context = 0;            // 0: the configuration's
    uint64_t seed = 0;
    double pose_noise_mm = 0;   // -> train.pose_noise_m
    train::TrainOptions train;
    DatasetOptions dataset;
};

int train_ranks(const Options& o, MpiCommunicator* mpi);

int run_train(const Options& o) {
    auto mpi = start_mpi();
    if (!mpi) return fail("train: " + mpi.error().str());
    MpiCommunicator* comm = mpi->get();
    const int status = train_ranks(o, comm);
    // One rank's failure must not leave the others waiting in an all-reduce.
    if (status != 0 && status != 130 && comm && comm->size() > 1) comm->abort_all(status);
    return status;
}

int train_ranks(const Options& o, MpiCommunicator* comm) {
    const std::vector<std::string>& data_paths = o.data_paths;
    const std::string& out = o.out;
    const std::string& config_name = o.config_name;
    const bool resume = o.resume, json = o.json;
    const bool quiet = o.quiet || (comm && comm->rank() != 0);
    const uint64_t seed = o.seed;
    const int threads = o.threads;
    train::TrainOptions opt = o.train;
    opt.pose_noise_m = o.pose_noise_mm / 1000.0;
    if (std::all_of(o.budget_options.begin(), o.budget_options.end(), [](const CLI::Option* b) { return b->count() == 0; }))
        opt.max_minutes = 10;   // the peer's default
    DatasetOptions dopt = o.dataset;
    dopt.threads = threads;
    opt.seed = seed;
    opt.model_out = out;
    opt.checkpoint = o.checkpoint.empty() ? out + ".ckpt" : o.checkpoint;
    opt.log_csv = o.log_path;
    opt.progress = !quiet;
    opt.interrupt = &g_interrupt;
    if (comm && comm->size() > 1) opt.comm = comm;

    auto config = flow::FlowConfig::named(config_name, o.context);
    if (!config) return usage_error("train: " + config.error().str());

    // Data.
    const std::string cache = o.cache.empty() ? out + ".features" : o.cache;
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
    if (!comm || comm->rank() == 0) print_warnings(data->warnings);   // not progress: --quiet keeps them
    opt.note = train::training_note("flowstyle-cli", config_name, o.context, data_paths);
    // The posture prior of the training split, stored with the weights (the transfer's
    // posture analogy reads it; only rank 0 writes the model). A library too small for it
    // trains without one.
    if (!comm || comm->rank() == 0) {
        if (auto prior = style::fit_posture_prior(*data))
            opt.posture_prior = std::move(prior).value();
        else if (!quiet)
            std::fprintf(stderr, "note: no posture prior stored (%s)\n", prior.error().message.c_str());
    }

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
    if (resume) {
        if (Status st = trainer->check_resumed_context(o.context); !st) return usage_error("train: --" + st.error().str());
    }
    if (resume && o.config_option->count() > 0 && trainer->model().config().to_json() != config->to_json() && !quiet)
        std::fprintf(stderr, "note: --resume continues the checkpoint's configuration '%s'; --config is ignored\n",
                     trainer->model().config().name.c_str());
    trainer->model().set_thread_pool(&pool);
    if (Status st = trainer->model().set_batched_precision(*flow::parse_precision(o.precision)); !st)
        return usage_error("train: --precision " + o.precision + ": " + st.error().str());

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
                            {"allreduce_s", r.allreduce_seconds},
                            {"threads", threads},
                            {"precision", o.precision},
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

void declare_train(CLI::App& app, Options& o) {
    const double inf = std::numeric_limits<double>::infinity();
    app.add_option("--data", o.data_paths, "BVH files or folders, or one features directory")->required();
    add_out(app, o.out, "model.fsm: the trained model (atomic)");
    o.config_option = app.add_option("--config", o.config_name, "compact|wen2021|baseline|lstm|FILE.json")->capture_default_str();
    app.add_option("--context", o.context, "frames of context tau (default: the configuration's, 10)")
        ->check(integer_in(1, kMaxContextFrames));
    o.budget_options = {
        app.add_option("--minutes", o.train.max_minutes, "budget in training minutes (default: 10)")->check(number_in(0, inf, true, true)),
        app.add_option("--epochs", o.train.max_epochs, "budget in epochs")->check(number_in(0, inf, true, true)),
        app.add_option("--steps", o.train.max_steps, "budget in optimiser steps")->check(integer_in(1, std::numeric_limits<int64_t>::max()))};
    app.add_flag("--resume", o.resume, "continue from the checkpoint");
    add_seed(app, o.seed, "seed of the initialisation and sampling");
    add_threads(app, o.threads);
    app.add_option("--precision", o.precision,
                   "the products' arithmetic: fp32, or bf16 (bfloat16 inputs, float32 sums and weights; AVX512_BF16 "
                   "CPUs, wen2021)")
        ->check(CLI::IsMember({"fp32", "bf16"}))
        ->capture_default_str();
    app.add_option("--log", o.log_path, "train.csv: the training curve");
    app.add_option("--checkpoint", o.checkpoint, "PATH (default: OUT.ckpt)");
    app.add_option("--checkpoint-every", o.train.checkpoint_every_s, "seconds between checkpoints; 0: only at the end")
        ->check(number_in(0, inf, false, true))->capture_default_str();
    app.add_option("--batch", o.train.batch, "batch (global under MPI; default: the configuration's)")->check(integer_in(1, 1 << 30));
    app.add_option("--lr", o.train.lr, "learning rate (default: the configuration's)")->check(number_in(0, inf, true, true));
    app.add_option("--warmup", o.train.warmup, "Noam warm-up steps (default: the configuration's)")->check(integer_in(0, 1 << 30));
    app.add_flag("--noam-decay", o.train.noam_decay, "decay as 1/sqrt(step) after the warm-up");
    app.add_option("--eval-every", o.train.eval_every_epochs, "epochs between held-out evaluations; 0: only at the end")
        ->check(number_in(0, inf, false, true))->capture_default_str();
    app.add_option("--features-cache", o.cache, "DIR (default: OUT.features)");
    app.add_option("--test-fraction", o.dataset.test_fraction, "held-out fraction of BVH input")
        ->check(number_in(0, 1, false, true))->capture_default_str();
    app.add_option("--grad-shards", o.train.grad_shards, "fix the gradient's summation order over R shards")
        ->check(integer_in(0, 1 << 20))->capture_default_str();
    app.add_option("--pose-noise-mm", o.pose_noise_mm,
                   "Gaussian noise (mm) on every training pose coordinate (core/train/trainer.h: pose_noise_m)")
        ->check(number_in(0, 100))->capture_default_str();
    add_json(app, o.json, "the final report as one JSON object");
    app.add_flag("--quiet", o.quiet, "no progress on stderr");
}

const Register reg(command<Options>("train", "train a flow model on BVH folders/files or a features directory (Ctrl+C saves a checkpoint)",
                                    declare_train, run_train));

}  // namespace
}  // namespace fs::cli
