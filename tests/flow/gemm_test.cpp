// The blocked GEMM (core/flow/gemm.h, gemm_kernels.h) against a double reference for every
// transpose, tails of the 12 x 32 tile and of the 16-wide packing, several k blocks, row
// strides wider than the matrix, bias and accumulation; its split invariance (rows and
// 32-column blocks computed apart give the same bits); that weight gradients read in place
// give the packed kernel's bits; and the bf16 kernel against the
// same product of bfloat16-rounded inputs. The kernels run only where this CPU has them.
#include "core/flow/gemm.h"
#include "core/flow/isa.h"
#include "core/flow/kernels.h"
#include "flow/flow_test_util.h"

#include <catch2/catch.hpp>

#include <cmath>
#include <cstring>
#include <random>
#include <stdexcept>
#include <tuple>
#include <vector>

namespace {

using fs::flow::GemmArgs;
using fs::flow::Precision;

struct Case {
    bool ta, tb;
    int64_t M, N, K;
};

// float -> the nearest bfloat16 (ties to even), as a float.
float bf16_round(float f) {
    uint32_t u;
    std::memcpy(&u, &f, 4);
    u = (u + 0x7fffu + ((u >> 16) & 1u)) & 0xffff0000u;
    std::memcpy(&f, &u, 4);
    return f;
}

// Operands stored with strides wider than their rows, and a C with a guard column.
struct Problem {
    Case c;
    int64_t lda, ldb, ldc;
    std::vector<float> A, B, C0, bias;
    Problem(Case c_, uint64_t seed) : c(c_) {
        std::mt19937_64 g(seed);
        std::normal_distribution<float> n(0, 1);
        lda = (c.ta ? c.M : c.K) + 5;
        ldb = (c.tb ? c.K : c.N) + 3;
        ldc = c.N + 7;
        A.resize(size_t((c.ta ? c.K : c.M) * lda));
        B.resize(size_t((c.tb ? c.N : c.K) * ldb));
        C0.resize(size_t(c.M * ldc));
        bias.resize(size_t(c.N));
        for (auto* v : {&A, &B, &C0, &bias})
            for (auto& e : *v) e = n(g);
    }
    float a(int64_t m, int64_t k) const { return c.ta ? A[size_t(k * lda + m)] : A[size_t(m * lda + k)]; }
    float b(int64_t k, int64_t n) const { return c.tb ? B[size_t(n * ldb + k)] : B[size_t(k * ldb + n)]; }
    GemmArgs args(float* C, const float* bias_or_null, bool accumulate) const {
        return {c.ta, c.tb, c.M, c.N, c.K, A.data(), lda, B.data(), ldb, C, ldc, bias_or_null, accumulate};
    }
    // The product in double, of the inputs as given or rounded to bfloat16.
    double ref(int64_t m, int64_t n, bool bf16) const {
        double s = 0;
        for (int64_t k = 0; k < c.K; ++k) {
            const float x = a(m, k), y = b(k, n);
            s += double(bf16 ? bf16_round(x) : x) * double(bf16 ? bf16_round(y) : y);
        }
        return s;
    }
};

const Case kCases[] = {
    {false, true, 50, 70, 600},     // forward: x W^T, three k blocks of fp32, tails everywhere
    {false, false, 37, 45, 300},    // dx = dy W
    {true, false, 29, 100, 270},    // dW = dy^T x, read in place (gemm_in_place)
    {true, false, 270, 250, 300},   // dW too large for in place: packed
    {true, true, 13, 33, 17},       // both transposed, one short k block
    {false, true, 12, 32, 16},      // exactly one tile
    {false, false, 1, 1, 1},
};

// Worst |C - want| over the matrix, and whether the guard columns kept C0's values.
void check_product(const Problem& p, const std::vector<float>& C, bool with_bias, bool accumulate, bool bf16, double tol) {
    double worst = 0;
    bool guard = true;
    for (int64_t m = 0; m < p.c.M; ++m) {
        for (int64_t n = 0; n < p.c.N; ++n) {
            double want = p.ref(m, n, bf16);
            if (accumulate) want += p.C0[size_t(m * p.ldc + n)];
            else if (with_bias) want += p.bias[size_t(n)];
            worst = std::max(worst, std::abs(want - double(C[size_t(m * p.ldc + n)])) / std::sqrt(double(p.c.K) + 1));
        }
        for (int64_t n = p.c.N; n < p.ldc; ++n) guard = guard && C[size_t(m * p.ldc + n)] == p.C0[size_t(m * p.ldc + n)];
    }
    CHECK(worst < tol);
    CHECK(guard);
}

}  // namespace

TEST_CASE("gemm equals the double product for every transpose, tail, bias and accumulation", "[flow][kernels][gemm]") {
    if (!fs::flow::gemm_blocked()) WARN("the blocked kernel does not run here: gemm() is Eigen's product");
    uint64_t seed = 1;
    for (const Case& c : kCases) {
        const Problem p(c, seed++);
        for (auto [with_bias, accumulate] : {std::pair{false, false}, {true, false}, {false, true}}) {
            INFO("ta " << c.ta << " tb " << c.tb << " M " << c.M << " N " << c.N << " K " << c.K << " bias " << with_bias
                       << " accumulate " << accumulate);
            std::vector<float> C = p.C0;
            fs::flow::gemm(p.args(C.data(), with_bias ? p.bias.data() : nullptr, accumulate));
            check_product(p, C, with_bias, accumulate, false, 5e-6);
        }
    }
}

TEST_CASE("gemm with no k writes the bias or leaves C, and says which kernel runs", "[flow][kernels][gemm]") {
    const Problem p({false, true, 20, 40, 0}, 9);
    std::vector<float> C = p.C0;
    fs::flow::gemm(p.args(C.data(), p.bias.data(), false));
    CHECK(C[0] == p.bias[0]);
    CHECK(C[size_t(19 * p.ldc + 39)] == p.bias[39]);
    C = p.C0;
    fs::flow::gemm(p.args(C.data(), p.bias.data(), true));
    CHECK(C == p.C0);
    const std::string name = fs::flow::gemm_kernel_name();
    CHECK(name == (fs::flow::gemm_blocked() ? "blocked-fp32-avx512" : "eigen"));
    CHECK(fs::flow::gemm_worth_blocking(1100, 694, 694));
    CHECK_FALSE(fs::flow::gemm_worth_blocking(1, 2082, 694));     // batch-1 synthesis: a gemv
    CHECK_FALSE(fs::flow::gemm_worth_blocking(256, 64, 64));      // compact's products
}

TEST_CASE("gemm gives the same bits for rows and column blocks computed apart", "[flow][kernels][gemm][threads]") {
    if (!fs::flow::gemm_blocked()) {
        WARN("the blocked kernel does not run here (Eigen's product promises no split invariance)");
        return;
    }
    const Problem p({false, true, 61, 100, 520}, 21);
    std::vector<float> whole = p.C0, parts = p.C0;
    fs::flow::gemm(p.args(whole.data(), p.bias.data(), false));
    // Rows [0, 25) and [25, 61), then the second part's columns [0, 64) and [64, 100).
    GemmArgs top = p.args(parts.data(), p.bias.data(), false);
    top.M = 25;
    fs::flow::gemm(top);
    for (auto [c0, c1] : {std::pair<int64_t, int64_t>{0, 64}, {64, 100}}) {
        GemmArgs g = p.args(parts.data() + 25 * p.ldc + c0, p.bias.data() + c0, false);
        g.A = p.A.data() + 25 * p.lda;
        g.M = 36;
        g.B = p.B.data() + c0 * p.ldb;   // trans_b: op(B)'s columns are B's rows
        g.N = c1 - c0;
        fs::flow::gemm(g);
    }
    CHECK(whole == parts);
}

TEST_CASE("dW products read in place give the packed kernel's bits", "[flow][kernels][gemm]") {
    if (!fs::flow::gemm_blocked()) {
        WARN("the blocked kernel does not run here: gemm() is Eigen's product");
        return;
    }
    // 270 x 250 is past the in-place size and packs; its corner 100 x 130 (and a 7-row,
    // 20-column tail) is read in place. Every element is the same chain of k blocks.
    const Problem p({true, false, 270, 250, 600}, 33);
    REQUIRE_FALSE(fs::flow::gemm_in_place(p.args(nullptr, nullptr, true)));
    for (bool accumulate : {false, true}) {
        std::vector<float> packed = p.C0;
        fs::flow::gemm(p.args(packed.data(), p.bias.data(), accumulate));
        for (auto [M, N] : {std::pair<int64_t, int64_t>{100, 130}, {7, 20}}) {
            INFO("accumulate " << accumulate << " M " << M << " N " << N);
            std::vector<float> corner = p.C0;
            GemmArgs g = p.args(corner.data(), p.bias.data(), accumulate);
            g.M = M;
            g.N = N;
            REQUIRE(fs::flow::gemm_in_place(g));
            fs::flow::gemm(g);
            bool same = true;
            for (int64_t m = 0; m < M; ++m)
                for (int64_t n = 0; n < N; ++n) same = same && corner[size_t(m * p.ldc + n)] == packed[size_t(m * p.ldc + n)];
            CHECK(same);
            CHECK(corner[size_t(M * p.ldc)] == p.C0[size_t(M * p.ldc)]);   // the row below: untouched
            CHECK(corner[size_t(N)] == p.C0[size_t(N)]);                   // the column right of it
        }
    }
}

TEST_CASE("bf16 gemm equals the product of bfloat16-rounded inputs", "[flow][kernels][gemm][bf16]") {
    if (!fs::flow::bf16_available()) {
        WARN("no AVX512_BF16 here: " << fs::flow::bf16_unavailable_reason());
        const Problem p({false, true, 40, 40, 40}, 3);
        std::vector<float> C = p.C0;
        CHECK_THROWS_AS(fs::flow::gemm(p.args(C.data(), nullptr, false), Precision::bf16), std::logic_error);
        return;
    }
    CHECK(std::string(fs::flow::gemm_kernel_name(Precision::bf16)) == "blocked-bf16-avx512bf16");
    uint64_t seed = 40;
    // Odd K (a zero high half in the last pair) and K past one bf16 block (512).
    for (Case c : {Case{false, true, 50, 70, 1201}, Case{true, false, 29, 100, 271}, Case{false, false, 13, 33, 17},
                   Case{true, true, 12, 32, 16}}) {
        const Problem p(c, seed++);
        for (bool accumulate : {false, true}) {
            INFO("ta " << c.ta << " tb " << c.tb << " M " << c.M << " N " << c.N << " K " << c.K << " accumulate "
                       << accumulate);
            std::vector<float> C = p.C0;
            fs::flow::gemm(p.args(C.data(), p.bias.data(), accumulate), Precision::bf16);
            check_product(p, C, true, accumulate, true, 2e-6);
        }
    }
}

TEST_CASE("float Linear layers on the blocked GEMM match double", "[flow][kernels][gemm]") {
    const int N = 150, in = 300, out = 70, ldx = 310, ldy = 80;
    REQUIRE(fs::flow::kernels::blocked_shape(N, out, in, Precision::fp32) == fs::flow::gemm_blocked());
    fs::flow::test::check_linear_case(fs::flow::test::linear_case(N, in, out, ldx, ldy, 8));
}
