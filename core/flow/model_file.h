// Model files (.fsm): a trained flow with everything needed to run it on new motion.
//
// Layout (little-endian; format version kModelFileVersion):
//   char[8]  magic "FSMODEL\0"
//   u32      format version
//   str      configuration JSON (FlowConfig::to_json, compact dump)
//   f32vec   pose_mean (63), pose_std (63), control_mean (3), control_std (3)
//   u32      joints; per joint: str name, i32 parent        (core/rig/canonical_skeleton.h)
//   body     (version >= 2) the body the model was trained on: str rig family, then per
//            joint f64 x, y, z: its rest offset from its parent in metres
//            (kCanonicalOffsets; core/rig/proportions.h brings clips to this body).
//            Version 1 files do not have it: they were all trained on the Bandai body.
//   meta     i64 steps, f64 epochs, f64 heldout_nll_per_dim (NaN = not measured),
//            i64 heldout_frames, u64 seed, f64 train_seconds, str note
//   prior    (version >= 3) the posture prior of the training library
//            (core/style/posture_prior.h): f32vec weights (0 values: none, or
//            kPosturePriorValues), i64 clips it was fit on. Older files have none.
//   metric   (version >= 4) the style metric of a library (core/style/style_metric.h):
//            f32vec projection (0 values: none, else kStyleMetricCodeDim x dims); with one,
//            i32 dims, i32 groups, i64 clips, i64 untied clips, f64 root mean[2], f64 root
//            scale[2], f32vec root slopes (2 x 126), f32vec family means (2 x 126);
//            (version >= 5) f32vec group means (0 values, or 2 x groups x dims), f32vec
//            group priors (0 values, or groups x kPosturePriorValues). Older files have none.
//   u32      tensors; per tensor: str name, u8 trainable, u32 ndim, i64 dims[ndim],
//            u64 count, f32 values[count]                  (FlowModel::parameters() order)
//   u64      FNV-1a 64 of every byte before it
// where str = u32 length + bytes, f32vec = u32 count + f32 values.
//
// Reading checks magic, version, checksum, then every length against the bytes left,
// then the tensors against the shapes the configuration implies: a truncated, corrupted,
// foreign or mismatched file is an Error, never a crash.
//
// No core/features types here (fs_flow must not depend on fs_features): the feature
// standardization is plain float vectors (core/train converts).
#pragma once

#include "core/common/error.h"
#include "core/common/standardization.h"
#include "core/flow/flow_model.h"

#include <nlohmann/json.hpp>

#include <cstdint>
#include <limits>
#include <string>
#include <string_view>
#include <vector>

namespace fs::flow {

constexpr char kModelFileMagic[8] = {'F', 'S', 'M', 'O', 'D', 'E', 'L', '\0'};
constexpr uint32_t kModelFileVersion = 5;
constexpr uint32_t kOldestModelFileVersion = 1;   // still read: gets the Bandai body (1), no posture prior (1, 2), no style metric (1-3), no style groups' priors (1-4)
// style::kPosturePriorTerms x style::kPosturePriorStats (5 x 126; fs_flow does not see core/style).
constexpr size_t kPosturePriorValues = 5 * 126;

// The posture prior of a training library (what it is: core/style/posture_prior.h).
struct PosturePrior {
    std::vector<float> weights;   // empty (none) or kPosturePriorValues: terms x statistics, row-major (metres)
    int64_t clips = 0;            // the library it was fit on
    bool empty() const { return weights.empty(); }
};

// The style metric of a library (what it is and how it is fit: core/style/style_metric.h).
constexpr int kStyleMetricCodeDim = 126;   // style::kStyleCodeDim (fs_flow does not see core/style)
constexpr int kMaxMetricGroups = 14;       // the most style groups a fit finds (style::kMaxStyleGroups)
struct StyleMetric {
    double root_mean[2] = {0, 0};       // the root-motion removal (style::RootMotionFit): forward m/s, turning rad/s
    double root_scale[2] = {0, 0};      // their spreads; 0: unused column
    std::vector<float> root_slopes;     // 2 x 126, row-major
    std::vector<float> family_mean;     // 2 x 126: walk family, run family (after the removal)
    std::vector<float> projection;      // 126 x dims, row-major; empty: no metric
    int dims = 0;
    int groups = 0;                     // style groups the fit found
    int64_t clips = 0;                  // travelling clips it was fit on
    int64_t untied_clips = 0;           // clips that tied to no other clip
    // The style groups the fit found (what they are for: core/style/posture_prior.h's group
    // analogy). Both empty for a metric of format version 4, or fit without statistics.
    std::vector<float> group_means;     // 2 x groups x dims: per family (walk, run), each group's mean in the metric's space
    std::vector<float> group_priors;    // groups x kPosturePriorValues: each group's posture prior
    bool empty() const { return projection.empty(); }
    bool has_groups() const { return !group_priors.empty(); }
};

// Sizes consistent with dims and groups (the group means and priors both present or both
// absent), 2 <= groups, clips >= untied clips >= 0, every value finite. An empty metric passes.
Status validate_style_metric(const StyleMetric& metric);

struct TrainingMeta {
    int64_t steps = 0;                 // optimiser steps taken
    double epochs = 0;                 // steps / steps per epoch (core/train/trainer.h)
    double heldout_nll_per_dim = std::numeric_limits<double>::quiet_NaN();  // nats / dim
    int64_t heldout_frames = 0;        // frames that figure averages over
    uint64_t seed = 0;
    double train_seconds = 0;          // wall clock of the training loop(s)
    std::string note;                  // free text (data, command line)
};

// The skeleton the model was trained on: the canonical joints and the body (proportions)
// its training clips were brought to.
struct SkeletonDesc {
    std::vector<std::string> names;    // canonical joint names
    std::vector<int> parents;          // -1 for the root
    std::string rig;                   // family the body comes from ("bandai")
    std::vector<double> offsets;       // 3 per joint: rest offset from the parent, metres, in the parent's frame
    static SkeletonDesc canonical();   // the 21-joint skeleton and Bandai body of core/rig
};

struct NamedTensor {
    std::string name;
    std::vector<int64_t> shape;
    bool trainable = true;
    std::vector<float> value;          // product(shape) values (1 for a 0-d tensor)
};

// Everything in a model file, before it is turned into a FlowModel.
struct ModelFileContents {
    nlohmann::json config;
    Standardization stats;   // of the features the model was trained on
    SkeletonDesc skeleton;
    TrainingMeta meta;
    PosturePrior posture_prior;
    StyleMetric style_metric;
    std::vector<NamedTensor> tensors;
};

std::string encode_model_file(const ModelFileContents& contents);
// `path` only names the source in errors.
Result<ModelFileContents> decode_model_file(std::string_view bytes, const std::string& path);
// The file at `path`, read and decoded (errors name `path`): what a command that rewrites a
// model file with one part changed starts from (flowstyle-cli prior and metric).
Result<ModelFileContents> read_model_file(const std::string& path);

// Snapshot of a model's parameters (values, shapes, names, buffers included).
ModelFileContents contents_of(FlowModel& model, const Standardization& stats, const TrainingMeta& meta,
                              const PosturePrior& prior = {});

struct LoadedModel {
    FlowModel model;
    Standardization stats;   // of the features the model was trained on
    TrainingMeta meta;
    SkeletonDesc skeleton;             // what the model was trained on (pass its body to to_canonical)
    PosturePrior posture_prior;        // empty when the file has none
    StyleMetric style_metric;          // empty when the file has none
};

// Builds the model the configuration describes and copies every tensor into it; each
// tensor must exist in the model with the same shape, and every model parameter must be
// in the file. The skeleton's joints must be the canonical ones; its body must have a
// finite offset per joint (other bodies than Bandai's are allowed).
Result<LoadedModel> model_from_contents(const ModelFileContents& contents, const std::string& path);

// Written atomically (fs::write_file_atomic).
Status save_model(const std::string& path, FlowModel& model, const Standardization& stats,
                  const TrainingMeta& meta, const PosturePrior& prior = {});
Result<LoadedModel> load_model(const std::string& path);   // errors name `path`

// Little-endian byte writer / bounds-checked reader, shared with core/train/checkpoint.
uint64_t fnv1a64(std::string_view bytes);

class ByteWriter {
public:
    std::string bytes;
    void raw(const void* p, size_t n) { bytes.append(static_cast<const char*>(p), n); }
    void u8(uint8_t v) { raw(&v, 1); }
    void u32(uint32_t v) { raw(&v, 4); }
    void i32(int32_t v) { raw(&v, 4); }
    void u64(uint64_t v) { raw(&v, 8); }
    void i64(int64_t v) { raw(&v, 8); }
    void f64(double v) { raw(&v, 8); }
    void str(std::string_view s);
    void f32vec(const std::vector<float>& v);
};

// Every read checks the bytes left; after the first failure ok() is false and all reads
// return zeros, so a parser can read a whole record and check once.
class ByteReader {
public:
    explicit ByteReader(std::string_view bytes) : b_(bytes) {}
    bool ok() const { return ok_; }
    size_t offset() const { return pos_; }
    size_t left() const { return b_.size() - pos_; }
    const std::string& what() const { return what_; }   // first failure
    bool raw(void* p, size_t n, const char* what);
    uint8_t u8(const char* what);
    uint32_t u32(const char* what);
    int32_t i32(const char* what);
    uint64_t u64(const char* what);
    int64_t i64(const char* what);
    double f64(const char* what);
    std::string str(const char* what, size_t max_len = 1u << 24);
    std::vector<float> f32vec(const char* what, size_t max_count);
    std::vector<float> f32s(size_t count, const char* what);
    void fail(const std::string& why);
private:
    std::string_view b_;
    size_t pos_ = 0;
    bool ok_ = true;
    std::string what_;
};

}  // namespace fs::flow
