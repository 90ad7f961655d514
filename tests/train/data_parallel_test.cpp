// Data-parallel training without MPI: ranks are threads of this process joined by an
// in-memory all-reduce, so the trainer's shard, weighting and agreement logic is checked
// in every build (the MPI transport itself: tests/cli/train_mpi.sh).
#include "core/train/data_parallel.h"
#include "core/train/trainer.h"
#include "synthetic_data.h"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <condition_variable>
#include <mutex>
#include <optional>
#include <thread>

using namespace fs;
using namespace fs::train;

namespace {

// All ranks of one process. Each all-reduce: every rank deposits its buffer, the last one
// in sums them in rank order (so every rank gets bit-identical sums), all copy it out.
class Room {
public:
    explicit Room(int size) : size_(size), slots_(static_cast<size_t>(size)) {}
    template <class T>
    void allreduce(int rank, T* data, size_t n) {
        std::unique_lock<std::mutex> lock(mu_);
        cv_.wait(lock, [&] { return !leaving_; });   // the previous round has emptied
        slots_[static_cast<size_t>(rank)].assign(data, data + n);
        if (++arrived_ == size_) {
            sum_.assign(n, 0.0);
            for (const auto& s : slots_)
                for (size_t i = 0; i < n; ++i) sum_[i] = static_cast<double>(static_cast<T>(sum_[i]) + static_cast<T>(s[i]));
            leaving_ = true;
            cv_.notify_all();
        } else {
            cv_.wait(lock, [&] { return leaving_; });
        }
        for (size_t i = 0; i < n; ++i) data[i] = static_cast<T>(sum_[i]);
        if (--arrived_ == 0) {
            leaving_ = false;
            cv_.notify_all();
        }
    }

private:
    int size_;
    std::vector<std::vector<double>> slots_;
    std::vector<double> sum_;
    int arrived_ = 0;
    bool leaving_ = false;
    std::mutex mu_;
    std::condition_variable cv_;
};

class ThreadRank : public Communicator {
public:
    ThreadRank(Room& room, int rank, int size) : room_(room), rank_(rank), size_(size) {}
    int rank() const override { return rank_; }
    int size() const override { return size_; }
    void allreduce_sum(float* d, size_t n) override { room_.allreduce(rank_, d, n); }
    void allreduce_sum(double* d, size_t n) override { room_.allreduce(rank_, d, n); }

private:
    Room& room_;
    int rank_, size_;
};

flow::FlowModel tiny_model(int batch) {
    auto c = flow::FlowConfig::from_json({{"conditioner", "compact"}, {"steps", 2}, {"d_model", 16}, {"heads", 2},
                                          {"d_ff", 32}, {"batch", batch}, {"lr", 3e-3}});
    REQUIRE(c.ok());
    auto m = flow::FlowModel::create(*c, 5);
    REQUIRE(m.ok());
    return std::move(*m);
}

TrainOptions steps_only(int64_t steps) {
    TrainOptions o;
    o.max_steps = steps;
    o.progress = false;
    o.log_every_s = 0;
    o.eval_every_epochs = 0;
    o.seed = 9;
    return o;
}

// Largest |a - b| / max|a| over the parameters.
double relative_difference(flow::FlowModel& a, flow::FlowModel& b) {
    double worst = 0;
    auto pa = a.parameters(), pb = b.parameters();
    REQUIRE(pa.size() == pb.size());
    for (size_t i = 0; i < pa.size(); ++i) {
        double diff = 0, scale = 1e-12;
        for (size_t k = 0; k < pa[i]->value.size(); ++k) {
            diff = std::max(diff, static_cast<double>(std::abs(pa[i]->value[k] - pb[i]->value[k])));
            scale = std::max(scale, static_cast<double>(std::abs(pa[i]->value[k])));
        }
        worst = std::max(worst, diff / scale);
    }
    return worst;
}

}  // namespace

TEST_CASE("shards cover the batch in rank order, sizes within one", "[data_parallel]") {
    for (int batch : {1, 7, 32, 33, 256})
        for (int size : {1, 2, 3, 8}) {
            int next = 0;
            for (int r = 0; r < size; ++r) {
                const auto [lo, hi] = shard_of(batch, r, size);
                CHECK(lo == next);
                CHECK(hi - lo >= batch / size);
                CHECK(hi - lo <= batch / size + 1);
                next = hi;
            }
            CHECK(next == batch);
        }
}

namespace {

// Runs `size` ranks as threads; returns their trainers after `steps` steps.
std::vector<std::optional<Trainer>> run_ranks(const Dataset& d, int batch, int64_t steps, int size, int grad_shards,
                                              double pose_noise_m = 0) {
    Room room(size);
    std::vector<ThreadRank> comms;
    for (int r = 0; r < size; ++r) comms.emplace_back(room, r, size);
    std::vector<std::optional<Trainer>> ranks(static_cast<size_t>(size));
    for (int r = 0; r < size; ++r) {
        TrainOptions o = steps_only(steps);
        o.comm = &comms[static_cast<size_t>(r)];
        o.grad_shards = grad_shards;
        o.pose_noise_m = pose_noise_m;
        auto t = Trainer::create(tiny_model(batch), d, o);
        REQUIRE(t.ok());
        ranks[static_cast<size_t>(r)].emplace(std::move(*t));
    }
    std::vector<std::thread> threads;
    std::vector<int> ok(static_cast<size_t>(size), 0);
    for (int r = 0; r < size; ++r)
        threads.emplace_back([&, r] { ok[static_cast<size_t>(r)] = ranks[static_cast<size_t>(r)]->run().ok(); });
    for (auto& th : threads) th.join();
    for (int r = 0; r < size; ++r) REQUIRE(ok[static_cast<size_t>(r)]);
    return ranks;
}

std::optional<Trainer> run_one(const Dataset& d, int batch, int64_t steps, int grad_shards, double pose_noise_m = 0) {
    TrainOptions o = steps_only(steps);
    o.grad_shards = grad_shards;
    o.pose_noise_m = pose_noise_m;
    auto t = Trainer::create(tiny_model(batch), d, o);
    REQUIRE(t.ok());
    REQUIRE(t->run().ok());
    return std::optional<Trainer>(std::move(*t));
}

}  // namespace

TEST_CASE("N ranks train the weights of one process with the same gradient shards", "[data_parallel][trainer]") {
    const Dataset d = test::synthetic_dataset(8, 60, 3);
    const int batch = 33;   // shards of 17 and 16, or 11 x 3
    const int64_t steps = 6;
    for (auto [size, shards] : {std::pair{2, 2}, std::pair{3, 3}}) {
        auto one = run_one(d, batch, steps, shards);
        auto ranks = run_ranks(d, batch, steps, size, shards);
        INFO(size << " ranks, " << shards << " gradient shards");
        for (int r = 0; r < size; ++r) {
            Trainer& t = *ranks[static_cast<size_t>(r)];
            CHECK(t.state().step == steps);
            CHECK(t.state().rng == one->state().rng);   // the same next batch
            // The test's all-reduce adds in rank order, as one process adds its shards.
            CHECK(relative_difference(one->model(), t.model()) == 0);
        }
    }
}

TEST_CASE("with pose noise, 2 ranks still train the weights of one process", "[data_parallel][trainer][noise]") {
    const Dataset d = test::synthetic_dataset(8, 60, 3);
    auto one = run_one(d, 33, 4, 2, 0.01);
    auto quiet_one = run_one(d, 33, 4, 2);
    CHECK(relative_difference(one->model(), quiet_one->model()) > 0);   // the noise acts
    auto ranks = run_ranks(d, 33, 4, 2, 2, 0.01);
    for (auto& t : ranks) CHECK(relative_difference(one->model(), t->model()) == 0);
}

TEST_CASE("the gradient's summation order matters: why gradient shards exist", "[data_parallel][trainer]") {
    // One shard against two: the same mean gradient up to rounding, yet after Adam's first
    // steps the ActNorm biases (exact gradient zero right after data initialisation) have
    // moved apart by a large fraction of their size. If this ever stops holding, the
    // shards could go.
    const Dataset d = test::synthetic_dataset(8, 60, 3);
    auto a = run_one(d, 33, 6, 1), b = run_one(d, 33, 6, 2);
    CHECK(relative_difference(a->model(), b->model()) > 1e-3);
}

TEST_CASE("gradient shards must be a multiple of the rank count", "[data_parallel][trainer]") {
    const Dataset d = test::synthetic_dataset(8, 60, 3);
    Room room(2);
    ThreadRank comm(room, 0, 2);
    TrainOptions o = steps_only(1);
    o.comm = &comm;
    o.grad_shards = 3;
    auto t = Trainer::create(tiny_model(32), d, o);
    REQUIRE_FALSE(t.ok());
    CHECK(t.error().message.find("multiple of the 2 ranks") != std::string::npos);
}
