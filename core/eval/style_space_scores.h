// How well the model's style space separates the real clips by style (issue 12, section 1,
// reported by `flowstyle-cli eval` as section 2 asks): the style code of every clip
// (core/style/style_code.h, 126 numbers from the neutral-context latents), with what the
// clips' root motion explains taken out over the scored clips as the GUI's map does
// (core/style/style_space.h, library_style_space), scored by its style label with the silhouette and the
// Calinski-Harabasz index (core/analysis/cluster_scores.h, scikit-learn's definitions);
// beside them the same scores of the codes as they are, and of the clips' posture
// statistics (EvalClip::statistics: the judges' features), the model-free reference the
// codes have to beat. Labels are used only to score.
#pragma once

#include "core/common/error.h"
#include "core/eval/transfer_eval.h"
#include "core/flow/model_file.h"

#include <vector>

namespace fs::eval {

struct StyleSpaceScores {
    int clips = 0, styles = 0;
    double silhouette = 0, chi = 0;                        // style codes, root motion taken out (the map's)
    double raw_silhouette = 0, raw_chi = 0;                // style codes as embed_clip gives them
    double statistics_silhouette = 0, statistics_chi = 0;  // posture statistics (EvalClip::statistics)
    bool metric = false;                                   // the model's style metric scored (core/style/style_metric.h)
    double metric_silhouette = 0, metric_chi = 0;          // style codes through it
};

// Every clip must be labeled; fails when fewer than 2 styles are present, when every clip
// has its own style (the scores need 2 <= styles <= clips - 1) or a clip cannot be embedded
// (the error names its file). Below style::kMinRootMotionClips clips both code scores are
// of the codes as they are (core/style/style_space.h, library_style_space).
// With a non-empty `metric` (the model file's) the codes through it are scored too.
Result<StyleSpaceScores> score_style_space(const flow::FlowModel& model, const Standardization& stats,
                                           const std::vector<EvalClip>& clips, const flow::StyleMetric& metric = {});

}  // namespace fs::eval
