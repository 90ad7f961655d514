// The style metric: a linear map of style codes (core/style/style_code.h, 126 floats) onto
// kStyleMetricDims directions along which clips of one style lie together whatever they
// do, learnt from a library of clips without labels.
//
// Why. In plain distance the codes of one style spread with what the clip does (walk, run,
// turn): the library's root-motion removal (style_space.h) leaves a silhouette of 0.20 by
// style on the held-out Bandai locomotion clips, while a linear map fitted with style
// labels reaches 0.73. What a label-free fit lacks is which (style, content) cells share a
// style. One clip keeps its style while its root does several things (a turning walk
// walks straight, then turns), so its windows fall in several clusters of window codes,
// and clusters that the same clips visit are one style (bench/results/style_space.md,
// stop 35).
//
// The fit, over the library's travelling clips (mean forward speed >= kTravelMps; a clip
// that stays in place has no gait to compare), each given by its code, its root motion and
// the codes of its kWindowFrames-frame windows every kWindowHop frames:
//  1. codes: the root-motion removal fitted on these clips; the walk family (forward
//     speed < kRunMps) and the run family, each centred on its own mean;
//  2. the walk family's window codes: PCA (kWindowPcaDims, whitened), k-means into
//     kWindowClusters clusters;
//  3. the clusters' co-occurrence C = H^T H without its diagonal, H the clip x cluster
//     histograms with rows summed to one. A cluster with under kSharedVisits of its visits
//     shared with another cluster ties nothing; a clip with half its windows or more in
//     such clusters leaves the walk family's groups (it is tied in step 5);
//  4. G groups, G by the largest gap of the normalized Laplacian's eigenvalues over the
//     tying clusters (2..kMaxStyleGroups), the count most of kClusterings clusterings of
//     step 2 give (one clustering's gap can fall a group or more either side), with the
//     first clustering that gives it; spectral
//     clustering of its clusters into G, a
//     clip in the group of most of its windows, then kRefineRounds rounds of LDA on the
//     groups and k-means in its space;
//  5. the other clips (the run family and step 3's): k-means into G in the walk groups'
//     LDA space, each cluster matched to a walk group (least total distance of the means;
//     with fewer than G such clips, each to the nearest group mean);
//  6. LDA (core/analysis/linear_discriminant.h) of every travelling clip by its group: the
//     projection;
//  7. the style groups, for the group analogy (core/style/posture_prior.h): the walk
//     family's as in step 6; step 5's clusters of the run family matched to them again in
//     the projection's space, at least total cost: the squared distance of the means over
//     its mean, plus kTempoWeight times the squared difference of the mean forward speeds,
//     each standardized over its family's groups. A style's tempo carries across gaits (an
//     exhausted run is its family's slowest as an exhausted walk is): step 5's match, on
//     codes alone, puts the Bandai library's active runs with the exhausted walks and the
//     exhausted runs with the active ones, and that match is still the projection's, since
//     it separates the styles within each family best (held-out silhouette 0.515 against
//     0.366 when the projection is fit on these groups). Then each family's mean of each
//     group in the projection's space and, where every clip carries its posture
//     statistics, each group's posture prior (fit_group_posture_priors).
// A code c of root motion r maps to (apply_root_motion(c, r) - family_mean[r's family]) . P.
// Unsupervised: codes and controls only, never a label. Deterministic for a seed.
//
// Measured (bench/results/style_space.md, stop 35): fit on dataset 2's 793 travelling
// training clips, the shipped model's codes of the 83 held-out Bandai locomotion clips
// through it have a silhouette of 0.515 by style (CHI 108; 7 groups found, every seed 0-3),
// against 0.205 for the root-motion removal alone and 0.37-0.50 for posture statistics
// through the same steps (the scikit-learn prototype, bench/style_space/cooccurrence_metric.py).
// It needs a library of travelling clips with several clips per style, some of which
// change what they do (turning walks); a handful of clips fits nothing (the errors say so).
#pragma once

#include "core/common/error.h"
#include "core/common/standardization.h"
#include "core/features/dataset.h"
#include "core/flow/flow_model.h"
#include "core/flow/model_file.h"
#include "core/style/posture_prior.h"
#include "core/style/style_code.h"
#include "core/style/style_space.h"

#include <cstdint>
#include <vector>

namespace fs::style {

constexpr double kTravelMps = 0.25;    // a clip travels at or above this mean forward speed
constexpr double kRunMps = 1.8;        // the run family from here (humans change gait near 2 m/s)
constexpr int kStyleMetricDims = 6;
constexpr int kWindowFrames = 60, kWindowHop = 30;   // 2 s windows every 1 s at 30 fps
constexpr int kWindowPcaDims = 10;
constexpr int kWindowClusters = 56;
constexpr double kSharedVisits = 0.1;
constexpr int kMaxStyleGroups = flow::kMaxMetricGroups;
constexpr int kRefineRounds = 5;
constexpr int kClusterings = 5;   // window clusterings that vote on the number of groups
constexpr double kTempoWeight = 1.0;   // step 7: the speeds' part of the cost, against the codes' (both of mean 1)
// Fewer travelling clips than this, or fewer walk-family windows than kWindowClusters:
// nothing to learn a metric from.
constexpr int kMinMetricClips = 20;

// One clip of the library.
struct StyleMetricClip {
    std::vector<float> code;            // kStyleCodeDim: the whole clip's (embed_clip's)
    RootMotion root;
    std::vector<float> window_codes;    // windows x kStyleCodeDim
    std::vector<float> statistics;      // kClipStatDims (core/features/clip_statistics.h), or empty: no group priors
};

// One type with the model file's (core/flow/model_file.h): the root-motion removal
// (RootMotionFit's mean, scale, slopes), the family means and the projection.
using StyleMetric = flow::StyleMetric;
static_assert(flow::kStyleMetricCodeDim == kStyleCodeDim, "the model file stores the metric at this size");

// The removal the metric stores, as style_space.h applies it.
RootMotionFit root_motion_fit_of(const StyleMetric& metric);

// Fails when fewer than kMinMetricClips clips travel, the walk family has fewer windows
// than kWindowClusters or fewer than 3 tying clusters, a code or window code is not
// kStyleCodeDim finite floats, or a numeric step fails (the message says which).
// prior: the base of the groups' posture priors (the model's; null: their pooled fit).
Result<StyleMetric> fit_style_metric(const std::vector<StyleMetricClip>& library, uint64_t seed = 0, const PosturePrior* prior = nullptr);

// codes: roots.size() rows of kStyleCodeDim; out: roots.size() x metric.dims. Fails when the
// metric is empty or malformed, the sizes disagree or a value is not finite.
Result<std::vector<float>> apply_style_metric(const StyleMetric& metric, const std::vector<float>& codes,
                                              const std::vector<RootMotion>& roots);

// Each clip's style group: the nearest group mean of its family in the metric's space.
// codes, roots as apply_style_metric's. Fails as apply_style_metric does, or when the
// metric has no groups (format version 4: refit with `flowstyle-cli metric`).
Result<std::vector<int>> style_groups(const StyleMetric& metric, const std::vector<float>& codes, const std::vector<RootMotion>& roots);

// One clip's style group: its code (embed_clip) through the model's metric (style_groups).
// Fails as style_groups does, or when the clip is too short to embed.
Result<int> style_group_of(const flow::FlowModel& model, const Standardization& stats, const StyleMetric& metric, const CanonicalMotion& clip);

// The group analogy's inputs (core/style/posture_prior.h) for a transfer of the styles onto
// content: their codes (embed_clip) through the model's metric. Fails when the metric has
// no groups, or a clip is too short to embed (the message says which clip).
Result<AnalogyGroups> analogy_groups(const flow::FlowModel& model, const Standardization& stats, const StyleMetric& metric,
                                     const CanonicalMotion& content, const std::vector<const CanonicalMotion*>& styles);

// The library of a dataset's training split (Dataset::split 0), every clip whatever its
// label: codes of the clip and of its windows from the neutral-context latents
// (encode_neutral_standardized; a window's code covers its frames' latents), its root
// motion from its controls. Clips that do not travel are left out, and so are clips too
// short to embed. model_stats: the model's standardization.
Result<std::vector<StyleMetricClip>> style_metric_library(const flow::FlowModel& model, const Standardization& model_stats,
                                                          const Dataset& data);

}  // namespace fs::style
