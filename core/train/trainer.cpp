#include "core/train/trainer.h"

#include "core/train/data_fingerprint.h"
#include "core/train/progress.h"

#include <chrono>
#include <cmath>
#include <cstdio>

namespace fs::train {

namespace {

double now_s() {
    return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

std::string fmt(const char* f, double v) {
    char b[64];
    std::snprintf(b, sizeof b, f, v);
    return b;
}

}  // namespace

struct Trainer::Impl {
    flow::FlowModel model;
    const Dataset* data = nullptr;
    TrainOptions opt;
    Standardization stats;
    Adam adam;
    LrSchedule schedule;
    WindowSampler sampler;
    std::vector<ClipRange> test_clips;
    Rng rng;
    TrainState state;
    int64_t steps_per_epoch = 1;
    BatchBuffer buf;
    std::vector<int64_t> starts, shard;   // the global batch's window starts, this rank's part
    std::vector<float> flat_grad;         // all-reduce workspace
    double allreduce_s = 0;               // wall time in the gradient all-reduces, this process's life
    std::vector<float> noise;             // the global batch's pose noise (pose_noise_m), standardized units
    std::unique_ptr<Progress> progress;

    explicit Impl(flow::FlowModel m) : model(std::move(m)) {}
    Status prepare(const Dataset& data, const TrainOptions& options, int batch);

    int tau() const { return model.context(); }
    int rank() const { return opt.comm ? opt.comm->rank() : 0; }
    int ranks() const { return opt.comm ? opt.comm->size() : 1; }
    int frames() const { return sampler.length(); }
    // Time in training steps; with several ranks the mean over them, so a --minutes budget
    // ends on every rank at the same step.
    void add_step_time(double t0) {
        double dt = now_s() - t0;
        if (ranks() > 1) {
            opt.comm->allreduce_sum(&dt, 1);
            dt /= ranks();
        }
        state.train_seconds += dt;
    }
    void say(const std::string& text) {
        if (!opt.progress) return;
        if (progress)
            progress->message(text);
        else
            std::fprintf(stderr, "%s\n", text.c_str());
    }
};

Trainer::Trainer(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
Trainer::Trainer(Trainer&&) noexcept = default;
Trainer& Trainer::operator=(Trainer&&) noexcept = default;
Trainer::~Trainer() = default;

// Sets up everything but the state: sampler, schedule, epoch length, test clips.
Status Trainer::Impl::prepare(const Dataset& data, const TrainOptions& opt, int batch) {
    Impl& t = *this;
    t.data = &data;
    t.opt = opt;
    const flow::FlowConfig& cfg = t.model.config();
    if (data.num_clips() == 0 || data.num_frames() == 0) return make_error("the training data holds no clips");
    if (static_cast<int64_t>(data.poses.size()) != data.num_frames() * kPoseDim)
        return make_error("the training data's poses and controls have different frame counts");
    if (data.split.size() != static_cast<size_t>(data.num_clips()))
        return make_error("the training data's split does not have one entry per clip");
    t.stats = data.stats;
    if (auto st = t.stats.validate("training data"); !st) return st.error();

    const int n = cfg.frames_per_sample(), tau = t.tau();
    if (n <= tau)
        return make_error("config.train_frames (" + std::to_string(n) + ") must exceed the context (" +
                          std::to_string(tau) + ")");
    t.sampler = WindowSampler(clips_of_split(data.clip_starts, data.num_frames(), data.split, 0), n);
    if (t.sampler.num_windows() == 0)
        return make_error("no training clip has the " + std::to_string(n) + " frames one training sample needs (" +
                          std::to_string(t.sampler.num_clips()) + " training clips)");
    t.test_clips = clips_of_split(data.clip_starts, data.num_frames(), data.split, 1);
    if (batch <= 0) return make_error("batch size must be positive");
    const int ranks = opt.comm ? opt.comm->size() : 1;
    if (opt.grad_shards < 0 || (opt.grad_shards > 0 && opt.grad_shards % ranks != 0))
        return make_error("gradient shards (" + std::to_string(opt.grad_shards) + ") must be a multiple of the " +
                          std::to_string(ranks) + " ranks");

    int64_t predictable = 0;
    for (int c = 0; c < data.num_clips(); ++c)
        if (data.split[static_cast<size_t>(c)] == 0)
            predictable += std::max<int64_t>(0, data.clip_end(c) - data.clip_starts[static_cast<size_t>(c)] - tau);
    const int64_t per_step = static_cast<int64_t>(batch) * (n - tau);
    t.steps_per_epoch = std::max<int64_t>(1, (predictable + per_step - 1) / per_step);

    t.schedule.base = opt.lr > 0 ? opt.lr : cfg.lr;
    t.schedule.warmup = opt.warmup >= 0 ? opt.warmup : cfg.warmup_steps;
    t.schedule.decay = opt.noam_decay;
    if (opt.comm && opt.comm->rank() != 0) {   // one voice: rank 0 writes files, logs and progress
        t.opt.progress = false;
        t.opt.model_out.clear();
        t.opt.checkpoint.clear();
        t.opt.log_csv.clear();
    }
    if (t.opt.progress) t.progress = std::make_unique<Progress>(stderr, opt.progress_tty);
    return ok_status();
}

Result<Trainer> Trainer::create(flow::FlowModel model, const Dataset& data, const TrainOptions& options) {
    auto impl = std::make_unique<Impl>(std::move(model));
    const int batch = options.batch > 0 ? options.batch : impl->model.config().batch;
    if (auto st = impl->prepare(data, options, batch); !st) return st.error();
    impl->adam = Adam(impl->model.parameters());
    impl->rng.reseed(options.seed);
    impl->state.seed = options.seed;
    impl->state.batch = batch;
    impl->state.rng = impl->rng.state();
    impl->state.actnorm_initialized = false;
    impl->state.data_fingerprint = data_fingerprint(data);
    return Trainer(std::move(impl));
}

Result<Trainer> Trainer::resume(const std::string& path, const Dataset& data, const TrainOptions& options) {
    auto ckpt = load_checkpoint(path);
    if (!ckpt) return ckpt.error();
    const uint64_t fp = data_fingerprint(data);
    if (ckpt->state.data_fingerprint != fp)
        return file_error(path, "the checkpoint was trained on different data (features, split or statistics differ); "
                                "resume with the same --data");
    auto loaded = flow::model_from_contents(ckpt->model, path);
    if (!loaded) return loaded.error();
    auto impl = std::make_unique<Impl>(std::move(loaded->model));
    if (auto st = impl->prepare(data, options, ckpt->state.batch); !st) return st.error();
    impl->adam = Adam(impl->model.parameters());
    if (auto st = restore_adam(ckpt->adam, impl->adam, path); !st) return st.error();
    impl->state = ckpt->state;
    impl->rng.set_state(impl->state.rng);
    return Trainer(std::move(impl));
}

std::string training_note(const std::string& program, const std::string& config, int context,
                          const std::vector<std::string>& data) {
    std::string note = program + " train --config " + config;
    if (context > 0) note += " --context " + std::to_string(context);
    note += " --data";
    for (const std::string& p : data) note += " " + p;
    return note;
}

Status Trainer::check_resumed_context(int asked) {
    const int own = model().context();
    if (asked == 0 || asked == own) return ok_status();
    return make_error("context " + std::to_string(asked) + " differs from the checkpoint's context (" + std::to_string(own) +
                      " frames); a resumed run keeps its model's");
}

flow::FlowModel& Trainer::model() { return impl_->model; }
const TrainState& Trainer::state() const { return impl_->state; }
const Adam& Trainer::optimizer() const { return impl_->adam; }
const WindowSampler& Trainer::sampler() const { return impl_->sampler; }
int64_t Trainer::steps_per_epoch() const { return impl_->steps_per_epoch; }
double Trainer::epoch() const {
    return static_cast<double>(impl_->state.step) / static_cast<double>(impl_->steps_per_epoch);
}
int Trainer::batch() const { return impl_->state.batch; }
double Trainer::lr_at(int64_t step) const { return impl_->schedule.at(step); }

flow::TrainingMeta Trainer::meta() const {
    flow::TrainingMeta m;
    m.steps = impl_->state.step;
    m.epochs = epoch();
    m.heldout_nll_per_dim = impl_->state.last_test_nll;
    m.heldout_frames = impl_->state.last_test_frames;
    m.seed = impl_->state.seed;
    m.train_seconds = impl_->state.train_seconds;
    m.note = impl_->opt.note;
    return m;
}

Result<StepResult> Trainer::step() {
    Impl& t = *impl_;
    const double t0 = now_s();
    t.sampler.draw(t.rng, t.state.batch, t.starts);
    t.state.rng = t.rng.state();
    ++t.state.batches;
    // Pose noise for the whole global batch, from (seed, step) alone: every shard and rank
    // adds the slice of its own windows, and a resumed run draws what it would have.
    const size_t window_values = static_cast<size_t>(t.frames()) * kPoseDim;
    if (t.opt.pose_noise_m > 0) {
        t.noise.resize(static_cast<size_t>(t.state.batch) * window_values);
        Rng noise_rng(t.state.seed * 0x9E3779B97F4A7C15ull + static_cast<uint64_t>(t.state.step) + 1);
        for (size_t i = 0; i < t.noise.size(); ++i)
            t.noise[i] = static_cast<float>(t.opt.pose_noise_m * noise_rng.normal()) / t.stats.pose_std[i % kPoseDim];
    }
    // wen2021: this step's windows start at one absolute position, drawn like the noise
    // from (seed, step) alone, so every shard and rank uses the same (FlowConfig::positions).
    const flow::FlowConfig& cfg = t.model.config();
    int64_t first_position = 0;
    if (cfg.causal_sequences() && cfg.positions > 0) {
        const int predicted = t.frames() - t.tau();
        Rng position_rng(t.state.seed * 0xD1B54A32D192ED03ull + static_cast<uint64_t>(t.state.step) + 1);
        first_position = static_cast<int64_t>(position_rng.below(static_cast<uint64_t>(cfg.positions - predicted + 1)));
    }
    auto gather = [&](const std::vector<int64_t>& starts, size_t first_window) {
        t.buf.gather(t.data->poses.data(), t.data->controls.data(), starts, t.frames());
        if (t.opt.pose_noise_m > 0) {
            const float* n = t.noise.data() + first_window * window_values;
            float* p = t.buf.poses.data();
            for (size_t i = 0; i < starts.size() * window_values; ++i) p[i] += n[i];
        }
        return flow::WindowBatch{t.buf.batch, t.buf.frames, t.buf.poses.data(), t.buf.controls.data(), first_position};
    };

    StepResult r;
    r.lr = t.schedule.at(t.state.step + 1);
    std::string bad;
    if (!t.state.actnorm_initialized) {
        // On the whole global batch, on every rank: the same statistics everywhere.
        const flow::WindowBatch all = gather(t.starts, 0);
        if (t.model.initialized()) {
            t.state.actnorm_initialized = true;
        } else if (!t.buf.finite()) {
            bad = "the ActNorm initialisation batch holds non-finite features";
        } else if (Status st = t.model.data_init(all); !st) {
            return st.error();
        } else {
            t.state.actnorm_initialized = true;
        }
    }
    if (bad.empty()) {
        t.model.zero_grad();
        const int shards = t.opt.grad_shards > 0 ? t.opt.grad_shards : t.ranks();
        if (shards == 1) {
            r.loss = t.model.nll(gather(t.starts, 0), true);
        } else {
            // This rank's shards, each one's mean loss and gradient weighted by its share of
            // the batch, summed in shard order, then over the ranks: the global batch's mean
            // (every sample predicts the same number of frames).
            const auto params = t.model.parameters();
            t.flat_grad.assign(gradient_count(params), 0.0f);
            double reduced[2] = {0.0, t.opt.interrupt && t.opt.interrupt->load() ? 1.0 : 0.0};
            const int per_rank = shards / t.ranks();
            for (int s = t.rank() * per_rank; s < (t.rank() + 1) * per_rank; ++s) {
                const auto [lo, hi] = shard_of(t.state.batch, s, shards);
                if (hi == lo) continue;
                t.shard.assign(t.starts.begin() + lo, t.starts.begin() + hi);
                const double weight = static_cast<double>(hi - lo) / t.state.batch;
                t.model.zero_grad();
                reduced[0] += weight * t.model.nll(gather(t.shard, static_cast<size_t>(lo)), true);
                accumulate_gradients(params, weight, t.flat_grad);
            }
            if (t.ranks() > 1) {
                const auto r0 = std::chrono::steady_clock::now();
                t.opt.comm->allreduce_sum(t.flat_grad.data(), t.flat_grad.size());
                t.opt.comm->allreduce_sum(reduced, 2);
                t.allreduce_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - r0).count();
            }
            set_gradients(params, t.flat_grad);
            r.loss = reduced[0];
            r.stop = reduced[1] > 0;
        }
        if (!std::isfinite(r.loss)) {
            bad = "non-finite loss (" + fmt("%g", r.loss) + ")";
        } else {
            const auto params = t.model.parameters();
            r.grad_norm = clip_gradients(params, cfg.clip_value, cfg.clip_norm, t.model.thread_pool());
            if (!std::isfinite(r.grad_norm)) bad = "non-finite gradient (norm " + fmt("%g", r.grad_norm) + ")";
        }
    }
    if (!bad.empty()) {
        t.model.zero_grad();
        r.skipped = true;
        ++t.state.skipped;
        ++t.state.consecutive_bad;
        t.add_step_time(t0);
        t.say("step " + std::to_string(t.state.step + 1) + ": " + bad + "; batch skipped (" +
              std::to_string(t.state.consecutive_bad) + " in a row, " + std::to_string(t.state.skipped) + " in all)");
        if (t.state.consecutive_bad >= t.opt.max_consecutive_bad)
            return make_error("training stopped: " + std::to_string(t.state.consecutive_bad) +
                              " consecutive batches had a non-finite loss or gradient (at step " +
                              std::to_string(t.state.step + 1) + "); no model was written");
        return r;
    }
    t.adam.step(r.lr, t.model.thread_pool());
    t.model.parameters_changed();
    ++t.state.step;
    t.state.consecutive_bad = 0;
    t.add_step_time(t0);
    return r;
}

NllResult Trainer::evaluate() {
    Impl& t = *impl_;
    NllResult r = mean_nll_per_dim(t.model, t.data->poses.data(), t.data->controls.data(), t.test_clips, t.opt.eval_batch);
    t.state.last_eval_step = t.state.step;
    t.state.last_test_nll = r.nll_per_dim;
    t.state.last_test_frames = r.frames;
    return r;
}

Status Trainer::save_checkpoint(const std::string& path) {
    return fs::train::save_checkpoint(path, impl_->model, impl_->stats, meta(), impl_->state, impl_->adam);
}

Status Trainer::save_model(const std::string& path) {
    return flow::save_model(path, impl_->model, impl_->stats, meta(), impl_->opt.posture_prior);
}

Result<TrainReport> Trainer::run() {
    Impl& t = *impl_;
    const TrainOptions& o = t.opt;
    if (o.max_steps <= 0 && o.max_epochs <= 0 && o.max_minutes <= 0)
        return make_error("no training budget: give a number of steps, epochs or minutes");
    const int64_t per_sample_frames = t.frames() - t.tau();
    const int64_t eval_every =
        o.eval_every_epochs > 0
            ? std::max<int64_t>(1, std::llround(o.eval_every_epochs * static_cast<double>(t.steps_per_epoch)))
            : 0;
    auto budget_done = [&] {
        return (o.max_steps > 0 && t.state.step >= o.max_steps) || (o.max_epochs > 0 && epoch() >= o.max_epochs) ||
               (o.max_minutes > 0 && t.state.train_seconds >= 60.0 * o.max_minutes);
    };

    CsvLog csv(o.log_csv);
    if (auto st = csv.load_existing(t.state.step); !st) return st.error();

    t.say("training '" + t.model.config().name + "' (" + std::to_string(t.model.num_trainable()) + " parameters): " +
          std::to_string(t.sampler.num_windows()) + " training windows of " + std::to_string(t.frames()) +
          " frames in " + std::to_string(t.sampler.usable_clips()) + " clips, " + std::to_string(t.test_clips.size()) +
          " held-out clips; batch " + std::to_string(t.state.batch) + ", " + std::to_string(t.steps_per_epoch) +
          " steps per epoch" + (t.state.step > 0 ? "; resuming at step " + std::to_string(t.state.step) : ""));

    TrainReport rep;
    const int64_t start_step = t.state.step;
    const double start_train_s = t.state.train_seconds;
    const double start_allreduce_s = t.allreduce_s;
    double last_ckpt = now_s(), last_row = now_s();
    double acc_loss = 0, acc_norm = 0;
    int64_t acc_n = 0, row_step = t.state.step;
    double row_train_s = t.state.train_seconds;
    double last_train_nll = std::numeric_limits<double>::quiet_NaN();
    double last_lr = t.schedule.at(t.state.step + 1);

    auto write_row = [&](double test_nll) -> Status {
        CsvRow row;
        row.step = t.state.step;
        row.epoch = epoch();
        row.elapsed_s = t.state.train_seconds;
        if (acc_n > 0) {
            last_train_nll = acc_loss / static_cast<double>(acc_n) / kPoseDim;
            row.grad_norm = acc_norm / static_cast<double>(acc_n);
        }
        row.train_nll_per_dim = acc_n > 0 ? last_train_nll : std::numeric_limits<double>::quiet_NaN();
        row.test_nll_per_dim = test_nll;
        row.lr = last_lr;
        const double dt = t.state.train_seconds - row_train_s;
        if (dt > 0) row.samples_per_s = static_cast<double>(t.state.step - row_step) * t.state.batch / dt;
        acc_loss = acc_norm = 0;
        acc_n = 0;
        row_step = t.state.step;
        row_train_s = t.state.train_seconds;
        last_row = now_s();
        return csv.append(row);
    };
    // `bar` false: only the on_progress observer (after the bar has finished).
    auto progress = [&](bool force, bool bar = true) {
        if (!(t.progress && bar) && !o.on_progress) return;
        ProgressInfo p;
        p.step = t.state.step;
        p.epoch = epoch();
        const double run_s = t.state.train_seconds - start_train_s;
        const double steps_per_s = run_s > 0 ? static_cast<double>(t.state.step - start_step) / run_s : 0;
        p.samples_per_s = steps_per_s * t.state.batch;
        p.train_nll = acc_n > 0 ? acc_loss / static_cast<double>(acc_n) / kPoseDim : last_train_nll;
        p.test_nll = t.state.last_test_nll;
        p.test_step = t.state.last_eval_step;
        double frac = 0, eta = -1;
        auto take = [&](double f, double e) {
            frac = std::max(frac, f);
            if (e >= 0) eta = eta < 0 ? e : std::min(eta, e);
        };
        if (o.max_steps > 0) {
            const double left = static_cast<double>(o.max_steps - t.state.step);
            take(static_cast<double>(t.state.step) / static_cast<double>(o.max_steps), steps_per_s > 0 ? left / steps_per_s : -1);
        }
        if (o.max_epochs > 0) {
            const double total = o.max_epochs * static_cast<double>(t.steps_per_epoch);
            take(static_cast<double>(t.state.step) / total,
                 steps_per_s > 0 ? (total - static_cast<double>(t.state.step)) / steps_per_s : -1);
        }
        if (o.max_minutes > 0) take(t.state.train_seconds / (60 * o.max_minutes), std::max(0.0, 60 * o.max_minutes - t.state.train_seconds));
        p.fraction = frac;
        p.eta_s = eta;
        if (t.progress && bar) t.progress->update(p, force);
        if (o.on_progress) o.on_progress(p);
    };
    auto eval_and_log = [&]() -> Status {
        const double e0 = now_s();
        NllResult r = evaluate();
        if (r.frames > 0)
            t.say("step " + std::to_string(t.state.step) + " (epoch " + fmt("%.2f", epoch()) + "): held-out NLL " +
                  fmt("%.5f", r.nll_per_dim) + " nats/dim over " + std::to_string(r.frames) + " frames (" +
                  fmt("%.1f", now_s() - e0) + " s)");
        return write_row(r.nll_per_dim);
    };

    while (!budget_done()) {
        if (t.ranks() == 1 && o.interrupt && o.interrupt->load()) {   // several ranks agree inside step()
            rep.interrupted = true;
            break;
        }
        auto r = step();
        if (!r) {
            if (t.progress) t.progress->finish();
            return r.error();
        }
        if (r->stop) rep.interrupted = true;   // after this step, on every rank alike
        if (!r->skipped) {
            acc_loss += r->loss;
            acc_norm += r->grad_norm;
            ++acc_n;
            last_lr = r->lr;
        }
        if (eval_every > 0 && !r->skipped && t.state.step % eval_every == 0) {
            if (auto st = eval_and_log(); !st) return st.error();
        } else if (o.log_every_s > 0 && now_s() - last_row >= o.log_every_s) {
            if (auto st = write_row(std::numeric_limits<double>::quiet_NaN()); !st) return st.error();
        }
        if (!o.checkpoint.empty() && o.checkpoint_every_s > 0 && now_s() - last_ckpt >= o.checkpoint_every_s) {
            if (auto st = save_checkpoint(o.checkpoint); !st) return st.error();
            last_ckpt = now_s();
        }
        progress(false);
        if (rep.interrupted) break;
    }
    progress(true);
    if (t.progress) t.progress->finish();

    if (!rep.interrupted && t.state.last_eval_step != t.state.step) {
        if (auto st = eval_and_log(); !st) return st.error();
        progress(true, false);   // the final held-out point, for the observer
    } else if (acc_n > 0) {
        if (auto st = write_row(std::numeric_limits<double>::quiet_NaN()); !st) return st.error();
    }
    if (!o.checkpoint.empty())
        if (auto st = save_checkpoint(o.checkpoint); !st) return st.error();
    if (!o.model_out.empty())
        if (auto st = save_model(o.model_out); !st) return st.error();
    if (rep.interrupted)
        t.say("interrupted at step " + std::to_string(t.state.step) +
              (o.checkpoint.empty() ? std::string() : "; checkpoint saved to " + o.checkpoint + " (continue with --resume)"));

    rep.steps = t.state.step;
    rep.epochs = epoch();
    rep.train_seconds = t.state.train_seconds;
    rep.train_nll_per_dim = last_train_nll;
    rep.test = NllResult{t.state.last_test_nll, t.state.last_test_frames, static_cast<int>(t.test_clips.size())};
    rep.skipped = t.state.skipped;
    const double run_s = t.state.train_seconds - start_train_s;
    if (run_s > 0) {
        rep.samples_per_s = static_cast<double>(t.state.step - start_step) * t.state.batch / run_s;
        rep.frames_per_s = rep.samples_per_s * static_cast<double>(per_sample_frames);
        rep.allreduce_seconds = t.allreduce_s - start_allreduce_s;
    }
    return rep;
}

}  // namespace fs::train
