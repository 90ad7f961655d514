// Measures this machine's practical DRAM read bandwidth (GB/s) at 1 and 2 threads: each
// thread sums its share of a 1 GiB array (far larger than any cache) with 4 independent
// vector accumulators. Batch-1 wen2021 synthesis reads all 340 MB of weights per frame,
// so this bounds its frames/s.
//   g++ -O3 -march=native -pthread bench/peak/read_bandwidth.cpp -o /tmp/read_bw && /tmp/read_bw [MIB]
// MIB (default 1024): the array's size. A small one (8) stays in the L3, which a VM shares
// with neighbours it cannot see; each thread then sweeps its share 1024 / MIB times per
// repeat, so every repeat still reads 1 GiB.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <thread>
#include <vector>

// 16 floats: one zmm register with AVX-512, two ymm with AVX2 (GCC vector extension, so
// one code path serves both instruction sets).
typedef float V __attribute__((vector_size(64)));
constexpr size_t kLanes = sizeof(V) / sizeof(float);

int main(int argc, char** argv) {
    const size_t mib = argc > 1 ? std::max(1ul, std::strtoul(argv[1], nullptr, 10)) : 1024;
    const size_t n = mib << 18;                          // floats
    const size_t passes = std::max<size_t>(1, 1024 / mib);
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
                    V acc[4] = {};   // independent chains, so the adds never wait on each other
                    const size_t b = n / size_t(threads) * size_t(t), e = n / size_t(threads) * size_t(t + 1);
                    for (size_t pass = 0; pass < passes; ++pass)
                        for (size_t i = b; i < e; i += 4 * kLanes)
                            for (size_t u = 0; u < 4; ++u) {
                                V x;
                                std::memcpy(&x, a + i + u * kLanes, sizeof x);   // one aligned vector load
                                acc[u] += x;
                            }
                    float sum = 0;
                    for (const V& v : acc)
                        for (size_t l = 0; l < kLanes; ++l) sum += v[l];
                    sums[size_t(t)] = sum;
                });
            for (auto& th : team) th.join();
            const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
            best = std::max(best, double(passes * n * sizeof(float)) / s / 1e9);
            float total = 0;
            for (float x : sums) total += x;
            if (total < 0) std::puts("unreachable");   // keeps the sums live
        }
        std::printf("{\"what\":\"read_bandwidth\",\"mib\":%zu,\"threads\":%d,\"gb_per_s\":%.1f}\n", mib, threads, best);
    }
    std::free(a);
}
