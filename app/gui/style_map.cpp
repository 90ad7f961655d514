#include "app/gui/style_map.h"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace fs::gui {

std::vector<float> normalise_map(const std::vector<float>& y, float margin) {
    const size_t n = y.size() / 2;
    std::vector<float> out(n * 2, 0.5f);
    if (n == 0) return {};
    float lo[2] = {y[0], y[1]}, hi[2] = {y[0], y[1]};
    for (size_t i = 0; i < n; ++i)
        for (int a = 0; a < 2; ++a) {
            lo[a] = std::min(lo[a], y[2 * i + a]);
            hi[a] = std::max(hi[a], y[2 * i + a]);
        }
    const float extent = std::max(hi[0] - lo[0], hi[1] - lo[1]);
    if (!(extent > 0.0f)) return out;
    const float s = (1.0f - 2.0f * margin) / extent;
    for (size_t i = 0; i < n; ++i)
        for (int a = 0; a < 2; ++a) out[2 * i + a] = 0.5f + (y[2 * i + a] - 0.5f * (lo[a] + hi[a])) * s;
    return out;
}

MapWeights kernel_weights(const std::vector<float>& xy, float x, float y, float bandwidth, int max_clips) {
    const int n = static_cast<int>(xy.size() / 2);
    MapWeights w;
    if (n == 0) return w;
    std::vector<float> d2(static_cast<size_t>(n));
    for (int i = 0; i < n; ++i) {
        const float dx = xy[2 * static_cast<size_t>(i)] - x, dy = xy[2 * static_cast<size_t>(i) + 1] - y;
        d2[static_cast<size_t>(i)] = dx * dx + dy * dy;
    }
    std::vector<int> order(static_cast<size_t>(n));
    std::iota(order.begin(), order.end(), 0);
    const int k = std::clamp(max_clips, 1, n);
    std::partial_sort(order.begin(), order.begin() + k, order.end(),
                      [&](int a, int b) { return d2[static_cast<size_t>(a)] < d2[static_cast<size_t>(b)] || (d2[static_cast<size_t>(a)] == d2[static_cast<size_t>(b)] && a < b); });
    const double h2 = 2.0 * static_cast<double>(bandwidth) * static_cast<double>(bandwidth);
    // Relative to the nearest point, so a far cursor does not underflow to all zeros.
    const double d0 = d2[static_cast<size_t>(order[0])];
    double total = 0;
    std::vector<double> raw(static_cast<size_t>(k));
    for (int j = 0; j < k; ++j) {
        raw[static_cast<size_t>(j)] = std::exp(-(d2[static_cast<size_t>(order[static_cast<size_t>(j)])] - d0) / h2);
        total += raw[static_cast<size_t>(j)];
    }
    for (int j = 0; j < k; ++j) {
        if (raw[static_cast<size_t>(j)] < 0.01 * raw[0]) break;   // sorted: the rest are smaller still
        w.index.push_back(order[static_cast<size_t>(j)]);
        w.weight.push_back(static_cast<float>(raw[static_cast<size_t>(j)]));
    }
    total = 0;
    for (float v : w.weight) total += v;
    for (float& v : w.weight) v = static_cast<float>(v / total);
    return w;
}

float default_bandwidth(int n) { return std::clamp(0.5f / std::sqrt(static_cast<float>(std::max(n, 1))), 0.03f, 0.2f); }

std::vector<float> interpolate_codes(const std::vector<float>& codes, int dim, const MapWeights& w) {
    std::vector<float> out(static_cast<size_t>(dim), 0.0f);
    for (size_t j = 0; j < w.index.size(); ++j)
        for (int d = 0; d < dim; ++d) out[static_cast<size_t>(d)] += w.weight[j] * codes[static_cast<size_t>(w.index[j]) * static_cast<size_t>(dim) + static_cast<size_t>(d)];
    return out;
}

}  // namespace fs::gui
