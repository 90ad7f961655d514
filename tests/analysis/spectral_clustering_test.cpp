#include "core/analysis/spectral_clustering.h"

#include <catch2/catch.hpp>

#include <limits>
#include <set>
#include <vector>

using fs::analysis::eigengap_clusters;
using fs::analysis::spectral_clustering;

namespace {

// Three cliques of 4, 5 and 6 nodes (affinity 1 inside), each tied to the next by one weak
// edge (0.05): a graph of three parts.
std::vector<double> three_parts(int* n) {
    const int sizes[3] = {4, 5, 6};
    *n = 15;
    std::vector<double> a(225, 0.0);
    int start = 0;
    for (int s : sizes) {
        for (int i = start; i < start + s; ++i)
            for (int j = start; j < start + s; ++j)
                if (i != j) a[static_cast<size_t>(i) * 15 + j] = 1;
        start += s;
    }
    a[3 * 15 + 4] = a[4 * 15 + 3] = 0.05;
    a[8 * 15 + 9] = a[9 * 15 + 8] = 0.05;
    return a;
}

}  // namespace

TEST_CASE("spectral clustering recovers a graph's loosely tied parts", "[spectral_clustering]") {
    int n = 0;
    const auto a = three_parts(&n);
    auto labels = spectral_clustering(a.data(), n, 3, 4, 0);
    REQUIRE(labels);
    const int part[15] = {0, 0, 0, 0, 1, 1, 1, 1, 1, 2, 2, 2, 2, 2, 2};
    std::set<std::pair<int, int>> pairs;
    for (int i = 0; i < n; ++i) pairs.insert({part[i], (*labels)[static_cast<size_t>(i)]});
    CHECK(pairs.size() == 3);   // one label per part, a different one for each
}

TEST_CASE("the eigengap counts a graph's parts", "[spectral_clustering]") {
    int n = 0;
    const auto a = three_parts(&n);
    auto k = eigengap_clusters(a.data(), n, 8);
    REQUIRE(k);
    CHECK(*k == 3);
}

TEST_CASE("spectral clustering refuses unusable graphs", "[spectral_clustering]") {
    int n = 0;
    auto a = three_parts(&n);
    CHECK_FALSE(spectral_clustering(a.data(), n, 0, 1, 0));
    CHECK_FALSE(spectral_clustering(a.data(), n, 16, 1, 0));
    CHECK_FALSE(eigengap_clusters(a.data(), n, 1));
    CHECK_FALSE(eigengap_clusters(a.data(), n, 15));
    auto asym = a;
    asym[1] = 0.5;   // (0, 1) no longer equals (1, 0)
    CHECK_FALSE(spectral_clustering(asym.data(), n, 3, 1, 0));
    auto negative = a;
    negative[1] = negative[15] = -1;
    CHECK_FALSE(eigengap_clusters(negative.data(), n, 4));
    auto lonely = a;
    for (int j = 0; j < n; ++j) lonely[static_cast<size_t>(j)] = lonely[static_cast<size_t>(j) * 15] = 0;   // node 0 without edges
    auto e = spectral_clustering(lonely.data(), n, 3, 1, 0);
    REQUIRE_FALSE(e);
    CHECK(e.error().message.find("node 0") != std::string::npos);
    auto nan = a;
    nan[2] = nan[30] = std::numeric_limits<double>::quiet_NaN();
    CHECK_FALSE(spectral_clustering(nan.data(), n, 3, 1, 0));
}
