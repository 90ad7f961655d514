#include "core/flow/packed_gemv.h"

#include "core/flow/bf16_kernels.h"
#include "core/flow/packed_linear.h"

#include <cstring>

namespace fs::flow {

uint16_t bf16_round(float x) {
    uint32_t u;
    std::memcpy(&u, &x, 4);
    if ((u & 0x7F800000u) == 0x7F800000u && (u & 0x007FFFFFu)) return uint16_t((u >> 16) | 0x0040u);   // NaN: quiet
    if ((u & 0x7F800000u) == 0) return uint16_t((u >> 16) & 0x8000u);                                // denormal or 0
    u += 0x7FFFu + ((u >> 16) & 1u);
    return uint16_t(u >> 16);
}

float bf16_to_float(uint16_t h) {
    const uint32_t u = uint32_t(h) << 16;
    float x;
    std::memcpy(&x, &u, 4);
    return x;
}

void bf16_pairs(uint32_t* xpairs, const float* x, int K) { detail::bf16_pairs_avx512(xpairs, x, K); }

void PackedGemv::pack(const float* W, const float* bias, int in_, int out_, Precision p, const int* row_of) {
    in = in_;
    out = out_;
    blocks = (out + kBlock - 1) / kBlock;
    precision = p;
    b.assign(size_t(blocks) * kBlock, 0.0f);
    const auto row = [&](int r) { return W + size_t(row_of ? row_of[r] : r) * size_t(in); };
    if (bias)
        for (int r = 0; r < out; ++r) b[size_t(r)] = bias[row_of ? row_of[r] : r];
    if (p == Precision::fp32) {
        w16.clear();
        w32.assign(size_t(blocks) * size_t(in) * kBlock, 0.0f);
        for (int r = 0; r < out; ++r) {
            const float* wr = row(r);
            float* dst = w32.data() + size_t(r / kBlock) * size_t(in) * kBlock + size_t(r % kBlock);
            for (int k = 0; k < in; ++k) dst[size_t(k) * kBlock] = wr[k];
        }
    } else {
        w32.clear();
        const size_t kp = size_t(in + 1) / 2;
        w16.assign(size_t(blocks) * kp * 64, 0);
        for (int r = 0; r < out; ++r) {
            const float* wr = row(r);
            const int c = r % kBlock, half = c / 16, lane = c % 16;
            uint16_t* dst = w16.data() + size_t(r / kBlock) * kp * 64 + size_t(half) * 32 + size_t(lane) * 2;
            for (int k = 0; k < in; ++k) dst[size_t(k / 2) * 64 + size_t(k % 2)] = bf16_round(wr[k]);
        }
    }
}

void PackedGemv::apply(float* y, const float* x, const uint32_t* xpairs, int b0, int b1) const {
    if (precision == Precision::bf16) {
        detail::gemv_bf16_avx512(y, w16.data(), xpairs, b.data(), (in + 1) / 2, b0, b1);
        return;
    }
    for (int bl = b0; bl < b1; ++bl)
        gemm_rows(y + bl * kBlock, kBlock, x, in, w32.data() + size_t(bl) * size_t(in) * kBlock, kBlock,
                  b.data() + bl * kBlock, 1, in, kBlock, false);
}

int64_t PackedGemv::weight_bytes() const {
    return precision == Precision::bf16 ? int64_t(w16.size()) * 2 : int64_t(w32.size()) * 4;
}

}  // namespace fs::flow
