// The editor's training job on three of the bundled sample clips (assets/clips) with a
// tiny configuration: request validation, a run that writes a loadable model and a
// held-out curve, and a cancel that keeps a checkpoint a resumed run continues.
#include "app/gui/training_job.h"

#include "core/common/atomic_file.h"
#include "core/flow/model_file.h"

#include "gui/temp_dir.h"

#include <catch2/catch.hpp>

#include <chrono>
#include <filesystem>
#include <thread>
#include <unistd.h>

using namespace fs;
using namespace fs::gui;
namespace stdfs = std::filesystem;
using namespace std::chrono_literals;

namespace {

// A folder of three sample clips and a tiny configuration file.
TrainingRequest tiny_request(const test::TempDir& dir) {
    const stdfs::path clips = stdfs::path(FLOWSTYLE_SOURCE_DIR) / "assets" / "clips";
    stdfs::create_directories(dir.path / "clips");
    for (const char* f : {"dataset-2_walk_elderly_001.bvh", "dataset-2_walk_normal_001.bvh", "dataset-2_walk_exhausted_001.bvh"})
        stdfs::copy_file(clips / f, dir.path / "clips" / f);
    REQUIRE(write_file_atomic(dir.file("tiny.json"), R"({"name": "tiny", "conditioner": "compact", "steps": 2, "d_model": 16,
        "heads": 2, "d_ff": 32, "batch": 16, "lr": 0.003})").ok());
    TrainingRequest r;
    r.folder = dir.file("clips");
    r.out = dir.file("new.fsm");
    r.config = dir.file("tiny.json");
    r.minutes = 10;
    r.test_fraction = 0.34;   // one of the three clips held out
    r.threads = 1;
    return r;
}

Result<TrainingOutcome> wait_for(TrainingJob& job) {
    const auto end = std::chrono::steady_clock::now() + 120s;
    while (std::chrono::steady_clock::now() < end) {
        if (auto r = job.poll()) return std::move(*r);
        std::this_thread::sleep_for(5ms);
    }
    FAIL("training did not finish within 120 s");
    return make_error("timeout");
}

}  // namespace

TEST_CASE("training requests are checked before a thread starts", "[training_job]") {
    test::TempDir dir("training_job_test");
    const TrainingRequest good = tiny_request(dir);
    CHECK(check_training_request(good).ok());
    auto bad = [&](auto edit, const char* says) {
        TrainingRequest r = good;
        edit(r);
        const Status st = check_training_request(r);
        REQUIRE_FALSE(st.ok());
        INFO(st.error().str());
        CHECK(st.error().str().find(says) != std::string::npos);
        TrainingJob job;
        CHECK_FALSE(job.start(r).ok());
        CHECK_FALSE(job.busy());
    };
    bad([&](TrainingRequest& r) { r.folder = dir.file("nope"); }, "nope: no such folder");
    bad([](TrainingRequest& r) { r.folder.clear(); }, "folder");
    bad([](TrainingRequest& r) { r.out.clear(); }, "model file");
    bad([](TrainingRequest& r) { r.minutes = 0; }, "minutes");
    bad([](TrainingRequest& r) { r.max_steps = -1; }, "step budget");
    bad([](TrainingRequest& r) { r.eval_every_epochs = 0; }, "cadence");
    bad([](TrainingRequest& r) { r.test_fraction = 0; }, "held-out");
    bad([](TrainingRequest& r) { r.resume = true; }, "new.fsm.ckpt: no checkpoint");
    bad([](TrainingRequest& r) { r.config = "no-such-config"; }, "no-such-config");
    bad([](TrainingRequest& r) { r.context = 121; }, "context 121");
    bad([](TrainingRequest& r) { r.context = -1; }, "context -1");
}

TEST_CASE("a request's context is the model's, and a resumed run keeps its own", "[training_job][context]") {
    test::TempDir dir("training_job_test");
    TrainingRequest r = tiny_request(dir);
    r.context = 4;
    r.max_steps = 2;
    TrainingJob job;
    REQUIRE(job.start(r).ok());
    auto first = wait_for(job);
    REQUIRE(first.ok());
    auto m = flow::load_model(first->model_path);
    REQUIRE(m.ok());
    CHECK(m->model.context() == 4);
    CHECK(m->meta.note.find("--context 4") != std::string::npos);

    TrainingRequest other = r;
    other.resume = true;
    other.max_steps = 4;
    other.context = 6;
    REQUIRE(job.start(other).ok());   // the checkpoint's context is known only once it is read
    auto refused = wait_for(job);
    REQUIRE_FALSE(refused.ok());
    CHECK(refused.error().str().find("context 6 differs from the checkpoint's context (4 frames)") != std::string::npos);

    other.context = 0;   // the checkpoint's own
    REQUIRE(job.start(other).ok());
    auto resumed = wait_for(job);
    REQUIRE(resumed.ok());
    CHECK(resumed->steps == 4);
    CHECK(flow::load_model(resumed->model_path)->model.context() == 4);
}

TEST_CASE("a training run writes a loadable model and a held-out curve", "[training_job]") {
    test::TempDir dir("training_job_test");
    TrainingRequest r = tiny_request(dir);
    r.max_steps = 8;
    r.eval_every_epochs = 0.05;   // every step or so: several points
    TrainingJob job;
    REQUIRE(job.start(r).ok());
    CHECK(job.busy());
    auto out = wait_for(job);
    REQUIRE(out.ok());
    CHECK_FALSE(out->interrupted);
    CHECK(out->steps == 8);
    CHECK(std::isfinite(out->heldout_nll_per_dim));
    const TrainingSnapshot s = job.snapshot();
    CHECK(s.phase == "done");
    CHECK(s.data.find("3 clips") != std::string::npos);
    REQUIRE(s.curve_nll.size() >= 2);
    CHECK(s.curve_step.back() == 8.0f);
    CHECK(s.curve_nll.back() == Approx(out->heldout_nll_per_dim));
    for (size_t i = 1; i < s.curve_step.size(); ++i) CHECK(s.curve_step[i] > s.curve_step[i - 1]);
    auto m = flow::load_model(out->model_path);
    REQUIRE(m.ok());
    CHECK(m->meta.steps == 8);
    CHECK(m->meta.note.find(r.folder) != std::string::npos);
    CHECK(stdfs::exists(r.out + ".features"));   // the cache load_data keeps
}

TEST_CASE("a cancel while the features are computed stops early and leaves a usable cache state", "[training_job]") {
    test::TempDir dir("training_job_test");
    TrainingRequest r = tiny_request(dir);
    r.max_steps = 2;
    TrainingJob job;
    REQUIRE(job.start(r).ok());
    job.cancel();   // microseconds in: the job is checking or reading clips
    auto first = wait_for(job);
    REQUIRE_FALSE(first.ok());
    CHECK(first.error().cancelled());
    // Whatever the cancel left, the next run reads all three clips.
    REQUIRE(job.start(r).ok());
    auto second = wait_for(job);
    REQUIRE(second.ok());
    CHECK(second->steps == 2);
    CHECK(job.snapshot().data.find("3 clips") != std::string::npos);
}

TEST_CASE("cancel keeps a checkpoint that a resumed run continues", "[training_job]") {
    test::TempDir dir("training_job_test");
    TrainingRequest r = tiny_request(dir);
    TrainingJob job;
    REQUIRE(job.start(r).ok());
    // Let it take a few steps, then cancel.
    const auto end = std::chrono::steady_clock::now() + 120s;
    while (job.snapshot().progress.step < 3 && std::chrono::steady_clock::now() < end) std::this_thread::sleep_for(2ms);
    REQUIRE(job.snapshot().progress.step >= 3);
    job.cancel();
    auto first = wait_for(job);
    REQUIRE(first.ok());
    CHECK(first->interrupted);
    CHECK(first->steps >= 3);
    CHECK(stdfs::exists(first->checkpoint));
    CHECK(job.snapshot().phase.find("cancelled") != std::string::npos);
    REQUIRE(flow::load_model(first->model_path).ok());   // the model so far is usable too

    TrainingRequest again = r;
    again.resume = true;
    again.max_steps = first->steps + 4;   // budgets are totals over a run and its resumptions
    REQUIRE(job.start(again).ok());
    auto second = wait_for(job);
    REQUIRE(second.ok());
    CHECK_FALSE(second->interrupted);
    CHECK(second->steps == first->steps + 4);
}
