// Training a new model from the editor: the CLI's `train` pipeline (core/train:
// load_data's features of a folder, cached next to the model; FlowModel::create;
// Trainer::create or Trainer::resume; Trainer::run) as a BackgroundJob, with what the
// Model panel draws: the phase, the progress bar and the held-out NLL curve.
//
// Cancel sets the trainer's interrupt flag: run() saves the checkpoint (<out>.ckpt) and
// the model so far and returns; a later start with `resume` continues it exactly. A
// cancel while the features are computed (a folder of the Bandai set takes about a
// minute) stops after the clips being read and leaves no features cache behind.
// No GL or ImGui here (tests/gui/training_job_test.cpp).
#pragma once

#include "app/gui/background_job.h"
#include "core/common/error.h"
#include "core/train/progress.h"

#include <memory>
#include <mutex>
#include <string>
#include <vector>

namespace fs::gui {

struct TrainingRequest {
    std::string folder;            // BVH files (searched recursively) or a features directory
    std::string out;               // the model file; checkpoint <out>.ckpt, features cache <out>.features
    std::string config = "compact";   // FlowConfig::named: a name or a JSON file
    int context = 0;               // frames of context tau (train --context); 0: the configuration's
    double minutes = 5;            // training-step time budget (the CLI's --minutes), > 0
    int64_t max_steps = 0;         // > 0: also stop after this many steps (total, as --steps)
    double eval_every_epochs = 0.25;   // held-out NLL cadence (the curve's points)
    double test_fraction = 0.1;    // clips held out for the curve
    int threads = 2;               // feature loading and the model's thread pool
    bool resume = false;           // continue <out>.ckpt instead of starting afresh
    uint64_t seed = 0;
};

// What the worker reports while it runs; the UI copies it under the lock.
struct TrainingSnapshot {
    std::string phase;                 // "computing features", "training", "saving", "done"
    std::string data;                  // "N clips, F frames (K skipped)" once the data is in
    train::ProgressInfo progress;      // last step's figures (fractions of the budget)
    std::vector<float> curve_step;     // held-out NLL curve: step of each evaluation
    std::vector<float> curve_nll;      // nats/dim
    std::vector<float> train_nll;      // training NLL per dim at each evaluation (NaN: none)
};

struct TrainingOutcome {
    std::string model_path;
    std::string checkpoint;
    bool interrupted = false;          // cancelled: the checkpoint resumes it
    long long steps = 0;
    double epochs = 0;
    double heldout_nll_per_dim = 0;    // NaN when never evaluated
    double seconds = 0;                // training-step time of the whole model
};

class TrainingMonitor {
public:
    TrainingSnapshot snapshot() const {
        std::lock_guard<std::mutex> lock(mu_);
        return s_;
    }
    template <class F>
    void update(F&& f) {
        std::lock_guard<std::mutex> lock(mu_);
        f(s_);
    }

private:
    mutable std::mutex mu_;
    TrainingSnapshot s_;
};

// Validates the request (folder exists, out given, budget > 0, config and context known) before any
// thread starts; the caller shows the Error.
Status check_training_request(const TrainingRequest& r);

// The whole job, run on the worker: progress into control.progress and `monitor`,
// stops at control.cancel (keeping the checkpoint).
Result<TrainingOutcome> run_training(const TrainingRequest& r, JobControl& control, TrainingMonitor& monitor);

// Owned by the UI thread: one training at a time (a new start cancels the old one, which
// saves its checkpoint, then starts).
class TrainingJob {
public:
    Status start(const TrainingRequest& r);
    void cancel() { job_.cancel(); }
    std::optional<Result<TrainingOutcome>> poll() { return job_.poll(); }
    bool busy() const { return job_.busy(); }
    float progress() const { return job_.progress(); }
    double elapsed_s() const { return job_.elapsed_s(); }
    // The running (or last) job's snapshot; empty before the first start.
    TrainingSnapshot snapshot() const { return monitor_ ? monitor_->snapshot() : TrainingSnapshot{}; }
    const TrainingRequest& request() const { return request_; }

private:
    TrainingRequest request_;
    std::shared_ptr<TrainingMonitor> monitor_;
    BackgroundJob<TrainingOutcome> job_{BackgroundJob<TrainingOutcome>::Overlap::Queue};
};

}  // namespace fs::gui
