// Training samples: windows of `length` consecutive frames inside one training clip,
// the window's start uniform over every window that fits (drawn with replacement, as the
// peer's train.py does with torch.randint).
//
//   compact, baseline, lstm: length = tau + 1 (11 at the default tau 10), i.e. a sample
//                      is any frame with >= tau earlier frames in its clip, packed with
//                      its context (tau = the model's context);
//   wen2021:           length = config.train_frames (32 = tau + 22 predicted frames).
//
// Frames are rows of the dataset arrays (clip_starts / num_frames as in core/features).
#pragma once

#include "core/common/rng.h"

#include <cstdint>
#include <vector>

namespace fs::train {

struct ClipRange {
    int64_t begin = 0, end = 0;   // rows [begin, end)
};

// Clips with split[c] == which (all clips when which < 0).
std::vector<ClipRange> clips_of_split(const std::vector<int64_t>& clip_starts, int64_t num_frames,
                                      const std::vector<uint8_t>& split, int which);

class WindowSampler {
public:
    WindowSampler() = default;
    WindowSampler(std::vector<ClipRange> clips, int length);

    int length() const { return length_; }
    int64_t num_windows() const { return total_; }      // windows that fit, over all clips
    int num_clips() const { return static_cast<int>(clips_.size()); }
    int usable_clips() const;                            // clips with at least one window

    // The i-th window (0 <= i < num_windows()): its first row.
    int64_t window_start(int64_t i) const;

    // `count` window starts drawn uniformly with replacement.
    void draw(Rng& rng, int count, std::vector<int64_t>& starts) const;

private:
    std::vector<ClipRange> clips_;
    std::vector<int64_t> cum_;   // cum_[c] = windows in clips before c; size clips + 1
    int length_ = 0;
    int64_t total_ = 0;
};

// Copies the windows into contiguous B x N x 63 poses and B x N x 3 controls.
struct BatchBuffer {
    int batch = 0, frames = 0;
    std::vector<float> poses, controls;
    void gather(const float* all_poses, const float* all_controls, const std::vector<int64_t>& starts, int frames);
    bool finite() const;
};

}  // namespace fs::train
