#include "core/analysis/assignment.h"

#include <cmath>
#include <limits>
#include <string>

namespace fs::analysis {

Result<std::vector<int>> min_cost_assignment(const double* cost, int n) {
    if (n < 1) return make_error("an assignment needs at least one row");
    for (int i = 0; i < n * n; ++i)
        if (!std::isfinite(cost[i]))
            return make_error("cost (" + std::to_string(i / n) + ", " + std::to_string(i % n) + ") is not finite");
    // Potentials u (rows), v (columns), 1-based with column 0 as the free start; p[j] is the
    // row matched to column j (e-maxx's formulation of Kuhn-Munkres).
    const double inf = std::numeric_limits<double>::infinity();
    std::vector<double> u(static_cast<size_t>(n) + 1, 0), v(static_cast<size_t>(n) + 1, 0);
    std::vector<int> p(static_cast<size_t>(n) + 1, 0), way(static_cast<size_t>(n) + 1, 0);
    for (int i = 1; i <= n; ++i) {
        p[0] = i;
        int j0 = 0;
        std::vector<double> minv(static_cast<size_t>(n) + 1, inf);
        std::vector<char> used(static_cast<size_t>(n) + 1, 0);
        do {
            used[static_cast<size_t>(j0)] = 1;
            const int i0 = p[static_cast<size_t>(j0)];
            double delta = inf;
            int j1 = 0;
            for (int j = 1; j <= n; ++j) {
                if (used[static_cast<size_t>(j)]) continue;
                const double cur = cost[static_cast<size_t>(i0 - 1) * n + (j - 1)] - u[static_cast<size_t>(i0)] - v[static_cast<size_t>(j)];
                if (cur < minv[static_cast<size_t>(j)]) minv[static_cast<size_t>(j)] = cur, way[static_cast<size_t>(j)] = j0;
                if (minv[static_cast<size_t>(j)] < delta) delta = minv[static_cast<size_t>(j)], j1 = j;
            }
            for (int j = 0; j <= n; ++j) {
                if (used[static_cast<size_t>(j)]) {
                    u[static_cast<size_t>(p[static_cast<size_t>(j)])] += delta;
                    v[static_cast<size_t>(j)] -= delta;
                } else {
                    minv[static_cast<size_t>(j)] -= delta;
                }
            }
            j0 = j1;
        } while (p[static_cast<size_t>(j0)] != 0);
        do {
            const int j1 = way[static_cast<size_t>(j0)];
            p[static_cast<size_t>(j0)] = p[static_cast<size_t>(j1)];
            j0 = j1;
        } while (j0 != 0);
    }
    std::vector<int> out(static_cast<size_t>(n));
    for (int j = 1; j <= n; ++j) out[static_cast<size_t>(p[static_cast<size_t>(j)] - 1)] = j - 1;
    return out;
}

}  // namespace fs::analysis
