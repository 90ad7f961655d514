// Spectral clustering of a graph given by its affinity matrix, and the number of clusters
// the graph itself suggests.
//
// affinity: n x n doubles, row-major, symmetric, >= 0; the diagonal is ignored (as
// scipy's csgraph Laplacian does). With D the degrees (row sums off the diagonal), the
// normalized Laplacian is L = I - D^-1/2 A D^-1/2.
//   spectral_clustering: the eigenvectors of L's k smallest eigenvalues, each divided by
//     sqrt(degree) per node, then k-means on the nodes' rows (core/analysis/kmeans.h), like
//     sklearn.cluster.SpectralClustering(affinity="precomputed").
//   eigengap_clusters: the k in [2, max_k] after which L's sorted eigenvalues rise most
//     (lambda_k - lambda_{k-1}, eigenvalues numbered from 1): a graph of k loosely tied
//     parts has k eigenvalues near 0 (von Luxburg, "A tutorial on spectral clustering", 2007).
// Owns nothing past the call.
#pragma once

#include "core/common/error.h"

#include <cstdint>
#include <vector>

namespace fs::analysis {

// n labels in [0, k). Errors: as validate below, or k < 1 or k > n.
Result<std::vector<int>> spectral_clustering(const double* affinity, int n, int k, int restarts, uint64_t seed);

// Errors: as validate below, or max_k < 2 or max_k >= n.
Result<int> eigengap_clusters(const double* affinity, int n, int max_k);

}  // namespace fs::analysis
