#include "core/analysis/linear_discriminant.h"

#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <vector>

using fs::analysis::fit_linear_discriminant;
using fs::analysis::lda_transform;

namespace {

// 18 points in 4-D, three classes of 6 (numpy default_rng(35) normals around three
// centres, rounded to 2 decimals). The references below were computed once with
// scikit-learn 1.2.1 (Debian python3-sklearn): LinearDiscriminantAnalysis(solver="eigen",
// shrinkage="auto", n_components=2).fit(X, y): explained_variance_ratio_ and transform(X).
const std::vector<double> kX = {-1.14, 0.77,  1.15,  0.74,  1.45,  0.00,  -1.42, -0.06, 0.48,  0.42,  -0.60, -2.06,
                                2.09,  -0.00, 0.47,  -0.64, -0.82, 0.64,  0.95,  -0.94, -0.56, -0.70, -1.09, -0.83,
                                1.88,  -1.25, 1.14,  -1.43, 1.61,  2.28,  -1.42, 0.04,  2.62,  2.20,  -1.90, 1.52,
                                0.89,  2.40,  0.14,  0.55,  1.69,  2.09,  -0.07, 1.28,  0.71,  0.52,  -0.66, 0.61,
                                -1.63, 0.39,  1.53,  -1.38, 0.25,  0.89,  1.13,  -1.89, -1.18, 0.83,  1.34,  -2.66,
                                -1.81, 1.11,  1.28,  -0.37, 0.66,  2.93,  0.44,  -1.48, 1.55,  1.85,  1.29,  -1.95};
const std::vector<int> kLabels = {0, 0, 0, 0, 0, 0, 1, 1, 1, 1, 1, 1, 2, 2, 2, 2, 2, 2};

}  // namespace

TEST_CASE("the shrunk linear discriminant matches scikit-learn up to each direction's sign", "[linear_discriminant]") {
    auto lda = fit_linear_discriminant(kX.data(), 18, 4, kLabels, 2);
    REQUIRE(lda);
    REQUIRE(lda->k == 2);
    CHECK(lda->explained_variance_ratio[0] == Approx(0.63195278).epsilon(1e-6));
    CHECK(lda->explained_variance_ratio[1] == Approx(0.19502789).epsilon(1e-6));
    const auto t = lda_transform(*lda, kX.data(), 18);
    const double ref[3][2] = {{0.48041439, 2.0378655}, {-1.93061656, -0.38766537}, {2.06574693, -0.36103586}};
    const int rows[3] = {0, 7, 13};
    for (int j = 0; j < 2; ++j) {
        const double sign = (t[static_cast<size_t>(rows[0]) * 2 + j] < 0) == (ref[0][j] < 0) ? 1.0 : -1.0;
        for (int r = 0; r < 3; ++r) CHECK(sign * t[static_cast<size_t>(rows[r]) * 2 + j] == Approx(ref[r][j]).epsilon(1e-6));
    }
}

TEST_CASE("the discriminant keeps at most classes - 1 directions and takes any label values", "[linear_discriminant]") {
    std::vector<int> odd(kLabels.size());
    for (size_t i = 0; i < odd.size(); ++i) odd[i] = kLabels[i] * 7 - 3;
    auto a = fit_linear_discriminant(kX.data(), 18, 4, kLabels, 10);
    auto b = fit_linear_discriminant(kX.data(), 18, 4, odd, 10);
    REQUIRE(a);
    REQUIRE(b);
    CHECK(a->k == 2);
    for (size_t i = 0; i < a->scalings.size(); ++i) CHECK(a->scalings[i] == Approx(b->scalings[i]));
}

TEST_CASE("the discriminant refuses unusable input", "[linear_discriminant]") {
    CHECK_FALSE(fit_linear_discriminant(kX.data(), 18, 4, std::vector<int>(18, 1), 2));    // one class
    CHECK_FALSE(fit_linear_discriminant(kX.data(), 18, 4, {0, 1, 2}, 2));                  // labels not one per point
    CHECK_FALSE(fit_linear_discriminant(kX.data(), 18, 0, kLabels, 2));                    // no dimension
    CHECK_FALSE(fit_linear_discriminant(kX.data(), 18, 4, kLabels, 0));                    // no direction
    std::vector<int> lone = kLabels;
    lone[17] = 9;                                                                          // a class of one point
    CHECK_FALSE(fit_linear_discriminant(kX.data(), 18, 4, lone, 2));
    std::vector<double> bad = kX;
    bad[5] = std::numeric_limits<double>::quiet_NaN();
    auto e = fit_linear_discriminant(bad.data(), 18, 4, kLabels, 2);
    REQUIRE_FALSE(e);
    CHECK(e.error().message.find("point 1") != std::string::npos);
}
