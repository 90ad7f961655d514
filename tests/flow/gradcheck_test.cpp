// Every layer's backward pass against central finite differences in double precision,
// then the whole flow's NLL gradient (K = 2) for all three conditioners.
#include "core/flow/basic_flow_model.h"
#include "core/flow/kernels.h"
#include "flow/flow_test_util.h"

#include <catch2/catch.hpp>

#include <cmath>
#include <cstdlib>
#include <random>
#include <tuple>
#include <vector>

using namespace fs::flow;
using V = std::vector<double>;

namespace {

using test::check_grad;
using test::dot;
V randv(std::mt19937_64& g, size_t n, double s = 1.0) { return test::randn<double>(g, n, s); }

}  // namespace

TEST_CASE("layer backward passes match finite differences", "[flow][grad]") {
    std::mt19937_64 g(7);
    SECTION("linear") {
        const int N = 5, I = 7, O = 4;
        V x = randv(g, N * I), W = randv(g, O * I), b = randv(g, O), R = randv(g, N * O), y(N * O);
        auto loss = [&] { kernels::linear_forward(y.data(), O, x.data(), I, W.data(), b.data(), N, I, O); return dot(R, y); };
        V dx(N * I, 0), dW(O * I, 0), db(O, 0);
        kernels::linear_backward(dx.data(), I, dW.data(), db.data(), R.data(), O, x.data(), I, W.data(), N, I, O);
        check_grad("linear dx", x, dx, loss);
        check_grad("linear dW", W, dW, loss);
        check_grad("linear db", b, db, loss);
    }
    SECTION("layernorm") {
        const int N = 4, C = 9;
        V x = randv(g, N * C), w = randv(g, C), b = randv(g, C), R = randv(g, N * C), y(N * C), m(N), r(N);
        auto loss = [&] { kernels::layernorm_forward(y.data(), C, m.data(), r.data(), x.data(), C, w.data(), b.data(), N, C); return dot(R, y); };
        loss();
        V dx(N * C, 0), dw(C, 0), db(C, 0);
        kernels::layernorm_backward(dx.data(), C, dw.data(), db.data(), R.data(), C, x.data(), C, m.data(), r.data(), w.data(), N, C);
        check_grad("layernorm dx", x, dx, loss);
        check_grad("layernorm dw", w, dw, loss);
        check_grad("layernorm db", b, db, loss);
    }
    SECTION("gelu and relu") {
        const int n = 40;
        V x = randv(g, n, 2), R = randv(g, n), y(n);
        auto lg = [&] { kernels::gelu_forward(y.data(), x.data(), n); return dot(R, y); };
        V dx(n, 0);
        lg();   // y = gelu(x), which the backward pass takes
        kernels::gelu_backward(dx.data(), R.data(), x.data(), y.data(), n);
        check_grad("gelu", x, dx, lg);
        for (auto& v : x) if (std::abs(v) < 1e-3) v = 0.5;   // away from the kink
        auto lr = [&] { kernels::relu_forward(y.data(), x.data(), n); return dot(R, y); };
        lr();
        V dr(n, 0);
        kernels::relu_backward(dr.data(), R.data(), y.data(), n);
        check_grad("relu", x, dr, lr);
    }
    SECTION("softmax") {
        const int rows = 3, cols = 6;
        V x = randv(g, rows * cols), R = randv(g, rows * cols), p(rows * cols);
        auto loss = [&] { p = x; kernels::softmax_rows(p.data(), rows, cols, cols); return dot(R, p); };
        loss();
        V d = R;
        kernels::softmax_rows_backward(d.data(), p.data(), rows, cols, cols);
        check_grad("softmax", x, d, loss);
    }
    SECTION("attention, full and query-only; generic and 16-channel heads") {
        for (auto [Tq, Tk, dh] : {std::tuple{5, 5, 3}, {1, 5, 3}, {11, 11, 16}, {1, 11, 16}}) {
            const int S = 2, H = 2, d = H * dh;
            V q = randv(g, S * Tq * d), kk = randv(g, S * Tk * d), v = randv(g, S * Tk * d), R = randv(g, S * Tq * d);
            V o(S * Tq * d), P(S * H * Tq * Tk), scr(Tq * Tk);
            const double sc = 1 / std::sqrt(double(dh));
            auto loss = [&] {
                kernels::attention_forward(o.data(), d, P.data(),
                                     kernels::AttentionInputs<double>{q.data(), d, kk.data(), v.data(), d, S, Tq, Tk, H, dh, sc});
                return dot(R, o);
            };
            loss();
            V dq(q.size(), 0), dk(kk.size(), 0), dv(v.size(), 0);
            kernels::attention_backward(kernels::AttentionGrads<double>{dq.data(), d, dk.data(), dv.data(), d}, R.data(), d, P.data(),
                                  kernels::AttentionInputs<double>{q.data(), d, kk.data(), v.data(), d, S, Tq, Tk, H, dh, sc},
                                  scr.data());
            check_grad("attention dq", q, dq, loss);
            check_grad("attention dk", kk, dk, loss);
            check_grad("attention dv", v, dv, loss);
        }
    }
    SECTION("banded causal attention (mask)") {
        for (int Tn : {4, 11}) {
            const int S = 2, H = 2, dh = 3, d = H * dh, W = 4;
            V q = randv(g, S * Tn * d), kk = randv(g, S * Tn * d), v = randv(g, S * Tn * d), R = randv(g, S * Tn * d);
            V o(S * Tn * d), P(S * H * Tn * W), scr(4 * W * W);
            const double sc = 1 / std::sqrt(double(dh));
            auto loss = [&] {
                kernels::band_attention_forward(o.data(), d, P.data(),
                                          kernels::AttentionInputs<double>{q.data(), d, kk.data(), v.data(), d, S, Tn, Tn, H, dh, sc},
                                          W, scr.data());
                return dot(R, o);
            };
            loss();
            V dq(q.size(), 0), dk(kk.size(), 0), dv(v.size(), 0);
            kernels::band_attention_backward(kernels::AttentionGrads<double>{dq.data(), d, dk.data(), dv.data(), d}, R.data(), d,
                                       P.data(),
                                       kernels::AttentionInputs<double>{q.data(), d, kk.data(), v.data(), d, S, Tn, Tn, H, dh, sc},
                                       W, scr.data());
            check_grad("band attention dq", q, dq, loss);
            check_grad("band attention dk", kk, dk, loss);
            check_grad("band attention dv", v, dv, loss);
            // the band: output row j does not depend on inputs outside j-W < i <= j
            V o0 = o;
            kk[(0 * Tn + 0) * d] += 1;   // key 0 of sequence 0
            loss();
            for (int j = W; j < Tn; ++j)
                for (int c = 0; c < d; ++c) CHECK(o[(0 * Tn + j) * d + c] == o0[(0 * Tn + j) * d + c]);
        }
    }
}

namespace {

FlowConfig small_config(const std::string& name, int K) {
    FlowConfig c = FlowConfig::named(name).value();
    c.steps = K;
    if (name == "wen2021") c.window = 3;
    if (name == "baseline") c.d_ff = 16;
    if (name == "lstm") c.d_model = 8, c.d_ff = 8;
    return c;
}

// Random heads (test::randomize_heads) so the couplings and the conditioner gradients
// are not trivial.
using test::randn;
using test::randomize_heads;

// The whole flow's NLL gradient (K = 2, double) of config c, analytic with stored
// activations and with per-step recomputation, against 5-point differences of a few
// entries of every trainable tensor; B windows of N frames.
void check_flow_gradient(const FlowConfig& c, int B, int N) {
    const std::string name = c.conditioner;
    auto m = BasicFlowModel<double>::create(c, 3).value();
    std::mt19937_64 g(11);
    auto poses = randn<double>(g, size_t(B) * N * kD), ctl = randn<double>(g, size_t(B) * N * kDC);
    BasicWindowBatch<double> b{B, N, poses.data(), ctl.data()};
    m.data_init(b);
    randomize_heads(m, 5, name == "wen2021" ? 0.02 : 0.1);
    // analytic, both with stored activations and with per-step recomputation
    m.zero_grad();
    m.nll(b, true);
    std::vector<std::vector<double>> grads;
    for (auto* p : m.parameters()) grads.push_back(p->grad);
    m.set_store_budget_bytes(0);
    m.zero_grad();
    m.nll(b, true);
    size_t pi = 0;
    double recompute_diff = 0;
    for (auto* p : m.parameters()) {
        for (size_t j = 0; j < p->grad.size(); ++j)
            recompute_diff = std::max(recompute_diff, std::abs(p->grad[j] - grads[pi][j]) / (1 + std::abs(grads[pi][j])));
        ++pi;
    }
    CHECK(recompute_diff <= 1e-12);
    // numeric, a few entries of every trainable tensor
    std::mt19937_64 pick(1);
    double worst = 0;
    int checked = 0;
    pi = 0;
    // Sanitized builds (slow) check every fourth tensor once: the analytic pass above has
    // already run every buffer under the sanitizers, the numeric one adds arithmetic only.
    const bool sanitized = std::getenv("FLOWSTYLE_SANITIZED") != nullptr;
    int tensor = 0;
    for (auto* p : m.parameters()) {
        const auto& gr = grads[pi++];
        if (!p->trainable) continue;
        if (sanitized && tensor++ % 4 != 0) continue;
        const int samples = name == "wen2021" || sanitized ? 1 : 3;
        for (int s = 0; s < samples; ++s) {
            const size_t j = pick() % p->value.size();
            // 5-point central difference: truncation O(eps^4), rounding ~1e-10 here
            const double keep = p->value[j], eps = 1e-4;
            auto at = [&](double v) {
                p->value[j] = v;
                m.parameters_changed();
                return m.nll(b, false);
            };
            const double num = (-at(keep + 2 * eps) + 8 * at(keep + eps) - 8 * at(keep - eps) + at(keep - 2 * eps)) / (12 * eps);
            p->value[j] = keep;
            m.parameters_changed();
            const double err = std::abs(num - gr[j]) / (std::max(std::abs(num), std::abs(gr[j])) + 1e-3);
            INFO(p->name << "[" << j << "]: analytic " << gr[j] << ", numeric " << num);
            CHECK(err < 1e-6);
            worst = std::max(worst, err);
            ++checked;
        }
    }
    WARN(name << " (context " << c.context << "): " << checked << " gradient entries checked, worst relative error " << worst);
}

}  // namespace

TEST_CASE("whole-flow NLL gradient matches finite differences (K = 2, double)", "[flow][grad]") {
    for (std::string name : {"compact", "baseline", "lstm", "wen2021"}) {
        DYNAMIC_SECTION(name) {
            // sanitized builds (slow): wen2021 with one step; everything else as normal
            const int K = (name == "wen2021" && std::getenv("FLOWSTYLE_SANITIZED")) ? 1 : 2;
            const int B = name == "wen2021" ? 2 : 3, N = name == "wen2021" ? 15 : 12;   // wen: 5 steps, W = 3
            check_flow_gradient(small_config(name, K), B, N);
        }
    }
}

TEST_CASE("whole-flow NLL gradient at contexts 4 and 17 (K = 2, double)", "[flow][grad][context]") {
    for (int tau : {4, 17}) {
        for (std::string name : {"compact", "baseline", "lstm", "wen2021"}) {
            DYNAMIC_SECTION(name << " context " << tau) {
                const bool wen = name == "wen2021";
                const int K = (wen && std::getenv("FLOWSTYLE_SANITIZED")) ? 1 : 2;
                FlowConfig c = small_config(name, K).with_context(tau).value();
                if (wen) c.d_ff = 32;   // the width is 31 + 66 tau + 3 (1156 at 17): a narrow feed-forward keeps it quick
                REQUIRE(c.context == tau);
                // two predicted frames per row window (row models), five per wen2021 sequence (W = 3)
                check_flow_gradient(c, wen ? 2 : 3, tau + (wen ? 5 : 2));
            }
        }
    }
}
