// A second, independent judge: a clip is labelled by the votes of its frames, each frame
// taking the label of its nearest real frame. It reads poses, not clip statistics, so a
// method that moves statistics (core/eval/posture_matching.h, core/style/posture_prior.h)
// without making poses like the style's real ones is not recognised by it; the
// statistics judge (core/eval/judge.h) cannot tell.
//
// Frames: facing-frame joint coordinates (PoseFeatures::poses, metres, 63 a frame), every
// kFrameJudgeStride-th frame of each real clip, distances in per-dimension standardized
// units (the real frames' spread). The clip's label is the label with most frame votes
// (ties: the alphabetically first).
#pragma once

#include "core/common/error.h"

#include <string>
#include <vector>

namespace fs::eval {

constexpr int kFrameJudgeStride = 2;

struct FrameJudge {
    std::vector<float> frames;        // kept frames x 63, standardized
    std::vector<int> clip_of;         // per kept frame: index of its clip
    std::vector<float> mean, scale;   // 63 each: the standardization
    int clips = 0;

    // Per frame of `poses` (frames x 63, metres): the clip of its nearest kept frame among
    // the clips not excluded, -1 when every clip is excluded. The search is the cost: one
    // search serves every label set (vote).
    std::vector<int> nearest_clips(const std::vector<float>& poses, const std::vector<int>& excluded = {}) const;
    // The label (labels: one per clip) with most votes among those frames; "" when no frame
    // voted or the labels are not one per clip.
    std::string vote(const std::vector<int>& nearest, const std::vector<std::string>& labels) const;
};

// poses: one PoseFeatures::poses array per real clip. Fails with no clip, a clip of no
// complete frame, or a non-finite value.
Result<FrameJudge> build_frame_judge(const std::vector<std::vector<float>>& poses);

// Each real clip judged with itself left out: how well nearest frames separate each label
// set (one accuracy per set, the same search for all) at all. Fails as build_frame_judge
// does, or when a label set is not one per clip.
Result<std::vector<double>> frame_judge_loo_accuracy(const std::vector<std::vector<float>>& poses,
                                                     const std::vector<std::vector<std::string>>& label_sets);

}  // namespace fs::eval
