// Flow properties: exact inverse in float32, log-det = log|det J| of a numerical Jacobian,
// wen2021's key/value cache = recomputation, encode(synthesize(z)) = z, ActNorm data init,
// thread-count determinism, configurations as JSON.
#include "core/common/thread_pool.h"
#include "core/flow/basic_flow_model.h"
#include "core/flow/flow_model.h"
#include "core/flow/isa.h"
#include "flow/flow_test_util.h"

#include <Eigen/Dense>
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <random>

using namespace fs;
using namespace fs::flow;

namespace {

using test::randn;
using test::randomize_heads;
FlowConfig cfg(const std::string& name, int K, int window = 22) {
    FlowConfig c = FlowConfig::named(name).value();
    c.steps = K;
    c.window = window;
    return c;
}
bool sanitized() { return std::getenv("FLOWSTYLE_SANITIZED") != nullptr; }

// A float model with ActNorm initialised on random poses x and controls c (tau + Tn
// frames, tau = fc.context) and random heads, and latents z for Tn synthesized frames.
struct SynthCase {
    BasicFlowModel<float> m;
    std::vector<float> x, c, z;
};
SynthCase synth_case(const FlowConfig& fc, uint64_t model_seed, uint64_t data_seed, int Tn, double head_scale = 0.1) {
    auto m = BasicFlowModel<float>::create(fc, model_seed).value();
    std::mt19937_64 g(data_seed);
    const int N = fc.context + Tn;
    auto x = randn<float>(g, size_t(N) * kD), c = randn<float>(g, size_t(N) * kDC);
    m.data_init(BasicWindowBatch<float>{1, N, x.data(), c.data()});
    randomize_heads(m, data_seed + 1, head_scale);
    auto z = randn<float>(g, size_t(Tn) * kD);
    return {std::move(m), std::move(x), std::move(c), std::move(z)};
}

}  // namespace

TEST_CASE("inverse(forward(x)) = x in float32", "[flow][inverse]") {
    for (std::string name : {"compact", "baseline", "lstm", "wen2021"}) {
        DYNAMIC_SECTION(name) {
            const int K = name == "wen2021" ? (sanitized() ? 2 : 4) : 16;
            auto m = BasicFlowModel<float>::create(cfg(name, K), 2).value();
            std::mt19937_64 g(3);
            const int tau = m.config().context, B = name == "wen2021" ? 2 : 64, N = name == "wen2021" ? 32 : 11;
            auto x = randn<float>(g, size_t(B) * N * kD, 1.5), c = randn<float>(g, size_t(B) * N * kDC);
            BasicWindowBatch<float> b{B, N, x.data(), c.data()};
            m.data_init(b);
            // head scale as the golden sets: weight ~ 0.5 / sqrt(fan_in)
            randomize_heads(m, 4, name == "wen2021" ? 0.02 : 0.0625);
            auto x2 = randn<float>(g, x.size(), 1.0);
            BasicWindowBatch<float> b2{B, N, x2.data(), c.data()};
            const size_t rows = size_t(B) * (N - tau);
            std::vector<float> z(rows * kD), xi(rows * kD);
            std::vector<double> ld(rows);
            m.forward_rows(b2, z.data(), ld.data());
            m.inverse_rows(b2, z.data(), xi.data());
            double err = 0, zspread = 0;
            for (size_t r = 0; r < rows; ++r)
                for (int j = 0; j < kD; ++j) {
                    const size_t w = r / size_t(N - tau), t = tau + r % size_t(N - tau);
                    err = std::max(err, double(std::abs(xi[r * kD + j] - x2[(w * N + t) * kD + j])));
                    zspread = std::max(zspread, double(std::abs(z[r * kD + j] - x2[(w * N + t) * kD + j])));
                }
            WARN(name << " K=" << K << ": max |f^-1(f(x)) - x| " << err << " (max |z - x| " << zspread << ")");
            CHECK(zspread > 0.1);   // the flow does something
            CHECK(err < 1e-4);
        }
    }
}

TEST_CASE("log-det matches a numerical Jacobian (double)", "[flow][logdet]") {
    for (std::string name : {"compact", "baseline", "lstm", "wen2021"}) {
        for (int K : {1, 2}) {
            if (K == 2 && name == "wen2021" && sanitized()) continue;   // too slow sanitized; K = 1 still runs
            DYNAMIC_SECTION(name << " K=" << K) {
                auto m = BasicFlowModel<double>::create(cfg(name, K, 2), 5).value();
                std::mt19937_64 g(9);
                const int tau = m.config().context, Tn = name == "wen2021" ? (K == 1 ? 2 : 1) : 1, N = tau + Tn;
                auto x = randn<double>(g, size_t(4) * N * kD), c = randn<double>(g, size_t(4) * N * kDC);
                m.data_init(BasicWindowBatch<double>{4, N, x.data(), c.data()});
                randomize_heads(m, 6, name == "wen2021" ? 0.05 : 0.2);
                BasicWindowBatch<double> b{1, N, x.data(), c.data()};
                const int D = Tn * kD;
                const size_t Dz = static_cast<size_t>(D), Tz = static_cast<size_t>(Tn);
                std::vector<double> z(Dz), zp(Dz), zm(Dz), ld(Tz), tmp(Tz);
                m.forward_rows(b, z.data(), ld.data());
                Eigen::MatrixXd J(D, D);
                const double eps = 1e-5;
                for (int i = 0; i < D; ++i) {
                    double& xi = x[size_t(tau) * kD + size_t(i)];
                    const double keep = xi;
                    xi = keep + eps;
                    m.forward_rows(b, zp.data(), tmp.data());
                    xi = keep - eps;
                    m.forward_rows(b, zm.data(), tmp.data());
                    xi = keep;
                    for (int o = 0; o < D; ++o) J(o, i) = (zp[size_t(o)] - zm[size_t(o)]) / (2 * eps);
                }
                // frame t depends only on frames <= t (block lower triangular); per-frame log-det
                // is its diagonal block's
                double total = 0;
                for (int t = 0; t < Tn; ++t) {
                    const double lj = std::log(std::abs(J.block(t * kD, t * kD, kD, kD).determinant()));
                    INFO("frame " << t << ": numeric " << lj << ", flow " << ld[size_t(t)]);
                    CHECK(std::abs(lj - ld[size_t(t)]) < 1e-6 * (1 + std::abs(lj)));
                    total += ld[size_t(t)];
                    for (int u = t + 1; u < Tn; ++u) CHECK(J.block(t * kD, u * kD, kD, kD).cwiseAbs().maxCoeff() < 1e-9);
                }
                CHECK(std::abs(std::log(std::abs(J.determinant())) - total) < 1e-6 * (1 + std::abs(total)));
            }
        }
    }
}

// double, K = 2, W = 5 over 14 frames so the rings wrap: the cached synthesis equals the
// recomputation, and encode(synthesize(z)) = z.
static void check_wen2021_cached_synthesis(int tau) {
    auto m = BasicFlowModel<double>::create(cfg("wen2021", 2, 5).with_context(tau).value(), 7).value();
    REQUIRE(m.config().d_model == 31 + 63 * tau + 3 * (tau + 1));
    std::mt19937_64 g(12);
    const int Tn = 14, N = tau + Tn;
    auto x = randn<double>(g, size_t(4) * N * kD), c = randn<double>(g, size_t(N) * kDC * 4);
    m.data_init(BasicWindowBatch<double>{4, N, x.data(), c.data()});
    randomize_heads(m, 8, 0.05);
    auto z = randn<double>(g, size_t(Tn) * kD);
    std::vector<double> a(size_t(N) * kD), bref(size_t(N) * kD), z2(size_t(Tn) * kD);
    m.synthesize(z.data(), Tn, x.data(), c.data(), a.data());
    m.synthesize_uncached(z.data(), Tn, x.data(), c.data(), bref.data());
    double d = 0;
    for (size_t i = 0; i < a.size(); ++i) d = std::max(d, std::abs(a[i] - bref[i]));
    INFO("cached vs uncached synthesis: max diff " << d);
    CHECK(d < 1e-10);
    m.encode(a.data(), c.data(), N, z2.data(), nullptr);
    double dz = 0;
    for (size_t i = 0; i < z.size(); ++i) dz = std::max(dz, std::abs(z[i] - z2[i]));
    CHECK(dz < 1e-10);
}

TEST_CASE("wen2021 cached synthesis equals recomputation, encode(synthesize(z)) = z", "[flow][synth]") {
    check_wen2021_cached_synthesis(kDefaultContextFrames);
}

TEST_CASE("wen2021 windows at an absolute position: the PE follows it, modulo the trained positions", "[flow][positions]") {
    FlowConfig fc = cfg("wen2021", 2, 5);
    fc.positions = 40;
    auto m = BasicFlowModel<double>::create(fc, 7).value();
    std::mt19937_64 g(21);
    const int B = 3, N = kDefaultContextFrames + 6;
    auto x = randn<double>(g, size_t(B) * N * kD), c = randn<double>(g, size_t(B) * N * kDC);
    m.data_init(BasicWindowBatch<double>{B, N, x.data(), c.data()});
    randomize_heads(m, 9, 0.05);
    auto nll_at = [&](int64_t p) { return m.nll(BasicWindowBatch<double>{B, N, x.data(), c.data(), p}, false); };
    const double at0 = nll_at(0), at7 = nll_at(7);
    CHECK(at7 != at0);              // the position reaches the tokens
    CHECK(nll_at(7 + 40) == at7);   // and wraps at FlowConfig::positions
    CHECK(nll_at(40) == at0);
    // encode runs a clip from position 0: its first window's rows are the batch at 0.
    std::vector<double> z(size_t(N - kDefaultContextFrames) * kD), logp(size_t(N - kDefaultContextFrames));
    m.encode(x.data(), c.data(), N, z.data(), logp.data());
    double first = 0;
    for (double v : logp) first -= v;
    const double per_frame = first / (N - kDefaultContextFrames);
    const double window0 = m.nll(BasicWindowBatch<double>{1, N, x.data(), c.data(), 0}, false);
    CHECK(per_frame == Approx(window0).epsilon(1e-12));
}

TEST_CASE("compact, baseline and lstm: encode(synthesize(z)) = z in float32", "[flow][synth]") {
    for (std::string name : {"compact", "baseline", "lstm"}) {
        auto [m, x, c, z] = synth_case(cfg(name, 16), 7, 13, 30);
        const int Tn = 30, N = m.config().context + Tn;
        std::mt19937_64 g(14);
        // Synthesis runs one frame at a time, encode all 30 rows at once. The second round
        // changes every coupling weight and calls parameters_changed(): derived inverse
        // state that did not follow would break the round trip.
        for (int round = 0; round < 2; ++round) {
            if (round == 1) {
                std::normal_distribution<double> d(0, 0.02);
                for (auto* p : m.parameters())
                    if (p->name.find(".coupling.") != std::string::npos)
                        for (auto& v : p->value) v += float(d(g));
                m.parameters_changed();
            }
            std::vector<float> out(size_t(N) * kD), z2(size_t(Tn) * kD);
            m.synthesize(z.data(), Tn, x.data(), c.data(), out.data());
            m.encode(out.data(), c.data(), N, z2.data(), nullptr);
            double dz = 0;
            for (size_t i = 0; i < z.size(); ++i) dz = std::max(dz, double(std::abs(z[i] - z2[i])));
            INFO(name << " round " << round);
            CHECK(dz < 1e-3);
        }
    }
}

TEST_CASE("compact split-frame synthesis equals the generic inverse, at any thread count", "[flow][synth][threads]") {
    // layers 1, 2 (shipped) and 3: the last-layer split, two barriers, alternating buffers
    for (int layers : {1, 2, 3}) {
        FlowConfig fc = cfg("compact", 16);
        fc.layers = layers;
        auto [m, x, c, z] = synth_case(fc, 3, 21, 40);
        const int Tn = 40, N = m.config().context + Tn;
        std::vector<float> ref(size_t(N) * kD), one(ref.size()), two(ref.size()), three(ref.size());
        m.synthesize_uncached(z.data(), Tn, x.data(), c.data(), ref.data());
        m.synthesize(z.data(), Tn, x.data(), c.data(), one.data());
        ThreadPool p2(2), p3(3);
        m.set_thread_pool(&p2);
        m.synthesize(z.data(), Tn, x.data(), c.data(), two.data());
        m.set_thread_pool(&p3);
        m.synthesize(z.data(), Tn, x.data(), c.data(), three.data());
        m.set_thread_pool(nullptr);
        double d = 0, scale = 0;
        for (size_t i = 0; i < ref.size(); ++i) {
            d = std::max(d, double(std::abs(one[i] - ref[i])));
            scale = std::max(scale, double(std::abs(ref[i])));
        }
        INFO("layers " << layers << ": max |fast - generic| " << d << " of max |x| " << scale);
        CHECK(d < 1e-4 * std::max(1.0, scale));
        CHECK(one == two);     // bit-identical: rows are split, never re-summed
        CHECK(one == three);
    }
}

TEST_CASE("compact synthesis on a busy machine goes on with thread 0 alone, with the same bits", "[flow][synth][threads]") {
    auto [m, x, c, z] = synth_case(cfg("compact", 16), 3, 21, 60);
    const int Tn = 60, N = m.config().context + Tn;
    std::vector<float> one(size_t(N) * kD), out(one.size());
    m.synthesize(z.data(), Tn, x.data(), c.data(), one.data());
    CHECK(m.last_synthesis().team.threads == 1);
    ThreadPool p2(2);
    m.set_thread_pool(&p2);
    m.synthesize(z.data(), Tn, x.data(), c.data(), out.data());
    CHECK(m.last_synthesis().team.threads == 2);
    fs::flow::test::busy_synthesis_bits(
        one,
        [&] {
            m.synthesize(z.data(), Tn, x.data(), c.data(), out.data());
            return out;
        },
        [&] { return m.last_synthesis().team.alone_from >= 0; }, 40);
    m.set_thread_pool(nullptr);
}

TEST_CASE("at contexts 4 and 17 synthesis inverts the training path, the split-frame path the generic one",
          "[flow][synth][context]") {
    for (int tau : {4, 17}) {
        for (std::string name : {"compact", "baseline", "lstm"}) {
            DYNAMIC_SECTION(name << " context " << tau) {
                const FlowConfig fc = cfg(name, sanitized() ? 4 : 16).with_context(tau).value();   // sanitized: fewer steps
                // Heads half as large as at context 10: a narrower context makes the MLP's
                // first layer wider in its init (1 / sqrt(fan in)), and the 16 couplings'
                // scales would grow the 30 frames without bound (the baseline at tau 4: 3e10).
                auto [m, x, c, z] = synth_case(fc, 7, 13, 30, 0.05);
                REQUIRE(m.config().context == tau);
                const int Tn = 30, N = tau + Tn;
                std::vector<float> out(size_t(N) * kD), ref(out.size()), z2(size_t(Tn) * kD);
                m.synthesize(z.data(), Tn, x.data(), c.data(), out.data());
                CHECK(std::equal(out.begin(), out.begin() + tau * kD, x.begin()));   // the first tau are the initial poses
                m.encode(out.data(), c.data(), N, z2.data(), nullptr);
                double dz = 0;
                for (size_t i = 0; i < z.size(); ++i) dz = std::max(dz, double(std::abs(z[i] - z2[i])));
                float mx = 0;
                for (float v : out) mx = std::max(mx, std::abs(v));
                INFO("max |x| " << mx);
                CHECK(mx < 100);   // a bounded synthesis, so the float round trip means something
                CHECK(dz < 1e-3);
                if (name != "compact") continue;
                // the split-frame path (its rings of tau frames) against the generic inverse
                m.synthesize_uncached(z.data(), Tn, x.data(), c.data(), ref.data());
                double d = 0, scale = 0;
                for (size_t i = 0; i < ref.size(); ++i) {
                    d = std::max(d, double(std::abs(out[i] - ref[i])));
                    scale = std::max(scale, double(std::abs(ref[i])));
                }
                INFO("max |fast - generic| " << d << " of max |x| " << scale);
                CHECK(d < 1e-4 * std::max(1.0, scale));
                ThreadPool p3(3);
                std::vector<float> three(out.size());
                m.set_thread_pool(&p3);
                m.synthesize(z.data(), Tn, x.data(), c.data(), three.data());
                m.set_thread_pool(nullptr);
                CHECK(three == out);
            }
        }
        DYNAMIC_SECTION("wen2021 context " << tau) { check_wen2021_cached_synthesis(tau); }
    }
}

TEST_CASE("compact and lstm: a long window's rows are the same bits as one-frame windows of them", "[flow][threads]") {
    // Rows of a long window share tau - 1 of their tau context frames with the next, and
    // the compact conditioner embeds each shared frame once (Rows::ctx_frames); one-frame
    // windows share nothing. Three windows of 17 predicted frames against 51 one-frame
    // windows cut from them: the same rows, so the same z, log-dets, NLL and gradients,
    // on one thread and on two (whose chunks split the rows mid-window).
    for (std::string name : {"compact", "lstm"}) {
        DYNAMIC_SECTION(name) {
            auto m = BasicFlowModel<float>::create(cfg(name, 4), 7).value();
            const int tau = m.config().context, Tn = 17, W = 3, N = tau + Tn;
            std::mt19937_64 g(9);
            const auto x = randn<float>(g, size_t(W) * N * kD), c = randn<float>(g, size_t(W) * N * kDC);
            const BasicWindowBatch<float> longb{W, N, x.data(), c.data()};
            std::vector<float> xs, cs;   // window (w, i): frames i .. i + tau of long window w
            for (int w = 0; w < W; ++w)
                for (int i = 0; i < Tn; ++i) {
                    const size_t f0 = size_t(w) * N + size_t(i);
                    xs.insert(xs.end(), x.begin() + long(f0 * kD), x.begin() + long((f0 + tau + 1) * kD));
                    cs.insert(cs.end(), c.begin() + long(f0 * kDC), c.begin() + long((f0 + tau + 1) * kDC));
                }
            const BasicWindowBatch<float> shortb{W * Tn, tau + 1, xs.data(), cs.data()};
            m.data_init(longb);
            randomize_heads(m, 10, 0.0625);
            ThreadPool pool(2);
            for (ThreadPool* p : {static_cast<ThreadPool*>(nullptr), &pool}) {
                INFO("threads " << (p ? 2 : 1));
                m.set_thread_pool(p);
                const size_t rows = size_t(W) * Tn;
                std::vector<float> z1(rows * kD), z2(rows * kD);
                std::vector<double> ld1(rows), ld2(rows);
                m.forward_rows(longb, z1.data(), ld1.data());
                m.forward_rows(shortb, z2.data(), ld2.data());
                CHECK(z1 == z2);
                CHECK(ld1 == ld2);
                const auto grads = [&](const BasicWindowBatch<float>& b, double& nll) {
                    m.zero_grad();
                    nll = m.nll(b, true);
                    std::vector<float> gr;
                    for (auto* q : m.parameters()) gr.insert(gr.end(), q->grad.begin(), q->grad.end());
                    return gr;
                };
                double n1 = 0, n2 = 0;
                const std::vector<float> g1 = grads(longb, n1), g2 = grads(shortb, n2);
                CHECK(n1 == n2);
                const bool same = g1 == g2;   // bitwise
                CHECK(same);
            }
        }
    }
}

TEST_CASE("ActNorm data init gives zero mean, unit variance at step 0", "[flow]") {
    auto m = BasicFlowModel<double>::create(cfg("compact", 2), 1).value();
    std::mt19937_64 g(2);
    const int tau = m.config().context, B = 200, N = tau + 1;
    auto x = randn<double>(g, size_t(B) * N * kD, 3.0), c = randn<double>(g, size_t(B) * N * kDC);
    for (auto& v : x) v += 0.7;
    CHECK(!m.initialized());
    m.data_init(BasicWindowBatch<double>{B, N, x.data(), c.data()});
    CHECK(m.initialized());
    const auto& b = m.find("steps.0.actnorm.b")->value;
    const auto& lg = m.find("steps.0.actnorm.logs")->value;
    for (int j = 0; j < kD; ++j) {
        double mean = 0, var = 0;
        for (int i = 0; i < B; ++i) mean += (x[(size_t(i) * N + tau) * kD + j] + b[j]) * std::exp(lg[j]);
        mean /= B;
        for (int i = 0; i < B; ++i) {
            const double y = (x[(size_t(i) * N + tau) * kD + j] + b[j]) * std::exp(lg[j]) - mean;
            var += y * y;
        }
        var /= B;
        CHECK(std::abs(mean) < 1e-9);
        CHECK(std::abs(var - 1) < 1e-4);
    }
}

TEST_CASE("nll and gradients are deterministic for a thread count and agree across counts", "[flow][threads]") {
    auto make = [] {
        auto m = FlowModel::create(cfg("compact", 4), 3).value();
        return m;
    };
    std::mt19937_64 g(5);
    const int B = 37, N = 11;
    auto x = randn<float>(g, size_t(B) * N * kD), c = randn<float>(g, size_t(B) * N * kDC);
    WindowBatch b{B, N, x.data(), c.data()};
    ThreadPool pool(2);
    std::vector<float> g1, g2a, g2b;
    double l1 = 0, l2a = 0, l2b = 0;
    for (int run = 0; run < 3; ++run) {
        auto m = make();
        REQUIRE(m.data_init(b));
        if (run > 0) m.set_thread_pool(&pool);
        m.zero_grad();
        const double l = m.nll(b, true);
        std::vector<float> gr;
        for (auto* p : m.parameters()) gr.insert(gr.end(), p->grad.begin(), p->grad.end());
        if (run == 0) { l1 = l; g1 = gr; }
        if (run == 1) { l2a = l; g2a = gr; }
        if (run == 2) { l2b = l; g2b = gr; }
    }
    CHECK(l2a == l2b);
    const bool same = g2a == g2b;   // bitwise
    CHECK(same);
    CHECK(std::abs(l1 - l2a) < 1e-4 * std::abs(l1));
    double d = 0, s = 0;
    for (size_t i = 0; i < g1.size(); ++i) {
        d = std::max(d, double(std::abs(g1[i] - g2a[i])));
        s = std::max(s, double(std::abs(g1[i])));
    }
    CHECK(d < 1e-4 * s);
}

TEST_CASE("configurations are data: JSON round trip, named, errors", "[flow][config]") {
    for (std::string n : {"compact", "wen2021", "baseline", "lstm"}) {
        auto c = FlowConfig::named(n);
        REQUIRE(c.ok());
        auto back = FlowConfig::from_json(c->to_json());
        REQUIRE(back.ok());
        CHECK(back->to_json() == c->to_json());
    }
    CHECK(FlowConfig::named("wen2021")->batch == 100);
    CHECK(FlowConfig::named("wen2021")->train_frames == 32);
    CHECK(FlowConfig::named("compact")->lr == 1e-3);
    CHECK(!FlowConfig::from_json({{"conditioner", "gru"}}).ok());
    CHECK(!FlowConfig::from_json({{"conditioner", "lstm"}, {"layers", 2}}).ok());
    CHECK(!FlowConfig::from_json({{"conditioner", "lstm"}, {"d_model", 0}}).ok());
    CHECK(!FlowConfig::from_json({{"steps", "many"}}).ok());
    CHECK(!FlowConfig::from_json({{"bogus", 1}}).ok());
    CHECK(!FlowConfig::named("/nonexistent/config.json").ok());
    // parameter counts as the peer's
    CHECK(FlowModel::create(*FlowConfig::named("compact"), 0)->num_trainable() == 1320944);
    // lstm, per step: LSTM 4H x (66 + H) + 4H, head (H + 34) x F + F, F x 64 + 64 (H 128, F 256)
    CHECK(FlowModel::create(*FlowConfig::named("lstm"), 0)->num_trainable() == 16 * (158016 + 4095));
}

TEST_CASE("thread pool splits deterministically", "[common][threads]") {
    ThreadPool pool(3);
    std::vector<int> owner(100, -1);
    pool.parallel_for(100, [&](int ci, int64_t b, int64_t e) {
        for (int64_t i = b; i < e; ++i) owner[size_t(i)] = ci;
    });
    for (int i = 0; i < 100; ++i) {
        const int expect = i < 34 ? 0 : (i < 67 ? 1 : 2);
        CHECK(owner[size_t(i)] == expect);
    }
}

// The batched products in bf16 (FlowModel::set_batched_precision): on wen2021 the NLL and
// its gradient stay within bfloat16's rounding of fp32 and differ from it (the products
// did run in bf16); compact, and CPUs without AVX512_BF16, are refused with the reason.
TEST_CASE("wen2021 nll and gradient with bf16 products stay near fp32, compact refuses", "[flow][bf16]") {
    FlowConfig cc = cfg("compact", 1, 5);
    auto compact = FlowModel::create(cc, 1).value();
    const Status sc = compact.set_batched_precision(Precision::bf16);
    REQUIRE_FALSE(sc.ok());
    CHECK(sc.error().str().find(bf16_available() ? "only the wen2021" : "bf16 products: ") != std::string::npos);
    CHECK(compact.set_batched_precision(Precision::fp32).ok());

    auto m = FlowModel::create(cfg("wen2021", 2, 5), 7).value();
    const Status st = m.set_batched_precision(Precision::bf16);
    if (!bf16_available()) {
        REQUIRE_FALSE(st.ok());
        CHECK(st.error().str().find(bf16_unavailable_reason()) != std::string::npos);
        return;
    }
    REQUIRE(st.ok());
    REQUIRE(m.set_batched_precision(Precision::fp32).ok());
    std::mt19937_64 g(31);
    const int B = 4, N = kDefaultContextFrames + 14;   // 56 predicted rows: the blocked kernel's sizes
    auto x = randn<float>(g, size_t(B) * N * kD), c = randn<float>(g, size_t(B) * N * kDC);
    const WindowBatch batch{B, N, x.data(), c.data()};
    REQUIRE(m.data_init(batch).ok());
    randomize_heads(m.basic(), 9, 0.05);
    const auto run = [&](Precision p, std::vector<float>& grad) {
        REQUIRE(m.set_batched_precision(p).ok());
        m.zero_grad();
        const double nll = m.nll(batch, true);
        grad.clear();
        for (const Parameter* q : m.parameters()) grad.insert(grad.end(), q->grad.begin(), q->grad.end());
        return nll;
    };
    std::vector<float> g32, g16;
    const double n32 = run(Precision::fp32, g32), n16 = run(Precision::bf16, g16);
    double dot = 0, a2 = 0, b2 = 0;
    for (size_t i = 0; i < g32.size(); ++i) {
        dot += double(g32[i]) * g16[i];
        a2 += double(g32[i]) * g32[i];
        b2 += double(g16[i]) * g16[i];
    }
    INFO("nll fp32 " << n32 << " bf16 " << n16 << ", gradient cosine " << dot / std::sqrt(a2 * b2));
    CHECK(n16 != n32);
    CHECK(std::abs(n16 - n32) < 2e-3 * std::abs(n32) + 1e-2);
    CHECK(dot / std::sqrt(a2 * b2) > 0.999);
}
