// attention16 on AVX-512 against the template in double (kernels.h, itself gradient-checked
// in gradcheck_test.cpp): every key count a register takes, query-only and full attention,
// the compact conditioner's interleaved Q|K|V strides, and both backward modes (add, set);
// and the forward pass's two layouts (queries one at a time, queries in lanes) bit for bit.
#include "core/flow/attention16_kernels.h"
#include "core/flow/kernels.h"
#include "flow/avx512_test_util.h"
#include "flow/flow_test_util.h"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

namespace kernels = fs::flow::kernels;
namespace detail = fs::flow::detail;

namespace {

std::vector<double> widen(const std::vector<float>& f) { return {f.begin(), f.end()}; }

double max_diff(const std::vector<float>& a, const std::vector<double>& b) {
    double m = 0;
    for (size_t i = 0; i < a.size(); ++i) m = std::max(m, std::abs(double(a[i]) - b[i]));
    return m;
}

}  // namespace

TEST_CASE("attention16 on AVX-512 equals the template in double", "[flow][kernels]") {
    if (!avx512_kernel_runs(detail::attention16_avx512_built(), "attention16")) return;
    std::mt19937_64 g(11);
    const int S = 3, H = 4, d = 16 * H, ld = 3 * d;   // one Q|K|V buffer per token, as compact's
    for (int Tk : {1, 2, 5, 11, 16})
        for (int Tq : {1, 3, Tk, 20}) {   // one query at a time (1, 3), in lanes (5 and up; 20: 16 + 4)
            INFO("Tq " << Tq << " Tk " << Tk);
            const float scale = 0.25f;
            std::vector<float> qkv = fs::flow::test::randn<float>(g, size_t(S * Tk * ld), 1.5);
            std::vector<float> qf = fs::flow::test::randn<float>(g, size_t(S * Tq * d), 1.5);
            std::vector<float> dout = fs::flow::test::randn<float>(g, size_t(S * Tq * d), 1.0);
            const std::vector<double> qkvd = widen(qkv), qd = widen(qf), doutd = widen(dout);
            const kernels::AttentionInputs<float> af{qf.data(), d, qkv.data() + d, qkv.data() + 2 * d, ld, S, Tq, Tk, H, 16,
                                                     scale};
            const kernels::AttentionInputs<double> ad{qd.data(), d, qkvd.data() + d, qkvd.data() + 2 * d, ld, S, Tq, Tk,
                                                      H, 16, double(scale)};
            std::vector<float> o(size_t(S * Tq * d)), P(size_t(S * H * Tq * Tk));
            std::vector<double> od(o.size()), Pd(P.size());
            detail::attention16_forward_avx512(o.data(), d, P.data(), af);
            kernels::attention16_forward(od.data(), d, Pd.data(), ad);
            CHECK(max_diff(o, od) < 1.6e-5);
            CHECK(max_diff(P, Pd) < 2e-6);
            for (bool set : {true, false}) {
                INFO("set " << set);
                // start from 1 so that "add" and "set" differ
                std::vector<float> dq(qf.size(), 1.0f), dkv(qkv.size(), 1.0f);
                std::vector<double> dqd(dq.size(), 1.0), dkvd(dkv.size(), 1.0);
                detail::attention16_backward_avx512({dq.data(), d, dkv.data() + d, dkv.data() + 2 * d, ld}, dout.data(), d,
                                                    P.data(), af, set);
                kernels::attention16_backward(kernels::AttentionGrads<double>{dqd.data(), d, dkvd.data() + d,
                                                                              dkvd.data() + 2 * d, ld},
                                              doutd.data(), d, Pd.data(), ad, set);
                CHECK(max_diff(dq, dqd) < 1e-5);
                CHECK(max_diff(dkv, dkvd) < 1e-5);
                // the Q columns of the Q|K|V buffer are not touched
                for (int r = 0; r < S * Tk; ++r)
                    for (int c = 0; c < d; ++c) CHECK(dkv[size_t(r * ld + c)] == 1.0f);
            }
        }
}

TEST_CASE("attention16's probabilities sum to one and ignore keys past Tk", "[flow][kernels]") {
    if (!avx512_kernel_runs(detail::attention16_avx512_built(), "attention16")) return;
    // Large scores (up to 80 after scaling) test the exponential's range; NaN keys past Tk
    // must not leak into the probabilities.
    std::mt19937_64 g(3);
    const int Tk = 7, d = 16, ld = 16;
    std::vector<float> k(16 * ld, std::nanf("")), v(16 * ld, std::nanf(""));
    const std::vector<float> kr = fs::flow::test::randn<float>(g, size_t(Tk * ld), 1.0),
                             vr = fs::flow::test::randn<float>(g, size_t(Tk * ld), 1.0),
                             q = fs::flow::test::randn<float>(g, size_t(Tk * d), 20.0);
    std::copy(kr.begin(), kr.end(), k.begin());
    std::copy(vr.begin(), vr.end(), v.begin());
    std::vector<float> o(size_t(Tk * d)), P(size_t(Tk * Tk));
    detail::attention16_forward_avx512(o.data(), d, P.data(), {q.data(), d, k.data(), v.data(), ld, 1, Tk, Tk, 1, 16, 1.0f});
    for (int i = 0; i < Tk; ++i) {
        double sum = 0;
        for (int j = 0; j < Tk; ++j) {
            CHECK(P[size_t(i * Tk + j)] >= 0.0f);
            sum += P[size_t(i * Tk + j)];
        }
        CHECK(std::abs(sum - 1.0) < 1e-6);
        for (int c = 0; c < d; ++c) CHECK(std::isfinite(o[size_t(i * d + c)]));
    }
}

TEST_CASE("attention16's queries in lanes give the bits of one query at a time", "[flow][kernels]") {
    if (!avx512_kernel_runs(detail::attention16_avx512_built(), "attention16")) return;
    // Batch-1 synthesis splits a layer's 11 token rows over threads (6 + 5, 3 + 3 + 3 + 2):
    // a row's output must not depend on which rows it ran with.
    std::mt19937_64 g(5);
    const int H = 4, d = 16 * H, ld = 3 * d;
    for (int Tk : {1, 7, 11, 16}) {
        const int Tq = Tk + 9;   // 10 to 25 rows: one or two groups of lanes
        INFO("Tq " << Tq << " Tk " << Tk);
        const std::vector<float> qkv = fs::flow::test::randn<float>(g, size_t(Tk * ld), 2.0),
                                 q = fs::flow::test::randn<float>(g, size_t(Tq * ld), 2.0);
        std::vector<float> o(size_t(Tq * d)), P(size_t(H * Tq * Tk)), o1(static_cast<size_t>(d)), P1(size_t(H * Tk));
        detail::attention16_forward_avx512(o.data(), d, P.data(),
                                           {q.data(), ld, qkv.data() + d, qkv.data() + 2 * d, ld, 1, Tq, Tk, H, 16, 0.25f});
        bool same = true;
        for (int i = 0; i < Tq; ++i) {
            detail::attention16_forward_avx512(o1.data(), d, P1.data(), {q.data() + i * ld, ld, qkv.data() + d,
                                                                         qkv.data() + 2 * d, ld, 1, 1, Tk, H, 16, 0.25f});
            for (int c = 0; c < d; ++c) same = same && o1[size_t(c)] == o[size_t(i * d + c)];
            for (int h = 0; h < H; ++h)
                for (int j = 0; j < Tk; ++j) same = same && P1[size_t(h * Tk + j)] == P[size_t((h * Tq + i) * Tk + j)];
        }
        CHECK(same);
    }
}
