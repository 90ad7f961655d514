// The `lstm` conditioner on its own (double): its hand-written backward through time against
// finite differences for every parameter tensor and a', and forward and backward against
// PyTorch's nn.LSTM (bench/lstm_reference/lstm_reference.py, when /usr/bin/python3 has torch).
#include "core/common/npy.h"
#include "core/flow/lstm_conditioner.h"
#include "flow/flow_test_util.h"

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>

#include <unistd.h>

using namespace fs;
using namespace fs::flow;
namespace stdfs = std::filesystem;

namespace {

using V = std::vector<double>;

// One conditioner with its inputs and an upstream gradient R = dL/dmus (L = sum(R * mus)).
struct Case {
    ParamStore<double> ps;
    std::unique_ptr<LstmConditioner<double>> cond;
    int64_t n;
    int tau = kDefaultContextFrames;   // LSTM steps: the context frames of every row
    V ctx, a, ct, R, acts, scratch, mus;
    Rows<double> rows() const {
        Rows<double> r;
        r.n = n;
        r.nseq = n;
        r.len = 1;
        r.ctx = ctx.data();
        r.ct = ct.data();
        return r;
    }
    double loss() {
        const Rows<double> r = rows();
        acts.assign(cond->acts_size(r), 0);
        mus.assign(size_t(n) * 64, 0);
        cond->forward(acts.data(), a.data(), kDA, r, mus.data(), ps);
        return test::dot(R, mus);
    }
    // dL/da (n x 31) and the flat parameter gradient, from one forward + backward.
    std::pair<V, V> grads() {
        loss();
        const Rows<double> r = rows();
        scratch.assign(cond->scratch_size(r), 0);
        V da(size_t(n) * kDA, 0), g(size_t(ps.total), 0);
        cond->backward(acts.data(), scratch.data(), a.data(), kDA, r, R.data(), da.data(), kDA, g.data(), ps);
        return {da, g};
    }
};

Case make_case(int64_t n, int H, int F, uint64_t seed, int tau = kDefaultContextFrames) {
    Case c;
    c.n = n;
    c.tau = tau;
    c.cond = std::make_unique<LstmConditioner<double>>(c.ps, "", tau, H, F);
    Rng rng(seed);
    c.cond->init(rng, c.ps);
    std::mt19937_64 g(seed);
    // a non-zero head, so the head's input (and the LSTM) get gradients
    for (size_t i = 0; i < c.ps.list.size(); ++i)
        if (c.ps.list[i].name.rfind("head.", 0) == 0) c.ps.list[i].value = test::randn<double>(g, c.ps.list[i].value.size(), 0.3);
    c.ctx = test::randn<double>(g, size_t(n) * size_t(tau) * kCtxIn);
    c.a = test::randn<double>(g, size_t(n) * kDA);
    c.ct = test::randn<double>(g, size_t(n) * kDC);
    c.R = test::randn<double>(g, size_t(n) * 64);
    return c;
}

// Every parameter tensor and a' against central differences, for tau LSTM steps.
void check_backward_through_time(int tau) {
    Case c = make_case(3, 5, 6, 7, tau);
    auto [da, g] = c.grads();
    test::check_grad("lstm da'", c.a, da, [&] { return c.loss(); });
    for (size_t i = 0; i < c.ps.list.size(); ++i) {
        auto& p = c.ps.list[i];
        const V grad(g.begin() + c.ps.offset[i], g.begin() + c.ps.offset[i] + static_cast<int64_t>(p.value.size()));
        INFO(p.name);
        test::check_grad(p.name.c_str(), p.value, grad, [&] { return c.loss(); });
    }
    // the gradient ADDS into da and g (several chunks and steps share them)
    const Rows<double> r = c.rows();
    V da2(da.size(), 1.0), g2(g.size(), 1.0);
    c.cond->backward(c.acts.data(), c.scratch.data(), c.a.data(), kDA, r, c.R.data(), da2.data(), kDA, g2.data(), c.ps);
    for (size_t i = 0; i < da.size(); ++i) CHECK(da2[i] == Approx(da[i] + 1).epsilon(1e-12));
    for (size_t i = 0; i < g.size(); ++i) CHECK(g2[i] == Approx(g[i] + 1).epsilon(1e-12));
}

}  // namespace

TEST_CASE("lstm conditioner: backward through time matches finite differences", "[flow][grad][lstm]") {
    check_backward_through_time(kDefaultContextFrames);
}

TEST_CASE("lstm conditioner: backward through time at contexts 4 and 17", "[flow][grad][lstm][context]") {
    for (int tau : {4, 17})
        DYNAMIC_SECTION("context " << tau) { check_backward_through_time(tau); }
}

TEST_CASE("lstm conditioner: rows are independent, and the context reaches the output", "[flow][lstm]") {
    Case c = make_case(4, 8, 8, 3);
    c.loss();
    const V m0 = c.mus;
    // row 2's context, a' and c_t change: only row 2's output moves
    c.ctx[size_t(2) * size_t(c.tau) * kCtxIn + 5] += 0.5;   // frame t-10, channel 5
    c.loss();
    for (int64_t i = 0; i < c.n; ++i)
        for (int k = 0; k < 64; ++k) {
            const double d = std::abs(c.mus[size_t(i * 64 + k)] - m0[size_t(i * 64 + k)]);
            if (i == 2) continue;
            CHECK(d == 0.0);
        }
    double moved = 0;
    for (int k = 0; k < 64; ++k) moved = std::max(moved, std::abs(c.mus[size_t(2 * 64 + k)] - m0[size_t(2 * 64 + k)]));
    CHECK(moved > 1e-6);   // the oldest context frame reaches h_9 through all ten steps
}

TEST_CASE("lstm conditioner matches PyTorch's nn.LSTM (forward and backward, double)", "[flow][lstm][torch]") {
    const std::string py = "/usr/bin/python3";
    const std::string script = std::string(FLOWSTYLE_SOURCE_DIR) + "/bench/lstm_reference/lstm_reference.py";
    if (!stdfs::exists(py) || std::system((py + " -c 'import torch' >/dev/null 2>&1").c_str()) != 0) {
        WARN("no /usr/bin/python3 with torch (Debian python3-torch): the PyTorch LSTM reference check is skipped");
        return;
    }
    const stdfs::path dir = stdfs::temp_directory_path() / ("flowstyle-lstm-reference-" + std::to_string(::getpid()));
    REQUIRE(std::system((py + " '" + script + "' --out '" + dir.string() + "' --seed 3 >/dev/null").c_str()) == 0);
    auto load = [&](const std::string& name) {
        auto r = read_npy((dir / (name + ".npy")).string());
        INFO(name);
        REQUIRE(r.ok());
        return r.value().to_f64();
    };
    nlohmann::json meta;
    std::ifstream(dir / "meta.json") >> meta;
    Case c;
    c.n = meta["rows"].get<int64_t>();
    // the reference's rows carry the default context (ctx is rows x 10 x 66)
    c.cond = std::make_unique<LstmConditioner<double>>(c.ps, "", kDefaultContextFrames, meta["hidden"].get<int>(),
                                                       meta["head"].get<int>());
    int loaded = 0;
    for (size_t i = 0; i < c.ps.list.size(); ++i) {
        auto& p = c.ps.list[i];
        const V v = load(p.name);
        REQUIRE(v.size() == p.value.size());
        p.value = v;
        ++loaded;
    }
    CHECK(loaded == static_cast<int>(meta["params"].size()));
    c.ctx = load("ctx");
    c.a = load("a");
    c.ct = load("ct");
    c.R = load("R");
    auto [da, g] = c.grads();
    const V mus = load("mus");
    REQUIRE(mus.size() == c.mus.size());
    double worst = 0;
    for (size_t i = 0; i < mus.size(); ++i) worst = std::max(worst, std::abs(mus[i] - c.mus[i]));
    CHECK(worst < 1e-12);
    const V ref_da = load("grad.a");
    for (size_t i = 0; i < da.size(); ++i) CHECK(da[i] == Approx(ref_da[i]).margin(1e-12));
    for (size_t i = 0; i < c.ps.list.size(); ++i) {
        const auto& p = c.ps.list[i];
        const V ref = load("grad." + p.name);
        double w = 0;
        for (size_t j = 0; j < ref.size(); ++j) w = std::max(w, std::abs(ref[j] - g[size_t(c.ps.offset[i]) + j]));
        INFO(p.name << ": max |ours - torch| " << w);
        CHECK(w < 1e-11);
    }
    stdfs::remove_all(dir);
}
