// Measures this CPU's practical fp32 FMA peak (GFLOP/s) per core and over N threads:
// independent 512-bit (or 256-bit) FMA chains, no memory traffic. The number the flow
// benchmark's gflop_per_s is compared against.
//   g++ -O2 -march=native -pthread bench/peak/fma_peak.cpp -o /tmp/fma_peak && /tmp/fma_peak 2
#include <immintrin.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <thread>
#include <vector>

static double run(long iters) {
#if defined(__AVX512F__)
    using V = __m512;
    constexpr int kLanes = 16;
#define SET1 _mm512_set1_ps
#define FMA _mm512_fmadd_ps
#else
    using V = __m256;
    constexpr int kLanes = 8;
#define SET1 _mm256_set1_ps
#define FMA _mm256_fmadd_ps
#endif
    const V m = SET1(0.9999999f), c = SET1(1e-7f);
    // 12 independent chains (covers FMA latency x pipes) in named registers
    V a0 = SET1(1.00f), a1 = SET1(1.01f), a2 = SET1(1.02f), a3 = SET1(1.03f), a4 = SET1(1.04f), a5 = SET1(1.05f);
    V a6 = SET1(1.06f), a7 = SET1(1.07f), a8 = SET1(1.08f), a9 = SET1(1.09f), a10 = SET1(1.10f), a11 = SET1(1.11f);
    const auto t0 = std::chrono::steady_clock::now();
    for (long it = 0; it < iters; ++it) {
        a0 = FMA(a0, m, c); a1 = FMA(a1, m, c); a2 = FMA(a2, m, c); a3 = FMA(a3, m, c);
        a4 = FMA(a4, m, c); a5 = FMA(a5, m, c); a6 = FMA(a6, m, c); a7 = FMA(a7, m, c);
        a8 = FMA(a8, m, c); a9 = FMA(a9, m, c); a10 = FMA(a10, m, c); a11 = FMA(a11, m, c);
    }
    V a[12] = {a0, a1, a2, a3, a4, a5, a6, a7, a8, a9, a10, a11};
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    float sink = 0;
    for (int i = 0; i < 12; ++i) {
        alignas(64) float tmp[kLanes];
        std::memcpy(tmp, &a[i], sizeof(tmp));
        sink += tmp[0];
    }
    if (sink == 12345.f) std::puts("");
    return 2.0 * kLanes * 12 * double(iters) / s / 1e9;
}

int main(int argc, char** argv) {
    const int threads = argc > 1 ? std::atoi(argv[1]) : 1;
    const long iters = 200'000'000;
    std::printf("{\"what\":\"fma_peak\",\"threads\":1,\"gflop_per_s\":%.1f}\n", run(iters));
    std::vector<double> g(static_cast<size_t>(threads));
    std::vector<std::thread> ts;
    for (int t = 0; t < threads; ++t) ts.emplace_back([&, t] { g[static_cast<size_t>(t)] = run(iters); });
    for (auto& t : ts) t.join();
    double sum = 0;
    for (double x : g) sum += x;
    std::printf("{\"what\":\"fma_peak\",\"threads\":%d,\"gflop_per_s\":%.1f}\n", threads, sum);
}
