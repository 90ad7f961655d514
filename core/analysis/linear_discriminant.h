// Linear discriminant analysis with Ledoit-Wolf shrinkage: the directions along which the
// given classes' means lie far apart against the scatter within each class, like
// sklearn.discriminant_analysis.LinearDiscriminantAnalysis(solver="eigen", shrinkage="auto").
//
//   Sw = sum_c prior_c * LW(points of class c)    prior_c = n_c / n
//   St = LW(all points),  Sb = St - Sw
//   Sb v = lambda Sw v, eigenvalues in decreasing order, each v scaled to v^T Sw v = 1
// where LW(.) is the Ledoit-Wolf shrunk covariance of the points standardized per column
// (a column without spread keeps scale 1), scaled back. A point x maps to x . v_j (no
// centring, as sklearn's eigen solver). Sign: each direction is flipped so that its entry
// of largest magnitude is positive (sklearn leaves it to LAPACK).
//
// Input x: n x d doubles, row-major; labels: n class ids (any ints). Owns nothing past the call.
#pragma once

#include "core/common/error.h"

#include <vector>

namespace fs::analysis {

struct LinearDiscriminant {
    int dim = 0;                                     // d
    int k = 0;                                       // directions kept
    std::vector<double> scalings;                    // d x k, row-major: column j is direction j
    std::vector<double> explained_variance_ratio;    // k: lambda_j / sum of all lambda
};

// k is clipped to min(classes - 1, d). Errors: d < 1, fewer than 2 classes, a class of
// fewer than 2 points, labels not n, k < 1, a non-finite value, or a within-class scatter
// that is not positive definite.
Result<LinearDiscriminant> fit_linear_discriminant(const double* x, int n, int d, const std::vector<int>& labels, int k);

// n x k, row-major: x_i . scalings[:, j]. x is n x lda.dim.
std::vector<double> lda_transform(const LinearDiscriminant& lda, const double* x, int n);

}  // namespace fs::analysis
