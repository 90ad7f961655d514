// Datasets of clips for training and evaluation.
//
// Scans folders for BVH files (recursively), parses labels from Bandai names
// (dataset-N_{content}_{style}_{id}.bvh; others are unlabeled), computes features per clip,
// makes a reproducible train/test split by clip, standardization statistics from the
// training split, slicing into windows, and the .npy export read by
// ../shared/bench/peer_torch/train.py.
#pragma once

#include "core/common/error.h"
#include "core/features/pose_features.h"

#include <cstdint>
#include <string>
#include <vector>

namespace fs {

struct ClipLabel {
    std::string dataset;   // "dataset-1", or empty when unlabeled
    std::string content;   // "walk", ...
    std::string style;     // "elderly", ...
    std::string id;        // "001"
    bool labeled() const { return !style.empty(); }
};

ClipLabel parse_label(const std::string& path);

struct Standardization {
    std::vector<float> pose_mean, pose_std;         // 63 each
    std::vector<float> control_mean, control_std;   // 3 each
};

struct Dataset {
    std::vector<std::string> paths;     // per clip
    std::vector<ClipLabel> labels;      // per clip
    std::vector<int64_t> clip_starts;   // per clip: first row in poses/controls
    std::vector<uint8_t> split;         // per clip: 0 train, 1 test
    std::vector<float> poses;           // total_frames x 63, standardized
    std::vector<float> controls;        // total_frames x 3, standardized
    Standardization stats;              // of the training split
    std::vector<std::string> skipped;   // files that failed to load, with the reason

    int64_t num_frames() const { return static_cast<int64_t>(controls.size() / kControlDim); }
    int num_clips() const { return static_cast<int>(clip_starts.size()); }
    int64_t clip_end(int clip) const { return clip + 1 < num_clips() ? clip_starts[clip + 1] : num_frames(); }
};

struct DatasetOptions {
    double test_fraction = 0.1;   // of the clips, chosen by a hash of the file name (reproducible)
    int min_frames = 32;          // shorter clips are skipped
};

// Recursively lists *.bvh / *.BVH under each path (a path may also be a file), sorted.
Result<std::vector<std::string>> find_bvh_files(const std::vector<std::string>& paths);

Result<Dataset> build_dataset(const std::vector<std::string>& paths, const DatasetOptions& options = {});

// Windows of `length` frames, overlap `overlap`, inside clips: (clip, first frame) pairs.
struct Window { int clip; int64_t start; };
std::vector<Window> slice_windows(const Dataset& data, int length = 32, int overlap = 8);

// poses.npy, controls.npy, pose_mean.npy, pose_std.npy, control_mean.npy, control_std.npy,
// clip_starts.npy, split.npy (and labels.json) into `dir` (created if missing).
Status export_npy(const Dataset& data, const std::string& dir);
Result<Dataset> import_npy(const std::string& dir);

}  // namespace fs
