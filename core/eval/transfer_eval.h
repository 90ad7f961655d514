// The quality figures of style transfer on pairs of real clips (issue 12, section 2), for
// the flow transfer and the baselines on the same pairs.
//
// A pair is (content clip C, style clip S). Each method makes an output motion:
//   flow              style::synthesize_content with EvalOptions::transfer (feet locked
//                     with EvalOptions::foot_lock), on the model adapted to S when
//                     EvalOptions::adapt asks;
//   content           C unchanged;
//   style             S itself (what a judge says of the real style clip);
//   match_mean_spread posture statistics matching (core/eval/posture_matching.h);
//   match_mean        the same, mean only;
//   match_analogy     C moved by the posture analogy (core/style/posture_prior.h) with
//                     EvalOptions::posture_prior, its feet then locked as the flow's are;
//   flow_analogy      the flow's output (before its feet are locked) moved likewise at
//                     the transfer's strength, then its feet locked as the flow's are:
//                     what flowstyle-cli transfer writes.
// Per output, against the pair:
//   style_ok / content_ok  the style judge names S's style / the content judge names C's
//                          content (judges: core/eval/judge.h, trained on the real judge
//                          clips, by default without the pair's own S and C);
//   *_frames               the same by the frame-vote judges (core/eval/frame_judge.h: the
//                          nearest real frames, the same clips left out), which read poses,
//                          not statistics;
//   sc / cc                the judges' probabilities of S's style / C's content: the soft
//                          versions of the two, our reading of Wen et al. 2021's Table 2
//                          "style consistency" and "content consistency" (the paper's
//                          evaluation code is not public; see the CLI's README section);
//   sliding, jitter        core/eval/foot_sliding.h, core/eval/jitter.h, set against C's;
//   nll                    NLL per dimension of the output under the model (naturalness).
#pragma once

#include "core/analysis/logistic_regression.h"
#include "core/common/error.h"
#include "core/eval/foot_sliding.h"
#include "core/features/dataset.h"
#include "core/flow/model_file.h"
#include "core/rig/canonical_motion.h"
#include "core/style/posture_prior.h"
#include "core/style/style_adaptation.h"
#include "core/style/style_metric.h"
#include "core/style/style_transfer.h"

#include <array>
#include <functional>
#include <string>
#include <vector>

namespace fs::eval {

enum Method : int { kFlow, kContent, kStyle, kMatchMeanSpread, kMatchMean, kMatchAnalogy, kFlowAnalogy, kMethods };
constexpr std::array<const char*, kMethods> kMethodNames = {"flow",       "content",       "style",       "match_mean_spread",
                                                            "match_mean", "match_analogy", "flow_analogy"};

// A real clip with what the figures need of it, computed once (prepare_clip).
struct EvalClip {
    std::string path;
    ClipLabel label;
    CanonicalMotion motion;
    std::vector<float> statistics;   // clip_statistics of its facing-frame coordinates
    std::vector<float> poses;        // its facing-frame coordinates, frames x 63 (the frame judge's)
    double sliding = 0, jitter = 0, nll = 0;
};

Result<EvalClip> prepare_clip(const flow::FlowModel& model, const Standardization& stats, const std::string& path,
                              CanonicalMotion motion, const ContactThresholds& contact = {});
// A clip that only judges (eval --judge-clips all: the training split's): its label,
// statistics and poses, what the judges read. No NLL, sliding or jitter (left 0): the
// model never encodes it, since no figure of a pair reads them.
Result<EvalClip> prepare_judge_clip(const std::string& path, CanonicalMotion motion);

struct EvalPair {
    int content = 0, style = 0;   // indices into the clips
};

struct OutputFigures {
    // The method produced no usable motion (the flow's synthesis left the finite range, or
    // its output could not be measured): a miss for style and content, sc = cc = 0, and
    // left out of the sliding, jitter and NLL means.
    bool failed = false;
    std::string failure;
    bool style_ok = false, content_ok = false;
    bool style_ok_frames = false, content_ok_frames = false;   // by the frame-vote judges
    double sc = 0, cc = 0;
    double sliding = 0, jitter = 0, nll = 0;
    std::string style_judged, content_judged;
    std::string style_judged_frames, content_judged_frames;
};

struct PairResult {
    EvalPair pair;
    bool same_content = false;   // S and C carry the same content label
    std::array<OutputFigures, kMethods> methods;
};

struct EvalOptions {
    style::TransferOptions transfer;
    // When active, every style clip's transfers run on a copy of the model adapted to it
    // (style::adapt_to_style, seeded by adapt.seed + the clip's index; a strength other
    // than 1 scales it, style::combine_adaptations); the NLL of outputs stays the
    // unadapted model's.
    style::AdaptOptions adapt;
    // The flow's output with its feet planted (style::lock_feet on C's floor), as the
    // export on the content's rig writes it; false measures the raw synthesis.
    bool foot_lock = false;
    // The library prior of the analogy methods (fit on clips that are not the pairs': the
    // CLI fits it on the data's training split). Required.
    const style::PosturePrior* posture_prior = nullptr;
    // The model's style metric: where it carries the style groups' priors, the analogy
    // methods are the group analogy (core/style/posture_prior.h), as transfer's default.
    const style::StyleMetric* style_metric = nullptr;
    bool leave_pair_out = true;   // judges trained without the pair's S and C
    ContactThresholds contact;
    analysis::LogisticRegressionOptions judge;
    std::function<void(int done, int total)> progress;   // optional, called after each pair
};

// `judge_clips`: indices of the clips the judges learn from (real clips only). Fails when
// the options have no posture prior, an index is out of range or a judge cannot be trained (fewer than 2 labels left). A
// transfer that fails is a failed output (OutputFigures::failed, naming the pair's files),
// not an error: a model that diverges on some pairs is measured, not refused. Cancellation
// (EvalOptions::transfer.cancel) is an error.
Result<std::vector<PairResult>> evaluate_pairs(const flow::FlowModel& model, const Standardization& stats,
                                               const std::vector<EvalClip>& clips, const std::vector<int>& judge_clips,
                                               const std::vector<EvalPair>& pairs, const EvalOptions& options = {});

// Aggregates over one group of pairs ("same": S and C share a content label, "across":
// they do not, "all"). Rates are fractions of the group's pairs; sliding, jitter and NLL
// are means over the pairs whose output did not fail, *_ratio = mean output / mean content
// of those same pairs.
struct MethodSummary {
    std::string method, group;
    int pairs = 0;
    int failed = 0;   // outputs that failed (counted in pairs, as misses)
    double sra = 0, content_accuracy = 0, sc = 0, cc = 0;
    double sra_frames = 0, content_accuracy_frames = 0;   // by the frame-vote judges
    double sliding = 0, content_sliding = 0, sliding_ratio = 0;
    double jitter = 0, content_jitter = 0, jitter_ratio = 0;
    double nll = 0;
};

std::vector<MethodSummary> summarize(const std::vector<PairResult>& results, const std::vector<EvalClip>& clips);

}  // namespace fs::eval
