#include "core/analysis/kmeans.h"

#include "core/common/finite.h"

#include <cmath>
#include <limits>
#include <random>
#include <string>

namespace fs::analysis {
namespace {

constexpr int kMaxIterations = 300;

double squared_distance(const double* a, const double* b, int d) {
    double s = 0;
    for (int c = 0; c < d; ++c) s += (a[c] - b[c]) * (a[c] - b[c]);
    return s;
}

// Greedy k-means++ (Arthur and Vassilvitskii 2007, as sklearn seeds): the first centre
// uniformly; each next one the best of 2 + log(k) candidates drawn with probability
// proportional to the squared distance from the nearest centre so far, best being the one
// that leaves the least total squared distance.
std::vector<double> seed_centres(const double* x, int n, int d, int k, std::mt19937_64& rng) {
    const int trials = 2 + static_cast<int>(std::log(static_cast<double>(k)));
    std::vector<double> centres(static_cast<size_t>(k) * d);
    std::vector<double> nearest(static_cast<size_t>(n)), trial(static_cast<size_t>(n)), best_nearest(static_cast<size_t>(n));
    const auto point = [&](int i) { return x + static_cast<size_t>(i) * d; };
    int pick = std::uniform_int_distribution<int>(0, n - 1)(rng);
    double total = 0;
    for (int i = 0; i < n; ++i) total += nearest[static_cast<size_t>(i)] = squared_distance(point(i), point(pick), d);
    std::copy(point(pick), point(pick) + d, centres.begin());
    for (int j = 1; j < k; ++j) {
        int best = -1;
        double best_total = std::numeric_limits<double>::infinity();
        for (int t = 0; t < trials; ++t) {
            int cand = std::uniform_int_distribution<int>(0, n - 1)(rng);
            if (total > 0) {
                double r = std::uniform_real_distribution<double>(0, total)(rng);
                cand = n - 1;
                for (int i = 0; i < n; ++i) {
                    r -= nearest[static_cast<size_t>(i)];
                    if (r < 0) {
                        cand = i;
                        break;
                    }
                }
            }
            double sum = 0;
            for (int i = 0; i < n; ++i)
                sum += trial[static_cast<size_t>(i)] = std::min(nearest[static_cast<size_t>(i)], squared_distance(point(i), point(cand), d));
            if (sum < best_total) best_total = sum, best = cand, best_nearest.swap(trial);
        }
        nearest.swap(best_nearest);
        total = best_total;
        std::copy(point(best), point(best) + d, centres.begin() + static_cast<long>(j) * d);
    }
    return centres;
}

KMeans lloyd(const double* x, int n, int d, int k, std::vector<double> centres) {
    KMeans m;
    m.k = k;
    m.dim = d;
    m.labels.assign(static_cast<size_t>(n), -1);
    std::vector<double> dist(static_cast<size_t>(n));
    for (int it = 0; it < kMaxIterations; ++it) {
        bool changed = false;
        for (int i = 0; i < n; ++i) {
            int best = 0;
            double bd = std::numeric_limits<double>::infinity();
            for (int j = 0; j < k; ++j) {
                const double s = squared_distance(x + static_cast<size_t>(i) * d, &centres[static_cast<size_t>(j) * d], d);
                if (s < bd) bd = s, best = j;
            }
            dist[static_cast<size_t>(i)] = bd;
            if (m.labels[static_cast<size_t>(i)] != best) m.labels[static_cast<size_t>(i)] = best, changed = true;
        }
        // Empty clusters take the points farthest from their centres, one each.
        std::vector<int> count(static_cast<size_t>(k), 0);
        for (int l : m.labels) ++count[static_cast<size_t>(l)];
        for (int j = 0; j < k; ++j) {
            if (count[static_cast<size_t>(j)] > 0) continue;
            int far = -1;
            for (int i = 0; i < n; ++i)
                if (count[static_cast<size_t>(m.labels[static_cast<size_t>(i)])] > 1 && (far < 0 || dist[static_cast<size_t>(i)] > dist[static_cast<size_t>(far)]))
                    far = i;
            if (far < 0) continue;
            --count[static_cast<size_t>(m.labels[static_cast<size_t>(far)])];
            m.labels[static_cast<size_t>(far)] = j;
            count[static_cast<size_t>(j)] = 1;
            dist[static_cast<size_t>(far)] = 0;
            changed = true;
        }
        std::fill(centres.begin(), centres.end(), 0.0);
        for (int i = 0; i < n; ++i)
            for (int c = 0; c < d; ++c) centres[static_cast<size_t>(m.labels[static_cast<size_t>(i)]) * d + c] += x[static_cast<size_t>(i) * d + c];
        for (int j = 0; j < k; ++j)
            for (int c = 0; c < d; ++c) centres[static_cast<size_t>(j) * d + c] /= std::max(count[static_cast<size_t>(j)], 1);
        if (!changed && it > 0) break;
    }
    m.inertia = 0;
    for (int i = 0; i < n; ++i)
        m.inertia += squared_distance(x + static_cast<size_t>(i) * d, &centres[static_cast<size_t>(m.labels[static_cast<size_t>(i)]) * d], d);
    m.centres = std::move(centres);
    return m;
}

}  // namespace

Result<KMeans> kmeans(const double* x, int n, int d, int k, int restarts, uint64_t seed) {
    if (n < 1 || d < 1) return make_error("k-means needs at least one point of at least one dimension");
    if (k < 1 || k > n)
        return make_error("k-means needs 1 <= k <= points, got k = " + std::to_string(k) + " for " + std::to_string(n) + " points");
    if (restarts < 1) return make_error("k-means needs at least one restart, got " + std::to_string(restarts));
    if (Status st = check_finite_rows(x, n, d, "point"); !st) return st.error();
    KMeans best;
    best.inertia = std::numeric_limits<double>::infinity();
    for (int r = 0; r < restarts; ++r) {
        std::mt19937_64 rng(seed * 1000003ULL + static_cast<uint64_t>(r));
        KMeans m = lloyd(x, n, d, k, seed_centres(x, n, d, k, rng));
        if (m.inertia < best.inertia) best = std::move(m);
    }
    return best;
}

}  // namespace fs::analysis
