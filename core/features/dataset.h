// Datasets of clips for training and evaluation.
//
// Scans folders for BVH files (recursively), parses labels from Bandai names
// (dataset-N_{content}_{style}_{id}.bvh; others are unlabeled), computes features per clip,
// makes a reproducible train/test split by clip, standardization statistics from the
// training split, slicing into windows, and the .npy export read by
// ../shared/bench/peer_torch/train.py.
#pragma once

#include "core/common/error.h"
#include "core/common/standardization.h"
#include "core/features/pose_features.h"

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace fs {

struct ClipLabel {
    std::string dataset;   // "dataset-1", or empty when unlabeled
    std::string content;   // "walk", "walk-turn-left", ... (hyphens, never underscores)
    std::string style;     // "elderly", "not-confident", ...
    std::string id;        // "001"
    bool labeled() const { return !style.empty(); }
};

// From the file name only: "dataset-N_{content}_{style}_{id}.bvh" (any case of .bvh), four
// '_'-separated fields, content/style of [A-Za-z0-9-], id of [A-Za-z0-9]. When a styles list
// "dataset-N.styles.txt" (lines "dataset-N_style") sits in the file's folder or one of its
// two parents, the style must be on it. Anything else is unlabeled (all fields empty).
ClipLabel parse_label(const std::string& path);

constexpr float kStdFloor = 1e-5f;   // standard deviations below this (constant channels) are floored

struct Dataset {
    std::vector<std::string> paths;     // per clip
    std::vector<ClipLabel> labels;      // per clip
    std::vector<int64_t> clip_starts;   // per clip: first row in poses/controls (strictly increasing, first 0)
    std::vector<uint8_t> split;         // per clip: 0 train, 1 test
    std::vector<float> poses;           // total_frames x 63, standardized
    std::vector<float> controls;        // total_frames x 3, standardized
    Standardization stats;              // of the training split
    std::vector<std::string> skipped;   // "path: reason" for files that were left out
    std::vector<std::string> excluded;  // paths left out by DatasetOptions::exclude_styles (not exported)
    // The BVH reader's warnings of the clips kept, "path: ..." (a file cut off mid-frame
    // loads up to its last full frame); of this load only: not exported, not cached.
    std::vector<std::string> warnings;

    int64_t num_frames() const { return static_cast<int64_t>(controls.size() / kControlDim); }
    int num_clips() const { return static_cast<int>(clip_starts.size()); }
    int64_t clip_end(int clip) const { return clip + 1 < num_clips() ? clip_starts[clip + 1] : num_frames(); }
};

// read_bvh + to_canonical: one BVH file as canonical motion; the error always names the
// file.
Result<CanonicalMotion> load_canonical(const std::string& path);
// The same, and the clip as read into `keep` (export on the content's own rig needs it).
Result<CanonicalMotion> load_canonical(const std::string& path, Clip* keep);

// Loads one file as canonical motion. The default (an empty function) is load_canonical;
// tests and tools may substitute their own.
using ClipLoader = std::function<Result<CanonicalMotion>(const std::string& path)>;

struct DatasetOptions {
    double test_fraction = 0.1;   // of the clips, chosen by a hash of the file name (reproducible)
    int min_frames = 32;          // shorter clips (at 30 fps) are skipped
    int threads = 2;              // loader threads; results keep the sorted file order
    ClipLoader loader;            // empty: read_bvh + to_canonical
    // Labeled clips of these styles (parse_label) are left out before loading, listed in
    // Dataset::excluded; an unseen-style experiment trains on the rest. A style no file
    // carries is an error (a misspelling would exclude nothing).
    std::vector<std::string> exclude_styles;
};

// Recursively lists *.bvh / *.BVH under each path (a path may also be a file, taken as
// given whatever its extension), sorted, duplicates removed. A missing path is an error.
Result<std::vector<std::string>> find_bvh_files(const std::vector<std::string>& paths);

// The split of one clip from its file name (the last path component) alone: a 64-bit hash
// mapped to [0, 1), test when below `test_fraction`. build_dataset applies this and then,
// only if the split came out one-sided, moves one clip so that with >= 2 clips there is at
// least one training clip and (for test_fraction > 0) at least one test clip: the lowest-hash
// clip becomes test, or the highest-hash clip becomes train.
double split_hash(const std::string& path);
bool is_test_clip(const std::string& path, double test_fraction);

// `paths` are files or folders (searched with find_bvh_files). Clips that fail to load,
// are shorter than options.min_frames or give non-finite features are skipped and listed
// in Dataset::skipped; clips of an excluded style are listed in Dataset::excluded. Fails when a path is missing, an
// excluded style matches no file, or no clip is left. The split of the clips kept is
// unchanged by exclusions (it hashes each file name alone).
Result<Dataset> build_dataset(const std::vector<std::string>& paths, const DatasetOptions& options = {});

// Per-channel mean and population standard deviation (floored at kStdFloor) of the raw
// frames of the training clips (split == 0). `poses` is frames x 63, `controls` frames x 3.
Standardization compute_standardization(const std::vector<float>& poses, const std::vector<float>& controls,
                                        const std::vector<int64_t>& clip_starts, const std::vector<uint8_t>& split);

// How many windows of `length` frames fit inside the clips with consecutive windows
// sharing `overlap` frames (stride length - overlap; a clip's tail shorter than a stride
// is not covered): the paper's data-set size (32 frames, overlap 8). 0 when length < 1 or
// overlap is not in [0, length). (Training samples windows itself: train/sampler.h.)
int64_t count_windows(const Dataset& data, int length = 32, int overlap = 8);

// poses.npy (N,63) f4, controls.npy (N,3) f4 (both standardized), pose_mean.npy (63,),
// pose_std.npy (63,), control_mean.npy (3,), control_std.npy (3,) f4, clip_starts.npy (M,) i8,
// split.npy (M,) u1 and labels.json ({"fps", "clips": [{path, dataset, content, style, id,
// frames, start (first row), split ("train"/"test")}], "skipped": [...]}) into `dir` (created
// if missing). Every file is written atomically. Fails on an empty or inconsistent dataset.
Status export_npy(const Dataset& data, const std::string& dir);
// Reads an export back. Only poses, controls and clip_starts are required (train.py's
// minimum): without split.npy every 10th clip (index % 10 == 9) is test, or the last when
// there are fewer than 10 (train.py's rule); without the statistics files mean 0 / std 1;
// without labels.json paths are empty and clips unlabeled.
Result<Dataset> import_npy(const std::string& dir);

}  // namespace fs
