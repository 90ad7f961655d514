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

    // Every frame of `poses` (frames x 63, metres) votes with its nearest kept frame of the
    // clips not excluded; labels: one per clip. Returns "" when every clip is excluded, the
    // poses are empty or the labels are not one per clip.
    std::string predict(const std::vector<float>& poses, const std::vector<std::string>& labels,
                        const std::vector<int>& excluded = {}) const;
};

// poses: one PoseFeatures::poses array per real clip. Fails with no clip, a clip of no
// complete frame, or a non-finite value.
Result<FrameJudge> build_frame_judge(const std::vector<std::vector<float>>& poses);

// Each real clip judged with itself left out: how well nearest frames separate the labels
// at all. Fails as build_frame_judge does, or when the labels are not one per clip.
Result<double> frame_judge_loo_accuracy(const std::vector<std::vector<float>>& poses, const std::vector<std::string>& labels);

}  // namespace fs::eval
