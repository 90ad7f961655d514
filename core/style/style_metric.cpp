// The style metric; what and why in style_metric.h.
#include "core/style/style_metric.h"

#include "core/analysis/assignment.h"
#include "core/analysis/kmeans.h"
#include "core/analysis/linear_discriminant.h"
#include "core/analysis/pca.h"
#include "core/analysis/spectral_clustering.h"
#include "core/common/finite.h"
#include "core/features/clip_statistics.h"
#include "core/style/style_code.h"

#include <algorithm>
#include <cmath>
#include <string>

namespace fs::style {
namespace {

constexpr int kD = kStyleCodeDim;

int family_of(const RootMotion& r) { return r.forward_mps >= kRunMps ? 1 : 0; }

// Rows `rows` of an n x kD matrix of doubles.
std::vector<double> take(const std::vector<double>& x, const std::vector<int>& rows) {
    std::vector<double> out;
    out.reserve(rows.size() * kD);
    for (int r : rows) out.insert(out.end(), x.begin() + static_cast<long>(r) * kD, x.begin() + static_cast<long>(r + 1) * kD);
    return out;
}

std::vector<int> dense_labels(const std::vector<int>& labels) {   // ids as 0.. in order of first use
    std::vector<int> ids, out;
    for (int l : labels) {
        auto it = std::find(ids.begin(), ids.end(), l);
        if (it == ids.end()) ids.push_back(l), it = ids.end() - 1;
        out.push_back(static_cast<int>(it - ids.begin()));
    }
    return out;
}

// A group of one clip has no scatter for the discriminant: its clips join the group whose
// mean code is nearest (x: rows of kD doubles, one per label).
std::vector<int> merge_small_groups(const std::vector<double>& x, std::vector<int> labels) {
    const int n = static_cast<int>(labels.size()), g = *std::max_element(labels.begin(), labels.end()) + 1;
    std::vector<int> size(static_cast<size_t>(g), 0);
    for (int l : labels) ++size[static_cast<size_t>(l)];
    std::vector<double> mean(static_cast<size_t>(g) * kD, 0.0);
    for (int i = 0; i < n; ++i)
        for (int d = 0; d < kD; ++d) mean[static_cast<size_t>(labels[static_cast<size_t>(i)]) * kD + d] += x[static_cast<size_t>(i) * kD + d];
    for (int j = 0; j < g; ++j)
        for (int d = 0; d < kD; ++d) mean[static_cast<size_t>(j) * kD + d] /= std::max(size[static_cast<size_t>(j)], 1);
    for (int i = 0; i < n; ++i) {
        if (size[static_cast<size_t>(labels[static_cast<size_t>(i)])] >= 2) continue;
        int best = -1;
        double bd = 0;
        for (int j = 0; j < g; ++j) {
            if (size[static_cast<size_t>(j)] < 2) continue;
            double s = 0;
            for (int d = 0; d < kD; ++d) s += std::pow(x[static_cast<size_t>(i) * kD + d] - mean[static_cast<size_t>(j) * kD + d], 2);
            if (best < 0 || s < bd) best = j, bd = s;
        }
        if (best >= 0) labels[static_cast<size_t>(i)] = best;
    }
    return dense_labels(labels);
}

std::string step(const std::string& what, const Error& e) { return "style metric: " + what + ": " + e.message; }

// Steps 3 and 4's count: the co-occurrence of one clustering of the walk family's windows.
struct Cooccurrence {
    std::vector<int> labels;        // per window: its cluster
    std::vector<double> affinity;   // K x K: H^T H without the diagonal, + 1e-6 (one connected graph)
    std::vector<char> ties;         // per cluster: shares >= kSharedVisits of its visits
    int groups = 0;                 // the eigengap's count over the tying clusters
};

Result<Cooccurrence> cooccurrence(const std::vector<int>& labels, const std::vector<int>& window_clip, int nc, int K) {
    Cooccurrence co;
    co.labels = labels;
    std::vector<double> h(static_cast<size_t>(nc) * K, 0.0);
    for (size_t i = 0; i < labels.size(); ++i) h[static_cast<size_t>(window_clip[i]) * K + labels[i]] += 1;
    for (int c = 0; c < nc; ++c) {
        double s = 0;
        for (int k = 0; k < K; ++k) s += h[static_cast<size_t>(c) * K + k];
        for (int k = 0; k < K; ++k) h[static_cast<size_t>(c) * K + k] /= s;
    }
    std::vector<double>& a = co.affinity;
    a.assign(static_cast<size_t>(K) * K, 0.0);
    std::vector<double> mass(static_cast<size_t>(K), 0.0);
    for (int c = 0; c < nc; ++c)
        for (int k = 0; k < K; ++k) {
            const double hk = h[static_cast<size_t>(c) * K + k];
            mass[static_cast<size_t>(k)] += hk;
            if (hk == 0) continue;
            for (int l = 0; l < K; ++l)
                if (l != k) a[static_cast<size_t>(k) * K + l] += hk * h[static_cast<size_t>(c) * K + l];
        }
    std::vector<int> tying;
    co.ties.assign(static_cast<size_t>(K), 0);
    for (int k = 0; k < K; ++k) {
        double shared = 0;
        for (int l = 0; l < K; ++l) shared += a[static_cast<size_t>(k) * K + l];
        if (mass[static_cast<size_t>(k)] > 0 && shared / mass[static_cast<size_t>(k)] >= kSharedVisits) co.ties[static_cast<size_t>(k)] = 1, tying.push_back(k);
    }
    if (tying.size() < 3)
        return make_error("style metric: " + std::to_string(tying.size()) +
                          " clusters of windows are shared between clips; a library needs clips that change what they do (turning walks)");
    for (double& v : a) v += 1e-6;
    std::vector<double> at;
    for (int k : tying)
        for (int l : tying) at.push_back(a[static_cast<size_t>(k) * K + l]);
    const int nt = static_cast<int>(tying.size());
    auto g = analysis::eigengap_clusters(at.data(), nt, std::min(kMaxStyleGroups, nt - 1));
    if (!g) return make_error(step("the number of groups", g.error()));
    co.groups = *g;
    return co;
}

}  // namespace

RootMotionFit root_motion_fit_of(const StyleMetric& metric) {
    RootMotionFit fit;
    for (int k = 0; k < 2; ++k) fit.mean[k] = metric.root_mean[k], fit.scale[k] = metric.root_scale[k];
    fit.slopes.assign(metric.root_slopes.begin(), metric.root_slopes.end());
    return fit;
}

Result<StyleMetric> fit_style_metric(const std::vector<StyleMetricClip>& library, uint64_t seed, const PosturePrior* prior) {
    // 0. The travelling clips.
    std::vector<int> travel;
    for (size_t i = 0; i < library.size(); ++i) {
        const StyleMetricClip& c = library[i];
        if (c.code.size() != static_cast<size_t>(kD) || !all_finite(c.code) || c.window_codes.size() % kD != 0 || !all_finite(c.window_codes) ||
            !std::isfinite(c.root.forward_mps) || !std::isfinite(c.root.turning_radps))
            return make_error("style metric: clip " + std::to_string(i) + " has a malformed or non-finite code, window code or root motion");
        if (c.root.forward_mps >= kTravelMps && !c.window_codes.empty()) travel.push_back(static_cast<int>(i));
    }
    const int n = static_cast<int>(travel.size());
    if (n < kMinMetricClips)
        return make_error("style metric: " + std::to_string(n) + " of the library's clips travel (mean forward speed >= " +
                          std::to_string(kTravelMps).substr(0, 4) + " m/s); at least " + std::to_string(kMinMetricClips) + " are needed");

    // 1. The root-motion removal, then each family centred.
    std::vector<float> codes;
    std::vector<RootMotion> roots;
    for (int i : travel) {
        codes.insert(codes.end(), library[static_cast<size_t>(i)].code.begin(), library[static_cast<size_t>(i)].code.end());
        roots.push_back(library[static_cast<size_t>(i)].root);
    }
    StyleMetric m;
    m.clips = n;
    auto fit = fit_root_motion(codes, roots);
    if (!fit) return make_error(step("the root-motion removal", fit.error()));
    for (int k = 0; k < 2; ++k) m.root_mean[k] = fit->mean[k], m.root_scale[k] = fit->scale[k];
    m.root_slopes.assign(fit->slopes.begin(), fit->slopes.end());
    // Applied as stored (its slopes as floats), so that the fit sees what apply_style_metric gives.
    const std::vector<float> removed = apply_root_motion(root_motion_fit_of(m), codes, roots);
    m.family_mean.assign(2 * kD, 0.0f);
    int count[2] = {0, 0};
    for (int i = 0; i < n; ++i) {
        const int f = family_of(roots[static_cast<size_t>(i)]);
        ++count[f];
        for (int d = 0; d < kD; ++d) m.family_mean[static_cast<size_t>(f) * kD + d] += removed[static_cast<size_t>(i) * kD + d];
    }
    for (int f = 0; f < 2; ++f)
        for (int d = 0; d < kD; ++d) m.family_mean[static_cast<size_t>(f) * kD + d] /= static_cast<float>(std::max(count[f], 1));
    std::vector<double> x(static_cast<size_t>(n) * kD);
    for (int i = 0; i < n; ++i)
        for (int d = 0; d < kD; ++d)
            x[static_cast<size_t>(i) * kD + d] = removed[static_cast<size_t>(i) * kD + d] -
                                                 m.family_mean[static_cast<size_t>(family_of(roots[static_cast<size_t>(i)])) * kD + d];

    // 2. The walk family's windows, whitened, clustered.
    std::vector<int> walk, window_clip;   // walk: indices into travel; window_clip: per window, its index in walk
    std::vector<float> windows;
    for (int i = 0; i < n; ++i) {
        if (family_of(roots[static_cast<size_t>(i)]) != 0) continue;
        const auto& w = library[static_cast<size_t>(travel[static_cast<size_t>(i)])].window_codes;
        for (size_t k = 0; k < w.size() / kD; ++k) window_clip.push_back(static_cast<int>(walk.size()));
        windows.insert(windows.end(), w.begin(), w.end());
        walk.push_back(i);
    }
    const int nw = static_cast<int>(window_clip.size());
    if (nw < kWindowClusters)
        return make_error("style metric: the walk family (mean forward speed under " + std::to_string(kRunMps).substr(0, 3) + " m/s) has " +
                          std::to_string(nw) + " windows, at least " + std::to_string(kWindowClusters) + " are needed");
    auto pca = analysis::fit_pca(windows.data(), nw, kD, kWindowPcaDims);
    if (!pca) return make_error(step("the windows' PCA", pca.error()));
    const std::vector<float> scores = analysis::pca_project(*pca, windows.data(), nw);
    std::vector<double> white(static_cast<size_t>(nw) * pca->k);
    for (int i = 0; i < nw; ++i)
        for (int j = 0; j < pca->k; ++j)
            white[static_cast<size_t>(i) * pca->k + j] =
                scores[static_cast<size_t>(i) * pca->k + j] / std::sqrt(std::max(pca->explained_variance[static_cast<size_t>(j)], 1e-12));
    const int K = kWindowClusters, nc = static_cast<int>(walk.size());

    // 3-4. Co-occurrence and the number of groups, over kClusterings clusterings of the
    // windows: the eigengap of one clustering may fall a group either side, so the count most
    // of them give is kept, with the first clustering that gives it.
    std::vector<Cooccurrence> clusterings;
    std::vector<int> counts;
    for (int r = 0; r < kClusterings; ++r) {
        auto km = analysis::kmeans(white.data(), nw, pca->k, K, 10, seed * kClusterings + static_cast<uint64_t>(r));
        if (!km) return make_error(step("the windows' k-means", km.error()));
        auto co = cooccurrence(km->labels, window_clip, nc, K);
        if (!co) return co.error();
        counts.push_back(co->groups);
        clusterings.push_back(std::move(co).value());
    }
    int G = counts[0], most = 0;
    for (int c : counts) {
        const int times = static_cast<int>(std::count(counts.begin(), counts.end(), c));
        if (times > most || (times == most && c < G)) G = c, most = times;
    }
    const Cooccurrence& co = clusterings[static_cast<size_t>(std::find(counts.begin(), counts.end(), G) - counts.begin())];
    const std::vector<int>& labels = co.labels;
    const std::vector<double>& a = co.affinity;
    const std::vector<char>& ties = co.ties;
    auto group_of_cluster = analysis::spectral_clustering(a.data(), K, G, 10, seed);
    if (!group_of_cluster) return make_error(step("the clusters' groups", group_of_cluster.error()));
    std::vector<int> tied, groups;   // tied: indices into travel of the walk clips that keep their group
    std::vector<double> votes(static_cast<size_t>(nc) * G, 0.0);
    std::vector<double> untied_share(static_cast<size_t>(nc), 0.0), windows_of(static_cast<size_t>(nc), 0.0);
    for (int i = 0; i < nw; ++i) {
        const int c = window_clip[static_cast<size_t>(i)], k = labels[static_cast<size_t>(i)];
        votes[static_cast<size_t>(c) * G + (*group_of_cluster)[static_cast<size_t>(k)]] += 1;
        untied_share[static_cast<size_t>(c)] += ties[static_cast<size_t>(k)] ? 0 : 1;
        windows_of[static_cast<size_t>(c)] += 1;
    }
    for (int c = 0; c < nc; ++c) {
        if (untied_share[static_cast<size_t>(c)] >= 0.5 * windows_of[static_cast<size_t>(c)]) continue;
        int best = 0;
        for (int j = 1; j < G; ++j)
            if (votes[static_cast<size_t>(c) * G + j] > votes[static_cast<size_t>(c) * G + best]) best = j;
        tied.push_back(walk[static_cast<size_t>(c)]);
        groups.push_back(best);
    }
    m.untied_clips = nc - static_cast<int>(tied.size());
    const std::vector<double> xt = take(x, tied);
    const int ntied = static_cast<int>(tied.size());
    analysis::LinearDiscriminant lda;
    for (int round = 0; round <= kRefineRounds; ++round) {
        groups = merge_small_groups(xt, dense_labels(groups));
        if (*std::max_element(groups.begin(), groups.end()) < 1)
            return make_error("style metric: the walk family's clips fall in one group; the library holds one style, or too few clips");
        auto l = analysis::fit_linear_discriminant(xt.data(), ntied, kD, groups, kStyleMetricDims);
        if (!l) return make_error(step("the walk groups' discriminant", l.error()));
        lda = std::move(l).value();
        if (round == kRefineRounds) break;
        const std::vector<double> y = analysis::lda_transform(lda, xt.data(), ntied);
        auto again = analysis::kmeans(y.data(), ntied, lda.k, std::min(G, ntied), 8, seed + static_cast<uint64_t>(round) + 1);
        if (!again) return make_error(step("the walk groups' k-means", again.error()));
        groups = again->labels;
    }
    const int groups_n = *std::max_element(groups.begin(), groups.end()) + 1;
    m.groups = groups_n;

    // 5. The other clips tied to the walk groups.
    std::vector<int> label_of(static_cast<size_t>(n), -1), others;
    for (size_t i = 0; i < tied.size(); ++i) label_of[static_cast<size_t>(tied[i])] = groups[i];
    for (int i = 0; i < n; ++i)
        if (label_of[static_cast<size_t>(i)] < 0) others.push_back(i);
    if (!others.empty()) {
        const std::vector<double> yw = analysis::lda_transform(lda, xt.data(), ntied);
        const std::vector<double> xo = take(x, others);
        const std::vector<double> yo = analysis::lda_transform(lda, xo.data(), static_cast<int>(others.size()));
        const int k = lda.k, no = static_cast<int>(others.size());
        std::vector<double> walk_mean(static_cast<size_t>(groups_n) * k, 0.0), size(static_cast<size_t>(groups_n), 0.0);
        for (int i = 0; i < ntied; ++i) {
            size[static_cast<size_t>(groups[static_cast<size_t>(i)])] += 1;
            for (int j = 0; j < k; ++j) walk_mean[static_cast<size_t>(groups[static_cast<size_t>(i)]) * k + j] += yw[static_cast<size_t>(i) * k + j];
        }
        for (int gi = 0; gi < groups_n; ++gi)
            for (int j = 0; j < k; ++j) walk_mean[static_cast<size_t>(gi) * k + j] /= size[static_cast<size_t>(gi)];
        const auto distance = [&](const double* p, int gi) {
            double s = 0;
            for (int j = 0; j < k; ++j) s += (p[j] - walk_mean[static_cast<size_t>(gi) * k + j]) * (p[j] - walk_mean[static_cast<size_t>(gi) * k + j]);
            return s;
        };
        if (no >= groups_n) {
            auto om = analysis::kmeans(yo.data(), no, k, groups_n, 8, seed);
            if (!om) return make_error(step("the other clips' k-means", om.error()));
            std::vector<double> cost(static_cast<size_t>(groups_n) * groups_n);
            for (int i = 0; i < groups_n; ++i)
                for (int j = 0; j < groups_n; ++j) cost[static_cast<size_t>(i) * groups_n + j] = distance(&om->centres[static_cast<size_t>(i) * k], j);
            auto match = analysis::min_cost_assignment(cost.data(), groups_n);
            if (!match) return make_error(step("the match of the other clips", match.error()));
            for (int i = 0; i < no; ++i) label_of[static_cast<size_t>(others[static_cast<size_t>(i)])] = (*match)[static_cast<size_t>(om->labels[static_cast<size_t>(i)])];
        } else {
            for (int i = 0; i < no; ++i) {
                int best = 0;
                for (int gi = 1; gi < groups_n; ++gi)
                    if (distance(&yo[static_cast<size_t>(i) * k], gi) < distance(&yo[static_cast<size_t>(i) * k], best)) best = gi;
                label_of[static_cast<size_t>(others[static_cast<size_t>(i)])] = best;
            }
        }
    }

    // 6. The projection.
    label_of = merge_small_groups(x, label_of);
    auto final_lda = analysis::fit_linear_discriminant(x.data(), n, kD, label_of, kStyleMetricDims);
    if (!final_lda) return make_error(step("the library's discriminant", final_lda.error()));
    m.dims = final_lda->k;
    m.projection.assign(final_lda->scalings.begin(), final_lda->scalings.end());
    m.groups = *std::max_element(label_of.begin(), label_of.end()) + 1;

    // 7. The style groups: the walk family's as above; the run family's clusters of step 5
    // matched to them again in the metric's space, by means and tempo.
    const int G7 = m.groups, dims = m.dims;
    const std::vector<double> y = analysis::lda_transform(*final_lda, x.data(), n);   // the clips in the metric's space
    // Per family f and group g of `labels` (index f * G7 + g): its clips' count, mean in the
    // metric's space and mean forward speed.
    struct FamilyGroups {
        std::vector<double> count, mean, speed;
    };
    const auto family_groups = [&](const std::vector<int>& labels) {
        FamilyGroups fg{std::vector<double>(2 * static_cast<size_t>(G7), 0.0), std::vector<double>(2 * static_cast<size_t>(G7) * dims, 0.0),
                        std::vector<double>(2 * static_cast<size_t>(G7), 0.0)};
        for (int i = 0; i < n; ++i) {
            const size_t c = static_cast<size_t>(family_of(roots[static_cast<size_t>(i)]) * G7 + labels[static_cast<size_t>(i)]);
            fg.count[c] += 1;
            fg.speed[c] += roots[static_cast<size_t>(i)].forward_mps;
            for (int j = 0; j < dims; ++j) fg.mean[c * dims + j] += y[static_cast<size_t>(i) * dims + j];
        }
        for (size_t c = 0; c < fg.count.size(); ++c) {
            if (fg.count[c] == 0) continue;
            fg.speed[c] /= fg.count[c];
            for (int j = 0; j < dims; ++j) fg.mean[c * dims + j] /= fg.count[c];
        }
        return fg;
    };
    const FamilyGroups step5 = family_groups(label_of);
    std::vector<int> walk_groups, run_clusters;   // groups that have walk-family clips; step 5's clusters of runs
    for (int g = 0; g < G7; ++g) {
        if (step5.count[static_cast<size_t>(g)] > 0) walk_groups.push_back(g);
        if (step5.count[static_cast<size_t>(G7 + g)] > 0) run_clusters.push_back(g);
    }
    std::vector<int> run_group(static_cast<size_t>(G7));   // step 5's run cluster -> style group
    for (int g = 0; g < G7; ++g) run_group[static_cast<size_t>(g)] = g;
    if (!run_clusters.empty() && !walk_groups.empty()) {
        const auto standardized = [](std::vector<double> v) {   // over the family's groups; all alike: zeros
            double mu = 0, var = 0;
            for (double e : v) mu += e / static_cast<double>(v.size());
            for (double e : v) var += (e - mu) * (e - mu) / static_cast<double>(v.size());
            for (double& e : v) e = var > 1e-12 ? (e - mu) / std::sqrt(var) : 0.0;
            return v;
        };
        std::vector<double> sr, sw;
        for (int g : run_clusters) sr.push_back(step5.speed[static_cast<size_t>(G7 + g)]);
        for (int g : walk_groups) sw.push_back(step5.speed[static_cast<size_t>(g)]);
        const std::vector<double> zr = standardized(sr), zw = standardized(sw);
        // Square for the assignment: rows the run clusters, then free rows; columns the walk groups, then free ones.
        const int nr = static_cast<int>(run_clusters.size()), nw7 = static_cast<int>(walk_groups.size()), side = std::max(nr, nw7);
        std::vector<double> dist(static_cast<size_t>(nr) * nw7);
        double mean_dist = 0;
        for (int r = 0; r < nr; ++r)
            for (int w = 0; w < nw7; ++w) {
                double s2 = 0;
                for (int j = 0; j < dims; ++j)
                    s2 += std::pow(step5.mean[static_cast<size_t>(G7 + run_clusters[static_cast<size_t>(r)]) * dims + j] -
                                       step5.mean[static_cast<size_t>(walk_groups[static_cast<size_t>(w)]) * dims + j], 2);
                dist[static_cast<size_t>(r) * nw7 + w] = s2;
                mean_dist += s2 / static_cast<double>(dist.size());
            }
        std::vector<double> cost(static_cast<size_t>(side) * side, 0.0);
        for (int r = 0; r < nr; ++r)
            for (int w = 0; w < nw7; ++w) {
                const double dz = zr[static_cast<size_t>(r)] - zw[static_cast<size_t>(w)];
                cost[static_cast<size_t>(r) * side + w] = dist[static_cast<size_t>(r) * nw7 + w] / std::max(mean_dist, 1e-12) + kTempoWeight * dz * dz;
            }
        for (int r = 0; r < nr; ++r)
            for (int w = nw7; w < side; ++w) cost[static_cast<size_t>(r) * side + w] = 1e6;   // a run cluster takes a walk group while one is free
        auto match = analysis::min_cost_assignment(cost.data(), side);
        if (!match) return make_error(step("the match of the runs to the style groups", match.error()));
        for (int r = 0; r < nr; ++r) {
            const int w = (*match)[static_cast<size_t>(r)];
            if (w < nw7) run_group[static_cast<size_t>(run_clusters[static_cast<size_t>(r)])] = walk_groups[static_cast<size_t>(w)];
        }
    }
    std::vector<int> group_of(static_cast<size_t>(n));
    for (int i = 0; i < n; ++i)
        group_of[static_cast<size_t>(i)] = family_of(roots[static_cast<size_t>(i)]) == 1 ? run_group[static_cast<size_t>(label_of[static_cast<size_t>(i)])]
                                                                                      : label_of[static_cast<size_t>(i)];
    // Each family's group means under the style groups; a group with no clip of a family takes the other family's.
    const FamilyGroups styles = family_groups(group_of);
    m.group_means.resize(styles.mean.size());
    for (int f = 0; f < 2; ++f)
        for (int g = 0; g < G7; ++g) {
            size_t c = static_cast<size_t>(f * G7 + g);
            if (styles.count[c] == 0) c = static_cast<size_t>((1 - f) * G7 + g);
            for (int j = 0; j < dims; ++j)
                m.group_means[static_cast<size_t>(f * G7 + g) * dims + j] = static_cast<float>(styles.mean[c * dims + j]);   // 0 where both are empty
        }
    std::vector<std::vector<float>> statistics;
    for (int i : travel)
        if (library[static_cast<size_t>(i)].statistics.size() == static_cast<size_t>(kClipStatDims)) statistics.push_back(library[static_cast<size_t>(i)].statistics);
    if (statistics.size() == static_cast<size_t>(n)) {
        // A group no clip is in (every run cluster matched away from it and no walk in it)
        // would have no prior: then the metric keeps no groups.
        std::vector<int> used(static_cast<size_t>(G7), 0);
        for (int g : group_of) used[static_cast<size_t>(g)] = 1;
        if (std::count(used.begin(), used.end(), 1) == G7) {
            auto priors = fit_group_posture_priors(statistics, roots, group_of, G7, prior);
            if (!priors) return make_error(step("the groups' posture priors", priors.error()));
            m.group_priors = std::move(priors).value();
        }
    }
    if (m.group_priors.empty()) m.group_means.clear();
    return m;
}

Result<std::vector<float>> apply_style_metric(const StyleMetric& metric, const std::vector<float>& codes,
                                              const std::vector<RootMotion>& roots) {
    if (metric.empty()) return make_error("style metric: none (fit one with `flowstyle-cli metric`)");
    if (Status st = flow::validate_style_metric(metric); !st) return make_error("style metric: " + st.error().message);
    if (codes.size() != roots.size() * kD)
        return make_error("style metric: " + std::to_string(codes.size()) + " code values for " + std::to_string(roots.size()) + " clips");
    if (!all_finite(codes)) return make_error("style metric: a code holds a non-finite value");
    const std::vector<float> removed = apply_root_motion(root_motion_fit_of(metric), codes, roots);
    std::vector<float> out(roots.size() * static_cast<size_t>(metric.dims));
    for (size_t i = 0; i < roots.size(); ++i) {
        const float* mean = &metric.family_mean[static_cast<size_t>(family_of(roots[i])) * kD];
        for (int j = 0; j < metric.dims; ++j) {
            double s = 0;
            for (int d = 0; d < kD; ++d)
                s += (static_cast<double>(removed[i * kD + static_cast<size_t>(d)]) - mean[d]) * metric.projection[static_cast<size_t>(d) * metric.dims + j];
            out[i * static_cast<size_t>(metric.dims) + static_cast<size_t>(j)] = static_cast<float>(s);
        }
    }
    return out;
}

Result<std::vector<int>> style_groups(const StyleMetric& metric, const std::vector<float>& codes, const std::vector<RootMotion>& roots) {
    if (!metric.has_groups()) return make_error("style metric: it has no style groups (a metric of format version 4: refit it with `flowstyle-cli metric`)");
    auto space = apply_style_metric(metric, codes, roots);
    if (!space) return space.error();
    std::vector<int> out;
    for (size_t i = 0; i < roots.size(); ++i) {
        const float* p = &(*space)[i * static_cast<size_t>(metric.dims)];
        const float* means = &metric.group_means[static_cast<size_t>(family_of(roots[i]) * metric.groups) * metric.dims];
        int best = 0;
        double bd = 0;
        for (int g = 0; g < metric.groups; ++g) {
            double d = 0;
            for (int j = 0; j < metric.dims; ++j) d += std::pow(static_cast<double>(p[j]) - means[static_cast<size_t>(g) * metric.dims + j], 2);
            if (g == 0 || d < bd) best = g, bd = d;
        }
        out.push_back(best);
    }
    return out;
}

Result<int> style_group_of(const flow::FlowModel& model, const Standardization& stats, const StyleMetric& metric, const CanonicalMotion& clip) {
    auto code = embed_clip(model, stats, clip);
    if (!code) return code.error();
    auto g = style_groups(metric, *code, {root_motion(clip)});
    if (!g) return g.error();
    return g->front();
}

Result<AnalogyGroups> analogy_groups(const flow::FlowModel& model, const Standardization& stats, const StyleMetric& metric,
                                     const CanonicalMotion& content, const std::vector<const CanonicalMotion*>& styles) {
    AnalogyGroups out;
    out.content = &content;
    out.priors = &metric.group_priors;
    for (size_t i = 0; i <= styles.size(); ++i) {
        auto g = style_group_of(model, stats, metric, i == 0 ? content : *styles[i - 1]);
        if (!g) return make_error("style groups, the " + (i == 0 ? std::string("content clip") : "style clip " + std::to_string(i)) + ": " +
                                  g.error().message);
        if (i == 0) out.content_group = *g;
        else out.style_groups.push_back(*g);
    }
    return out;
}

Result<std::vector<StyleMetricClip>> style_metric_library(const flow::FlowModel& model, const Standardization& model_stats,
                                                          const Dataset& data) {
    if (Status st = model_stats.validate(); !st) return st.error();
    const int tau = model.context();
    std::vector<StyleMetricClip> out;
    for (int c = 0; c < data.num_clips(); ++c) {
        if (data.split[static_cast<size_t>(c)] != 0) continue;
        const int64_t b = data.clip_starts[static_cast<size_t>(c)], e = data.clip_end(c);
        const int frames = static_cast<int>(e - b);
        if (frames < tau + kMinCodeFrames) continue;
        std::vector<float> poses(data.poses.begin() + b * kPoseDim, data.poses.begin() + e * kPoseDim);
        std::vector<float> controls(data.controls.begin() + b * kControlDim, data.controls.begin() + e * kControlDim);
        std::vector<float> raw = controls;
        data.stats.destandardize(nullptr, raw.data(), frames);
        StyleMetricClip clip;
        clip.root = root_motion(raw.data(), frames);
        if (clip.root.forward_mps < kTravelMps) continue;
        restandardize(poses, controls, data.stats, model_stats);
        auto enc = encode_neutral_standardized(model, poses.data(), controls.data(), frames);
        if (!enc) return Error{data.paths[static_cast<size_t>(c)], 0, 0, "style metric: " + enc.error().message};
        clip.code = style_code(*enc);
        model_stats.destandardize(poses.data(), nullptr, frames);   // back to metres for the statistics
        auto st = clip_statistics(poses.data(), frames);
        if (!st) return Error{data.paths[static_cast<size_t>(c)], 0, 0, "style metric: " + st.error().message};
        clip.statistics = std::move(st).value();
        // Windows [s, s + kWindowFrames) of the clip (the whole clip when shorter): the
        // latents of their frames t >= s + tau.
        const int last = std::max(frames - kWindowFrames, 0);
        for (int s = 0; s <= last; s += kWindowHop) {
            const int t0 = s, t1 = std::min(s + kWindowFrames, frames);
            if (t1 - t0 < tau + kMinCodeFrames) break;
            StyleEncoding w;
            w.frames = t1 - t0 - tau;
            w.z.assign(enc->z.begin() + static_cast<long>(t0) * kPoseDim, enc->z.begin() + static_cast<long>(t0 + w.frames) * kPoseDim);
            const std::vector<float> code = style_code(w);
            clip.window_codes.insert(clip.window_codes.end(), code.begin(), code.end());
        }
        out.push_back(std::move(clip));
    }
    return out;
}

}  // namespace fs::style
