#include "core/flow/gemm.h"

#include "core/flow/isa.h"

#include <Eigen/Core>

#include <stdexcept>
#include <vector>

namespace fs::flow {

namespace {

// Each thread's packing buffer, grown to the widest product it has run; 64-byte aligned
// for the kernel's aligned panel loads (Eigen's allocator gives 32 in the AVX2 build).
float* workspace(int64_t floats) {
    thread_local std::vector<float> buf;
    const size_t need = size_t(floats) + 16;
    if (buf.size() < need) buf.assign(need, 0.0f);
    const uintptr_t p = reinterpret_cast<uintptr_t>(buf.data());
    return reinterpret_cast<float*>((p + 63) & ~uintptr_t(63));
}

using RowMat = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
using CMap = Eigen::Map<const RowMat, Eigen::Unaligned, Eigen::OuterStride<>>;
using Map = Eigen::Map<RowMat, Eigen::Unaligned, Eigen::OuterStride<>>;

void gemm_eigen(const GemmArgs& g) {
    Map C(g.C, g.M, g.N, Eigen::OuterStride<>(g.ldc));
    const CMap A(g.A, g.trans_a ? g.K : g.M, g.trans_a ? g.M : g.K, Eigen::OuterStride<>(g.lda));
    const CMap B(g.B, g.trans_b ? g.N : g.K, g.trans_b ? g.K : g.N, Eigen::OuterStride<>(g.ldb));
    const auto product = [&](auto&& a, auto&& b) {
        if (g.accumulate) {
            C.noalias() += a * b;
        } else {
            C.noalias() = a * b;
            if (g.bias) C.rowwise() += Eigen::Map<const Eigen::RowVectorXf>(g.bias, g.N);
        }
    };
    if (g.trans_a && g.trans_b) product(A.transpose(), B.transpose());
    else if (g.trans_a) product(A.transpose(), B);
    else if (g.trans_b) product(A, B.transpose());
    else product(A, B);
}

}  // namespace

bool gemm_blocked() {
    static const bool ok = kernel_isa() == Isa::Avx512 && detail::gemm_avx512_built();
    return ok;
}

const char* gemm_kernel_name(Precision precision) {
    if (precision == Precision::bf16) return "blocked-bf16-avx512bf16";
    return gemm_blocked() ? "blocked-fp32-avx512" : "eigen";
}

void gemm(const GemmArgs& g, Precision precision) {
    if (precision == Precision::bf16) {
        if (!bf16_available() || !detail::gemm_bf16_built())
            throw std::logic_error(std::string("bf16 products: ") +
                                   (bf16_unavailable_reason() ? bf16_unavailable_reason() : "not built"));
        detail::gemm_bf16_avx512(g, workspace(detail::gemm_workspace_floats(g.N)));
        return;
    }
    if (gemm_in_place(g)) {
        detail::gemm_f32_in_place_avx512(g);
        return;
    }
    if (gemm_blocked()) {
        detail::gemm_f32_avx512(g, workspace(detail::gemm_workspace_floats(g.N)));
        return;
    }
    gemm_eigen(g);
}

}  // namespace fs::flow
