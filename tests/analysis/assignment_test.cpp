#include "core/analysis/assignment.h"

#include <catch2/catch.hpp>

#include <algorithm>
#include <limits>
#include <numeric>
#include <random>
#include <vector>

using fs::analysis::min_cost_assignment;

TEST_CASE("the assignment matches scipy's on a fixed matrix", "[assignment]") {
    // scipy.optimize.linear_sum_assignment([[4, 1, 3], [2, 0, 5], [3, 2, 2]]): columns 1, 0, 2 (cost 5).
    const std::vector<double> c = {4, 1, 3, 2, 0, 5, 3, 2, 2};
    auto a = min_cost_assignment(c.data(), 3);
    REQUIRE(a);
    CHECK(*a == std::vector<int>{1, 0, 2});
}

TEST_CASE("the assignment is the cheapest of every permutation", "[assignment]") {
    std::mt19937_64 rng(3);
    std::uniform_real_distribution<double> u(-5, 5);
    for (int n = 1; n <= 7; ++n) {
        std::vector<double> c(static_cast<size_t>(n) * n);
        for (double& v : c) v = u(rng);
        auto a = min_cost_assignment(c.data(), n);
        REQUIRE(a);
        std::vector<int> perm(static_cast<size_t>(n));
        std::iota(perm.begin(), perm.end(), 0);
        double best = std::numeric_limits<double>::infinity();
        do {
            double s = 0;
            for (int i = 0; i < n; ++i) s += c[static_cast<size_t>(i) * n + perm[static_cast<size_t>(i)]];
            best = std::min(best, s);
        } while (std::next_permutation(perm.begin(), perm.end()));
        double got = 0;
        for (int i = 0; i < n; ++i) got += c[static_cast<size_t>(i) * n + (*a)[static_cast<size_t>(i)]];
        CHECK(got == Approx(best));
        std::vector<int> cols = *a;
        std::sort(cols.begin(), cols.end());
        for (int i = 0; i < n; ++i) CHECK(cols[static_cast<size_t>(i)] == i);
    }
}

TEST_CASE("the assignment refuses unusable costs", "[assignment]") {
    const std::vector<double> c = {1, std::numeric_limits<double>::quiet_NaN(), 0, 1};
    CHECK_FALSE(min_cost_assignment(c.data(), 2));
    CHECK_FALSE(min_cost_assignment(c.data(), 0));
}
