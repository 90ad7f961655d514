// SpinBarrier (core/common/spin_barrier.h): nobody leaves a round before all arrived, over
// many rounds and team sizes, with waits short enough to spin and long enough to sleep; and
// a waiter whose partner is late sleeps instead of burning its core.
#include "core/common/spin_barrier.h"

#include <catch2/catch.hpp>

#include <atomic>
#include <chrono>
#include <ctime>
#include <thread>
#include <vector>

namespace {

// CPU time the calling thread has used, in seconds.
double thread_cpu_seconds() {
    timespec ts{};
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
    return double(ts.tv_sec) + 1e-9 * double(ts.tv_nsec);
}

}  // namespace

TEST_CASE("SpinBarrier lets nobody through a round before all arrived", "[common][threads]") {
    for (int n : {2, 3, 4}) {
        INFO(n << " threads");
        constexpr int kRounds = 3000;
        fs::SpinBarrier bar(n);
        std::vector<std::atomic<int>> reached(static_cast<size_t>(n));
        std::atomic<int> early{0};
        std::vector<std::thread> team;
        for (int tid = 0; tid < n; ++tid)
            team.emplace_back([&, tid] {
                for (int r = 1; r <= kRounds; ++r) {
                    // Now and then one thread is slow: past the spin, so the others sleep.
                    if (r % 1000 == tid) std::this_thread::sleep_for(std::chrono::milliseconds(2));
                    reached[static_cast<size_t>(tid)].store(r);
                    bar.wait();
                    for (int o = 0; o < n; ++o)
                        if (reached[static_cast<size_t>(o)].load() < r) early.fetch_add(1);
                }
            });
        for (auto& t : team) t.join();
        CHECK(early.load() == 0);
        for (int o = 0; o < n; ++o) CHECK(reached[static_cast<size_t>(o)].load() == kRounds);
    }
}

TEST_CASE("SpinBarrier: a waiter whose partner is late sleeps", "[common][threads]") {
    fs::SpinBarrier bar(2);
    double waiter_cpu = -1;
    std::thread waiter([&] {
        const double c0 = thread_cpu_seconds();
        bar.wait();
        waiter_cpu = thread_cpu_seconds() - c0;
    });
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    bar.wait();
    waiter.join();
    // Spinning through the 300 ms would take about 0.3 s of CPU; sleeping, the spin
    // (SpinBarrier::kSpin, 1 ms) and a wake-up.
    INFO("the waiter used " << waiter_cpu << " s of CPU in a 0.3 s wait");
    CHECK(waiter_cpu >= 0);
    CHECK(waiter_cpu < 0.1);
}
