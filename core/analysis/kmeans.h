// k-means clustering of n points in d dimensions (Lloyd's iterations from greedy k-means++ seeds),
// like sklearn.cluster.KMeans(n_clusters=k, n_init=restarts): every restart seeds and
// iterates, the one of least inertia is kept. Deterministic for a seed, on any thread count.
//
// Input x: n x d doubles, row-major. Owns nothing past the call.
#pragma once

#include "core/common/error.h"

#include <cstdint>
#include <vector>

namespace fs::analysis {

struct KMeans {
    int k = 0, dim = 0;
    std::vector<double> centres;   // k x dim, row-major: each cluster's mean
    std::vector<int> labels;       // n, each in [0, k): the nearest centre
    double inertia = 0;            // sum over points of the squared distance to their centre
};

// Errors: n < 1, d < 1, k < 1, k > n, restarts < 1, or a non-finite value (named by row
// and column). A cluster that empties takes the point farthest from its centre, so every
// label in [0, k) is used.
Result<KMeans> kmeans(const double* x, int n, int d, int k, int restarts, uint64_t seed);

}  // namespace fs::analysis
