#include "core/analysis/pca.h"

#include "core/common/finite.h"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <string>

namespace fs::analysis {

Result<Pca> fit_pca(const float* x, int n, int d, int k) {
    if (n < 2) return make_error("PCA needs at least 2 codes, got " + std::to_string(n));
    if (d < 1) return make_error("PCA needs codes of at least 1 dimension");
    if (k < 1) return make_error("PCA needs k >= 1 directions, got " + std::to_string(k));
    if (Status st = check_finite_rows(x, n, d, "code"); !st) return st.error();
    k = std::min({k, n, d});

    Eigen::MatrixXd a(n, d);
    for (int i = 0; i < n; ++i)
        for (int c = 0; c < d; ++c) a(i, c) = x[static_cast<size_t>(i) * d + c];
    const Eigen::RowVectorXd mean = a.colwise().mean();
    a.rowwise() -= mean;
    Eigen::BDCSVD<Eigen::MatrixXd> svd(a, Eigen::ComputeThinV);
    const Eigen::VectorXd& s = svd.singularValues();   // decreasing
    const Eigen::MatrixXd& v = svd.matrixV();           // d x min(n, d)

    Pca p;
    p.dim = d;
    p.k = k;
    p.samples = n;
    p.mean.resize(static_cast<size_t>(d));
    for (int c = 0; c < d; ++c) p.mean[static_cast<size_t>(c)] = static_cast<float>(mean(c));
    p.total_variance = a.squaredNorm() / (n - 1);
    p.components.resize(static_cast<size_t>(k) * d);
    for (int i = 0; i < k; ++i) {
        int big = 0;
        for (int c = 1; c < d; ++c)
            if (std::abs(v(c, i)) > std::abs(v(big, i))) big = c;
        const double sign = v(big, i) < 0 ? -1.0 : 1.0;
        for (int c = 0; c < d; ++c) p.components[static_cast<size_t>(i) * d + c] = static_cast<float>(sign * v(c, i));
        const double var = s(i) * s(i) / (n - 1);
        p.explained_variance.push_back(var);
        p.explained_variance_ratio.push_back(p.total_variance > 0 ? var / p.total_variance : 0.0);
    }
    return p;
}

std::vector<float> pca_project(const Pca& pca, const float* x, int n) {
    std::vector<float> out(static_cast<size_t>(n) * pca.k);
    for (int i = 0; i < n; ++i)
        for (int j = 0; j < pca.k; ++j) {
            double s = 0;
            for (int c = 0; c < pca.dim; ++c)
                s += (static_cast<double>(x[static_cast<size_t>(i) * pca.dim + c]) - pca.mean[static_cast<size_t>(c)]) *
                     pca.components[static_cast<size_t>(j) * pca.dim + c];
            out[static_cast<size_t>(i) * pca.k + j] = static_cast<float>(s);
        }
    return out;
}

std::vector<float> pca_reconstruct(const Pca& pca, const float* scores, int n) {
    std::vector<float> out(static_cast<size_t>(n) * pca.dim);
    for (int i = 0; i < n; ++i)
        for (int c = 0; c < pca.dim; ++c) {
            double s = pca.mean[static_cast<size_t>(c)];
            for (int j = 0; j < pca.k; ++j)
                s += static_cast<double>(scores[static_cast<size_t>(i) * pca.k + j]) * pca.components[static_cast<size_t>(j) * pca.dim + c];
            out[static_cast<size_t>(i) * pca.dim + c] = static_cast<float>(s);
        }
    return out;
}

}  // namespace fs::analysis
