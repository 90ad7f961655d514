// Helpers shared by the flow tests: random tensors, random coupling heads (a fresh model's
// heads are zero, so every coupling would be the identity), and a busy machine for the
// synthesis paths' fall-back to one thread.
#pragma once

#include "core/flow/basic_flow_model.h"
#include "core/flow/kernels.h"

#include <catch2/catch.hpp>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <functional>
#include <random>
#include <string>
#include <thread>
#include <vector>

namespace fs::flow::test {

template <class T>
std::vector<T> randn(std::mt19937_64& g, size_t n, double s = 1) {
    std::normal_distribution<double> d(0, s);
    std::vector<T> v(n);
    for (auto& x : v) x = T(d(g));
    return v;
}

inline double dot(const std::vector<double>& a, const std::vector<double>& b) {
    double s = 0;
    for (size_t i = 0; i < a.size(); ++i) s += a[i] * b[i];
    return s;
}

// Checks the analytic gradient dL/dx (in `grad`) against central differences of loss()
// on every `stride`-th entry of x (double precision).
inline void check_grad(const char* what, std::vector<double>& x, const std::vector<double>& grad,
                       const std::function<double()>& loss, size_t stride = 1) {
    const double eps = 1e-5;
    double worst = 0, scale = 0;
    for (size_t i = 0; i < x.size(); i += stride) {
        const double keep = x[i];
        x[i] = keep + eps;
        const double lp = loss();
        x[i] = keep - eps;
        const double lm = loss();
        x[i] = keep;
        const double num = (lp - lm) / (2 * eps);
        worst = std::max(worst, std::abs(num - grad[i]));
        scale = std::max(scale, std::abs(num));
    }
    INFO(what << ": max |analytic - numeric| " << worst << ", max |numeric| " << scale);
    CHECK(scale > 0);
    CHECK(worst <= 1e-6 * scale);
}

// Head weights ~ N(0, s^2), then parameters_changed().
template <class T>
void randomize_heads(BasicFlowModel<T>& m, uint64_t seed, double s = 0.05) {
    std::mt19937_64 g(seed);
    std::normal_distribution<double> d(0, s);
    for (auto* p : m.parameters())
        if (p->name.find("head.") != std::string::npos)
            for (auto& v : p->value) v = T(d(g));
    m.parameters_changed();
}

// The Linear layer (kernels.h) in double and in float on the same random operands (N rows,
// x and dy with row strides ldx and ldy): forward, then backward twice, accumulated and
// then set (dx starts at 0.5, dW at 0.25). The float results' path is whatever kernel the
// shape takes; the double ones are the reference.
struct LinearCase {
    int N, in, out, ldx, ldy;
    std::vector<double> xd, Wd, bd, dyd, yd, dxd, dWd, dbd;
    std::vector<float> xf, Wf, bf, dyf, yf, dxf, dWf, dbf;
};
inline LinearCase linear_case(int N, int in, int out, int ldx, int ldy, uint64_t seed) {
    std::mt19937_64 g(seed);
    LinearCase c{N, in, out, ldx, ldy, {}, {}, {}, {}, {}, {}, {}, {}, {}, {}, {}, {}, {}, {}, {}, {}};
    c.xd = randn<double>(g, size_t(N) * ldx);
    c.Wd = randn<double>(g, size_t(out) * in);
    c.bd = randn<double>(g, size_t(out));
    c.dyd = randn<double>(g, size_t(N) * ldy);
    const auto f = [](const std::vector<double>& v) { return std::vector<float>(v.begin(), v.end()); };
    c.xf = f(c.xd), c.Wf = f(c.Wd), c.bf = f(c.bd), c.dyf = f(c.dyd);
    c.yd.assign(size_t(N) * ldy, 0), c.dxd.assign(size_t(N) * ldx, 0.5), c.dWd.assign(c.Wd.size(), 0.25), c.dbd.assign(out, 0);
    c.yf = f(c.yd), c.dxf = f(c.dxd), c.dWf = f(c.dWd), c.dbf = f(c.dbd);
    kernels::linear_forward(c.yd.data(), ldy, c.xd.data(), ldx, c.Wd.data(), c.bd.data(), N, in, out);
    kernels::linear_forward(c.yf.data(), ldy, c.xf.data(), ldx, c.Wf.data(), c.bf.data(), N, in, out);
    for (bool set : {false, true}) {
        kernels::linear_backward(c.dxd.data(), ldx, c.dWd.data(), c.dbd.data(), c.dyd.data(), ldy, c.xd.data(), ldx,
                                 c.Wd.data(), N, in, out, set);
        kernels::linear_backward(c.dxf.data(), ldx, c.dWf.data(), c.dbf.data(), c.dyf.data(), ldy, c.xf.data(), ldx,
                                 c.Wf.data(), N, in, out, set);
    }
    return c;
}
// Largest |a - b| over rows x cols at row stride ld.
inline double worst_gap(const std::vector<double>& a, const std::vector<float>& b, int rows, int cols, int ld) {
    double w = 0;
    for (int r = 0; r < rows; ++r)
        for (int c = 0; c < cols; ++c) w = std::max(w, std::abs(a[size_t(r * ld + c)] - double(b[size_t(r * ld + c)])));
    return w;
}
// The four checks every shape must pass: y and dx to 1e-4, dW and db (sums over N rows,
// twice) to 1e-3.
inline void check_linear_case(const LinearCase& c) {
    CHECK(worst_gap(c.yd, c.yf, c.N, c.out, c.ldy) < 1e-4);
    CHECK(worst_gap(c.dxd, c.dxf, c.N, c.in, c.ldx) < 1e-4);
    CHECK(worst_gap(c.dWd, c.dWf, c.out, c.in, c.in) < 1e-3);
    CHECK(worst_gap(c.dbd, c.dbf, 1, c.out, c.out) < 1e-3);
}

// A busy machine for as long as it lives: one spinning thread per core and one more, so
// that the scheduler takes turns and a team's threads get descheduled mid-frame.
struct BusyCores {
    std::atomic<bool> stop{false};
    std::vector<std::thread> hogs;
    BusyCores() {
        const unsigned n = std::max(1u, std::thread::hardware_concurrency()) + 1;
        for (unsigned i = 0; i < n; ++i)
            hogs.emplace_back([this] {
                while (!stop.load(std::memory_order_relaxed)) {
                }
            });
    }
    ~BusyCores() {
        stop = true;
        for (auto& t : hogs) t.join();
    }
};

// Synthesizes with synth() (which returns the frames) on a busy machine until thread 0 has
// gone on alone twice (at most `tries` times): every result must have the bits of `want`.
// Returns how often it went on alone.
template <class Synth, class Alone>
int busy_synthesis_bits(const std::vector<float>& want, Synth synth, Alone went_alone, int tries) {
    BusyCores busy;
    int alone = 0;
    bool same = true;
    for (int i = 0; i < tries && alone < 2; ++i) {
        same = same && synth() == want;
        alone += went_alone();
    }
    CHECK(same);
    if (alone == 0) WARN("the team never found the machine busy: only the bits of a team were checked");
    return alone;
}

}  // namespace fs::flow::test
