// The posture prior: a library's expected posture statistics given a clip's root motion,
// and the posture analogy that uses it to give a motion the style clip S's style without
// S's content.
//
// The prior, per statistic k (the mean and the spread of each facing-frame coordinate:
// clip_statistics [0, 126), core/features/clip_statistics.h), over the library's n clips:
// least squares of s_k on the regressors
//   r = [1, forward, turning, forward^2, |turning|]    (RootMotion: m/s, rad/s)
// Unsupervised: the clips' own poses and controls, never a label. What the root does
// (stand, walk, run, turn) sets most of a clip's posture statistics; the prior is that
// part, so a clip's statistics minus the prior's are mostly its style.
//
// The analogy, for a motion X on the content clip C's root path (C itself, or the flow's
// transfer onto C, whose root is C's) and the style clip S, per coordinate d:
//   mu*_d    = E_mu(X)_d + (mu(S)_d - E_mu(S)_d)
//   sigma*_d = max(E_sigma(X)_d, 1 mm) * sigma(S)_d / max(E_sigma(S)_d, 1 mm)
// (E_.(Y) = the prior at Y's root motion; a blend of styles S_i with weights w_i summing
// to 1 takes sum_i w_i (mu(S_i) - E_mu(S_i)) and prod_i (sigma(S_i) / E_sigma(S_i))^w_i),
// then with strength a in [0, 2]
//   mu'_d = mu(X)_d + a (mu*_d - mu(X)_d),  sigma'_d = sigma(X)_d (sigma*_d / sigma(X)_d)^a
// and X's coordinates moved to (mu', sigma') (move_posture_statistics), except the heights
// of the toes and ankles: those scale by sigma'/sigma about X's floor of that joint pair
// (both sides' 5th percentile, core/rig/foot_contact.h), so the stance stays on X's ground
// (the mean S's swing gives would lift it off or sink it). Strength 0 gives X.
// Why: statistics matching to S itself (mu(S), sigma(S)) carries S's style and S's content
// with it: a run's spread turns a walk into a run (bench/results/style-adaptation.md).
// S - E(S) keeps S's stoop or swagger and cancels the run.
//
// The group analogy, where the model's style metric carries the style groups' priors E_g
// (core/style/style_metric.h; each group's own slopes on r, fit on its clips and shrunk to
// the pooled fit): an elderly run is not an elderly walk plus a normal run, so the style's
// change is taken at C's own root motion, between S's group and C's, with half of S's own
// difference from its group (kStyleResidual) for what sets S apart within its group:
//   mu*_d    = mu(C)_d + E_gS(C)_d - E_gC(C)_d + kStyleResidual (mu(S)_d - E_gS(S)_d)
//   log sigma*_d = log sigma(C)_d + log E_gS(C)_d - log E_gC(C)_d
//                  + kStyleResidual (log sigma(S)_d - log E_gS(S)_d)
// (blends: the weighted sum of each style's terms), then strength and the feet as above.
// It keeps C's own statistics where the plain analogy puts the prior's: what C does that
// its root motion does not say (a walk's slight lean into a curve) stays. Measured in
// closed form on the held-out Bandai pairs (bench/results/posture-analogy.md, stop 36):
// content kept across types 0.922 -> 0.966, style recognised across 0.865 -> 0.903; in
// eval's export (the flow, then the analogy) content across 0.931 -> 0.956, SRA across
// 0.887 -> 0.875, SRA within types 0.950 either way.
#pragma once

#include "core/common/error.h"
#include "core/common/feature_layout.h"
#include "core/features/dataset.h"
#include "core/flow/model_file.h"
#include "core/rig/canonical_motion.h"
#include "core/style/style_space.h"

#include <vector>

namespace fs::style {

constexpr int kPosturePriorTerms = 5;                 // the regressors r above
constexpr int kPosturePriorStats = 2 * kPoseDim;      // mean and spread of the 63 coordinates
// Fewer clips than this: too few to fit five terms and trust them.
constexpr int kMinPosturePriorClips = 2 * kPosturePriorTerms;
// The group priors' shrinkage to the pooled fit: ridge on the difference, in units of the
// regressors' sums of squares (a group of ~100 clips moves far; one of 5 stays near).
constexpr double kGroupPriorRidge = 30.0;
constexpr double kStyleResidual = 0.5;   // the share of S's own difference from its group

static_assert(static_cast<size_t>(kPosturePriorTerms * kPosturePriorStats) == flow::kPosturePriorValues,
              "the model file stores the posture prior at this size");

// weights: kPosturePriorTerms x kPosturePriorStats, row-major (metres); clips: the library
// it was fit on. One type with the model file's.
using PosturePrior = flow::PosturePrior;

// statistics: one clip_statistics vector (kClipStatDims) per clip; roots: one per clip.
// Fails when fewer than kMinPosturePriorClips clips, the sizes disagree, or a value is not
// finite.
Result<PosturePrior> fit_posture_prior(const std::vector<std::vector<float>>& statistics, const std::vector<RootMotion>& roots);

// Each group's prior: a base plus the group's own ridge fit of its clips' difference from
// it (kGroupPriorRidge). The base: `base` where given (the model's prior, fit on its whole
// training library: measured better than these clips' pooled fit, bench/results/
// posture-analogy.md, stop 36), else the pooled fit over these clips. labels: one per clip
// in [0, groups), every group used. Out: groups x kPosturePriorTerms x kPosturePriorStats.
// Fails as fit_posture_prior does, or when a label is out of range, a group has no clip or
// the base is malformed.
Result<std::vector<float>> fit_group_posture_priors(const std::vector<std::vector<float>>& statistics, const std::vector<RootMotion>& roots,
                                                    const std::vector<int>& labels, int groups, const PosturePrior* base = nullptr);

// The prior's statistics at a root motion: kPosturePriorStats values (means, then spreads;
// a spread may come out below zero far outside the library: callers floor it).
std::vector<float> expected_statistics(const PosturePrior& prior, const RootMotion& root);

// The prior of a dataset's training split (Dataset::split 0, every clip of >= 2 frames,
// whatever its label): what `flowstyle-cli train` and `flowstyle-cli prior` store in a
// model file. Fails as fit_posture_prior does.
Result<PosturePrior> fit_posture_prior(const Dataset& data);

// The prior a model file carries (flow::LoadedModel::posture_prior), or an error naming
// the file when it has none (a model of format version < 3, or saved without one: attach
// one with `flowstyle-cli prior`).
Result<PosturePrior> posture_prior_of(const flow::LoadedModel& model, const std::string& path);

// The group analogy's inputs: C, and the groups of C and of each style clip under the
// model's style metric (style_groups in core/style/style_metric.h).
struct AnalogyGroups {
    const CanonicalMotion* content = nullptr;
    int content_group = -1;
    std::vector<int> style_groups;               // one per style clip
    const std::vector<float>* priors = nullptr;  // groups x kPosturePriorValues (StyleMetric::group_priors)
};

// The analogy above (the group analogy when groups is given). Output: X's frames, world positions (metres, Y up, 30 fps), X's
// mapping, units and root trajectory. Fails when the prior is malformed, the strength is
// outside [0, 2], a clip has < 2 frames or non-finite features, or the weights are not
// one per style, >= 0, with a positive sum, or the groups are not one per style and within
// the priors.
Result<CanonicalMotion> posture_analogy(const CanonicalMotion& motion, const std::vector<const CanonicalMotion*>& styles,
                                        const std::vector<float>& weights, const PosturePrior& prior, float strength = 1.0f,
                                        const AnalogyGroups* groups = nullptr);
// One style clip.
Result<CanonicalMotion> posture_analogy(const CanonicalMotion& motion, const CanonicalMotion& style, const PosturePrior& prior,
                                        float strength = 1.0f, const AnalogyGroups* groups = nullptr);

}  // namespace fs::style
