// BackgroundJob: results handed out once, cancel, a newer start superseding an older one
// (Retire: at once, the old result dropped; Queue: after the old one stopped, one at a
// time, only the newest queued start run), exceptions as Errors, join on destruction.
#include "app/gui/background_job.h"

#include <catch2/catch.hpp>

#include <chrono>
#include <stdexcept>
#include <thread>

using namespace fs;
using namespace fs::gui;
using namespace std::chrono_literals;

namespace {

// Polls until a result arrives (or 10 s pass, failing the test).
template <class T>
Result<T> wait_for(BackgroundJob<T>& job) {
    const auto end = std::chrono::steady_clock::now() + 10s;
    while (std::chrono::steady_clock::now() < end) {
        if (auto r = job.poll()) return std::move(*r);
        std::this_thread::sleep_for(1ms);
    }
    FAIL("no result within 10 s");
    return make_error("timeout");
}

// Work that runs until cancelled, counting how many such runs are alive at once.
struct Gauge {
    std::atomic<int> alive{0}, max_alive{0}, started{0};
};
BackgroundJob<int>::Work until_cancelled(Gauge& g, int value) {
    return [&g, value](JobControl& c) -> Result<int> {
        g.started++;
        const int now = ++g.alive;
        int m = g.max_alive.load();
        while (now > m && !g.max_alive.compare_exchange_weak(m, now)) {}
        while (!c.cancel.load()) std::this_thread::sleep_for(1ms);
        --g.alive;
        (void)value;
        return cancelled_error();
    };
}

}  // namespace

TEST_CASE("a job's result is handed out once, with its progress while it runs", "[background_job]") {
    BackgroundJob<int> job;
    CHECK_FALSE(job.busy());
    CHECK_FALSE(job.poll().has_value());
    std::atomic<bool> go{false};
    job.start([&](JobControl& c) -> Result<int> {
        c.progress.store(0.5f);
        while (!go.load()) std::this_thread::sleep_for(1ms);
        return 42;
    }, "answer");
    CHECK(job.busy());
    CHECK(job.label() == "answer");
    while (job.progress() < 0.5f) std::this_thread::sleep_for(1ms);
    CHECK_FALSE(job.poll().has_value());   // still running
    go = true;
    Result<int> r = wait_for(job);
    REQUIRE(r.ok());
    CHECK(*r == 42);
    CHECK_FALSE(job.busy());
    CHECK_FALSE(job.poll().has_value());   // once only
}

TEST_CASE("cancel stops the work and its cancelled Error is the result", "[background_job]") {
    Gauge g;
    BackgroundJob<int> job;
    job.start(until_cancelled(g, 1));
    while (g.started.load() == 0) std::this_thread::sleep_for(1ms);
    job.cancel();
    Result<int> r = wait_for(job);
    REQUIRE_FALSE(r.ok());
    CHECK(r.error().cancelled());
}

TEST_CASE("Retire: a newer start runs at once, the older is cancelled and its result dropped", "[background_job]") {
    Gauge g;
    BackgroundJob<int> job(BackgroundJob<int>::Overlap::Retire);
    job.start(until_cancelled(g, 1), "old");
    while (g.started.load() == 0) std::this_thread::sleep_for(1ms);
    job.start([](JobControl&) -> Result<int> { return 2; }, "new");
    CHECK(job.label() == "new");
    Result<int> r = wait_for(job);
    REQUIRE(r.ok());
    CHECK(*r == 2);
    // The old run saw its cancel flag and ends on its own; a later poll joins it.
    while (g.alive.load() > 0) std::this_thread::sleep_for(1ms);
    for (int i = 0; i < 1000 && job.retired() > 0; ++i) {
        CHECK_FALSE(job.poll().has_value());
        std::this_thread::sleep_for(1ms);
    }
    CHECK(job.retired() == 0);
}

TEST_CASE("Queue: one run at a time, only the newest queued start runs, the superseded result is dropped", "[background_job]") {
    Gauge g;
    std::atomic<int> second_ran{0}, alive_at_third{-1};   // (Catch2 asserts on this thread only)
    BackgroundJob<int> job(BackgroundJob<int>::Overlap::Queue);
    job.start(until_cancelled(g, 1), "first");
    while (g.started.load() == 0) std::this_thread::sleep_for(1ms);
    job.start([&](JobControl&) -> Result<int> { second_ran++; return 2; }, "second");
    job.start([&](JobControl& c) -> Result<int> {
        alive_at_third = g.alive.load();   // must not overlap the first one
        c.progress.store(1.0f);
        return 3;
    }, "third");
    CHECK(job.busy());
    CHECK(job.label() == "third");   // what the user asked for last
    Result<int> r = wait_for(job);
    REQUIRE(r.ok());
    CHECK(*r == 3);
    CHECK(second_ran.load() == 0);
    CHECK(alive_at_third.load() == 0);
    CHECK(g.max_alive.load() == 1);
    CHECK_FALSE(job.busy());
}

TEST_CASE("Queue: cancel drops the queued start too", "[background_job]") {
    Gauge g;
    std::atomic<int> queued_ran{0};
    BackgroundJob<int> job(BackgroundJob<int>::Overlap::Queue);
    job.start(until_cancelled(g, 1));
    while (g.started.load() == 0) std::this_thread::sleep_for(1ms);
    job.start([&](JobControl&) -> Result<int> { queued_ran++; return 2; });
    job.cancel();
    Result<int> r = wait_for(job);
    REQUIRE_FALSE(r.ok());
    CHECK(r.error().cancelled());
    CHECK(queued_ran.load() == 0);
}

TEST_CASE("an exception in the work becomes an Error naming the label", "[background_job]") {
    BackgroundJob<int> job;
    job.start([](JobControl&) -> Result<int> { throw std::runtime_error("out of memory"); }, "huge.bvh");
    Result<int> r = wait_for(job);
    REQUIRE_FALSE(r.ok());
    CHECK(r.error().file == "huge.bvh");
    CHECK(r.error().message.find("out of memory") != std::string::npos);
}

TEST_CASE("destruction cancels and joins running and superseded runs", "[background_job]") {
    Gauge g;
    {
        BackgroundJob<int> job(BackgroundJob<int>::Overlap::Retire);
        job.start(until_cancelled(g, 1));
        job.start(until_cancelled(g, 2));
        while (g.started.load() < 2) std::this_thread::sleep_for(1ms);
    }
    CHECK(g.alive.load() == 0);   // both returned before the destructor did
}
