// PackedLinear against a plain Eigen product, for every row count a kernel block takes
// and a padded output width (63 -> 64).
#include "core/flow/packed_linear.h"

#include <Eigen/Dense>
#include <catch2/catch.hpp>

#include <random>

using fs::flow::PackedLinear;

TEST_CASE("PackedLinear equals x W^T + b for 1..13 rows and padded widths", "[flow][kernels]") {
    std::mt19937_64 g(5);
    std::normal_distribution<float> n(0, 1);
    for (auto [in, out] : {std::pair{66, 64}, {64, 192}, {128, 64}, {63, 63}, {34, 64}}) {
        Eigen::MatrixXf W(out, in), X(13, in);
        Eigen::VectorXf b(out);
        for (Eigen::Index i = 0; i < W.size(); ++i) W.data()[i] = n(g);
        for (Eigen::Index i = 0; i < X.size(); ++i) X.data()[i] = n(g);
        for (Eigen::Index i = 0; i < b.size(); ++i) b[i] = n(g);
        using RM = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
        const RM Wr = W, Xr = X;
        PackedLinear p;
        p.pack(Wr.data(), b.data(), in, out);
        REQUIRE(p.out_pad % 32 == 0);
        for (int M = 1; M <= 13; ++M) {
            RM Y = RM::Constant(M, p.out_pad, 7.0f);
            p.apply(Y.data(), p.out_pad, Xr.data(), in, M);
            const RM ref = (Xr.topRows(M) * Wr.transpose()).rowwise() + b.transpose();
            INFO("in " << in << " out " << out << " rows " << M);
            CHECK((Y.leftCols(out) - ref).cwiseAbs().maxCoeff() < 1e-4f);
            if (p.out_pad > out) CHECK(Y.rightCols(p.out_pad - out).cwiseAbs().maxCoeff() == 0.0f);
        }
    }
}
