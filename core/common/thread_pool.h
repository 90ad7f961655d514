// A small fixed-size thread pool: the caller plus (threads - 1) workers.
//
// Work is split deterministically: for a given thread count, chunk i of
// parallel_for(n, ...) always covers the same range and always runs on the same thread
// (chunk 0 on the caller). Results that are reduced in chunk order are therefore
// bit-identical from run to run. Calls are not re-entrant: one parallel_for at a time
// per pool (a nested call from inside a task runs inline, serially).
//
// Hand-off cost matters: wen2021 synthesis splits every matrix product of one token over
// the pool, hundreds of run() calls per frame of a few tens of microseconds each. So idle
// workers and a waiting caller spin for a short bounded time (kSpinIterations pauses,
// about 50 us) before they sleep on a condition variable; a sleeping pool costs nothing.
#pragma once

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <mutex>
#include <thread>
#include <utility>
#include <vector>

namespace fs {

class ThreadPool {
public:
    // threads >= 1 (values < 1 are treated as 1); 0 workers when threads == 1.
    explicit ThreadPool(int threads);
    ~ThreadPool();
    ThreadPool(const ThreadPool&) = delete;
    ThreadPool& operator=(const ThreadPool&) = delete;

    int size() const { return threads_; }

    // [begin, end) of chunk `i` when [0, n) is cut into `parts` near-equal contiguous chunks.
    static std::pair<int64_t, int64_t> chunk(int64_t n, int parts, int i);

    // Runs fn(task) for task in [0, tasks); task t runs on thread t % size() (caller = 0),
    // tasks of one thread in increasing order. Returns when all are done.
    void run(int tasks, const std::function<void(int task)>& fn);

    // Runs fn(0..tasks-1) each on its own thread at the same time, so the tasks may wait
    // for one another (SpinBarrier). Returns false, running nothing, when that cannot be
    // promised: tasks > size(), or a nested call while the pool is busy.
    bool run_team(int tasks, const std::function<void(int task)>& fn);

    // Cuts [0, n) into min(size(), n) chunks (see chunk()) and runs fn(i, begin, end) for each.
    void parallel_for(int64_t n, const std::function<void(int chunk, int64_t begin, int64_t end)>& fn);

private:
    void worker(int id);
    void dispatch(int tasks, const std::function<void(int)>& fn);

    int threads_ = 1;
    std::vector<std::thread> workers_;
    std::mutex mutex_;
    std::condition_variable wake_, done_;
    // job_ and tasks_ are written before generation_ is bumped (release) and read after a
    // worker sees the new generation (acquire).
    const std::function<void(int)>* job_ = nullptr;
    int tasks_ = 0;
    std::atomic<uint64_t> generation_{0};
    std::atomic<int> pending_{0};
    std::atomic<bool> stop_{false};
    bool busy_ = false;   // under mutex_
};

// fn(begin, end) over [0, n): split into parallel_for's chunks where there is a pool of
// more than one thread and more than one item, else one call on this thread.
template <class F>
void for_ranges(ThreadPool* pool, int64_t n, F&& fn) {
    if (pool && pool->size() > 1 && n > 1)
        pool->parallel_for(n, [&](int, int64_t b, int64_t e) { fn(b, e); });
    else
        fn(int64_t(0), n);
}

}  // namespace fs
