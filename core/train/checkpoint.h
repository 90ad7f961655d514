// Training checkpoints: everything --resume needs to continue bit-exactly.
//
// Layout (little-endian): char[8] "FSCKPT\0\0", u32 version, str embedded model file
// (core/flow/model_file.h bytes, its own checksum inside), the TrainState fields,
// u64 Adam step, u32 count, per trainable parameter: str name, f32vec m, f32vec v;
// u64 FNV-1a 64 of everything before. Written atomically.
#pragma once

#include "core/common/error.h"
#include "core/flow/model_file.h"
#include "core/train/adam.h"

#include <array>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

namespace fs::train {

constexpr uint32_t kCheckpointVersion = 1;

// Counters of the training loop (what is not in the model or the optimiser).
struct TrainState {
    int64_t step = 0;              // optimiser steps taken
    int64_t batches = 0;           // batches drawn (steps + skipped)
    int64_t skipped = 0;           // batches skipped for a non-finite loss or gradient
    int consecutive_bad = 0;
    double train_seconds = 0;      // time in training steps (evaluation and saving excluded)
    bool actnorm_initialized = false;
    std::array<uint64_t, 4> rng{}; // the sampler's Rng state
    uint64_t seed = 0;
    int batch = 0;                 // samples per step the run uses
    uint64_t data_fingerprint = 0; // of the dataset trained on
    int64_t last_eval_step = -1;
    double last_test_nll = std::numeric_limits<double>::quiet_NaN();
    int64_t last_test_frames = 0;
};

struct AdamState {
    int64_t t = 0;
    std::vector<std::string> names;
    std::vector<std::vector<float>> m, v;
};

struct Checkpoint {
    flow::ModelFileContents model;
    TrainState state;
    AdamState adam;
};

std::string encode_checkpoint(const flow::ModelFileContents& model, const TrainState& state, const Adam& adam);
Result<Checkpoint> decode_checkpoint(std::string_view bytes, const std::string& path);

Status save_checkpoint(const std::string& path, flow::FlowModel& model, const Standardization& stats,
                       const flow::TrainingMeta& meta, const TrainState& state, const Adam& adam);
Result<Checkpoint> load_checkpoint(const std::string& path);

// Copies the moments into `adam` (built over the restored model's parameters); names,
// order and sizes must match.
Status restore_adam(const AdamState& saved, Adam& adam, const std::string& path);

}  // namespace fs::train
