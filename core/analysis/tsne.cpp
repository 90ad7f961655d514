#include "core/analysis/tsne.h"

#include "core/common/rng.h"
#include "core/common/finite.h"

#include "core/analysis/pca.h"
#include "core/common/thread_pool.h"

#include <Eigen/Core>

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <cstring>
#include <limits>
#include <numeric>
#include <string>
#include <utility>

namespace fs::analysis {
namespace {

// Row i's conditional distribution p_j|i over its neighbours' squared distances d (k of
// them), written into p: the bandwidth beta is bisected until the entropy is log(perplexity)
// (sklearn's _binary_search_perplexity). Distances are shifted by their minimum first,
// which leaves p and the entropy unchanged but keeps exp() from underflowing.
void calibrate_row(const double* d, int k, double perplexity, double* p) {
    if (k == 0) return;
    const double dmin = *std::min_element(d, d + k);
    const double target = std::log(perplexity);
    double beta = 1.0, lo = -std::numeric_limits<double>::infinity(), hi = std::numeric_limits<double>::infinity();
    for (int step = 0; step < 100; ++step) {
        double sum = 0;
        for (int j = 0; j < k; ++j) sum += (p[j] = std::exp(-(d[j] - dmin) * beta));
        double sum_dp = 0;
        for (int j = 0; j < k; ++j) {
            p[j] /= sum;
            sum_dp += (d[j] - dmin) * p[j];
        }
        const double diff = std::log(sum) + beta * sum_dp - target;
        if (std::abs(diff) <= 1e-5) break;
        if (diff > 0) {
            lo = beta;
            beta = std::isinf(hi) ? beta * 2 : (beta + hi) / 2;
        } else {
            hi = beta;
            beta = std::isinf(lo) ? beta / 2 : (beta + lo) / 2;
        }
    }
}

// The k nearest neighbours of every point (excluding itself), ascending by distance then
// index, with squared distances in double. Candidates come from a float matrix product in
// fixed blocks of rows (so the result does not depend on the thread count); the chosen
// neighbours' distances are then recomputed exactly.
void nearest_neighbors(const float* x, int n, int d, int k, ThreadPool* pool, std::vector<int>& nbr,
                       std::vector<double>& dist) {
    nbr.assign(static_cast<size_t>(n) * k, 0);
    dist.assign(static_cast<size_t>(n) * k, 0.0);
    if (k == n - 1) {   // everyone: no search needed
        for_ranges(pool, n, [&](int64_t b, int64_t e) {
            std::vector<std::pair<double, int>> row(static_cast<size_t>(n - 1));
            for (int64_t i = b; i < e; ++i) {
                int m = 0;
                for (int j = 0; j < n; ++j) {
                    if (j == i) continue;
                    double s = 0;
                    for (int c = 0; c < d; ++c) {
                        const double v = static_cast<double>(x[i * d + c]) - x[static_cast<int64_t>(j) * d + c];
                        s += v * v;
                    }
                    row[static_cast<size_t>(m++)] = {s, j};
                }
                std::sort(row.begin(), row.end());
                for (int j = 0; j < k; ++j) {
                    dist[static_cast<size_t>(i) * k + j] = row[static_cast<size_t>(j)].first;
                    nbr[static_cast<size_t>(i) * k + j] = row[static_cast<size_t>(j)].second;
                }
            }
        });
        return;
    }
    using Mat = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
    Eigen::Map<const Mat> xm(x, n, d);
    const Eigen::RowVectorXf mean = xm.colwise().mean();
    const Mat xc = xm.rowwise() - mean;   // centred: smaller norms, less cancellation
    const Eigen::VectorXf norm = xc.rowwise().squaredNorm();
    constexpr int kBlock = 64;
    const int blocks = (n + kBlock - 1) / kBlock;
    for_ranges(pool, blocks, [&](int64_t b0, int64_t b1) {
        Mat g;
        std::vector<std::pair<float, int>> row(static_cast<size_t>(n));
        for (int64_t blk = b0; blk < b1; ++blk) {
            const int r0 = static_cast<int>(blk) * kBlock, rows = std::min(kBlock, n - r0);
            g.noalias() = xc.middleRows(r0, rows) * xc.transpose();
            for (int r = 0; r < rows; ++r) {
                const int i = r0 + r;
                int m = 0;
                for (int j = 0; j < n; ++j)
                    if (j != i) row[static_cast<size_t>(m++)] = {norm(i) + norm(j) - 2 * g(r, j), j};
                std::nth_element(row.begin(), row.begin() + k, row.begin() + m);
                std::vector<std::pair<double, int>> best(static_cast<size_t>(k));
                for (int j = 0; j < k; ++j) {
                    const int q = row[static_cast<size_t>(j)].second;
                    double s = 0;
                    for (int c = 0; c < d; ++c) {
                        const double v = static_cast<double>(x[static_cast<int64_t>(i) * d + c]) - x[static_cast<int64_t>(q) * d + c];
                        s += v * v;
                    }
                    best[static_cast<size_t>(j)] = {s, q};
                }
                std::sort(best.begin(), best.end());
                for (int j = 0; j < k; ++j) {
                    dist[static_cast<size_t>(i) * k + j] = best[static_cast<size_t>(j)].first;
                    nbr[static_cast<size_t>(i) * k + j] = best[static_cast<size_t>(j)].second;
                }
            }
        }
    });
}

// Four doubles in one register (GCC/Clang vector extension; AVX2 where built for it): the
// lanes are summed in a fixed order, so results do not depend on the thread count.
using V4 = double __attribute__((vector_size(32)));
constexpr int kLanes = 4;

// Sums one point's interactions with a list of bodies (x, y, weight), n a multiple of 4:
// z = sum w q, (fx, fy) = sum w q^2 (p - body), q = 1 / (1 + |p - body|^2).
inline void sum_list(double x, double y, const double* lx, const double* ly, const double* lc, int n, double& z,
                     double& fx, double& fy) {
    V4 zs = {0, 0, 0, 0}, ax = zs, ay = zs;
    const V4 one = {1, 1, 1, 1}, vx = {x, x, x, x}, vy = {y, y, y, y};
    for (int k = 0; k < n; k += kLanes) {
        V4 bx, by, bc;
        std::memcpy(&bx, lx + k, sizeof bx);
        std::memcpy(&by, ly + k, sizeof by);
        std::memcpy(&bc, lc + k, sizeof bc);
        const V4 dx = vx - bx, dy = vy - by;
        const V4 q = one / (one + dx * dx + dy * dy);
        const V4 wq = bc * q, wq2 = wq * q;
        zs += wq;
        ax += wq2 * dx;
        ay += wq2 * dy;
    }
    z = (zs[0] + zs[1]) + (zs[2] + zs[3]);
    fx = (ax[0] + ax[1]) + (ax[2] + ax[3]);
    fy = (ay[0] + ay[1]) + (ay[2] + ay[3]);
}

// A quadtree over the embedding, rebuilt every step. Points are sorted by their Morton
// code (16 bits per axis inside the square bounding box), so every node covers a
// contiguous range of the sorted points and its centre of mass comes from prefix sums.
class QuadTree {
public:
    static constexpr int kLeafSize = 8;
    static constexpr int kGroupSize = 64;
    static constexpr int kLevels = 16;

    struct Node {
        double cx, cy;      // centre of mass
        double w2;          // squared cell width
        int count;
        int first;          // children: nodes [first, first + children); leaf: points [begin, end)
        int children;       // 0 for a leaf
        int begin, end;     // sorted points
    };

    void build(const double* y, int n) {
        double x0 = y[0], x1 = y[0], y0 = y[1], y1 = y[1];
        for (int i = 1; i < n; ++i) {
            x0 = std::min(x0, y[2 * i]), x1 = std::max(x1, y[2 * i]);
            y0 = std::min(y0, y[2 * i + 1]), y1 = std::max(y1, y[2 * i + 1]);
        }
        side_ = std::max(x1 - x0, y1 - y0) * (1 + 1e-9);
        if (!(side_ > 0)) side_ = 1;
        const double scale = 65536.0 / side_;
        keys_.resize(static_cast<size_t>(n));
        for (int i = 0; i < n; ++i) {
            const auto qx = static_cast<uint32_t>(std::min(65535.0, std::max(0.0, (y[2 * i] - x0) * scale)));   // NaN -> 0
            const auto qy = static_cast<uint32_t>(std::min(65535.0, std::max(0.0, (y[2 * i + 1] - y0) * scale)));
            keys_[static_cast<size_t>(i)] = (static_cast<uint64_t>(interleave(qx) | (interleave(qy) << 1)) << 32) | static_cast<uint32_t>(i);
        }
        radix_sort();
        order.resize(static_cast<size_t>(n));
        px.resize(static_cast<size_t>(n));
        py.resize(static_cast<size_t>(n));
        sx_.resize(static_cast<size_t>(n) + 1);
        sy_.resize(static_cast<size_t>(n) + 1);
        sx_[0] = sy_[0] = 0;
        for (int i = 0; i < n; ++i) {
            const int id = static_cast<int>(keys_[static_cast<size_t>(i)] & 0xffffffffu);
            order[static_cast<size_t>(i)] = id;
            px[static_cast<size_t>(i)] = y[2 * id];
            py[static_cast<size_t>(i)] = y[2 * id + 1];
            sx_[static_cast<size_t>(i) + 1] = sx_[static_cast<size_t>(i)] + px[static_cast<size_t>(i)];
            sy_[static_cast<size_t>(i) + 1] = sy_[static_cast<size_t>(i)] + py[static_cast<size_t>(i)];
        }
        nodes.clear();
        nodes.push_back({});
        make(0, 0, n, 0);
        groups_.clear();
        collect_groups(0);
    }

    // Repulsion on every point: z[i] = sum_j q_ij Z and rep[i] = sum_j (q_ij Z)^2 (y_i - y_j),
    // j != i, for point i in input order. Grouped walk (Barnes 1990): the tree is walked
    // once per group of nearby points (a node of <= kGroupSize points), against the group's
    // bounding box: a cell is taken as one body when w < theta * (its centre of mass's
    // distance to the box), which implies w / r < theta for every point of the group, so
    // this is never less accurate than the per-point test. The accepted cells and the
    // points of opened leaves form an interaction list that every point of the group then
    // sums with vector arithmetic. The group's own points are on the list; each point's own
    // entry adds exactly 1 to its Z (q = 1 at distance 0) and nothing to the force, and is
    // subtracted.
    // then(i) runs right after point i, on the same thread (the caller's per-point work).
    template <class Then>
    void repulsion(double theta2, ThreadPool* pool, double* z, double* rep, const Then& then) const {
        for_ranges(pool, static_cast<int64_t>(groups_.size()), [&](int64_t g0, int64_t g1) {
            std::vector<double> lx, ly, lc;
            for (int64_t g = g0; g < g1; ++g) {
                const Node& grp = nodes[static_cast<size_t>(groups_[static_cast<size_t>(g)])];
                double bx0 = px[static_cast<size_t>(grp.begin)], bx1 = bx0, by0 = py[static_cast<size_t>(grp.begin)], by1 = by0;
                for (int s = grp.begin + 1; s < grp.end; ++s) {
                    bx0 = std::min(bx0, px[static_cast<size_t>(s)]), bx1 = std::max(bx1, px[static_cast<size_t>(s)]);
                    by0 = std::min(by0, py[static_cast<size_t>(s)]), by1 = std::max(by1, py[static_cast<size_t>(s)]);
                }
                lx.clear(), ly.clear(), lc.clear();
                int stack[4 * (kLevels + 2)];
                int sp = 0;
                stack[sp++] = 0;
                while (sp > 0) {
                    const Node& nd = nodes[static_cast<size_t>(stack[--sp])];
                    const double dx = std::max({bx0 - nd.cx, 0.0, nd.cx - bx1}), dy = std::max({by0 - nd.cy, 0.0, nd.cy - by1});
                    if (nd.w2 < theta2 * (dx * dx + dy * dy)) {
                        lx.push_back(nd.cx), ly.push_back(nd.cy), lc.push_back(nd.count);
                    } else if (nd.children == 0) {
                        for (int j = nd.begin; j < nd.end; ++j)
                            lx.push_back(px[static_cast<size_t>(j)]), ly.push_back(py[static_cast<size_t>(j)]), lc.push_back(1.0);
                    } else {
                        for (int c = 0; c < nd.children; ++c) stack[sp++] = nd.first + c;
                    }
                }
                while (lx.size() % kLanes) lx.push_back(0), ly.push_back(0), lc.push_back(0);   // weight 0: no effect
                for (int s = grp.begin; s < grp.end; ++s) {
                    double zs, ax, ay;
                    sum_list(px[static_cast<size_t>(s)], py[static_cast<size_t>(s)], lx.data(), ly.data(), lc.data(),
                             static_cast<int>(lx.size()), zs, ax, ay);
                    const size_t i = static_cast<size_t>(order[static_cast<size_t>(s)]);
                    z[i] = zs - 1.0;
                    rep[2 * i] = ax;
                    rep[2 * i + 1] = ay;
                    then(static_cast<int64_t>(i));
                }
            }
        });
    }

    std::vector<int> order;              // sorted position -> point
    std::vector<double> px, py;          // sorted positions
    std::vector<Node> nodes;

private:
    static uint32_t interleave(uint32_t v) {   // 16 bits -> even bits of 32
        v &= 0xffff;
        v = (v | (v << 8)) & 0x00ff00ff;
        v = (v | (v << 4)) & 0x0f0f0f0f;
        v = (v | (v << 2)) & 0x33333333;
        v = (v | (v << 1)) & 0x55555555;
        return v;
    }

    void make(int id, int b, int e, int level) {
        const double cnt = e - b;
        const double w = side_ / static_cast<double>(1u << level);
        Node nd{(sx_[static_cast<size_t>(e)] - sx_[static_cast<size_t>(b)]) / cnt,
                (sy_[static_cast<size_t>(e)] - sy_[static_cast<size_t>(b)]) / cnt,
                w * w, e - b, 0, 0, b, e};
        if (e - b <= kLeafSize || level == kLevels) {
            nodes[static_cast<size_t>(id)] = nd;
            return;
        }
        // Children by the next two Morton bits (codes sit in the keys' upper 32 bits).
        const int shift = 32 + 2 * (kLevels - 1 - level);
        int bounds[5];
        bounds[0] = b;
        bounds[4] = e;
        for (int q = 1; q < 4; ++q) {
            auto it = std::partition_point(keys_.begin() + b, keys_.begin() + e,
                                           [&](uint64_t key) { return static_cast<int>((key >> shift) & 3) < q; });
            bounds[q] = static_cast<int>(it - keys_.begin());
        }
        nd.first = static_cast<int>(nodes.size());
        for (int q = 0; q < 4; ++q)
            if (bounds[q + 1] > bounds[q]) {
                nodes.push_back({});
                ++nd.children;
            }
        nodes[static_cast<size_t>(id)] = nd;
        int child = nd.first;
        for (int q = 0; q < 4; ++q)
            if (bounds[q + 1] > bounds[q]) make(child++, bounds[q], bounds[q + 1], level + 1);
    }

    // Sorts keys_ by their code (upper 32 bits); equal codes keep the point order (the
    // lower 32 bits) because the passes are stable and the keys start in point order.
    void radix_sort() {
        tmp_.resize(keys_.size());
        for (int pass = 0; pass < 4; ++pass) {
            const int shift = 32 + 8 * pass;
            size_t count[257] = {};
            for (uint64_t k : keys_) ++count[((k >> shift) & 0xff) + 1];
            for (int b = 0; b < 256; ++b) count[b + 1] += count[b];
            for (uint64_t k : keys_) tmp_[count[(k >> shift) & 0xff]++] = k;
            keys_.swap(tmp_);
        }
    }

    // The highest nodes of <= kGroupSize points (or leaves), in sorted-point order.
    void collect_groups(int id) {
        const Node& nd = nodes[static_cast<size_t>(id)];
        if (nd.count <= kGroupSize || nd.children == 0) {
            groups_.push_back(id);
            return;
        }
        for (int c = 0; c < nd.children; ++c) collect_groups(nd.first + c);
    }

    double side_ = 1;
    std::vector<int> groups_;
    std::vector<uint64_t> keys_;     // Morton code << 32 | point
    std::vector<uint64_t> tmp_;
    std::vector<double> sx_, sy_;    // prefix sums of px, py
};

// The work buffers of kl_divergence, kept across the optimiser's steps.
struct Workspace {
    QuadTree tree;
    std::vector<double> z, rep, attr, kl;   // per point: Z part, repulsion (x, y), attraction (x, y), KL part
};

// Point i's attraction sum_j p_ij q_ij Z (y_i - y_j) over P's row i (P unscaled), four
// entries at a time, then the tail.
inline void attraction(const SparseP& p, const double* y, int64_t i, double& fx, double& fy) {
    const int64_t t0 = p.row_start[static_cast<size_t>(i)], t1 = p.row_start[static_cast<size_t>(i) + 1];
    const double yx = y[2 * i], yy = y[2 * i + 1];
    V4 vax = {0, 0, 0, 0}, vay = vax;
    const V4 one = {1, 1, 1, 1}, vx = {yx, yx, yx, yx}, vy = {yy, yy, yy, yy};
    int64_t t = t0;
    for (; t + kLanes <= t1; t += kLanes) {
        const int* c = p.col.data() + t;
        const V4 bx = {y[2 * c[0]], y[2 * c[1]], y[2 * c[2]], y[2 * c[3]]};
        const V4 by = {y[2 * c[0] + 1], y[2 * c[1] + 1], y[2 * c[2] + 1], y[2 * c[3] + 1]};
        V4 pv;
        std::memcpy(&pv, p.val.data() + t, sizeof pv);
        const V4 dx = vx - bx, dy = vy - by;
        const V4 pq = pv / (one + dx * dx + dy * dy);
        vax += pq * dx;
        vay += pq * dy;
    }
    double ax = (vax[0] + vax[1]) + (vax[2] + vax[3]), ay = (vay[0] + vay[1]) + (vay[2] + vay[3]);
    for (; t < t1; ++t) {
        const int j = p.col[static_cast<size_t>(t)];
        const double dx = yx - y[2 * j], dy = yy - y[2 * j + 1];
        const double pq = p.val[static_cast<size_t>(t)] / (1.0 + dx * dx + dy * dy);
        ax += pq * dx;
        ay += pq * dy;
    }
    fx = ax, fy = ay;
}

// Returns the KL divergence when want_kl (else 0): its logs cost as much as the rest, so
// the optimiser asks for it every 50 steps. One parallel pass computes every point's
// repulsion and attraction; Z is their sum, then the gradient is assembled in order.
double kl_and_gradient(const SparseP& p, const double* y, double* grad, double theta, double exaggeration,
                       bool want_kl, ThreadPool* pool, Workspace& ws) {
    const int n = p.n;
    ws.z.assign(static_cast<size_t>(n), 0.0);
    ws.rep.assign(static_cast<size_t>(n) * 2, 0.0);
    ws.attr.assign(static_cast<size_t>(n) * 2, 0.0);
    ws.kl.assign(static_cast<size_t>(n), 0.0);
    const auto attract = [&](int64_t i) {
        if (grad) attraction(p, y, i, ws.attr[static_cast<size_t>(i) * 2], ws.attr[static_cast<size_t>(i) * 2 + 1]);
    };
    if (theta < 0) {
        // All pairs; point i's row in full (not the i < j half) so each row stands alone.
        for_ranges(pool, n, [&](int64_t b, int64_t e) {
            for (int64_t i = b; i < e; ++i) {
                double zs = 0, ax = 0, ay = 0;
                for (int j = 0; j < n; ++j) {
                    if (j == i) continue;
                    const double dx = y[2 * i] - y[2 * j], dy = y[2 * i + 1] - y[2 * j + 1];
                    const double q = 1.0 / (1.0 + dx * dx + dy * dy);
                    zs += q;
                    ax += q * q * dx;
                    ay += q * q * dy;
                }
                ws.z[static_cast<size_t>(i)] = zs;
                ws.rep[static_cast<size_t>(i) * 2] = ax;
                ws.rep[static_cast<size_t>(i) * 2 + 1] = ay;
                attract(i);
            }
        });
    } else {
        ws.tree.build(y, n);
        ws.tree.repulsion(theta * theta, pool, ws.z.data(), ws.rep.data(), attract);
    }
    double zsum = 0;
    for (double v : ws.z) zsum += v;
    zsum = std::max(zsum, DBL_MIN);
    const double inv_z = 1.0 / zsum;
    if (grad)
        for (size_t c = 0; c < static_cast<size_t>(n) * 2; ++c) grad[c] = 4.0 * (exaggeration * ws.attr[c] - ws.rep[c] * inv_z);
    if (!want_kl) return 0;
    for_ranges(pool, n, [&](int64_t b, int64_t e) {
        for (int64_t i = b; i < e; ++i) {
            double kl = 0;
            for (int64_t t = p.row_start[static_cast<size_t>(i)]; t < p.row_start[static_cast<size_t>(i) + 1]; ++t) {
                const int j = p.col[static_cast<size_t>(t)];
                const double pij = p.val[static_cast<size_t>(t)] * exaggeration;
                const double dx = y[2 * i] - y[2 * j], dy = y[2 * i + 1] - y[2 * j + 1];
                const double q = 1.0 / (1.0 + dx * dx + dy * dy);
                kl += pij * std::log(std::max(pij, static_cast<double>(FLT_MIN)) / std::max(q * inv_z, static_cast<double>(FLT_MIN)));
            }
            ws.kl[static_cast<size_t>(i)] = kl;
        }
    });
    double kl = 0;
    for (double v : ws.kl) kl += v;
    return kl;
}

Status check_input(const float* x, int n, int d) {
    if (n < 2) return make_error("t-SNE needs at least 2 codes, got " + std::to_string(n));
    if (d < 1) return make_error("t-SNE needs codes of at least 1 dimension");
    return check_finite_rows(x, n, d, "code");
}

}  // namespace

SparseP joint_probabilities(const float* x, int n, int d, double perplexity, int neighbors, ThreadPool* pool) {
    SparseP out;
    out.n = n;
    const int k = std::clamp(neighbors, 0, n - 1);
    std::vector<int> nbr;
    std::vector<double> dist;
    nearest_neighbors(x, n, d, k, pool, nbr, dist);
    std::vector<double> cond(static_cast<size_t>(n) * k);
    for_ranges(pool, n, [&](int64_t b, int64_t e) {
        for (int64_t i = b; i < e; ++i)
            calibrate_row(dist.data() + i * k, k, perplexity, cond.data() + i * k);
    });
    // P + P^T: row i = its own neighbours merged with the points that have i as a neighbour.
    std::vector<int64_t> tstart(static_cast<size_t>(n) + 1, 0);
    for (int v : nbr) ++tstart[static_cast<size_t>(v) + 1];
    for (int i = 0; i < n; ++i) tstart[static_cast<size_t>(i) + 1] += tstart[static_cast<size_t>(i)];
    std::vector<int> tcol(nbr.size());
    std::vector<double> tval(nbr.size());
    {
        std::vector<int64_t> fill(tstart.begin(), tstart.end() - 1);
        for (int i = 0; i < n; ++i)   // i increasing: each transposed row comes out sorted
            for (int j = 0; j < k; ++j) {
                const size_t t = static_cast<size_t>(i) * k + j;
                const int64_t at = fill[static_cast<size_t>(nbr[t])]++;
                tcol[static_cast<size_t>(at)] = i;
                tval[static_cast<size_t>(at)] = cond[t];
            }
    }
    out.row_start.assign(static_cast<size_t>(n) + 1, 0);
    std::vector<std::vector<std::pair<int, double>>> rows(static_cast<size_t>(n));
    for_ranges(pool, n, [&](int64_t b, int64_t e) {
        std::vector<std::pair<int, double>> own(static_cast<size_t>(k));
        for (int64_t i = b; i < e; ++i) {
            for (int j = 0; j < k; ++j) own[static_cast<size_t>(j)] = {nbr[static_cast<size_t>(i) * k + j], cond[static_cast<size_t>(i) * k + j]};
            std::sort(own.begin(), own.end());
            auto& r = rows[static_cast<size_t>(i)];
            size_t a = 0;
            int64_t t = tstart[static_cast<size_t>(i)];
            const int64_t te = tstart[static_cast<size_t>(i) + 1];
            while (a < own.size() || t < te) {
                if (t >= te || (a < own.size() && own[a].first < tcol[static_cast<size_t>(t)])) {
                    r.push_back(own[a++]);
                } else if (a >= own.size() || tcol[static_cast<size_t>(t)] < own[a].first) {
                    r.emplace_back(tcol[static_cast<size_t>(t)], tval[static_cast<size_t>(t)]);
                    ++t;
                } else {
                    r.emplace_back(own[a].first, own[a].second + tval[static_cast<size_t>(t)]);
                    ++a, ++t;
                }
            }
        }
    });
    double total = 0;
    for (int i = 0; i < n; ++i) {
        out.row_start[static_cast<size_t>(i) + 1] = out.row_start[static_cast<size_t>(i)] + static_cast<int64_t>(rows[static_cast<size_t>(i)].size());
        for (const auto& [j, v] : rows[static_cast<size_t>(i)]) total += v;
    }
    total = std::max(total, DBL_EPSILON);
    out.col.reserve(static_cast<size_t>(out.row_start.back()));
    out.val.reserve(static_cast<size_t>(out.row_start.back()));
    const bool exact = k == n - 1;
    for (const auto& r : rows)
        for (const auto& [j, v] : r) {
            out.col.push_back(j);
            out.val.push_back(exact ? std::max(v / total, DBL_EPSILON) : v / total);
        }
    return out;
}

double kl_divergence(const SparseP& p, const double* y, double* grad, double theta, double exaggeration, ThreadPool* pool) {
    Workspace ws;
    return kl_and_gradient(p, y, grad, theta, exaggeration, true, pool, ws);
}

Result<TsneResult> tsne(const float* x, int n, int d, const TsneOptions& o) {
    if (Status st = check_input(x, n, d); !st) return st.error();
    if (!(o.perplexity > 0) || !std::isfinite(o.perplexity)) return make_error("perplexity must be a number > 0");
    if (o.iterations < 1) return make_error("iterations must be >= 1");
    if (o.exaggeration_iterations < 0 || o.exaggeration_iterations > o.iterations)
        return make_error("exaggeration_iterations must be in [0, iterations]");
    if (!(o.early_exaggeration > 0) || !std::isfinite(o.early_exaggeration)) return make_error("early_exaggeration must be > 0");
    if (!(o.theta >= 0) || !std::isfinite(o.theta)) return make_error("theta must be >= 0");
    if (!(o.learning_rate >= 0) || !std::isfinite(o.learning_rate)) return make_error("learning_rate must be >= 0");

    TsneResult r;
    r.n = n;
    r.exact = n < o.exact_below;
    r.perplexity = std::min(o.perplexity, (n - 1) / 3.0);
    r.learning_rate = o.learning_rate > 0 ? o.learning_rate : std::max(n / o.early_exaggeration / 4.0, 50.0);
    const int neighbors = r.exact ? n - 1 : std::min(n - 1, static_cast<int>(3.0 * r.perplexity + 1.0));
    const SparseP p = joint_probabilities(x, n, d, r.perplexity, neighbors, o.pool);
    const double theta = r.exact ? -1.0 : o.theta;

    std::vector<double> y(static_cast<size_t>(n) * 2);
    if (o.pca_init) {
        auto pca = fit_pca(x, n, d, 2);
        if (!pca) return pca.error();
        const std::vector<float> s = pca_project(*pca, x, n);
        double m = 0, v = 0;
        for (int i = 0; i < n; ++i) m += s[static_cast<size_t>(i) * pca->k];
        m /= n;
        for (int i = 0; i < n; ++i) v += (s[static_cast<size_t>(i) * pca->k] - m) * (s[static_cast<size_t>(i) * pca->k] - m);
        const double sd = std::sqrt(v / n);
        const double scale = sd > 0 ? 1e-4 / sd : 1.0;
        for (int i = 0; i < n; ++i)
            for (int c = 0; c < 2; ++c)
                y[static_cast<size_t>(i) * 2 + c] = c < pca->k ? s[static_cast<size_t>(i) * pca->k + c] * scale : 0.0;
    } else {
        Rng g(o.seed);   // portable: the same map on every platform for a seed
        for (double& v : y) v = 1e-4 * g.normal();
    }

    Workspace ws;
    std::vector<double> grad(y.size()), update(y.size()), gains(y.size());
    constexpr int kCheckEvery = 50;
    auto phase = [&](int begin, int end, double momentum, double exaggeration, int patience) {
        std::fill(update.begin(), update.end(), 0.0);
        std::fill(gains.begin(), gains.end(), 1.0);
        double best = std::numeric_limits<double>::max();
        int best_iter = begin, it = begin;
        for (; it < end; ++it) {
            const bool check = (it + 1) % kCheckEvery == 0;
            const double kl = kl_and_gradient(p, y.data(), grad.data(), theta, exaggeration, check, o.pool, ws);
            double norm2 = 0;
            for (size_t c = 0; c < y.size(); ++c) {
                gains[c] = (update[c] * grad[c] < 0.0) ? gains[c] + 0.2 : gains[c] * 0.8;
                gains[c] = std::max(gains[c], 0.01);
                const double g = gains[c] * grad[c];
                norm2 += g * g;
                update[c] = momentum * update[c] - r.learning_rate * g;
                y[c] += update[c];
            }
            ++r.iterations;
            if (check) {
                r.kl_history.push_back(kl);
                if (kl < best) {
                    best = kl;
                    best_iter = it;
                } else if (it - best_iter > patience) {
                    break;
                }
                if (std::sqrt(norm2) <= 1e-7) break;
            }
        }
        return std::min(it, end - 1);
    };
    int last = -1;
    if (o.exaggeration_iterations > 0) last = phase(0, o.exaggeration_iterations, 0.5, o.early_exaggeration, 250);
    if (o.iterations > last + 1) phase(last + 1, o.iterations, 0.8, 1.0, 300);

    for (double v : y)
        if (!std::isfinite(v)) return make_error("t-SNE diverged: the map has non-finite positions");
    r.kl = kl_and_gradient(p, y.data(), nullptr, theta, 1.0, true, o.pool, ws);
    r.y.resize(y.size());
    for (size_t c = 0; c < y.size(); ++c) r.y[c] = static_cast<float>(y[c]);
    return r;
}

}  // namespace fs::analysis
