// PackedGemv, the batch-1 matrix-vector products of wen2021 synthesis: fp32 against a
// scalar fused-multiply-add loop (the row kernel's order, bit for bit), bf16 against a
// scalar model of _mm512_dpbf16_ps on inputs rounded the same way (bit for bit), the
// rounding itself, and that splitting the column blocks changes no bit.
#include "core/flow/bf16_kernels.h"
#include "core/flow/isa.h"
#include "core/flow/packed_gemv.h"

#include <catch2/catch.hpp>

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <iterator>
#include <limits>
#include <random>
#include <vector>

using fs::flow::PackedGemv;
using fs::flow::Precision;
using fs::flow::bf16_round;
using fs::flow::bf16_to_float;

namespace {

uint32_t bits(float x) {
    uint32_t u;
    std::memcpy(&u, &x, 4);
    return u;
}

std::vector<float> randn(std::mt19937_64& g, size_t n) {
    std::normal_distribution<float> d(0, 1);
    std::vector<float> v(n);
    for (auto& x : v) x = d(g);
    return v;
}

// One dpbf16 step on one lane: acc += w1 x1, then acc += w0 x0, each product exact in
// float (8-bit significands) and each sum rounded once. (Denormals are not modelled: the
// test data keep away from them.)
float dp_step(float acc, uint16_t w0, uint16_t w1, uint16_t x0, uint16_t x1) {
    acc = acc + bf16_to_float(w1) * bf16_to_float(x1);
    acc = acc + bf16_to_float(w0) * bf16_to_float(x0);
    return acc;
}

// bf16_kernels.h's arithmetic: even pairs from the bias, odd pairs from 0, then their sum.
std::vector<float> bf16_reference(const std::vector<float>& W, const float* b, const std::vector<float>& x, int in,
                                  int out) {
    std::vector<float> y(static_cast<size_t>(out));
    const int kp = (in + 1) / 2;
    const auto wb = [&](int r, int k) { return k < in ? bf16_round(W[size_t(r) * in + k]) : uint16_t(0); };
    const auto xb = [&](int k) { return k < in ? bf16_round(x[size_t(k)]) : uint16_t(0); };
    for (int r = 0; r < out; ++r) {
        float even = b ? b[r] : 0.0f, odd = 0.0f;
        for (int p = 0; p < kp; ++p) {
            float& acc = p % 2 ? odd : even;
            acc = dp_step(acc, wb(r, 2 * p), wb(r, 2 * p + 1), xb(2 * p), xb(2 * p + 1));
        }
        y[size_t(r)] = even + odd;
    }
    return y;
}

}  // namespace

TEST_CASE("bf16_round rounds to nearest even, keeps NaN and infinities, flushes denormals", "[flow][kernels][bf16]") {
    CHECK(bf16_round(1.0f) == 0x3F80);
    CHECK(bf16_round(-2.0f) == 0xC000);
    const auto from = [](uint32_t u) {
        float x;
        std::memcpy(&x, &u, 4);
        return x;
    };
    CHECK(bf16_round(from(0x3F808000u)) == 0x3F80);   // tie, even below: stays
    CHECK(bf16_round(from(0x3F818000u)) == 0x3F82);   // tie, odd below: rounds up
    CHECK(bf16_round(from(0x3F808001u)) == 0x3F81);   // above the tie
    CHECK(bf16_round(from(0x7F7FFFFFu)) == 0x7F80);   // FLT_MAX rounds to +inf
    CHECK(bf16_round(std::numeric_limits<float>::infinity()) == 0x7F80);
    const uint16_t nan = bf16_round(std::numeric_limits<float>::quiet_NaN());
    CHECK(std::isnan(bf16_to_float(nan)));
    CHECK(bf16_round(from(0x7F800001u)) == 0x7FC0);   // a signalling NaN comes back quiet
    CHECK(bf16_round(std::numeric_limits<float>::denorm_min()) == 0x0000);
    CHECK(bf16_round(-std::numeric_limits<float>::denorm_min()) == 0x8000);
    for (float v : {0.5f, 3.140625f, -0.0078125f, 65280.0f}) CHECK(bits(bf16_to_float(bf16_round(v))) == bits(v));
}

TEST_CASE("the AVX512_BF16 conversion of the activations equals bf16_round", "[flow][kernels][bf16]") {
    if (!fs::flow::bf16_available()) {
        WARN("no AVX512_BF16 here (" << fs::flow::bf16_unavailable_reason() << "): the conversion is not run");
        CHECK_FALSE((fs::flow::bf16_supported() && fs::flow::choose_bf16(std::getenv("FLOWSTYLE_ISA"), true)));
        return;
    }
    std::mt19937_64 g(11);
    std::vector<float> x = randn(g, 77);
    // the rounding's edge cases, spread over both halves of a 32-float chunk
    const uint32_t special[] = {0x3F808000u, 0x3F818000u, 0x3F808001u, 0x7F7FFFFFu, 0x7F800000u, 0xFF800000u,
                                0x7FC00000u, 0x00000001u, 0x80400000u, 0x00800000u};
    for (size_t i = 0; i < std::size(special); ++i) std::memcpy(&x[i * 7], &special[i], 4);
    for (int K : {1, 2, 15, 16, 17, 31, 32, 33, 63, 64, 77}) {
        std::vector<uint32_t> xp(size_t(K + 1) / 2 + 4, 0xDEADBEEFu);
        fs::flow::bf16_pairs(xp.data(), x.data(), K);
        INFO("K " << K);
        for (int k = 0; k < K; ++k) {
            const uint16_t got = uint16_t(k % 2 ? xp[size_t(k / 2)] >> 16 : xp[size_t(k / 2)] & 0xFFFFu);
            INFO("k " << k << " x bits " << std::hex << bits(x[size_t(k)]));
            CHECK(got == bf16_round(x[size_t(k)]));
        }
        if (K % 2) CHECK((xp[size_t(K / 2)] >> 16) == 0u);           // the odd K's zero half
        CHECK(xp[size_t(K + 1) / 2] == 0xDEADBEEFu);                  // nothing written past the pairs
    }
}

TEST_CASE("PackedGemv fp32 and bf16 equal their scalar references bit for bit", "[flow][kernels][bf16]") {
    std::mt19937_64 g(12);
    for (auto [in, out] : {std::pair{694, 2082}, {512, 694}, {694, 64}, {33, 40}, {1, 32}, {5, 1}}) {
        const std::vector<float> W = randn(g, size_t(in) * out), b = randn(g, size_t(out)), x = randn(g, size_t(in));
        INFO("in " << in << " out " << out);
        // fp32: bias + x_0 w_0 + x_1 w_1 + ..., one fused multiply-add per k in increasing k.
        PackedGemv p;
        p.pack(W.data(), b.data(), in, out, Precision::fp32);
        REQUIRE(p.blocks == (out + 31) / 32);
        CHECK(p.weight_bytes() == int64_t(p.blocks) * 32 * in * 4);
        std::vector<float> y(size_t(p.blocks) * 32, 7.0f);
        p.apply(y.data(), x.data(), nullptr, 0, p.blocks);
        int wrong = 0;
        for (int r = 0; r < out; ++r) {
            float acc = b[size_t(r)];
            for (int k = 0; k < in; ++k) acc = std::fma(x[size_t(k)], W[size_t(r) * in + k], acc);
            wrong += bits(acc) != bits(y[size_t(r)]);
        }
        CHECK(wrong == 0);
        for (size_t c = size_t(out); c < y.size(); ++c) CHECK(y[c] == 0.0f);

        if (!fs::flow::bf16_available()) continue;
        p.pack(W.data(), b.data(), in, out, Precision::bf16);
        CHECK(p.weight_bytes() == int64_t(p.blocks) * 32 * ((in + 1) / 2) * 2 * 2);
        std::vector<uint32_t> xp(size_t(in + 1) / 2);
        fs::flow::bf16_pairs(xp.data(), x.data(), in);
        std::fill(y.begin(), y.end(), 7.0f);
        p.apply(y.data(), x.data(), xp.data(), 0, p.blocks);
        const std::vector<float> ref = bf16_reference(W, b.data(), x, in, out);
        wrong = 0;
        double worst = 0;
        for (int r = 0; r < out; ++r) {
            wrong += bits(ref[size_t(r)]) != bits(y[size_t(r)]);
            worst = std::max(worst, double(std::abs(ref[size_t(r)] - y[size_t(r)])));
        }
        INFO("bf16: " << wrong << " columns differ from the scalar model, by at most " << worst);
        CHECK(wrong == 0);
        for (size_t c = size_t(out); c < y.size(); ++c) CHECK(y[c] == 0.0f);
    }
}

TEST_CASE("PackedGemv: a split of the column blocks changes no bit, a row order is honoured", "[flow][kernels][bf16][threads]") {
    std::mt19937_64 g(13);
    const int in = 101, out = 200;
    const std::vector<float> W = randn(g, size_t(in) * out), b = randn(g, size_t(out)), x = randn(g, size_t(in));
    std::vector<int> rows(static_cast<size_t>(out));
    for (int r = 0; r < out; ++r) rows[size_t(r)] = (r * 7) % out;   // 7 and 200 coprime: a permutation
    for (Precision prec : {Precision::fp32, Precision::bf16}) {
        if (prec == Precision::bf16 && !fs::flow::bf16_available()) continue;
        PackedGemv p, q;
        p.pack(W.data(), b.data(), in, out, prec);
        q.pack(W.data(), b.data(), in, out, prec, rows.data());
        std::vector<uint32_t> xp(size_t(in + 1) / 2);
        if (prec == Precision::bf16) fs::flow::bf16_pairs(xp.data(), x.data(), in);
        std::vector<float> whole(size_t(p.blocks) * 32), parts(whole.size()), perm(whole.size());
        p.apply(whole.data(), x.data(), xp.data(), 0, p.blocks);
        p.apply(parts.data(), x.data(), xp.data(), 0, 3);
        p.apply(parts.data(), x.data(), xp.data(), 3, 4);
        p.apply(parts.data(), x.data(), xp.data(), 4, p.blocks);
        q.apply(perm.data(), x.data(), xp.data(), 0, q.blocks);
        INFO(fs::flow::precision_name(prec));
        CHECK(std::memcmp(whole.data(), parts.data(), sizeof(float) * whole.size()) == 0);
        int wrong = 0;
        for (int r = 0; r < out; ++r) wrong += bits(perm[size_t(r)]) != bits(whole[size_t(rows[size_t(r)])]);
        CHECK(wrong == 0);
    }
}
