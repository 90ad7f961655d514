// Where training and evaluation data come from: a features directory (the .npy export of
// core/features, e.g. made by `flowstyle-cli features`, read with import_npy) or BVH
// files and folders (features computed with build_dataset and cached).
//
// The cache is a features directory; `cache_dir/source.key` holds a hash of the sorted
// input file list with each file's size and modification time plus the dataset options.
// A matching key reuses the cache; anything else rebuilds it. Fresh builds are read back
// from the cache, so a first run and a later --resume see bit-identical arrays.
#pragma once

#include "core/common/error.h"
#include "core/features/dataset.h"

#include <string>
#include <vector>

namespace fs::train {

bool is_features_dir(const std::string& path);   // a directory holding poses.npy

struct DataSourceInfo {
    bool from_features_dir = false;
    bool cache_hit = false;
    std::string cache_dir;     // where the features were cached (BVH input), else empty
    int files = 0;             // BVH files found
};

// `cache_dir` empty: no caching (BVH input is processed every time).
Result<Dataset> load_data(const std::vector<std::string>& paths, const std::string& cache_dir,
                          const DatasetOptions& options, DataSourceInfo* info = nullptr);

// The cache key of a BVH input (hex), for tests and messages.
Result<std::string> source_key(const std::vector<std::string>& files, const DatasetOptions& options);

}  // namespace fs::train
