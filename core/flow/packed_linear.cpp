#include "core/flow/packed_linear.h"

#include "core/flow/isa.h"
#include "core/flow/packed_linear_kernels.h"

#include <algorithm>

namespace fs::flow {

void PackedLinear::pack(const float* W, const float* bias, int in_, int out_) {
    in = in_;
    out = out_;
    out_pad = (out + kColBlock - 1) / kColBlock * kColBlock;
    wt.assign(size_t(in) * size_t(out_pad), 0.0f);
    b.assign(size_t(out_pad), 0.0f);
    for (int o = 0; o < out; ++o)
        for (int i = 0; i < in; ++i) wt[size_t(i) * size_t(out_pad) + size_t(o)] = W[size_t(o) * size_t(in) + size_t(i)];
    if (bias) std::copy(bias, bias + out, b.begin());
}

// The kernel bodies live in packed_linear_avx2.cpp and packed_linear_avx512.cpp; this picks
// the one kernel_isa() chose.
void gemm_rows(float* y, int64_t ldy, const float* x, int64_t ldx, const float* B, int64_t ldb, const float* bias,
               int64_t M, int K, int N, bool accumulate) {
    if (kernel_isa() == Isa::Avx512) detail::gemm_rows_avx512(y, ldy, x, ldx, B, ldb, bias, M, K, N, accumulate);
    else detail::gemm_rows_avx2(y, ldy, x, ldx, B, ldb, bias, M, K, N, accumulate);
}

void PackedLinear::apply(float* y, int64_t ldy, const float* x, int64_t ldx, int M) const {
    gemm_rows(y, ldy, x, ldx, wt.data(), out_pad, b.data(), M, in, out_pad, false);
}

}  // namespace fs::flow
