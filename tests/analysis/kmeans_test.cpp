#include "core/analysis/kmeans.h"

#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <random>
#include <set>
#include <vector>

using fs::analysis::kmeans;

namespace {

// Three tight blobs of 20 points in 2-D around (0, 0), (10, 0) and (0, 10).
std::vector<double> blobs() {
    std::mt19937_64 rng(7);
    std::normal_distribution<double> g(0, 0.3);
    std::vector<double> x;
    const double c[3][2] = {{0, 0}, {10, 0}, {0, 10}};
    for (int b = 0; b < 3; ++b)
        for (int i = 0; i < 20; ++i) {
            x.push_back(c[b][0] + g(rng));
            x.push_back(c[b][1] + g(rng));
        }
    return x;
}

}  // namespace

TEST_CASE("k-means finds separated blobs, each its own cluster", "[kmeans]") {
    const auto x = blobs();
    auto m = kmeans(x.data(), 60, 2, 3, 4, 0);
    REQUIRE(m);
    std::set<int> seen;
    for (int b = 0; b < 3; ++b) {
        const int l = m->labels[static_cast<size_t>(b) * 20];
        for (int i = 0; i < 20; ++i) CHECK(m->labels[static_cast<size_t>(b) * 20 + i] == l);
        seen.insert(l);
    }
    CHECK(seen.size() == 3);
    // Each centre is its blob's mean, and the inertia is the sum of squared distances to it.
    double inertia = 0;
    for (int i = 0; i < 60; ++i) {
        const double* c = &m->centres[static_cast<size_t>(m->labels[static_cast<size_t>(i)]) * 2];
        inertia += std::pow(x[static_cast<size_t>(i) * 2] - c[0], 2) + std::pow(x[static_cast<size_t>(i) * 2 + 1] - c[1], 2);
    }
    CHECK(m->inertia == Approx(inertia));
    CHECK(m->inertia < 60 * 2 * 0.3 * 0.3 * 1.5);
}

TEST_CASE("k-means is deterministic for a seed and uses every cluster", "[kmeans]") {
    const auto x = blobs();
    auto a = kmeans(x.data(), 60, 2, 7, 3, 5);
    auto b = kmeans(x.data(), 60, 2, 7, 3, 5);
    REQUIRE(a);
    REQUIRE(b);
    CHECK(a->labels == b->labels);
    CHECK(std::set<int>(a->labels.begin(), a->labels.end()).size() == 7);
    // As many clusters as points: every point alone, no inertia.
    auto all = kmeans(x.data(), 60, 2, 60, 1, 1);
    REQUIRE(all);
    CHECK(std::set<int>(all->labels.begin(), all->labels.end()).size() == 60);
    CHECK(all->inertia == Approx(0).margin(1e-12));
}

TEST_CASE("k-means refuses unusable input", "[kmeans]") {
    const auto x = blobs();
    CHECK_FALSE(kmeans(x.data(), 60, 2, 0, 1, 0));     // no cluster
    CHECK_FALSE(kmeans(x.data(), 60, 2, 61, 1, 0));    // more clusters than points
    CHECK_FALSE(kmeans(x.data(), 60, 2, 3, 0, 0));     // no restart
    CHECK_FALSE(kmeans(x.data(), 0, 2, 1, 1, 0));      // no point
    auto bad = x;
    bad[9] = std::numeric_limits<double>::infinity();
    auto e = kmeans(bad.data(), 60, 2, 3, 1, 0);
    REQUIRE_FALSE(e);
    CHECK(e.error().message.find("point 4") != std::string::npos);
}
