#include "core/common/thread_pool.h"

#include <algorithm>

#if defined(__x86_64__) || defined(__i386__)
#include <immintrin.h>
#define FS_CPU_RELAX() _mm_pause()
#else
#define FS_CPU_RELAX() ((void)0)
#endif

namespace fs {
namespace {
constexpr int kSpinIterations = 1 << 14;   // ~50 us of pause instructions
}

ThreadPool::ThreadPool(int threads) : threads_(std::max(1, threads)) {
    for (int i = 1; i < threads_; ++i) workers_.emplace_back([this, i] { worker(i); });
}

ThreadPool::~ThreadPool() {
    {
        std::lock_guard<std::mutex> lock(mutex_);
        stop_.store(true);
    }
    wake_.notify_all();
    for (auto& t : workers_) t.join();
}

std::pair<int64_t, int64_t> ThreadPool::chunk(int64_t n, int parts, int i) {
    parts = std::max(1, parts);
    const int64_t base = n / parts, rest = n % parts;
    const int64_t begin = i * base + std::min<int64_t>(i, rest);
    return {begin, begin + base + (i < rest ? 1 : 0)};
}

void ThreadPool::worker(int id) {
    uint64_t seen = 0;
    for (;;) {
        for (int i = 0; i < kSpinIterations && generation_.load(std::memory_order_acquire) == seen &&
                        !stop_.load(std::memory_order_relaxed);
             ++i)
            FS_CPU_RELAX();
        if (generation_.load(std::memory_order_acquire) == seen) {
            std::unique_lock<std::mutex> lock(mutex_);
            wake_.wait(lock, [&] { return stop_.load() || generation_.load() != seen; });
        }
        if (stop_.load()) return;
        seen = generation_.load(std::memory_order_acquire);
        const std::function<void(int)>* job = job_;
        const int tasks = tasks_;
        for (int t = id; t < tasks; t += threads_) (*job)(t);
        if (pending_.fetch_sub(1, std::memory_order_acq_rel) == 1) {
            std::lock_guard<std::mutex> lock(mutex_);   // pairs with the caller's wait
            done_.notify_one();
        }
    }
}

void ThreadPool::run(int tasks, const std::function<void(int)>& fn) {
    if (tasks <= 0) return;
    bool inline_only = threads_ == 1 || tasks == 1;
    if (!inline_only) {
        std::lock_guard<std::mutex> lock(mutex_);
        if (busy_) inline_only = true;   // nested call: run serially
        else busy_ = true;
    }
    if (inline_only) {
        for (int t = 0; t < tasks; ++t) fn(t);
        return;
    }
    dispatch(tasks, fn);
}

bool ThreadPool::run_team(int tasks, const std::function<void(int)>& fn) {
    if (tasks <= 0 || tasks > threads_) return false;
    if (tasks == 1) {
        fn(0);
        return true;
    }
    {
        std::lock_guard<std::mutex> lock(mutex_);
        if (busy_) return false;
        busy_ = true;
    }
    dispatch(tasks, fn);
    return true;
}

// With busy_ set by the caller: hands fn to the workers, runs the caller's share, waits.
void ThreadPool::dispatch(int tasks, const std::function<void(int)>& fn) {
    {
        std::lock_guard<std::mutex> lock(mutex_);
        job_ = &fn;
        tasks_ = tasks;
        pending_.store(threads_ - 1, std::memory_order_relaxed);
        generation_.fetch_add(1, std::memory_order_release);
    }
    wake_.notify_all();
    for (int t = 0; t < tasks; t += threads_) fn(t);
    for (int i = 0; i < kSpinIterations && pending_.load(std::memory_order_acquire) != 0; ++i) FS_CPU_RELAX();
    std::unique_lock<std::mutex> lock(mutex_);
    done_.wait(lock, [&] { return pending_.load(std::memory_order_acquire) == 0; });
    job_ = nullptr;
    busy_ = false;
}

void ThreadPool::parallel_for(int64_t n, const std::function<void(int, int64_t, int64_t)>& fn) {
    if (n <= 0) return;
    const int parts = static_cast<int>(std::min<int64_t>(threads_, n));
    run(parts, [&](int i) {
        auto [b, e] = chunk(n, parts, i);
        fn(i, b, e);
    });
}

}  // namespace fs
