// Adam against torch.optim.Adam and a hand-written step; the Noam schedule against the
// peer's model.noam_lr; clipping against torch.nn.utils.clip_grad_value_/clip_grad_norm_.
#include "core/train/adam.h"
#include "core/train/lr_schedule.h"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <limits>

using fs::flow::Parameter;
using fs::train::Adam;

static Parameter make_param(std::vector<float> v, bool trainable = true) {
    const size_t n = v.size();
    return Parameter{std::string("p"), {static_cast<int64_t>(n)}, std::move(v),
                     std::vector<float>(trainable ? n : 0, 0.0f), trainable};
}

TEST_CASE("Adam's first step matches the hand-computed update", "[adam]") {
    Parameter p = make_param({1.0f});
    Adam adam({&p});
    p.grad = {0.5f};
    adam.step(0.1);
    // m = 0.1 * 0.5, v = 0.001 * 0.25; bias-corrected m^ = 0.5, v^ = 0.25:
    // p = 1 - 0.1 * 0.5 / (sqrt(0.25) + 1e-8).
    const double expected = 1.0 - 0.1 * 0.5 / (0.5 + 1e-8);
    CHECK(p.value[0] == Approx(expected).epsilon(1e-7));
    CHECK(adam.m[0][0] == Approx(0.05f));
    CHECK(adam.v[0][0] == Approx(0.00025f));
    CHECK(adam.steps() == 1);

    // Second step, g = -1, by the formulas in double.
    p.grad = {-1.0f};
    adam.step(0.1);
    const double m = 0.9 * 0.05 - 0.1, v = 0.999 * 0.00025 + 0.001;
    const double mh = m / (1 - 0.81), vh = v / (1 - 0.999 * 0.999);
    CHECK(p.value[0] == Approx(expected - 0.1 * mh / (std::sqrt(vh) + 1e-8)).epsilon(1e-6));
}

TEST_CASE("Adam matches torch.optim.Adam over three steps", "[adam]") {
    // Reference values printed by torch 1.13 (Adam lr 0.01, betas 0.9/0.999, eps 1e-8).
    Parameter p = make_param({1.0f, -2.0f, 0.5f, 3.0f});
    Parameter buffer = make_param({7.0f}, false);
    Adam adam({&p, &buffer}, {});
    REQUIRE(adam.params().size() == 1);   // buffers are not optimised
    const float grads[3][4] = {{0.5f, -1.0f, 2.0f, 1e-3f}, {-1.0f, 0.25f, 2.0f, -1e-3f}, {0.1f, 0.1f, -3.0f, 0.0f}};
    const double expected[3][4] = {
        {0.9900000095367432, -1.9900000095367432, 0.49000000953674316, 2.990000009536743},
        {0.9936610460281372, -1.9853053092956543, 0.48000001907348633, 2.9905264377593994},
        {0.9959103465080261, -1.9823107719421387, 0.4793490767478943, 2.9909331798553467}};
    for (int s = 0; s < 3; ++s) {
        p.grad.assign(grads[s], grads[s] + 4);
        adam.step(0.01);
        for (int i = 0; i < 4; ++i) CHECK(p.value[i] == Approx(expected[s][i]).epsilon(2e-7));
    }
    CHECK(buffer.value[0] == 7.0f);
}

TEST_CASE("Adam minimises a quadratic", "[adam]") {
    // loss = sum (x_i - t_i)^2, grad = 2 (x - t).
    Parameter p = make_param({5.0f, -3.0f, 0.0f});
    const float target[3] = {1.0f, 2.0f, -0.5f};
    Adam adam({&p});
    for (int it = 0; it < 2000; ++it) {
        for (int i = 0; i < 3; ++i) p.grad[i] = 2 * (p.value[i] - target[i]);
        adam.step(0.05);
    }
    for (int i = 0; i < 3; ++i) CHECK(p.value[i] == Approx(target[i]).margin(1e-3));
}

TEST_CASE("Noam schedule matches the peer's noam_lr", "[schedule]") {
    fs::train::LrSchedule s{1e-4, 1000, false};
    // base * min(step / warmup, sqrt(warmup / step)), floored at base after warm-up.
    CHECK(s.at(1) == Approx(1e-7));
    CHECK(s.at(500) == Approx(5e-5));
    CHECK(s.at(1000) == Approx(1e-4));
    CHECK(s.at(4000) == Approx(1e-4));
    fs::train::LrSchedule d{1e-4, 1000, true};
    CHECK(d.at(250) == Approx(2.5e-5));
    CHECK(d.at(1000) == Approx(1e-4));
    CHECK(d.at(4000) == Approx(1e-4 * std::sqrt(1000.0 / 4000.0)));
    CHECK(d.at(100000) == Approx(1e-5));
    fs::train::LrSchedule c{1e-3, 0, false};
    CHECK(c.at(1) == 1e-3);
    CHECK(c.at(123456) == 1e-3);
}

TEST_CASE("Adam over a long parameter: the vector body and its tail follow the formulas", "[adam]") {
    // torch's four-element case above only reaches the loop's tail; 1,003 elements run the
    // vectorised body too. Each element against the formulas in double, three steps.
    const size_t n = 1003;
    std::vector<float> init(n);
    for (size_t i = 0; i < n; ++i) init[i] = float(int(i % 17) - 8) * 0.25f;
    Parameter p = make_param(init);
    Adam adam({&p});
    std::vector<double> x(init.begin(), init.end()), m(n, 0.0), v(n, 0.0);
    for (int t = 1; t <= 3; ++t) {
        for (size_t i = 0; i < n; ++i) p.grad[i] = float(int((i * 7 + size_t(t)) % 13) - 6) * 0.1f;
        adam.step(0.01);
        const double bc1 = 1 - std::pow(0.9, t), bc2 = 1 - std::pow(0.999, t);
        for (size_t i = 0; i < n; ++i) {
            const double g = p.grad[i];
            m[i] = 0.9 * m[i] + 0.1 * g;
            v[i] = 0.999 * v[i] + 0.001 * g * g;
            x[i] -= 0.01 / bc1 * m[i] / (std::sqrt(v[i]) / std::sqrt(bc2) + 1e-8);
        }
    }
    for (size_t i = 0; i < n; ++i) CHECK(p.value[i] == Approx(x[i]).epsilon(1e-6).margin(1e-7));
}

TEST_CASE("gradient clipping by value then by norm matches torch", "[clip]") {
    Parameter a = make_param({0, 0, 0}), b = make_param({0, 0});
    a.grad = {10.f, -7.f, 1.f};
    b.grad = {3.f, -0.5f};
    std::vector<Parameter*> ps{&a, &b};
    const double norm = fs::train::clip_gradients(ps, 5.0, 4.0);
    // torch: clip_grad_value_(5) then clip_grad_norm_(4) returns 7.762087 and these grads.
    CHECK(norm == Approx(7.762087345123291));
    CHECK(a.grad[0] == Approx(2.5766263008117676));
    CHECK(a.grad[1] == Approx(-2.5766263008117676));
    CHECK(a.grad[2] == Approx(0.5153252482414246));
    CHECK(b.grad[0] == Approx(1.545975685119629));
    CHECK(b.grad[1] == Approx(-0.2576626241207123));
    CHECK(fs::train::grad_norm(ps) == Approx(4.0).epsilon(1e-5));
}

TEST_CASE("clipping off leaves gradients alone and reports the norm", "[clip]") {
    Parameter a = make_param({0, 0});
    a.grad = {3.f, 4.f};
    std::vector<Parameter*> ps{&a};
    CHECK(fs::train::clip_gradients(ps, 0, 0) == Approx(5.0));
    CHECK(a.grad[0] == 3.f);
    CHECK(a.grad[1] == 4.f);
    // Norm below the limit: unchanged.
    CHECK(fs::train::clip_gradients(ps, 0, 10) == Approx(5.0));
    CHECK(a.grad[1] == 4.f);
}

TEST_CASE("a non-finite gradient gives a non-finite norm", "[clip]") {
    Parameter a = make_param({0, 0});
    a.grad = {1.f, std::numeric_limits<float>::quiet_NaN()};
    std::vector<Parameter*> ps{&a};
    CHECK_FALSE(std::isfinite(fs::train::clip_gradients(ps, 5, 100)));
    a.grad = {1.f, std::numeric_limits<float>::infinity()};
    CHECK_FALSE(std::isfinite(fs::train::clip_gradients(ps, 0, 100)));
}

TEST_CASE("clipping long gradients: every element clipped, the norm as a double sum, NaN anywhere seen", "[clip]") {
    // Long enough for the eight-lane body and a tail (1,003 = 125 x 8 + 3).
    Parameter a = make_param(std::vector<float>(1003, 0.f));
    std::vector<Parameter*> ps{&a};
    auto fill = [&] {
        for (size_t i = 0; i < a.grad.size(); ++i) a.grad[i] = float(int(i % 23) - 11) * 0.75f;   // -8.25 .. 8.25
    };
    fill();
    double want = 0;
    for (float g : a.grad) {
        const double c = std::min(5.0, std::max(-5.0, double(g)));
        want += c * c;
    }
    CHECK(fs::train::clip_gradients(ps, 5.0, 0) == Approx(std::sqrt(want)).epsilon(1e-12));
    for (size_t i = 0; i < a.grad.size(); ++i) {
        const float g = float(int(i % 23) - 11) * 0.75f;
        CHECK(a.grad[i] == std::min(5.f, std::max(-5.f, g)));
    }
    // A NaN in the body and one in the tail: the norm is not finite and the NaN is kept.
    for (size_t at : {size_t(517), size_t(1001)}) {
        fill();
        a.grad[at] = std::numeric_limits<float>::quiet_NaN();
        CHECK_FALSE(std::isfinite(fs::train::clip_gradients(ps, 5.0, 100)));
        CHECK(std::isnan(a.grad[at]));
    }
    // Infinities clip to the limit, as torch's clip_grad_value_.
    fill();
    a.grad[300] = -std::numeric_limits<float>::infinity();
    fs::train::clip_gradients(ps, 5.0, 0);
    CHECK(a.grad[300] == -5.f);
}
