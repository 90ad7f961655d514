// LayerNorm of 64 channels on AVX-512 against the template in double (kernels.h, itself
// gradient-checked in gradcheck_test.cpp): row strides wider than the row, large offsets
// and scales, dx added to, dw and db accumulated over rows or left alone when null.
#include "core/flow/kernels.h"
#include "core/flow/layernorm_kernels.h"
#include "flow/avx512_test_util.h"

#include <catch2/catch.hpp>

#include <cmath>
#include <random>
#include <vector>

namespace kernels = fs::flow::kernels;
namespace detail = fs::flow::detail;

TEST_CASE("LayerNorm of 64 channels on AVX-512 equals the template in double", "[flow][kernels]") {
    if (!avx512_kernel_runs(detail::layernorm_avx512_built(), "LayerNorm")) return;
    constexpr int C = 64;
    std::mt19937_64 g(3);
    std::normal_distribution<float> nd(0, 1);
    for (int N : {1, 5, 37}) {
        INFO("rows " << N);
        const int ld = C + 16;   // rows wider than 64: the kernel must keep to its 64
        std::vector<float> x(size_t(N) * ld), dy(x.size()), w(C), b(C);
        for (int i = 0; i < N; ++i)
            for (int c = 0; c < C; ++c) {
                x[size_t(i) * ld + c] = 40.0f * float(i % 3) + (1.0f + float(i % 4)) * nd(g);   // offsets and scales
                dy[size_t(i) * ld + c] = nd(g);
            }
        for (int c = 0; c < C; ++c) w[size_t(c)] = 1.0f + 0.3f * nd(g), b[size_t(c)] = 0.2f * nd(g);
        std::vector<double> xd(x.begin(), x.end()), dyd(dy.begin(), dy.end()), wd(w.begin(), w.end()), bd(b.begin(), b.end());
        std::vector<double> yd(x.size()), md(static_cast<size_t>(N)), rd(static_cast<size_t>(N));
        kernels::layernorm_forward(yd.data(), ld, md.data(), rd.data(), xd.data(), ld, wd.data(), bd.data(), N, C);
        std::vector<float> y(x.size(), 7.0f), m(static_cast<size_t>(N)), r(static_cast<size_t>(N));
        detail::layernorm64_forward_avx512(y.data(), ld, m.data(), r.data(), x.data(), ld, w.data(), b.data(), N);
        for (int i = 0; i < N; ++i) {
            CHECK(m[size_t(i)] == Approx(md[size_t(i)]).epsilon(1e-6).margin(1e-5));
            CHECK(r[size_t(i)] == Approx(rd[size_t(i)]).epsilon(1e-5));
            for (int c = 0; c < C; ++c) CHECK(std::abs(y[size_t(i) * ld + c] - yd[size_t(i) * ld + c]) < 1e-5 * (1 + std::abs(yd[size_t(i) * ld + c])));
            for (int c = C; c < ld; ++c) CHECK(y[size_t(i) * ld + c] == 7.0f);   // nothing past the row's 64
        }
        // Backward on the double pass's saved statistics, dx added to 0.5 everywhere.
        std::vector<double> dxd(x.size(), 0.5), dwd(C, 0.25), dbd(C, -0.25);
        kernels::layernorm_backward(dxd.data(), ld, dwd.data(), dbd.data(), dyd.data(), ld, xd.data(), ld, md.data(), rd.data(), wd.data(), N, C);
        std::vector<float> mf(md.begin(), md.end()), rf(rd.begin(), rd.end());
        std::vector<float> dx(x.size(), 0.5f), dw(C, 0.25f), db(C, -0.25f);
        detail::layernorm64_backward_avx512(dx.data(), ld, dw.data(), db.data(), dy.data(), ld, x.data(), ld, mf.data(), rf.data(), w.data(), N);
        for (int i = 0; i < N; ++i) {
            for (int c = 0; c < C; ++c) {
                const double want = dxd[size_t(i) * ld + c];
                CHECK(std::abs(dx[size_t(i) * ld + c] - want) < 2e-5 * (1 + std::abs(want)));
            }
            for (int c = C; c < ld; ++c) CHECK(dx[size_t(i) * ld + c] == 0.5f);
        }
        for (int c = 0; c < C; ++c) {
            CHECK(std::abs(dw[size_t(c)] - dwd[size_t(c)]) < 1e-5 * (1 + std::abs(dwd[size_t(c)])));
            CHECK(std::abs(db[size_t(c)] - dbd[size_t(c)]) < 1e-5 * (1 + std::abs(dbd[size_t(c)])));
        }
        // Null dw and db: only dx.
        std::vector<float> dx2(x.size(), 0.5f);
        detail::layernorm64_backward_avx512(dx2.data(), ld, nullptr, nullptr, dy.data(), ld, x.data(), ld, mf.data(), rf.data(), w.data(), N);
        CHECK(dx2 == dx);
    }
}
