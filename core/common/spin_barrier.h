// SpinBarrier: n threads meet, none leaves until all arrived. For phases of a few
// microseconds (one frame's coupling split over the cores), where sleeping on a condition
// variable would cost more than the work. After a long wait it yields, so a descheduled
// partner on a busy machine does not leave the other core burning a full time slice.
// Use only between threads that are known to run at the same time (ThreadPool::run_team).
#pragma once

#include "core/common/thread_pool.h"

#include <atomic>
#include <thread>

#if defined(__x86_64__) || defined(__i386__)
#include <immintrin.h>
#endif

namespace fs {

class SpinBarrier {
public:
    explicit SpinBarrier(int n) : n_(n) {}

    void wait() {
        if (n_ <= 1) return;
        const unsigned g = generation_.load(std::memory_order_acquire);
        if (arrived_.fetch_add(1, std::memory_order_acq_rel) == n_ - 1) {
            arrived_.store(0, std::memory_order_relaxed);
            generation_.store(g + 1, std::memory_order_release);
            return;
        }
        for (unsigned spins = 0; generation_.load(std::memory_order_acquire) == g; ++spins) {
#if defined(__x86_64__) || defined(__i386__)
            _mm_pause();
#endif
            if (spins > (1u << 16)) std::this_thread::yield();
        }
    }

private:
    const int n_;
    std::atomic<int> arrived_{0};
    std::atomic<unsigned> generation_{0};
};

// fn(team, tid, barrier) on `team` threads of the pool meeting at one SpinBarrier, or on
// the calling thread alone (team 1, a barrier of one) when team < 2 or the pool is busy
// (run_team refused): how the batch-1 synthesis paths split a frame over the cores.
template <class F>
void run_spinning_team(ThreadPool* pool, int team, F&& fn) {
    if (pool && team > 1) {
        SpinBarrier bar(team);
        if (pool->run_team(team, [&](int tid) { fn(team, tid, bar); })) return;
    }
    SpinBarrier solo(1);
    fn(1, 0, solo);
}

}  // namespace fs
