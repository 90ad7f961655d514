// The training loop: exact resume, non-finite batch skipping, interrupt, CSV log,
// checkpoint corruption, and a short real run that lowers the held-out NLL.
#include "core/common/atomic_file.h"
#include "core/train/evaluate.h"
#include "core/train/trainer.h"
#include "synthetic_data.h"

#include <catch2/catch.hpp>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <sstream>
#include <unistd.h>

using namespace fs;
using namespace fs::train;
namespace stdfs = std::filesystem;

namespace {

struct TempDir {
    stdfs::path path;
    TempDir() {
        static int n = 0;
        path = stdfs::temp_directory_path() / ("fs_trainer_test_" + std::to_string(::getpid()) + "_" + std::to_string(n++));
        stdfs::create_directories(path);
    }
    ~TempDir() { stdfs::remove_all(path); }
    std::string file(const std::string& name) const { return (path / name).string(); }
};

flow::FlowConfig tiny_config(int batch = 32) {
    auto c = flow::FlowConfig::from_json({{"conditioner", "compact"}, {"steps", 2}, {"d_model", 16}, {"heads", 2},
                                          {"d_ff", 32}, {"batch", batch}, {"lr", 3e-3}});
    REQUIRE(c.ok());
    return *c;
}

flow::FlowModel new_model(const flow::FlowConfig& c, uint64_t seed = 1) {
    auto m = flow::FlowModel::create(c, seed);
    REQUIRE(m.ok());
    return std::move(*m);
}

TrainOptions quiet(int64_t steps) {
    TrainOptions o;
    o.max_steps = steps;
    o.progress = false;
    o.log_every_s = 0;
    return o;
}

bool same_parameters(flow::FlowModel& a, flow::FlowModel& b) {
    auto pa = a.parameters(), pb = b.parameters();
    if (pa.size() != pb.size()) return false;
    for (size_t i = 0; i < pa.size(); ++i)
        if (pa[i]->value.size() != pb[i]->value.size() ||
            std::memcmp(pa[i]->value.data(), pb[i]->value.data(), pa[i]->value.size() * sizeof(float)) != 0)
            return false;
    return true;
}

bool all_finite(flow::FlowModel& m) {
    for (auto* p : m.parameters())
        for (float v : p->value)
            if (!std::isfinite(v)) return false;
    return true;
}

// `c` trained from the seed-3 initialisation for o.max_steps.
Trainer trained(const flow::FlowConfig& c, const Dataset& d, const TrainOptions& o) {
    auto t = Trainer::create(new_model(c, 3), d, o);
    REQUIRE(t.ok());
    REQUIRE(t->run().ok());
    return std::move(*t);
}

// The same run in two halves: half the steps, a checkpoint at `checkpoint`, then resumed.
Trainer trained_in_halves(const flow::FlowConfig& c, const Dataset& d, const TrainOptions& o, const std::string& checkpoint) {
    TrainOptions first = o;
    first.max_steps = o.max_steps / 2;
    first.checkpoint = checkpoint;
    trained(c, d, first);
    TrainOptions rest = first;
    rest.max_steps = o.max_steps;
    auto t = Trainer::resume(checkpoint, d, rest);
    REQUIRE(t.ok());
    REQUIRE(t->run().ok());
    return std::move(*t);
}

}  // namespace

TEST_CASE("epoch length and sampler follow the definitions", "[trainer]") {
    Dataset d = test::synthetic_dataset(8, 60, 1);   // 6 training clips of 60 frames
    auto t = Trainer::create(new_model(tiny_config(32)), d, quiet(1));
    REQUIRE(t.ok());
    CHECK(t->sampler().length() == 11);
    CHECK(t->sampler().num_windows() == 6 * 50);
    // 300 predictable frames / 32 per step, rounded up.
    CHECK(t->steps_per_epoch() == 10);
    CHECK(t->batch() == 32);
    CHECK(t->lr_at(1) == 3e-3);
}

TEST_CASE("resume continues exactly: 2N steps == N + checkpoint + N", "[trainer][resume]") {
    TempDir dir;
    Dataset d = test::synthetic_dataset(6, 50, 2);
    const int N = 6;
    TrainOptions o = quiet(2 * N);
    o.seed = 5;
    o.eval_every_epochs = 0.5;
    auto a = Trainer::create(new_model(tiny_config(), 3), d, o);
    REQUIRE(a.ok());
    auto ra = a->run();
    REQUIRE(ra.ok());
    CHECK(ra->steps == 2 * N);

    TrainOptions o1 = o;
    o1.max_steps = N;
    o1.checkpoint = dir.file("ckpt");
    o1.log_csv = dir.file("log.csv");
    auto b = Trainer::create(new_model(tiny_config(), 3), d, o1);
    REQUIRE(b.ok());
    REQUIRE(b->run().ok());
    REQUIRE(stdfs::exists(o1.checkpoint));
    CHECK_FALSE(same_parameters(a->model(), b->model()));

    TrainOptions o2 = o1;
    o2.max_steps = 2 * N;
    auto c = Trainer::resume(o1.checkpoint, d, o2);
    REQUIRE(c.ok());
    CHECK(c->state().step == N);
    auto rc = c->run();
    REQUIRE(rc.ok());
    CHECK(rc->steps == 2 * N);
    CHECK(same_parameters(a->model(), c->model()));
    CHECK((a->optimizer().m == c->optimizer().m));   // (no vector dump on failure)
    CHECK((a->optimizer().v == c->optimizer().v));
    CHECK(a->state().rng == c->state().rng);
    CHECK(a->state().last_test_nll == c->state().last_test_nll);

    // The CSV holds one curve: header + rows with increasing steps.
    auto csv = read_file(o1.log_csv);
    REQUIRE(csv.ok());
    std::istringstream in(*csv);
    std::string line;
    std::getline(in, line);
    CHECK(line == CsvLog::kHeader);
    long long prev = -1;
    int rows = 0, with_test = 0;
    while (std::getline(in, line)) {
        const long long step = std::stoll(line);
        CHECK(step > prev);
        prev = step;
        ++rows;
        std::vector<std::string> cells;
        std::stringstream ss(line);
        std::string cell;
        while (std::getline(ss, cell, ',')) cells.push_back(cell);
        if (cells.size() > 4 && !cells[4].empty()) ++with_test;
    }
    CHECK(prev == 2 * N);
    CHECK(rows >= 2);
    CHECK(with_test >= 2);
}

TEST_CASE("a model with 20 frames of context trains on 21-frame samples and resumes exactly", "[trainer][resume][context]") {
    TempDir dir;
    Dataset d = test::synthetic_dataset(6, 50, 2);   // clips 0-2, 4, 5 train; clip 3 is held out
    const flow::FlowConfig cfg = tiny_config().with_context(20).value();
    const int N = 3;
    TrainOptions o = quiet(2 * N);
    o.seed = 5;
    o.eval_every_epochs = 0.5;
    auto a = Trainer::create(new_model(cfg, 3), d, o);
    REQUIRE(a.ok());
    CHECK(a->model().context() == 20);
    CHECK(a->sampler().length() == 21);
    CHECK(a->sampler().num_windows() == 5 * 30);
    CHECK(a->steps_per_epoch() == 5);   // 150 predictable frames / 32 per step, rounded up
    auto ra = a->run();
    REQUIRE(ra.ok());
    CHECK(ra->steps == 2 * N);
    CHECK(ra->test.frames == 30);       // the held-out clip's frames after its first 20
    CHECK(std::isfinite(ra->test.nll_per_dim));

    TrainOptions o1 = o;
    o1.max_steps = N;
    o1.checkpoint = dir.file("ckpt");
    auto b = Trainer::create(new_model(cfg, 3), d, o1);
    REQUIRE(b.ok());
    REQUIRE(b->run().ok());
    TrainOptions o2 = o1;
    o2.max_steps = 2 * N;
    auto c = Trainer::resume(o1.checkpoint, d, o2);
    REQUIRE(c.ok());
    CHECK(c->model().context() == 20);
    CHECK(c->state().step == N);
    REQUIRE(c->run().ok());
    CHECK(same_parameters(a->model(), c->model()));
    CHECK((a->optimizer().m == c->optimizer().m));
    CHECK((a->optimizer().v == c->optimizer().v));
    CHECK(a->state().rng == c->state().rng);
    CHECK(a->state().last_test_nll == c->state().last_test_nll);
}

TEST_CASE("resume refuses a different dataset and a corrupted checkpoint", "[trainer][resume]") {
    TempDir dir;
    Dataset d = test::synthetic_dataset(6, 50, 2);
    TrainOptions o = quiet(2);
    o.checkpoint = dir.file("ckpt");
    auto t = Trainer::create(new_model(tiny_config()), d, o);
    REQUIRE(t.ok());
    REQUIRE(t->run().ok());

    Dataset other = test::synthetic_dataset(6, 50, 3);
    auto r = Trainer::resume(o.checkpoint, other, o);
    REQUIRE_FALSE(r.ok());
    CHECK(r.error().message.find("different data") != std::string::npos);

    auto bytes = read_file(o.checkpoint);
    REQUIRE(bytes.ok());
    std::string bad = *bytes;
    bad[bad.size() / 2] ^= 4;
    REQUIRE(write_file_atomic(dir.file("bad"), bad).ok());
    auto r2 = Trainer::resume(dir.file("bad"), d, o);
    REQUIRE_FALSE(r2.ok());
    CHECK(r2.error().message.find("checksum") != std::string::npos);
    REQUIRE(write_file_atomic(dir.file("short"), bytes->substr(0, 100)).ok());
    CHECK_FALSE(Trainer::resume(dir.file("short"), d, o).ok());
}

TEST_CASE("a batch with a NaN pose is skipped and training goes on", "[trainer][nan]") {
    TempDir dir;
    Dataset d = test::synthetic_dataset(5, 60, 4, 5);   // 4 training clips, 200 windows
    d.poses[static_cast<size_t>(d.clip_starts[1] + 30) * 63 + 7] = std::numeric_limits<float>::quiet_NaN();
    TrainOptions o = quiet(30);
    o.batch = 8;   // P(batch holds one of the 11 NaN windows) ~ 0.36
    o.model_out = dir.file("m.fsm");
    auto t = Trainer::create(new_model(tiny_config()), d, o);
    REQUIRE(t.ok());
    auto r = t->run();
    REQUIRE(r.ok());
    CHECK(r->steps == 30);
    CHECK(r->skipped > 0);
    CHECK(t->state().batches == 30 + r->skipped);
    CHECK(all_finite(t->model()));
    CHECK(std::isfinite(r->test.nll_per_dim));
    auto loaded = flow::load_model(o.model_out);
    REQUIRE(loaded.ok());
    CHECK(loaded->meta.steps == 30);
}

TEST_CASE("repeated non-finite batches stop training without writing a model", "[trainer][nan]") {
    TempDir dir;
    Dataset d = test::synthetic_dataset(4, 40, 5);
    for (int c = 0; c < d.num_clips(); ++c)
        if (d.split[static_cast<size_t>(c)] == 0)
            d.poses[static_cast<size_t>(d.clip_starts[static_cast<size_t>(c)] + 15) * 63] =
                std::numeric_limits<float>::infinity();   // in every window of every training clip
    TrainOptions o = quiet(50);
    o.model_out = dir.file("m.fsm");
    auto t = Trainer::create(new_model(tiny_config()), d, o);
    REQUIRE(t.ok());
    auto r = t->run();
    REQUIRE_FALSE(r.ok());
    CHECK(r.error().message.find("10 consecutive") != std::string::npos);
    CHECK(t->state().step == 0);
    CHECK_FALSE(stdfs::exists(o.model_out));
}

TEST_CASE("an interrupt saves a checkpoint and the model and stops", "[trainer]") {
    TempDir dir;
    Dataset d = test::synthetic_dataset(6, 50, 6);
    std::atomic<bool> stop{false};
    TrainOptions o = quiet(1000000);
    o.interrupt = &stop;
    o.checkpoint = dir.file("ckpt");
    o.model_out = dir.file("m.fsm");
    auto t = Trainer::create(new_model(tiny_config()), d, o);
    REQUIRE(t.ok());
    for (int i = 0; i < 3; ++i) REQUIRE(t->step().ok());
    stop = true;
    auto r = t->run();
    REQUIRE(r.ok());
    CHECK(r->interrupted);
    CHECK(r->steps == 3);
    CHECK(stdfs::exists(o.checkpoint));
    auto m = flow::load_model(o.model_out);
    REQUIRE(m.ok());
    CHECK(m->meta.steps == 3);
    CHECK(m->model.initialized());
}

TEST_CASE("on_progress sees every step and each held-out evaluation, without the terminal bar", "[trainer][progress]") {
    Dataset d = test::synthetic_dataset(6, 50, 10);
    TrainOptions o = quiet(12);
    auto t0 = Trainer::create(new_model(tiny_config()), d, o);
    REQUIRE(t0.ok());
    const int64_t per_epoch = t0->steps_per_epoch();
    o.max_steps = 3 * per_epoch + 1;   // three evaluations in the loop, one at the end
    o.eval_every_epochs = 1;
    std::vector<ProgressInfo> seen;
    o.on_progress = [&](const ProgressInfo& p) { seen.push_back(p); };
    auto t = Trainer::create(new_model(tiny_config()), d, o);
    REQUIRE(t.ok());
    auto r = t->run();
    REQUIRE(r.ok());
    REQUIRE(seen.size() >= static_cast<size_t>(o.max_steps));
    std::vector<long long> evals;
    for (size_t i = 0; i < seen.size(); ++i) {
        if (i > 0) CHECK(seen[i].step >= seen[i - 1].step);
        if (seen[i].test_step >= 0 && (evals.empty() || evals.back() != seen[i].test_step)) {
            evals.push_back(seen[i].test_step);
            CHECK(std::isfinite(seen[i].test_nll));
        }
    }
    CHECK(evals == std::vector<long long>{per_epoch, 2 * per_epoch, 3 * per_epoch, o.max_steps});
    CHECK(seen.back().fraction == Approx(1.0));
    CHECK(seen.back().test_nll == Approx(r->test.nll_per_dim));
}

TEST_CASE("run needs a budget", "[trainer]") {
    Dataset d = test::synthetic_dataset(4, 40, 7);
    TrainOptions o = quiet(0);
    auto t = Trainer::create(new_model(tiny_config()), d, o);
    REQUIRE(t.ok());
    CHECK_FALSE(t->run().ok());
}

TEST_CASE("data without any usable training window is an error", "[trainer]") {
    Dataset d = test::synthetic_dataset(4, 10, 8);   // clips of 10 frames < 11
    CHECK_FALSE(Trainer::create(new_model(tiny_config()), d, quiet(1)).ok());
}

TEST_CASE("a short training run lowers the held-out NLL", "[trainer][learn]") {
    TempDir dir;
    Dataset d = test::synthetic_dataset(10, 80, 9, 5);
    TrainOptions o = quiet(60);
    o.eval_every_epochs = 0;
    o.model_out = dir.file("m.fsm");
    auto t = Trainer::create(new_model(tiny_config(64)), d, o);
    REQUIRE(t.ok());
    // After ActNorm init only (no step): the baseline figure.
    REQUIRE(t->step().ok());
    const NllResult before = t->evaluate();
    auto r = t->run();
    REQUIRE(r.ok());
    INFO("held-out NLL/dim after 1 step " << before.nll_per_dim << ", after 60 " << r->test.nll_per_dim);
    CHECK(r->test.frames == 2 * 70);
    CHECK(r->test.nll_per_dim < before.nll_per_dim - 0.1);

    // The figure from the saved model, on the same data, is the same.
    auto m = flow::load_model(o.model_out);
    REQUIRE(m.ok());
    const auto clips = clips_of_split(d.clip_starts, d.num_frames(), d.split, 1);
    const NllResult again = mean_nll_per_dim(m->model, d.poses.data(), d.controls.data(), clips, 64);
    CHECK(again.nll_per_dim == Approx(r->test.nll_per_dim).epsilon(1e-9));
    CHECK(m->meta.heldout_nll_per_dim == r->test.nll_per_dim);
}

TEST_CASE("pose noise changes training and resumes exactly", "[trainer][noise]") {
    TempDir dir;
    Dataset d = test::synthetic_dataset(6, 50, 2);
    TrainOptions o = quiet(8);
    o.seed = 5;
    o.eval_every_epochs = 0;
    Trainer plain = trained(tiny_config(), d, o);
    o.pose_noise_m = 0.01;
    Trainer a = trained(tiny_config(), d, o);
    CHECK_FALSE(same_parameters(a.model(), plain.model()));
    // The noise comes from (seed, step), so the halves draw the same: the same weights.
    Trainer c = trained_in_halves(tiny_config(), d, o, dir.file("ckpt"));
    CHECK(same_parameters(a.model(), c.model()));
    // (Shards and ranks: tests/train/data_parallel_test.cpp.)
}

TEST_CASE("wen2021 windows start at a position drawn per step: it changes training and resumes exactly", "[trainer][positions]") {
    TempDir dir;
    Dataset d = test::synthetic_dataset(6, 50, 2);
    auto config = [](int positions) {
        auto c = flow::FlowConfig::from_json({{"conditioner", "wen2021"}, {"steps", 1}, {"layers", 1}, {"d_ff", 16},
                                              {"window", 4}, {"train_frames", 14}, {"batch", 4}, {"lr", 1e-3},
                                              {"warmup_steps", 0}, {"positions", positions}});
        REQUIRE(c.ok());
        return *c;
    };
    TrainOptions o = quiet(4);
    o.seed = 5;
    o.eval_every_epochs = 0;
    Trainer at0 = trained(config(0), d, o);
    Trainer a = trained(config(64), d, o);
    CHECK_FALSE(same_parameters(a.model(), at0.model()));
    // The positions come from (seed, step), so the halves draw the same: the same weights.
    Trainer c = trained_in_halves(config(64), d, o, dir.file("ckpt"));
    CHECK(same_parameters(a.model(), c.model()));
}

TEST_CASE("a training run's note is the command that starts it", "[trainer]") {
    CHECK(training_note("flowstyle-cli", "compact", 0, {"a", "b c"}) == "flowstyle-cli train --config compact --data a b c");
    CHECK(training_note("flowstyle (editor)", "w.json", 30, {"/clips"}) ==
          "flowstyle (editor) train --config w.json --context 30 --data /clips");
}
