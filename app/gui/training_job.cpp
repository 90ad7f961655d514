#include "app/gui/training_job.h"

#include "core/common/thread_pool.h"
#include "core/features/dataset.h"
#include "core/flow/flow_config.h"
#include "core/flow/flow_model.h"
#include "core/train/data_source.h"
#include "core/train/trainer.h"

#include <atomic>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <system_error>

namespace fs::gui {

Status check_training_request(const TrainingRequest& r) {
    std::error_code ec;
    if (r.folder.empty()) return make_error("training needs a folder of BVH clips (or a features directory)");
    if (!std::filesystem::exists(r.folder, ec)) return file_error(r.folder, "no such folder");
    if (r.out.empty()) return make_error("training needs a model file to write (e.g. my_model.fsm)");
    if (!(r.minutes > 0) || !std::isfinite(r.minutes)) return make_error("the training budget must be a positive number of minutes");
    if (r.max_steps < 0) return make_error("the step budget must be >= 0");
    if (!(r.eval_every_epochs > 0)) return make_error("the held-out evaluation cadence must be > 0 epochs");
    if (!(r.test_fraction > 0 && r.test_fraction < 1)) return make_error("the held-out fraction must be in (0, 1): the curve needs held-out clips");
    if (r.resume && !std::filesystem::exists(r.out + ".ckpt", ec)) return file_error(r.out + ".ckpt", "no checkpoint to resume from");
    if (auto c = flow::FlowConfig::named(r.config, r.context); !c) return c.error();
    return ok_status();
}

Result<TrainingOutcome> run_training(const TrainingRequest& r, JobControl& control, TrainingMonitor& monitor) {
    if (Status st = check_training_request(r); !st) return st.error();
    monitor.update([](TrainingSnapshot& s) { s.phase = "computing features"; });

    // Data: the same call as `flowstyle-cli train --data FOLDER --out OUT`.
    DatasetOptions dopt;
    dopt.threads = std::max(r.threads, 1);
    dopt.test_fraction = r.test_fraction;
    // A cancel while features are computed skips the remaining files (the default loader
    // otherwise); the half-built cache is then removed, so no later run reads it.
    std::atomic<bool> stopped{false};
    dopt.loader = [&](const std::string& path) -> Result<CanonicalMotion> {
        if (control.cancel.load()) {
            stopped = true;
            return cancelled_error();
        }
        return load_canonical(path);
    };
    train::DataSourceInfo info;
    const std::string cache = r.out + ".features";
    auto data = train::load_data({r.folder}, cache, dopt, &info);
    if (stopped.load()) {
        std::error_code ec;
        std::filesystem::remove_all(cache, ec);
        return cancelled_error();
    }
    if (!data) return data.error();
    {
        char line[160];
        std::snprintf(line, sizeof(line), "%d clips, %lld frames, %zu skipped%s", data->num_clips(),
                      static_cast<long long>(data->num_frames()), data->skipped.size(),
                      info.from_features_dir ? " (features directory)" : info.cache_hit ? " (cached features)" : "");
        monitor.update([&](TrainingSnapshot& s) { s.data = line; });
    }
    if (control.cancel.load()) return cancelled_error();

    train::TrainOptions opt;
    opt.max_minutes = r.minutes;
    opt.max_steps = r.max_steps;
    opt.seed = r.seed;
    opt.eval_every_epochs = r.eval_every_epochs;
    opt.model_out = r.out;
    opt.checkpoint = r.out + ".ckpt";
    opt.checkpoint_every_s = 60;
    opt.progress = false;   // the panel shows it; the terminal stays quiet
    opt.interrupt = &control.cancel;
    opt.note = train::training_note("flowstyle (editor)", r.config, r.context, {r.folder});
    opt.on_progress = [&](const train::ProgressInfo& p) {
        control.progress.store(static_cast<float>(std::clamp(p.fraction, 0.0, 1.0)), std::memory_order_relaxed);
        monitor.update([&](TrainingSnapshot& s) {
            s.progress = p;
            if (p.test_step >= 0 && std::isfinite(p.test_nll) &&
                (s.curve_step.empty() || s.curve_step.back() != static_cast<float>(p.test_step))) {
                s.curve_step.push_back(static_cast<float>(p.test_step));
                s.curve_nll.push_back(static_cast<float>(p.test_nll));
                s.train_nll.push_back(static_cast<float>(p.train_nll));
            }
        });
    };

    auto config = flow::FlowConfig::named(r.config, r.context);
    if (!config) return config.error();
    ThreadPool pool(std::max(r.threads, 1));
    Result<train::Trainer> trainer = [&]() -> Result<train::Trainer> {
        if (r.resume) return train::Trainer::resume(opt.checkpoint, *data, opt);
        auto model = flow::FlowModel::create(*config, r.seed);
        if (!model) return model.error();
        return train::Trainer::create(std::move(model).value(), *data, opt);
    }();
    if (!trainer) return trainer.error();
    if (r.resume) {
        if (Status st = trainer->check_resumed_context(r.context); !st) return st.error();
    }
    trainer->model().set_thread_pool(&pool);
    monitor.update([](TrainingSnapshot& s) { s.phase = "training"; });
    auto report = trainer->run();
    if (!report) return report.error();
    monitor.update([&](TrainingSnapshot& s) { s.phase = report->interrupted ? "cancelled (checkpoint kept)" : "done"; });

    TrainingOutcome out;
    out.model_path = r.out;
    out.checkpoint = opt.checkpoint;
    out.interrupted = report->interrupted;
    out.steps = report->steps;
    out.epochs = report->epochs;
    out.heldout_nll_per_dim = report->test.nll_per_dim;
    out.seconds = report->train_seconds;
    return out;
}

Status TrainingJob::start(const TrainingRequest& r) {
    if (Status st = check_training_request(r); !st) return st;
    request_ = r;
    // Each run reports into its own monitor, so a queued run starts with an empty curve.
    auto monitor = std::make_shared<TrainingMonitor>();
    monitor_ = monitor;
    job_.start([r, monitor](JobControl& control) { return run_training(r, control, *monitor); }, r.out);
    return ok_status();
}

}  // namespace fs::gui
