// The training loop: maximum likelihood with Adam on windows drawn from the training
// clips (core/train/sampler.h), held-out NLL every epoch, CSV curve, progress bar,
// atomic checkpoints, exact resume, Ctrl+C, non-finite batch skipping.
//
// Definitions:
//   sample      one window of N frames (compact/baseline N = tau + 1, one predicted
//               frame; wen2021 N = config.train_frames, N - tau predicted frames).
//   epoch       as many steps as it takes to predict, in expectation, every predictable
//               training frame (one with >= tau earlier frames) once:
//               steps_per_epoch = ceil(predictable frames / (batch * (N - tau))).
//               For compact that is one pass-equivalent over the training samples.
//   budgets     --steps / --epochs / --minutes are totals over a run and its resumptions;
//               minutes count time spent in training steps (evaluation, logging and
//               checkpoint writes excluded), as the peer's train.py budget does.
//   step        one Adam update; a skipped batch (non-finite loss or gradient) is not a
//               step, but it consumed random numbers, so resume stays exact.
//
// Exactness: everything a step depends on (parameters, Adam moments and step, the Rng
// state, the counters) is in the checkpoint; training 2N steps equals training N, saving,
// resuming and training N more, bit for bit (at the same thread count). Under data
// parallelism the state is the same on every rank, so a checkpoint resumes at any rank
// count; N ranks match one process to float rounding (the shards' sums are added in a
// different order), not bit for bit.
#pragma once

#include "core/common/error.h"
#include "core/features/dataset.h"
#include "core/flow/flow_model.h"
#include "core/flow/model_file.h"
#include "core/train/adam.h"
#include "core/train/checkpoint.h"
#include "core/train/csv_log.h"
#include "core/train/data_parallel.h"
#include "core/train/evaluate.h"
#include "core/train/lr_schedule.h"
#include "core/train/progress.h"
#include "core/common/rng.h"
#include "core/train/sampler.h"

#include <atomic>
#include <cstdint>
#include <functional>
#include <limits>
#include <memory>
#include <string>
#include <vector>

namespace fs::train {

struct TrainOptions {
    // Budgets: the first one reached stops the run; at least one must be > 0.
    int64_t max_steps = 0;
    double max_epochs = 0;
    double max_minutes = 0;

    uint64_t seed = 0;            // sampling (the model's initialisation takes its own seed)
    // Overrides of the configuration's training defaults (0 or < 0: the config's).
    int batch = 0;
    double lr = 0;
    int warmup = -1;
    bool noam_decay = false;

    double eval_every_epochs = 1;  // held-out NLL cadence; 0 = only at the end
    int eval_batch = 1024;         // windows per nll call during evaluation

    std::string model_out;         // final model (also on interrupt); empty = none
    std::string checkpoint;        // empty = no checkpoints
    double checkpoint_every_s = 300;
    std::string log_csv;           // empty = no CSV
    double log_every_s = 10;       // CSV rows between evaluations
    bool progress = true;          // progress bar and messages on stderr
    int progress_tty = -1;         // -1: isatty(stderr)
    int max_consecutive_bad = 10;  // non-finite batches in a row before giving up
    const std::atomic<bool>* interrupt = nullptr;   // set (e.g. by SIGINT): save and stop
    // Called on the training thread after every step and at the end (whether or not
    // `progress` is on): what the terminal bar shows, for a GUI's bar and held-out curve
    // (a new point whenever test_step changes). Must be quick; run() waits on it.
    std::function<void(const ProgressInfo&)> on_progress;
    // Data-parallel training (core/train/data_parallel.h); null = one process. Every rank
    // runs the same loop on the same data; rank 0 alone writes the model, checkpoints,
    // the CSV and progress. The batch is the global batch, split over the ranks.
    Communicator* comm = nullptr;
    // Gradient shards R (core/train/data_parallel.h, "Reduction order"): 0 = one per rank
    // (1 for one process, which computes the batch in one piece as before); otherwise a
    // multiple of the rank count, fixing the gradient's summation order across rank counts.
    int grad_shards = 0;
    // Gaussian noise of this standard deviation (metres) added to every training pose
    // coordinate, context and predicted frames alike, drawn anew each step (seeded by the
    // run's seed and the step, so a resumed run and any rank count draw the same noise).
    // Why: the canonical poses satisfy exact constraints (bone lengths), and a flow fit to
    // them puts sub-millimetre variances on those directions: 0.25 mm of noise on a real
    // walk cost the 20-minute model (shipped until stop 21) 1.35 nats/dim
    // (bench/results/pose-noise.md). 0 = off.
    double pose_noise_m = 0;
    std::string note;              // stored in the model file's metadata (training_note())
    // Stored in the model file with the weights (core/style/posture_prior.h: the CLI fits
    // it on the training split); empty: none.
    flow::PosturePrior posture_prior;
};

struct TrainReport {
    int64_t steps = 0;
    double epochs = 0;
    double train_seconds = 0;
    double train_nll_per_dim = std::numeric_limits<double>::quiet_NaN();   // mean over the last log interval
    NllResult test;                // last held-out evaluation
    int64_t skipped = 0;
    bool interrupted = false;
    double samples_per_s = 0;      // this run (windows/s)
    double frames_per_s = 0;       // this run (predicted frames/s)
    double allreduce_seconds = 0;  // this run: wall time this rank spent in the gradient all-reduce (0 on one process)
};

struct StepResult {
    bool skipped = false;
    double loss = 0;               // nats per frame (mean over predicted frames)
    double grad_norm = 0;          // before norm clipping
    double lr = 0;
    bool stop = false;             // a rank was interrupted: every rank stops after this step
};

// The model file's note of a training run: "<program> train --config C [--context N]
// --data P...", as the command line and the editor's Model panel start one (context 0:
// the configuration's, left out).
std::string training_note(const std::string& program, const std::string& config, int context,
                          const std::vector<std::string>& data);

class Trainer {
public:
    // `data` (standardized, its stats go into the model file) must outlive the trainer.
    static Result<Trainer> create(flow::FlowModel model, const Dataset& data, const TrainOptions& options);
    // Continues from a checkpoint written by save_checkpoint on the same data.
    static Result<Trainer> resume(const std::string& checkpoint, const Dataset& data, const TrainOptions& options);
    // A resumed run keeps its model's context: an error when `asked` (frames; 0 = any)
    // is another.
    Status check_resumed_context(int asked);

    Trainer(Trainer&&) noexcept;
    Trainer& operator=(Trainer&&) noexcept;
    ~Trainer();

    // One batch: an Adam step, or a skipped batch. Error once max_consecutive_bad
    // batches in a row failed.
    Result<StepResult> step();
    // The budget loop with evaluation, logging, checkpoints, then the final model.
    Result<TrainReport> run();

    NllResult evaluate();   // held-out NLL on the test split (records it in the state)
    Status save_checkpoint(const std::string& path);
    Status save_model(const std::string& path);

    flow::FlowModel& model();
    const TrainState& state() const;
    const Adam& optimizer() const;
    const WindowSampler& sampler() const;
    int64_t steps_per_epoch() const;
    double epoch() const;
    int batch() const;
    double lr_at(int64_t step) const;
    flow::TrainingMeta meta() const;

private:
    struct Impl;
    explicit Trainer(std::unique_ptr<Impl> impl);
    std::unique_ptr<Impl> impl_;
};

}  // namespace fs::train
