// BackgroundJob<T>: one piece of work (a clip load, a model load, a transfer, a training
// run) on its own std::thread, owned and polled by the UI thread, which never waits on it.
//
// start(work) runs `work(control)` on a new thread; the work writes control.progress
// (0..1) and reads control.cancel when it can stop early. poll(), once per frame, hands
// out the newest run's Result exactly once when it has finished. A newer start()
// supersedes the older run: its cancel flag is set and its result is dropped, in one of
// two ways (Overlap):
//   Retire  the new run starts at once; the old one finishes on its own thread and is
//           joined by a later poll() once done (loads: each run owns its inputs).
//   Queue   the new run waits until the old one has stopped, then starts (transfers:
//           one FlowModel must not be used by two threads at a time). Only the newest
//           queued start is kept.
// The destructor cancels every run and joins it: a work function must return soon after
// control.cancel is set, or be bounded (a parse is bounded by its file's size).
// An exception escaping the work becomes an Error naming the run's label.
#pragma once

#include "core/common/error.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <exception>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <thread>
#include <utility>
#include <vector>

namespace fs::gui {

// What a running job shares with the UI thread.
struct JobControl {
    std::atomic<float> progress{0.0f};   // 0..1, written by the work
    std::atomic<bool> cancel{false};     // set by the UI thread, read by the work
};

template <class T>
class BackgroundJob {
public:
    using Work = std::function<Result<T>(JobControl&)>;
    enum class Overlap { Retire, Queue };

    explicit BackgroundJob(Overlap overlap = Overlap::Retire) : overlap_(overlap) {}
    BackgroundJob(const BackgroundJob&) = delete;
    BackgroundJob& operator=(const BackgroundJob&) = delete;
    ~BackgroundJob() {
        queued_.reset();
        if (current_) current_->control.cancel.store(true);
        for (auto& r : retired_) r->control.cancel.store(true);
        // Run destructors join.
    }

    // `label` names the run in the UI and in an exception's Error (a path, a clip name).
    void start(Work work, std::string label = {}) {
        if (current_ && overlap_ == Overlap::Queue) {
            current_->control.cancel.store(true);
            queued_.emplace(Queued{std::move(work), std::move(label)});
            return;
        }
        if (current_) {
            current_->control.cancel.store(true);
            retired_.push_back(std::move(current_));
        }
        launch(std::move(work), std::move(label));
    }

    // Cancels the running work and drops a queued start; poll() still hands out what the
    // running work returns (a cancelled Error, usually).
    void cancel() {
        queued_.reset();
        if (current_) current_->control.cancel.store(true);
    }

    // The newest run's result once it has finished (once); nullopt otherwise. Never blocks:
    // threads are joined only after they have set `done`.
    std::optional<Result<T>> poll() {
        std::erase_if(retired_, [](const std::unique_ptr<Run>& r) { return r->done.load(std::memory_order_acquire); });
        if (!current_ || !current_->done.load(std::memory_order_acquire)) return std::nullopt;
        std::unique_ptr<Run> finished = std::move(current_);
        finished->thread.join();
        if (queued_) {   // superseded: its result is stale either way
            Queued next = std::move(*queued_);
            queued_.reset();
            launch(std::move(next.work), std::move(next.label));
            return std::nullopt;
        }
        return std::move(finished->result);
    }

    bool busy() const { return current_ != nullptr || queued_.has_value(); }   // running or queued
    bool running() const { return current_ != nullptr; }
    float progress() const { return current_ ? current_->control.progress.load(std::memory_order_relaxed) : 0.0f; }
    double elapsed_s() const {
        return current_ ? std::chrono::duration<double>(std::chrono::steady_clock::now() - current_->start).count() : 0.0;
    }
    // The running run's label (or the queued one's, which is what the user asked for last).
    const std::string& label() const {
        static const std::string none;
        return queued_ ? queued_->label : current_ ? current_->label : none;
    }
    size_t retired() const { return retired_.size(); }   // superseded runs still finishing

private:
    struct Run {
        JobControl control;
        std::string label;
        std::chrono::steady_clock::time_point start = std::chrono::steady_clock::now();
        std::atomic<bool> done{false};
        std::optional<Result<T>> result;
        std::thread thread;   // started last, after the members it uses exist
        ~Run() {
            control.cancel.store(true);
            if (thread.joinable()) thread.join();
        }
    };
    struct Queued {
        Work work;
        std::string label;
    };

    void launch(Work work, std::string label) {
        auto run = std::make_unique<Run>();
        run->label = std::move(label);
        Run* r = run.get();
        r->thread = std::thread([r, work = std::move(work)] {
            // Core reports errors as values; an exception here can only be a failed
            // allocation (a huge file), which must still not take the editor down.
            try {
                r->result.emplace(work(r->control));
            } catch (const std::exception& e) {
                r->result.emplace(file_error(r->label, std::string("failed: ") + e.what()));
            }
            r->done.store(true, std::memory_order_release);
        });
        current_ = std::move(run);
    }

    Overlap overlap_;
    std::unique_ptr<Run> current_;
    std::vector<std::unique_ptr<Run>> retired_;
    std::optional<Queued> queued_;
};

}  // namespace fs::gui
