// Measures this machine's practical DRAM read bandwidth (GB/s) at 1 and 2 threads: each
// thread sums its share of a 1 GiB array (far larger than any cache) with 4 independent
// vector accumulators. Batch-1 wen2021 synthesis reads all 340 MB of weights per frame,
// so this bounds its frames/s.
//   g++ -O3 -march=native -pthread bench/peak/read_bandwidth.cpp -o /tmp/read_bw && /tmp/read_bw
#include <immintrin.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <thread>
#include <vector>

#if defined(__AVX512F__)
using V = __m512;
constexpr size_t kLanes = 16;
static V vzero() { return _mm512_setzero_ps(); }
static V vload(const float* p) { return _mm512_load_ps(p); }
static V vadd(V a, V b) { return _mm512_add_ps(a, b); }
static void vstore(float* p, V a) { _mm512_store_ps(p, a); }
#else
using V = __m256;
constexpr size_t kLanes = 8;
static V vzero() { return _mm256_setzero_ps(); }
static V vload(const float* p) { return _mm256_load_ps(p); }
static V vadd(V a, V b) { return _mm256_add_ps(a, b); }
static void vstore(float* p, V a) { _mm256_store_ps(p, a); }
#endif

static float vsum(V a) {
    alignas(64) float t[kLanes];
    vstore(t, a);
    float s = 0;
    for (float x : t) s += x;
    return s;
}

int main() {
    const size_t n = size_t(1) << 28;   // floats: 1 GiB
    float* a = static_cast<float*>(std::aligned_alloc(64, n * sizeof(float)));
    if (!a) return 1;
    std::fill(a, a + n, 1.0f);          // touch every page before timing
    for (int threads : {1, 2}) {
        double best = 0;
        for (int rep = 0; rep < 5; ++rep) {
            std::vector<float> sums(static_cast<size_t>(threads));
            std::vector<std::thread> team;
            const auto t0 = std::chrono::steady_clock::now();
            for (int t = 0; t < threads; ++t)
                team.emplace_back([&, t] {
                    V s0 = vzero(), s1 = s0, s2 = s0, s3 = s0;
                    const size_t b = n / size_t(threads) * size_t(t), e = n / size_t(threads) * size_t(t + 1);
                    for (size_t i = b; i < e; i += 4 * kLanes) {
                        s0 = vadd(s0, vload(a + i));
                        s1 = vadd(s1, vload(a + i + kLanes));
                        s2 = vadd(s2, vload(a + i + 2 * kLanes));
                        s3 = vadd(s3, vload(a + i + 3 * kLanes));
                    }
                    sums[size_t(t)] = vsum(vadd(vadd(s0, s1), vadd(s2, s3)));
                });
            for (auto& th : team) th.join();
            const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
            best = std::max(best, double(n * sizeof(float)) / s / 1e9);
            float total = 0;
            for (float x : sums) total += x;
            if (total < 0) std::puts("unreachable");   // keeps the sums live
        }
        std::printf("{\"what\":\"read_bandwidth\",\"threads\":%d,\"gb_per_s\":%.1f}\n", threads, best);
    }
    std::free(a);
}
