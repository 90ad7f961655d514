// flowstyle-cli bench flow [--config NAME] [--context N] [--threads N] [--quick]
//                          [--only train|inference|synthesize] [--precision fp32|bf16]
//                          [--synthesis fast|generic] [--json]
// Speed of the flow with the same `what` names and workloads as the peer's bench.py:
//   train_step  frames/s through forward + backward + Adam at the configuration's batch
//               (compact/baseline: 256 frames; wen2021: 100 windows x 22 predicted frames,
//               with clip-by-value 5, clip-by-norm 100 and the Noam warm-up), random data;
//   encode      frames/s, one 310-frame clip (300 predicted frames) in one call;
//   synthesize  frames/s, 300 frames autoregressively at batch 1 (wen2021: K/V cache).
// --context N: the configuration with N frames of context (FlowConfig::named(name, N)).
// min/median/max are rates over the repeats; train_step also reports the sustained
// GFLOP/s (forward FLOPs per frame x 3 for forward + backward; x 4 when the backward
// recomputes each step's conditioner). "isa" is the compile target, "kernels" the row
// kernels' instruction set this process chose (FLOWSTYLE_ISA=avx2 forces AVX2);
// train_step and encode name the large products' kernel ("products", core/flow/gemm.h:
// "blocked-fp32-avx512", "blocked-bf16-avx512bf16" or "eigen") and "precision".
// --precision bf16 rounds the inputs of every large product to bfloat16 (train_step,
// encode) and synthesizes on bf16 weights.
// synthesize also names what it ran (core/flow/synthesis_options.h): "precision" and
// "synthesis" as asked (--synthesis generic: the Eigen reference path), "synth_kernels"
// as run, and where counted the matrix weights one frame reads ("weight_mb_per_frame")
// and that times the median frames/s ("weight_gb_per_s", to set against bench/peak's
// read bandwidth). "synth_threads" is the frame split's team, "synth_alone_repeats" the
// repeats (warm-up included) in which the team's barrier found the machine busy and thread 0
// went on alone: a run where it is not 0 did not measure the team.
#include "app/cli/command.h"

#include "core/common/thread_pool.h"
#include "core/flow/basic_flow_model.h"
#include "core/flow/flow_model.h"
#include "core/flow/gemm.h"
#include "core/flow/isa.h"
#include "core/train/adam.h"
#include "core/train/lr_schedule.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <functional>
#include <random>

namespace fs::cli {
namespace {

using Clock = std::chrono::steady_clock;

// The compile target: Eigen's products and all code but the row kernels (core/flow/isa.h).
const char* isa() {
#if defined(__AVX512F__)
    return "avx512";
#elif defined(__AVX2__)
    return "avx2";
#else
    return "sse2";
#endif
}

// Wall seconds per repeat; cpu_total gets the process CPU seconds of all repeats (all
// threads), which stays meaningful when other jobs share the cores.
std::vector<double> time_it(const std::function<void()>& fn, int warmup, int repeats, double* cpu_total = nullptr) {
    for (int i = 0; i < warmup; ++i) fn();
    std::vector<double> s;
    const std::clock_t c0 = std::clock();
    for (int i = 0; i < repeats; ++i) {
        const auto t0 = Clock::now();
        fn();
        s.push_back(std::chrono::duration<double>(Clock::now() - t0).count());
    }
    if (cpu_total) *cpu_total = double(std::clock() - c0) / CLOCKS_PER_SEC;
    return s;
}

void row(bool json, const std::string& config, int threads, const char* what, const char* unit, double work,
         const std::vector<double>& secs, const std::string& extra) {
    std::vector<double> r;
    for (double s : secs) r.push_back(work / s);
    std::sort(r.begin(), r.end());
    const char* kernels = flow::isa_name(flow::kernel_isa());
    const double med = r.size() % 2 ? r[r.size() / 2] : 0.5 * (r[r.size() / 2 - 1] + r[r.size() / 2]);
    if (json)
        std::printf("{\"what\":\"%s\",\"config\":\"%s\",\"impl\":\"flowstyle-cpp\",\"unit\":\"%s\",\"value\":%.2f,"
                    "\"min\":%.2f,\"median\":%.2f,\"max\":%.2f,\"repeats\":%zu,\"threads\":%d,\"isa\":\"%s\","
                    "\"kernels\":\"%s\"%s}\n",
                    what, config.c_str(), unit, med, r.front(), med, r.back(), r.size(), threads, isa(), kernels,
                    extra.c_str());
    else
        std::printf("%-11s %-8s %10.1f %s (min %.1f, max %.1f), %zu repeats, %d threads, %s, kernels %s%s\n", what,
                    config.c_str(), med, unit, r.front(), r.back(), r.size(), threads, isa(), kernels, extra.c_str());
    std::fflush(stdout);
}

std::vector<float> randn(std::mt19937_64& g, size_t n) {
    std::normal_distribution<float> d(0, 1);
    std::vector<float> v(n);
    for (auto& x : v) x = d(g);
    return v;
}

struct Options {
    std::string config = "compact", only, precision = "fp32", synthesis = "fast";
    int threads = 2;
    int context = 0;   // 0: the configuration's
    bool json = false, quick = false;
};

int run_bench_flow(const Options& o) {
    const bool json = o.json, quick = o.quick;
    const int threads = o.threads;
    const std::string& only = o.only;
    auto cfg = flow::FlowConfig::named(o.config, o.context);
    if (!cfg) return usage_error(cfg.error().str());
    const flow::FlowConfig& c = cfg.value();
    // Sequence configurations (wen2021) train on windows of train_frames: fewer, heavier
    // samples and repeats.
    const bool seq = c.causal_sequences();
    const std::string cname = c.name;

    ThreadPool pool(threads);
    auto made = flow::FlowModel::create(c, 0);
    if (!made) return fail(made.error().str());
    flow::FlowModel m = std::move(made).value();
    if (threads > 1) m.set_thread_pool(&pool);
    const flow::Precision precision = *flow::parse_precision(o.precision);
    const flow::SynthesisOptions syn{precision, o.synthesis == "fast"};
    if (Status st = m.set_synthesis(syn); !st) return fail(st.error().str());
    if (Status st = m.set_batched_precision(precision); !st) return fail(st.error().str());
    // What the large batched products (train_step, encode) ran on.
    const std::string products = std::string(",\"precision\":\"") + o.precision + "\",\"products\":\"" +
                                 flow::gemm_kernel_name(precision) + "\"";
    std::mt19937_64 g(0);
    {
        const int B = seq ? 16 : 512, N = c.frames_per_sample();
        auto x = randn(g, size_t(B) * N * 63), u = randn(g, size_t(B) * N * 3);
        if (Status st = m.data_init({B, N, x.data(), u.data()}); !st) return fail(st.error().str());
    }

    if (only.empty() || only == "train") {
        const int B = c.batch, N = c.frames_per_sample(), P = N - c.context;
        std::vector<std::vector<float>> xs, us;
        for (int i = 0; i < (seq ? 2 : 4); ++i) {
            xs.push_back(randn(g, size_t(B) * N * 63));
            us.push_back(randn(g, size_t(B) * N * 3));
        }
        train::Adam adam(m.parameters());
        train::LrSchedule sched{c.lr, c.warmup_steps, false};
        int it = 0;
        double loss = 0;
        auto step = [&] {
            const size_t d = size_t(it) % xs.size();
            ++it;
            m.zero_grad();
            loss = m.nll({B, N, xs[d].data(), us[d].data()}, true);
            if (c.clip_value > 0 || c.clip_norm > 0) train::clip_gradients(adam.params(), c.clip_value, c.clip_norm, m.thread_pool());
            adam.step(sched.at(adam.steps() + 1), m.thread_pool());
        };
        const int warm = seq ? (quick ? 1 : 2) : (quick ? 1 : 5), reps = seq ? (quick ? 1 : 10) : (quick ? 3 : 30);
        double cpu = 0;
        auto secs = time_it(step, warm, reps, &cpu);
        // backward ~ 2x forward; recomputation (activations over the budget) adds 1x
        const double fpf = m.basic().flops_per_frame(N);
        const double mult = m.basic().last_backward_recomputed() ? 4.0 : 3.0;
        std::sort(secs.begin(), secs.end());
        const double med_s = secs[secs.size() / 2];
        char extra[256];
        std::snprintf(extra, sizeof extra,
                      ",\"batch\":%d,\"frames_per_sample\":%d,\"fwd_mflop_per_frame\":%.2f,\"gflop_per_s\":%.1f,"
                      "\"frames_per_cpu_s\":%.1f,\"last_loss\":%.3f%s",
                      B, P, fpf / 1e6, fpf * mult * B * P / med_s / 1e9, double(B) * P * reps / cpu, loss, products.c_str());
        row(json, cname, threads, "train_step", "frames/s", double(B) * P, secs, extra);
    }
    if (only.empty() || only == "inference" || only == "synthesize") {
        // non-trivial couplings, as the peer's bench (speed does not depend on the weights)
        std::normal_distribution<float> d(0, 1);
        for (auto* p : m.parameters())
            if (p->name.find("head.weight") != std::string::npos) {
                const float s = 0.02f * 8 / std::sqrt(float(p->shape[1]));
                for (auto& v : p->value) v = s * d(g);
            }
        m.parameters_changed();
        const int F = quick ? 100 : 300, N = F + c.context;
        auto x = randn(g, size_t(N) * 63), u = randn(g, size_t(N) * 3), z = randn(g, size_t(F) * 63);
        std::vector<float> zo(size_t(F) * 63), xo(size_t(N) * 63);
        std::vector<float> lp(static_cast<size_t>(F));
        double cpu = 0;
        const int re = quick ? 2 : 20, rs = quick ? 1 : (seq ? 3 : 5);
        Status st = ok_status();
        char extra[512];
        if (only != "synthesize") {
            auto secs = time_it([&] { st = m.encode(x.data(), u.data(), N, zo.data(), lp.data()); }, 2, re, &cpu);
            if (!st) return fail(st.error().str());
            std::snprintf(extra, sizeof extra, ",\"frames\":%d,\"fwd_mflop_per_frame\":%.2f,\"frames_per_cpu_s\":%.1f%s", F,
                          m.basic().flops_per_frame(N) / 1e6, double(F) * re / cpu, products.c_str());
            row(json, cname, threads, "encode", "frames/s", F, secs, extra);
        }
        int alone = 0;   // repeats in which thread 0 went on alone (a busy machine)
        auto secs = time_it(
            [&] {
                st = m.synthesize(z.data(), F, x.data(), u.data(), xo.data());
                alone += m.basic().last_synthesis().team.alone_from >= 0;
            },
            seq ? 0 : 1, rs, &cpu);
        if (!st) return fail(st.error().str());
        float mx = 0;
        for (float v : xo) mx = std::max(mx, std::abs(v));
        const flow::SynthesisReport rep = m.basic().last_synthesis();
        std::vector<double> fps;
        for (double sec : secs) fps.push_back(F / sec);
        std::sort(fps.begin(), fps.end());
        const double med_fps = fps.size() % 2 ? fps[fps.size() / 2] : 0.5 * (fps[fps.size() / 2 - 1] + fps[fps.size() / 2]);
        std::snprintf(extra, sizeof extra,
                      ",\"frames\":%d,\"max_abs_x\":%.2f,\"frames_per_cpu_s\":%.1f,\"precision\":\"%s\",\"synthesis\":\"%s\","
                      "\"synth_kernels\":\"%s\",\"weight_mb_per_frame\":%.1f,\"weight_gb_per_s\":%.2f,"
                      "\"synth_threads\":%d,\"synth_alone_repeats\":%d",
                      F, double(mx), double(F) * rs / cpu, o.precision.c_str(), o.synthesis.c_str(), rep.kernels.c_str(),
                      double(rep.weight_bytes_per_frame) / 1e6, double(rep.weight_bytes_per_frame) * med_fps / 1e9,
                      rep.team.threads, alone);
        row(json, cname, threads, "synthesize", "frames/s", F, secs, extra);
    }
    return 0;
}

void declare_bench_flow(CLI::App& app, Options& o) {
    app.add_option("--config", o.config, "compact|wen2021|baseline|FILE.json")->capture_default_str();
    app.add_option("--context", o.context, "frames of context (default: the configuration's)")
        ->check(integer_in(1, kMaxContextFrames));
    add_threads(app, o.threads);
    app.add_flag("--quick", o.quick, "fewer repeats, 100 inference frames");
    app.add_option("--only", o.only, "one half of the benchmark, or only synthesize (default: both)")
        ->check(CLI::IsMember({"train", "inference", "synthesize"}));
    app.add_option("--precision", o.precision,
                   "the products of train_step, encode and synthesis: fp32, or bf16 (AVX512_BF16 CPUs, wen2021)")
        ->check(CLI::IsMember({"fp32", "bf16"}))
        ->capture_default_str();
    app.add_option("--synthesis", o.synthesis, "fast paths, or generic (the Eigen reference path)")
        ->check(CLI::IsMember({"fast", "generic"}))
        ->capture_default_str();
    add_json(app, o.json, "one JSON object per line");
}

const Register reg(command<Options>("bench flow", "flow speed (train_step, encode, synthesize frames/s) with the peer's bench.py names", declare_bench_flow, run_bench_flow));

}  // namespace
}  // namespace fs::cli
