// wen2021's fast batch-1 synthesis (wen2021_synthesis.h): fp32 equals the generic cached
// path (SynthesisOptions::fast = false) to float rounding; fp32 and bf16 give the same bits
// at 1, 2 and 3 threads; bf16 stays within a stated distance of fp32 and encodes back to
// its latents; new parameters are packed again; bf16 is refused where it cannot run and
// for configurations without a bf16 path.
#include "core/common/thread_pool.h"
#include "core/flow/basic_flow_model.h"
#include "core/flow/flow_model.h"
#include "core/flow/isa.h"
#include "flow/flow_test_util.h"

#include <catch2/catch.hpp>

#include <cmath>
#include <random>
#include <string>

using namespace fs;
using namespace fs::flow;

namespace {

// A small wen2021 flow (3 steps, d_ff 40: not a multiple of the 32-column blocks; band 5
// over 14 frames, so the rings wrap), ActNorm initialised on random data, random heads.
struct WenCase {
    BasicFlowModel<float> m;
    std::vector<float> x, c, z;
    static constexpr int Tn = 14, N = kDefaultContextFrames + Tn;
};
WenCase wen_case(uint64_t seed) {
    FlowConfig fc = FlowConfig::named("wen2021").value();
    fc.steps = 3;
    fc.d_ff = 40;
    fc.window = 5;
    auto m = BasicFlowModel<float>::create(fc, seed).value();
    std::mt19937_64 g(seed + 100);
    auto x = test::randn<float>(g, size_t(2) * WenCase::N * kD), c = test::randn<float>(g, size_t(2) * WenCase::N * kDC);
    m.data_init(BasicWindowBatch<float>{2, WenCase::N, x.data(), c.data()});
    test::randomize_heads(m, seed + 1, 0.05);
    auto z = test::randn<float>(g, size_t(WenCase::Tn) * kD);
    return {std::move(m), std::move(x), std::move(c), std::move(z)};
}

std::vector<float> synth(WenCase& w, ThreadPool* pool) {
    std::vector<float> out(size_t(WenCase::N) * kD);
    w.m.set_thread_pool(pool);
    w.m.synthesize(w.z.data(), WenCase::Tn, w.x.data(), w.c.data(), out.data());
    w.m.set_thread_pool(nullptr);
    return out;
}

double max_diff(const std::vector<float>& a, const std::vector<float>& b) {
    double d = 0;
    for (size_t i = 0; i < a.size(); ++i) d = std::max(d, double(std::abs(a[i] - b[i])));
    return d;
}
double max_abs(const std::vector<float>& a) {
    double d = 0;
    for (float v : a) d = std::max(d, double(std::abs(v)));
    return d;
}

}  // namespace

TEST_CASE("wen2021 fast fp32 synthesis equals the generic cached path, at any thread count", "[flow][synth][threads]") {
    WenCase w = wen_case(3);
    ThreadPool p2(2), p3(3);
    w.m.set_synthesis({Precision::fp32, false});
    const std::vector<float> ref = synth(w, nullptr), ref2 = synth(w, &p2);
    CHECK(w.m.last_synthesis().kernels == "eigen");
    w.m.set_synthesis({Precision::fp32, true});
    const std::vector<float> one = synth(w, nullptr), two = synth(w, &p2), three = synth(w, &p3);
    CHECK(w.m.last_synthesis().kernels == std::string("gemv-fp32-") + isa_name(kernel_isa()));
    const double d = max_diff(one, ref), scale = max_abs(ref);
    INFO("max |fast - generic| " << d << " of max |x| " << scale << "; generic 1 vs 2 threads " << max_diff(ref, ref2));
    CHECK(d < 1e-4 * std::max(1.0, scale));
    CHECK(d > 0);   // (the generic path sums in another order: this compared two computations)
    CHECK(one == two);   // bit-identical: columns are split, never re-summed
    CHECK(one == three);
    // The first tau rows are the initial poses.
    CHECK(std::equal(one.begin(), one.begin() + kDefaultContextFrames * kD, w.x.begin()));
    // Weight bytes: 3 steps x (2 layers x (3d^2 + d^2 + 2 d F) + 64 d) at 4 bytes, padded
    // to 32 columns (3d = 2082 -> 2112, d -> 704, F = 40 -> 64).
    const int64_t d_ = 694;
    CHECK(w.m.last_synthesis().weight_bytes_per_frame == 3 * (2 * (d_ * 2112 + d_ * 704 + d_ * 64 + 40 * 704) + d_ * 64) * 4);
}

TEST_CASE("wen2021 fast synthesis packs again after parameters_changed()", "[flow][synth]") {
    WenCase w = wen_case(4);
    const std::vector<float> before = synth(w, nullptr);
    std::mt19937_64 g(5);
    std::normal_distribution<double> nd(0, 0.02);
    for (auto* p : w.m.parameters())
        if (p->name.find(".coupling.") != std::string::npos)
            for (auto& v : p->value) v += float(nd(g));
    w.m.parameters_changed();
    const std::vector<float> fast = synth(w, nullptr);
    w.m.set_synthesis({Precision::fp32, false});
    const std::vector<float> ref = synth(w, nullptr);
    CHECK(max_diff(fast, before) > 1e-3);
    CHECK(max_diff(fast, ref) < 1e-4 * std::max(1.0, max_abs(ref)));
}

TEST_CASE("wen2021 bf16 synthesis: within its tolerance of fp32, same bits at any thread count", "[flow][synth][threads][bf16]") {
    if (!bf16_available()) {
        WARN("bf16 not run: " << bf16_unavailable_reason());
        CHECK(bf16_unavailable_reason() != nullptr);
        return;
    }
    WenCase w = wen_case(6);
    ThreadPool p2(2), p3(3);
    const std::vector<float> fp32 = synth(w, nullptr);
    w.m.set_synthesis({Precision::bf16, true});
    const std::vector<float> one = synth(w, nullptr), two = synth(w, &p2), three = synth(w, &p3);
    CHECK(w.m.last_synthesis().kernels == "gemv-bf16-avx512bf16");
    CHECK(one == two);
    CHECK(one == three);
    // bf16 keeps 8 significant bits (relative rounding <= 2^-9) of every weight and input
    // of the products; the couplings' scales and the autoregressive feedback carry that
    // into the poses. Tolerance: 2% of the largest |x| over 14 frames of 3 couplings.
    const double d = max_diff(one, fp32), scale = max_abs(fp32);
    INFO("max |bf16 - fp32| " << d << " of max |x| " << scale);
    CHECK(d > 0);
    CHECK(d < 0.02 * scale);
    // The flow stays invertible: encoding (fp32) the bf16 poses recovers z up to the
    // conditioner's bf16 error.
    std::vector<float> z2(w.z.size());
    w.m.encode(one.data(), w.c.data(), WenCase::N, z2.data(), nullptr);
    const double dz = max_diff(z2, w.z);
    INFO("max |encode(bf16 synthesis) - z| " << dz << " of max |z| " << max_abs(w.z));
    CHECK(dz < 0.02 * max_abs(w.z));
    // bf16 halves the bytes of the weights one frame reads.
    w.m.set_synthesis({Precision::fp32, true});
    synth(w, nullptr);
    const int64_t b32 = w.m.last_synthesis().weight_bytes_per_frame;
    w.m.set_synthesis({Precision::bf16, true});
    synth(w, nullptr);
    CHECK(w.m.last_synthesis().weight_bytes_per_frame * 2 == b32);
}

TEST_CASE("bf16 synthesis is refused where it cannot run, and for compact", "[flow][isa][bf16]") {
    FlowConfig wc = FlowConfig::named("wen2021").value();
    wc.steps = 1;
    wc.d_ff = 32;
    auto wen = FlowModel::create(wc, 1).value();
    const Status st = wen.set_synthesis({Precision::bf16, true});
    if (bf16_available()) {
        CHECK(st.ok());
    } else {
        REQUIRE_FALSE(st.ok());
        INFO(st.error().str());
        CHECK(st.error().str().find("bf16 synthesis: ") != std::string::npos);
        CHECK(st.error().str().find(bf16_unavailable_reason()) != std::string::npos);
    }
    CHECK(wen.set_synthesis({Precision::fp32, true}).ok());
    FlowConfig cc = FlowConfig::named("compact").value();
    cc.steps = 1;
    auto compact = FlowModel::create(cc, 1).value();
    const Status sc = compact.set_synthesis({Precision::bf16, true});
    REQUIRE_FALSE(sc.ok());
    CHECK(sc.error().str().find(bf16_available() ? "only the wen2021" : "bf16 synthesis: ") != std::string::npos);
    CHECK(compact.set_synthesis({Precision::fp32, true}).ok());
    CHECK(parse_precision("bf16") == Precision::bf16);
    CHECK(parse_precision("fp32") == Precision::fp32);
    CHECK_FALSE(parse_precision("fp16").has_value());
    CHECK(std::string(precision_name(Precision::bf16)) == "bf16");
}
