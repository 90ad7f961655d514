// GELU on AVX-512 against the template in double (kernels.h, itself gradient-checked in
// gradcheck_test.cpp): lengths with and without a tail, values far out on both sides, and
// both backward modes (add, set).
#include "core/flow/gelu_kernels.h"
#include "core/flow/kernels.h"
#include "flow/avx512_test_util.h"

#include <catch2/catch.hpp>

#include <cmath>
#include <random>
#include <vector>

namespace kernels = fs::flow::kernels;
namespace detail = fs::flow::detail;

TEST_CASE("GELU on AVX-512 equals the template in double", "[flow][kernels]") {
    if (!avx512_kernel_runs(detail::gelu_avx512_built(), "GELU")) return;
    std::mt19937_64 g(2);
    std::normal_distribution<float> nd(0, 3);
    for (int n : {1, 15, 16, 17, 200}) {
        INFO("n " << n);
        std::vector<float> x(size_t(n) + 1), dy(x.size());
        for (auto& v : x) v = nd(g);
        for (auto& v : dy) v = nd(g);
        x[0] = -60, x[size_t(n - 1)] = 60;   // the exponential's clamps
        if (n > 2) x[1] = 0;                 // s = y / x has no quotient there
        std::vector<double> xd(x.begin(), x.end()), dyd(dy.begin(), dy.end()), yd(x.size()), dxd(x.size(), 0.5);
        kernels::gelu_forward(yd.data(), xd.data(), n);
        std::vector<float> y(x.size(), 7.0f);
        detail::gelu_forward_avx512(y.data(), x.data(), n);
        for (int i = 0; i < n; ++i) CHECK(std::abs(y[size_t(i)] - yd[size_t(i)]) < 1e-6 * (1 + std::abs(yd[size_t(i)])));
        CHECK(y[size_t(n)] == 7.0f);   // nothing past n is written
        kernels::gelu_backward(dxd.data(), dyd.data(), xd.data(), yd.data(), n);
        for (bool set : {false, true}) {
            std::vector<float> dx(x.size(), 0.5f);
            detail::gelu_backward_avx512(dx.data(), dy.data(), x.data(), y.data(), n, set);
            for (int i = 0; i < n; ++i) {
                const double want = dxd[size_t(i)] - (set ? 0.5 : 0.0);
                CHECK(std::abs(dx[size_t(i)] - want) < 2e-6 * (1 + std::abs(want)));
            }
            CHECK(dx[size_t(n)] == 0.5f);
        }
    }
}
