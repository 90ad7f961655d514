#include "core/analysis/spectral_clustering.h"

#include "core/analysis/kmeans.h"

#include <Eigen/Dense>

#include <cmath>
#include <string>

namespace fs::analysis {
namespace {

struct Spectrum {
    Eigen::VectorXd values;    // L's eigenvalues, increasing
    Eigen::MatrixXd vectors;   // n x n, columns
    Eigen::VectorXd root_degree;
};

Result<Spectrum> normalized_laplacian(const double* a, int n) {
    if (n < 2) return make_error("a graph needs at least 2 nodes, got " + std::to_string(n));
    Eigen::MatrixXd w(n, n);
    for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j) {
            const double v = a[static_cast<size_t>(i) * n + j], t = a[static_cast<size_t>(j) * n + i];
            if (!std::isfinite(v) || v < 0)
                return make_error("affinity (" + std::to_string(i) + ", " + std::to_string(j) + ") is not a finite value >= 0");
            if (std::abs(v - t) > 1e-9 * std::max(1.0, std::abs(v)))
                return make_error("affinity is not symmetric at (" + std::to_string(i) + ", " + std::to_string(j) + ")");
            w(i, j) = i == j ? 0.0 : v;
        }
    Spectrum s;
    s.root_degree = w.rowwise().sum().cwiseSqrt();
    for (int i = 0; i < n; ++i)
        if (s.root_degree(i) == 0) return make_error("node " + std::to_string(i) + " of the graph has no edge");
    const Eigen::VectorXd inv = s.root_degree.cwiseInverse();
    const Eigen::MatrixXd l = Eigen::MatrixXd::Identity(n, n) - inv.asDiagonal() * w * inv.asDiagonal();
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(l);
    if (es.info() != Eigen::Success) return make_error("the graph's Laplacian has no eigen-decomposition");
    s.values = es.eigenvalues();
    s.vectors = es.eigenvectors();
    return s;
}

}  // namespace

Result<std::vector<int>> spectral_clustering(const double* affinity, int n, int k, int restarts, uint64_t seed) {
    auto s = normalized_laplacian(affinity, n);
    if (!s) return s.error();
    if (k < 1 || k > n) return make_error("spectral clustering needs 1 <= k <= nodes, got k = " + std::to_string(k));
    std::vector<double> rows(static_cast<size_t>(n) * k);
    for (int j = 0; j < k; ++j) {
        Eigen::VectorXd v = s->vectors.col(j).cwiseQuotient(s->root_degree);
        Eigen::Index big = 0;
        v.cwiseAbs().maxCoeff(&big);
        if (v(big) < 0) v = -v;   // a deterministic sign, as sklearn's
        for (int i = 0; i < n; ++i) rows[static_cast<size_t>(i) * k + j] = v(i);
    }
    auto m = kmeans(rows.data(), n, k, k, restarts, seed);
    if (!m) return m.error();
    return m->labels;
}

Result<int> eigengap_clusters(const double* affinity, int n, int max_k) {
    auto s = normalized_laplacian(affinity, n);
    if (!s) return s.error();
    if (max_k < 2 || max_k >= n)
        return make_error("the eigengap needs 2 <= max_k < nodes, got max_k = " + std::to_string(max_k) + " for " + std::to_string(n) + " nodes");
    int best = 2;
    for (int k = 2; k <= max_k; ++k)
        if (s->values(k) - s->values(k - 1) > s->values(best) - s->values(best - 1)) best = k;
    return best;
}

}  // namespace fs::analysis
