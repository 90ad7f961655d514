// PackedLinear against a plain Eigen product, for every row count a kernel block takes
// and a padded output width (63 -> 64); each instruction set's row kernel called directly.
#include "core/flow/isa.h"
#include "core/flow/kernels.h"
#include "core/flow/packed_linear.h"
#include "core/flow/packed_linear_kernels.h"
#include "flow/flow_test_util.h"

#include <Eigen/Dense>
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <tuple>
#include <random>
#include <vector>

using fs::flow::PackedLinear;
namespace kernels = fs::flow::kernels;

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

// The float Linear forward and backward take the row kernel for shapes like these (many
// rows, widths a multiple of 32) when the row kernels run on AVX-512; the double instance
// (gradient-checked) never does. The row kernels are also called directly, so every build checks them.
TEST_CASE("float linear_forward / linear_backward on the packed path match double", "[flow][kernels]") {
    const int N = 150, in = 64, out = 96, ldx = 70, ldy = 100;
    // (Where kernel_isa() is avx2 packed_shape() is false, and these check the Eigen path.)
    CHECK(kernels::packed_shape(N, out) == (fs::flow::kernel_isa() == fs::flow::Isa::Avx512));
    const auto c = fs::flow::test::linear_case(N, in, out, ldx, ldy, 6);
    fs::flow::test::check_linear_case(c);
    using fs::flow::test::worst_gap;

    // The row kernels themselves: forward, then dx set and accumulated (dx = 2 dy W).
    std::vector<float> yr(c.yf.size(), 0), dxr(c.dxf.size(), 0);
    kernels::linear_forward_rows(yr.data(), ldy, c.xf.data(), ldx, c.Wf.data(), c.bf.data(), N, in, out);
    CHECK(worst_gap(c.yd, yr, N, out, ldy) < 1e-4);
    std::vector<double> dx2(size_t(N) * ldx, 0);
    kernels::linear_backward<double>(dx2.data(), ldx, nullptr, nullptr, c.dyd.data(), ldy, c.xd.data(), ldx, c.Wd.data(), N,
                                     in, out, true);
    for (auto& e : dx2) e *= 2;
    kernels::linear_dx_rows(dxr.data(), ldx, c.dyf.data(), ldy, c.Wf.data(), N, in, out, true);
    kernels::linear_dx_rows(dxr.data(), ldx, c.dyf.data(), ldy, c.Wf.data(), N, in, out, false);
    CHECK(worst_gap(dx2, dxr, N, in, ldx) < 1e-4);
}

// Both variants against Eigen, set and accumulated, over panel edges (96 rows) and a row
// stride wider than N; and against each other bit for bit (one FMA per k in the same
// order). The AVX-512 one only where this CPU runs it.
TEST_CASE("gemm_rows on AVX2 and on AVX-512 equal x B + bias and each other's bits", "[flow][kernels][isa]") {
    namespace detail = fs::flow::detail;
    using RM = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
    const bool avx512 = fs::flow::avx512_available();
    if (!avx512) WARN("no AVX-512 on this CPU or build: only the AVX2 kernel is checked");
    std::mt19937_64 g(7);
    std::normal_distribution<float> n(0, 1);
    const auto fill = [&](RM& m) {
        for (Eigen::Index i = 0; i < m.size(); ++i) m.data()[i] = n(g);
    };
    // One row: up to 256 columns at once on AVX-512 (320: 256 then 64), a block at a time on AVX2.
    for (auto [M, K, N] : {std::tuple{1, 5, 32}, {1, 64, 192}, {1, 40, 320}, {6, 64, 64}, {13, 66, 96}, {97, 128, 32},
                           {200, 63, 160}}) {
        const int ldy = N + 8, ldx = K + 3, ldb = N + 16;
        RM X(M, ldx), B(K, ldb), bias(1, N), Y0(M, ldy);
        fill(X);
        fill(B);
        fill(bias);
        fill(Y0);
        const RM ref = (X.leftCols(K) * B.leftCols(N)).rowwise() + bias.row(0);
        const RM acc = Y0.leftCols(N) + X.leftCols(K) * B.leftCols(N);
        for (bool accumulate : {false, true}) {
            INFO("M " << M << " K " << K << " N " << N << (accumulate ? " accumulate" : " set"));
            RM y2 = Y0, y5 = Y0;
            detail::gemm_rows_avx2(y2.data(), ldy, X.data(), ldx, B.data(), ldb, bias.data(), M, K, N, accumulate);
            const RM& want = accumulate ? acc : ref;
            CHECK((y2.leftCols(N) - want).cwiseAbs().maxCoeff() < 1e-4f * std::max(1.0f, want.cwiseAbs().maxCoeff()));
            CHECK((y2.rightCols(ldy - N).array() == Y0.rightCols(ldy - N).array()).all());   // the stride's gap untouched
            if (avx512) {
                detail::gemm_rows_avx512(y5.data(), ldy, X.data(), ldx, B.data(), ldb, bias.data(), M, K, N, accumulate);
                CHECK((y5.array() == y2.array()).all());
            }
        }
    }
}
