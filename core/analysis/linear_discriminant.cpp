#include "core/analysis/linear_discriminant.h"

#include "core/common/finite.h"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <map>
#include <string>

namespace fs::analysis {
namespace {

// sklearn.covariance.ledoit_wolf on x standardized per column, scaled back
// (discriminant_analysis._cov with shrinkage="auto").
Eigen::MatrixXd shrunk_covariance(Eigen::MatrixXd x) {
    const double n = static_cast<double>(x.rows());
    const Eigen::Index p = x.cols();
    x.rowwise() -= x.colwise().mean();
    Eigen::VectorXd scale = (x.colwise().squaredNorm() / n).cwiseSqrt().transpose();
    for (Eigen::Index c = 0; c < p; ++c)
        if (scale(c) == 0) scale(c) = 1;
    x = x * scale.cwiseInverse().asDiagonal();
    const Eigen::MatrixXd emp = x.transpose() * x / n;
    const Eigen::MatrixXd x2 = x.cwiseAbs2();
    const double mu = emp.trace() / static_cast<double>(p);
    const double beta_ = (x2.transpose() * x2).sum();
    const double delta_ = (x.transpose() * x).cwiseAbs2().sum() / (n * n);
    double beta = 1.0 / (static_cast<double>(p) * n) * (beta_ / n - delta_);
    const double delta = (delta_ - 2.0 * mu * emp.trace() + static_cast<double>(p) * mu * mu) / static_cast<double>(p);
    beta = std::min(beta, delta);
    const double shrinkage = beta == 0 ? 0.0 : beta / delta;
    Eigen::MatrixXd s = (1.0 - shrinkage) * emp;
    s.diagonal().array() += shrinkage * mu;
    return scale.asDiagonal() * s * scale.asDiagonal();
}

}  // namespace

Result<LinearDiscriminant> fit_linear_discriminant(const double* x, int n, int d, const std::vector<int>& labels, int k) {
    if (d < 1) return make_error("linear discriminant needs points of at least 1 dimension");
    if (labels.size() != static_cast<size_t>(n))
        return make_error("linear discriminant needs a label per point: " + std::to_string(labels.size()) + " labels for " +
                          std::to_string(n) + " points");
    if (k < 1) return make_error("linear discriminant needs k >= 1 directions, got " + std::to_string(k));
    if (Status st = check_finite_rows(x, n, d, "point"); !st) return st.error();
    std::map<int, std::vector<int>> members;
    for (int i = 0; i < n; ++i) members[labels[static_cast<size_t>(i)]].push_back(i);
    if (members.size() < 2) return make_error("linear discriminant needs at least 2 classes, got " + std::to_string(members.size()));
    for (const auto& [label, rows] : members)
        if (rows.size() < 2)
            return make_error("linear discriminant needs at least 2 points per class; class " + std::to_string(label) + " has " +
                              std::to_string(rows.size()));

    const Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>> all(x, n, d);
    Eigen::MatrixXd sw = Eigen::MatrixXd::Zero(d, d);
    for (const auto& [label, rows] : members) {
        Eigen::MatrixXd g(static_cast<Eigen::Index>(rows.size()), d);
        for (size_t r = 0; r < rows.size(); ++r) g.row(static_cast<Eigen::Index>(r)) = all.row(rows[r]);
        sw += static_cast<double>(rows.size()) / n * shrunk_covariance(std::move(g));
    }
    const Eigen::MatrixXd sb = shrunk_covariance(all) - sw;
    Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> es(sb, sw, Eigen::ComputeEigenvectors | Eigen::Ax_lBx);
    if (es.info() != Eigen::Success) return make_error("linear discriminant: the within-class scatter is not positive definite");

    LinearDiscriminant lda;
    lda.dim = d;
    lda.k = std::min({k, static_cast<int>(members.size()) - 1, d});
    lda.scalings.resize(static_cast<size_t>(d) * lda.k);
    const Eigen::VectorXd& ev = es.eigenvalues();   // increasing
    const double total = ev.sum();
    for (int j = 0; j < lda.k; ++j) {
        const Eigen::VectorXd v = es.eigenvectors().col(d - 1 - j);
        Eigen::Index big = 0;
        v.cwiseAbs().maxCoeff(&big);
        const double sign = v(big) < 0 ? -1.0 : 1.0;
        for (int c = 0; c < d; ++c) lda.scalings[static_cast<size_t>(c) * lda.k + j] = sign * v(c);
        lda.explained_variance_ratio.push_back(total != 0 ? ev(d - 1 - j) / total : 0.0);
    }
    return lda;
}

std::vector<double> lda_transform(const LinearDiscriminant& lda, const double* x, int n) {
    std::vector<double> out(static_cast<size_t>(n) * lda.k, 0.0);
    for (int i = 0; i < n; ++i)
        for (int c = 0; c < lda.dim; ++c) {
            const double v = x[static_cast<size_t>(i) * lda.dim + c];
            for (int j = 0; j < lda.k; ++j) out[static_cast<size_t>(i) * lda.k + j] += v * lda.scalings[static_cast<size_t>(c) * lda.k + j];
        }
    return out;
}

}  // namespace fs::analysis
