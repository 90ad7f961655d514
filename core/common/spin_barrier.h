// SpinBarrier: n threads meet, none leaves until all arrived. For phases of a few
// microseconds (one frame's coupling split over the cores), where sleeping on a condition
// variable would cost more than the work. A waiter that has spun kSpin without its partners
// sleeps in the kernel (a futex, std::atomic::wait) until the last one arrives: on a busy
// machine a partner may be descheduled for a whole time slice, and a waiter that kept
// spinning (or yielding) held the core that partner needed. The sleeps are counted, so that
// a team can see its machine is busy and leave thread 0 to go on alone (team_is_late).
// Use only between threads that are known to run at the same time (ThreadPool::run_team).
#pragma once

#include "core/common/thread_pool.h"

#include <atomic>
#include <chrono>
#include <cstdint>

#if defined(__x86_64__) || defined(__i386__)
#include <immintrin.h>
#endif

namespace fs {

class SpinBarrier {
public:
    // How long a waiter spins before it sleeps: far above a quiet machine's waits (a few
    // microseconds for compact, tens for wen2021), below a time slice (milliseconds).
    static constexpr std::chrono::microseconds kSpin{1000};

    explicit SpinBarrier(int n) : n_(n) {}

    void wait() {
        if (n_ <= 1) return;
        const unsigned g = generation_.load(std::memory_order_acquire);
        if (arrived_.fetch_add(1, std::memory_order_acq_rel) == n_ - 1) {
            arrived_.store(0, std::memory_order_relaxed);
            // seq_cst on both sides (here, and a sleeper's count then check): either this
            // load sees the sleeper, or the sleeper sees the new generation.
            generation_.store(g + 1, std::memory_order_seq_cst);
            if (sleepers_.load(std::memory_order_seq_cst) > 0) generation_.notify_all();
            return;
        }
        std::chrono::steady_clock::time_point t0{};
        for (unsigned spins = 1; generation_.load(std::memory_order_acquire) == g; ++spins) {
#if defined(__x86_64__) || defined(__i386__)
            _mm_pause();
#endif
            if (spins % 1024 != 0) continue;   // the clock is read now and then
            const auto now = std::chrono::steady_clock::now();
            if (spins == 1024) t0 = now;
            else if (now - t0 > kSpin) {
                sleeps_.fetch_add(1, std::memory_order_relaxed);
                sleepers_.fetch_add(1, std::memory_order_seq_cst);
                while (generation_.load(std::memory_order_seq_cst) == g) generation_.wait(g, std::memory_order_seq_cst);
                sleepers_.fetch_sub(1, std::memory_order_relaxed);
                return;
            }
        }
    }

    // How many times a waiter has gone to sleep: a team can see that its machine is busy.
    int64_t sleeps() const { return sleeps_.load(std::memory_order_relaxed); }

private:
    const int n_;
    std::atomic<int> arrived_{0};
    std::atomic<unsigned> generation_{0};
    std::atomic<int> sleepers_{0};   // waiters asleep in generation_.wait
    std::atomic<int64_t> sleeps_{0};
};

// Thread 0's test, once a frame, of whether its team should leave it to go on alone: the
// team's barrier slept at least twice since `mark` (then updated). The answer must reach
// the others through a meeting of the barrier that follows. (Used by compact's synthesis,
// which acts on it from the third frame: the first frames' waits include the helpers'
// waking. It still calls it every frame, so that `mark` keeps up.)
inline bool team_is_late(const SpinBarrier& bar, int64_t& mark) {
    const int64_t now = bar.sleeps();
    const bool late = now - mark >= 2;
    mark = now;
    return late;
}

// fn(team, tid, barrier) on `team` threads of the pool meeting at one SpinBarrier, or on
// the calling thread alone (team 1, a barrier of one) when team < 2 or the pool is busy
// (run_team refused): how the batch-1 synthesis paths split a frame over the cores.
// Returns the team it ran on.
template <class F>
int run_spinning_team(ThreadPool* pool, int team, F&& fn) {
    if (pool && team > 1) {
        SpinBarrier bar(team);
        if (pool->run_team(team, [&](int tid) { fn(team, tid, bar); })) return team;
    }
    SpinBarrier solo(1);
    fn(1, 0, solo);
    return 1;
}

}  // namespace fs
