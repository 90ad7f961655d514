#include "core/flow/model_file.h"

#include "core/common/atomic_file.h"
#include "core/rig/canonical_skeleton.h"

#include <bit>
#include <cmath>
#include <cstring>
#include <unordered_set>

namespace fs::flow {

static_assert(std::endian::native == std::endian::little, "model files are little-endian");

uint64_t fnv1a64(std::string_view bytes) {
    uint64_t h = 14695981039346656037ull;
    for (unsigned char c : bytes) {
        h ^= c;
        h *= 1099511628211ull;
    }
    return h;
}

void ByteWriter::str(std::string_view s) {
    u32(static_cast<uint32_t>(s.size()));
    raw(s.data(), s.size());
}

void ByteWriter::f32vec(const std::vector<float>& v) {
    u32(static_cast<uint32_t>(v.size()));
    raw(v.data(), v.size() * sizeof(float));
}

void ByteReader::fail(const std::string& why) {
    if (ok_) what_ = why;
    ok_ = false;
}

bool ByteReader::raw(void* p, size_t n, const char* what) {
    if (!ok_ || n > left()) {
        if (ok_)
            fail(std::string("truncated: ") + what + " needs " + std::to_string(n) + " bytes at offset " +
                 std::to_string(pos_) + ", " + std::to_string(left()) + " left");
        if (n > 0) std::memset(p, 0, n);   // p may be an empty vector's null data()
        return false;
    }
    if (n > 0) std::memcpy(p, b_.data() + pos_, n);
    pos_ += n;
    return true;
}

#define FS_READ_SCALAR(T, fn)          \
    T ByteReader::fn(const char* what) { \
        T v{};                           \
        raw(&v, sizeof v, what);         \
        return v;                        \
    }
FS_READ_SCALAR(uint8_t, u8)
FS_READ_SCALAR(uint32_t, u32)
FS_READ_SCALAR(int32_t, i32)
FS_READ_SCALAR(uint64_t, u64)
FS_READ_SCALAR(int64_t, i64)
FS_READ_SCALAR(double, f64)
#undef FS_READ_SCALAR

std::string ByteReader::str(const char* what, size_t max_len) {
    uint32_t n = u32(what);
    if (!ok_) return {};
    if (n > max_len || n > left()) {
        fail(std::string(what) + ": length " + std::to_string(n) + " at offset " + std::to_string(pos_ - 4) +
             " exceeds " + (n > max_len ? "the limit " + std::to_string(max_len) : "the " + std::to_string(left()) + " bytes left"));
        return {};
    }
    std::string s(b_.substr(pos_, n));
    pos_ += n;
    return s;
}

std::vector<float> ByteReader::f32s(size_t count, const char* what) {
    if (!ok_) return {};
    if (count > left() / sizeof(float)) {
        fail(std::string("truncated: ") + what + " needs " + std::to_string(count) + " floats at offset " +
             std::to_string(pos_) + ", " + std::to_string(left()) + " bytes left");
        return {};
    }
    std::vector<float> v(count);
    raw(v.data(), count * sizeof(float), what);
    return v;
}

std::vector<float> ByteReader::f32vec(const char* what, size_t max_count) {
    uint32_t n = u32(what);
    if (!ok_) return {};
    if (n > max_count) {
        fail(std::string(what) + ": " + std::to_string(n) + " values, at most " + std::to_string(max_count) + " expected");
        return {};
    }
    return f32s(n, what);
}

SkeletonDesc SkeletonDesc::canonical() {
    SkeletonDesc s;
    for (int j = 0; j < kCanonicalJoints; ++j) {
        s.names.emplace_back(kCanonicalJointNames[static_cast<size_t>(j)]);
        s.parents.push_back(kCanonicalParents[static_cast<size_t>(j)]);
        for (double v : kCanonicalOffsets[j]) s.offsets.push_back(v);
    }
    s.rig = kCanonicalRig;
    return s;
}

std::string encode_model_file(const ModelFileContents& c) {
    ByteWriter w;
    w.raw(kModelFileMagic, sizeof kModelFileMagic);
    w.u32(kModelFileVersion);
    w.str(c.config.dump());
    w.f32vec(c.stats.pose_mean);
    w.f32vec(c.stats.pose_std);
    w.f32vec(c.stats.control_mean);
    w.f32vec(c.stats.control_std);
    w.u32(static_cast<uint32_t>(c.skeleton.names.size()));
    for (size_t j = 0; j < c.skeleton.names.size(); ++j) {
        w.str(c.skeleton.names[j]);
        w.i32(j < c.skeleton.parents.size() ? c.skeleton.parents[j] : -1);
    }
    w.str(c.skeleton.rig);
    for (size_t k = 0; k < 3 * c.skeleton.names.size(); ++k) w.f64(k < c.skeleton.offsets.size() ? c.skeleton.offsets[k] : 0.0);
    w.i64(c.meta.steps);
    w.f64(c.meta.epochs);
    w.f64(c.meta.heldout_nll_per_dim);
    w.i64(c.meta.heldout_frames);
    w.u64(c.meta.seed);
    w.f64(c.meta.train_seconds);
    w.str(c.meta.note);
    w.f32vec(c.posture_prior.weights);
    w.i64(c.posture_prior.clips);
    const StyleMetric& m = c.style_metric;
    w.f32vec(m.projection);
    if (!m.empty()) {
        w.i32(m.dims);
        w.i32(m.groups);
        w.i64(m.clips);
        w.i64(m.untied_clips);
        for (int k = 0; k < 2; ++k) w.f64(m.root_mean[k]);
        for (int k = 0; k < 2; ++k) w.f64(m.root_scale[k]);
        w.f32vec(m.root_slopes);
        w.f32vec(m.family_mean);
        w.f32vec(m.group_means);
        w.f32vec(m.group_priors);
    }
    w.u32(static_cast<uint32_t>(c.tensors.size()));
    for (const auto& t : c.tensors) {
        w.str(t.name);
        w.u8(t.trainable ? 1 : 0);
        w.u32(static_cast<uint32_t>(t.shape.size()));
        for (int64_t d : t.shape) w.i64(d);
        w.u64(t.value.size());
        w.raw(t.value.data(), t.value.size() * sizeof(float));
    }
    w.u64(fnv1a64(w.bytes));
    return std::move(w.bytes);
}

static std::string shape_str(const std::vector<int64_t>& s) {
    std::string r = "[";
    for (size_t i = 0; i < s.size(); ++i) r += (i ? ", " : "") + std::to_string(s[i]);
    return r + "]";
}

Result<ModelFileContents> decode_model_file(std::string_view bytes, const std::string& path) {
    constexpr size_t kMin = sizeof kModelFileMagic + 4 + 8;
    if (bytes.size() < sizeof kModelFileMagic || std::memcmp(bytes.data(), kModelFileMagic, sizeof kModelFileMagic) != 0)
        return file_error(path, "not a flowstyle model file (the first 8 bytes are not \"FSMODEL\\0\")");
    if (bytes.size() < kMin)
        return file_error(path, "truncated model file: " + std::to_string(bytes.size()) + " bytes");
    uint32_t version;
    std::memcpy(&version, bytes.data() + sizeof kModelFileMagic, 4);
    if (version < kOldestModelFileVersion || version > kModelFileVersion)
        return file_error(path, "model file format version " + std::to_string(version) +
                                    " is not supported (this build reads versions " +
                                    std::to_string(kOldestModelFileVersion) + " to " +
                                    std::to_string(kModelFileVersion) + ")");
    uint64_t stored;
    std::memcpy(&stored, bytes.data() + bytes.size() - 8, 8);
    std::string_view body = bytes.substr(0, bytes.size() - 8);
    if (fnv1a64(body) != stored)
        return file_error(path, "checksum mismatch: the model file is corrupted or truncated (" +
                                    std::to_string(bytes.size()) + " bytes)");

    ByteReader r(body.substr(sizeof kModelFileMagic + 4));
    ModelFileContents c;
    std::string cfg = r.str("configuration JSON");
    if (r.ok()) {
        c.config = nlohmann::json::parse(cfg, nullptr, /*allow_exceptions=*/false);
        if (c.config.is_discarded() || !c.config.is_object())
            return file_error(path, "the configuration JSON does not parse as an object");
    }
    c.stats.pose_mean = r.f32vec("pose_mean", 1u << 16);
    c.stats.pose_std = r.f32vec("pose_std", 1u << 16);
    c.stats.control_mean = r.f32vec("control_mean", 1u << 16);
    c.stats.control_std = r.f32vec("control_std", 1u << 16);
    uint32_t joints = r.u32("joint count");
    if (r.ok() && joints > 1024) r.fail("joint count " + std::to_string(joints) + " is implausible");
    for (uint32_t j = 0; r.ok() && j < joints; ++j) {
        c.skeleton.names.push_back(r.str("joint name", 256));
        c.skeleton.parents.push_back(r.i32("joint parent"));
    }
    if (version >= 2) {
        c.skeleton.rig = r.str("skeleton rig", 256);
        for (uint32_t k = 0; r.ok() && k < 3 * joints; ++k) c.skeleton.offsets.push_back(r.f64("joint offset"));
    } else {   // version 1 predates the stored body: every such model was trained on Bandai's
        const SkeletonDesc canon = SkeletonDesc::canonical();
        c.skeleton.rig = canon.rig;
        c.skeleton.offsets = canon.offsets;
    }
    c.meta.steps = r.i64("steps");
    c.meta.epochs = r.f64("epochs");
    c.meta.heldout_nll_per_dim = r.f64("held-out NLL");
    c.meta.heldout_frames = r.i64("held-out frames");
    c.meta.seed = r.u64("seed");
    c.meta.train_seconds = r.f64("training seconds");
    c.meta.note = r.str("note");
    if (version >= 3) {
        c.posture_prior.weights = r.f32vec("posture prior", kPosturePriorValues);
        c.posture_prior.clips = r.i64("posture prior clips");
    }
    if (version >= 4) {
        StyleMetric& m = c.style_metric;
        m.projection = r.f32vec("style metric", static_cast<size_t>(kStyleMetricCodeDim) * kStyleMetricCodeDim);
        if (r.ok() && !m.empty()) {
            m.dims = r.i32("style metric dims");
            m.groups = r.i32("style metric groups");
            m.clips = r.i64("style metric clips");
            m.untied_clips = r.i64("style metric untied clips");
            for (int k = 0; k < 2; ++k) m.root_mean[k] = r.f64("style metric root mean");
            for (int k = 0; k < 2; ++k) m.root_scale[k] = r.f64("style metric root scale");
            m.root_slopes = r.f32vec("style metric root slopes", 2 * kStyleMetricCodeDim);
            m.family_mean = r.f32vec("style metric family means", 2 * kStyleMetricCodeDim);
            if (version >= 5) {
                m.group_means = r.f32vec("style metric group means", 2 * static_cast<size_t>(kStyleMetricCodeDim) * kMaxMetricGroups);
                m.group_priors = r.f32vec("style metric group priors", kPosturePriorValues * kMaxMetricGroups);
            }
        }
    }
    uint32_t count = r.u32("tensor count");
    if (r.ok() && count > 1000000) r.fail("tensor count " + std::to_string(count) + " is implausible");
    std::unordered_set<std::string> seen;
    for (uint32_t i = 0; r.ok() && i < count; ++i) {
        NamedTensor t;
        t.name = r.str("tensor name", 1024);
        t.trainable = r.u8("tensor flags") != 0;
        uint32_t ndim = r.u32("tensor rank");
        if (r.ok() && ndim > 8) r.fail("tensor '" + t.name + "' has rank " + std::to_string(ndim));
        int64_t product = 1;
        for (uint32_t d = 0; r.ok() && d < ndim; ++d) {
            int64_t n = r.i64("tensor dimension");
            if (r.ok() && (n < 0 || n > (int64_t{1} << 32) || (n > 0 && product > (int64_t{1} << 40) / n)))
                r.fail("tensor '" + t.name + "' has an invalid dimension " + std::to_string(n));
            t.shape.push_back(n);
            product *= n;
        }
        uint64_t n = r.u64("tensor size");
        if (r.ok() && n != static_cast<uint64_t>(product))
            r.fail("tensor '" + t.name + "' of shape " + shape_str(t.shape) + " stores " + std::to_string(n) + " values");
        t.value = r.f32s(static_cast<size_t>(n), "tensor values");
        if (r.ok() && !seen.insert(t.name).second) r.fail("tensor '" + t.name + "' appears twice");
        c.tensors.push_back(std::move(t));
    }
    if (r.ok() && r.left() != 0) r.fail(std::to_string(r.left()) + " unexpected bytes after the last tensor");
    if (!r.ok()) return file_error(path, "malformed model file: " + r.what());
    return c;
}

Status validate_style_metric(const StyleMetric& m) {
    if (m.empty()) return ok_status();
    const size_t d = kStyleMetricCodeDim;
    if (m.dims < 1 || m.dims > kStyleMetricCodeDim || m.projection.size() != d * static_cast<size_t>(m.dims))
        return make_error(std::to_string(m.projection.size()) + " projection values for " + std::to_string(m.dims) + " dimensions of " +
                          std::to_string(d));
    if (m.root_slopes.size() != 2 * d || m.family_mean.size() != 2 * d)
        return make_error("root slopes or family means are not 2 x " + std::to_string(d) + " values");
    if (m.groups < 2 || m.clips < 1 || m.untied_clips < 0 || m.untied_clips > m.clips)
        return make_error(std::to_string(m.groups) + " groups, " + std::to_string(m.clips) + " clips and " + std::to_string(m.untied_clips) +
                          " untied clips do not make a fit");
    if (m.group_means.empty() != m.group_priors.empty() ||
        (!m.group_means.empty() && (m.groups > kMaxMetricGroups || m.group_means.size() != 2 * static_cast<size_t>(m.groups) * m.dims ||
                                    m.group_priors.size() != static_cast<size_t>(m.groups) * kPosturePriorValues)))
        return make_error(std::to_string(m.group_means.size()) + " group means and " + std::to_string(m.group_priors.size()) +
                          " group prior values are not 2 x " + std::to_string(m.groups) + " x " + std::to_string(m.dims) + " and " +
                          std::to_string(m.groups) + " x " + std::to_string(kPosturePriorValues));
    for (int k = 0; k < 2; ++k)
        if (!std::isfinite(m.root_mean[k]) || !std::isfinite(m.root_scale[k]) || m.root_scale[k] < 0)
            return make_error("the root-motion mean or scale is not finite");
    for (const auto* v : {&m.projection, &m.root_slopes, &m.family_mean, &m.group_means, &m.group_priors})
        for (float x : *v)
            if (!std::isfinite(x)) return make_error("holds a non-finite value");
    return ok_status();
}

ModelFileContents contents_of(FlowModel& model, const Standardization& stats, const TrainingMeta& meta, const PosturePrior& prior) {
    ModelFileContents c;
    c.posture_prior = prior;
    c.config = model.config().to_json();
    c.stats = stats;
    c.skeleton = SkeletonDesc::canonical();
    c.meta = meta;
    for (Parameter* p : model.parameters())
        c.tensors.push_back(NamedTensor{p->name, p->shape, p->trainable, p->value});
    return c;
}

Result<LoadedModel> model_from_contents(const ModelFileContents& c, const std::string& path) {
    auto config = FlowConfig::from_json(c.config);
    if (!config) return file_error(path, "model configuration: " + config.error().str());
    if (auto st = c.stats.validate(path); !st) return st.error();
    SkeletonDesc canon = SkeletonDesc::canonical();
    if (c.skeleton.names != canon.names || c.skeleton.parents != canon.parents)
        return file_error(path, "the model's skeleton (" + std::to_string(c.skeleton.names.size()) +
                                    " joints) is not the canonical 21-joint skeleton of this build");
    if (c.skeleton.offsets.size() != 3 * c.skeleton.names.size())
        return file_error(path, "the model's body has " + std::to_string(c.skeleton.offsets.size()) +
                                    " offset values, expected 3 per joint (" + std::to_string(3 * c.skeleton.names.size()) + ")");
    for (size_t k = 0; k < c.skeleton.offsets.size(); ++k)
        if (!std::isfinite(c.skeleton.offsets[k]) || std::abs(c.skeleton.offsets[k]) > 10.0)
            return file_error(path, "the model's body: offset of joint '" + c.skeleton.names[k / 3] + "' is not a finite length under 10 m");
    const PosturePrior& prior = c.posture_prior;
    if (!prior.empty() && prior.weights.size() != kPosturePriorValues)
        return file_error(path, "the model's posture prior has " + std::to_string(prior.weights.size()) + " values, expected " +
                                    std::to_string(kPosturePriorValues) + " or none");
    for (float v : prior.weights)
        if (!std::isfinite(v)) return file_error(path, "the model's posture prior holds a non-finite value");
    if (!prior.empty() && prior.clips < 1)
        return file_error(path, "the model's posture prior was fit on " + std::to_string(prior.clips) + " clips");
    if (Status st = validate_style_metric(c.style_metric); !st) return file_error(path, "the model's style metric: " + st.error().message);
    auto model = FlowModel::create(*config, 0);
    if (!model) return file_error(path, "cannot build the model the file describes: " + model.error().str());
    std::unordered_set<std::string> filled;
    for (const auto& t : c.tensors) {
        Parameter* p = model->find(t.name);
        if (!p)
            return file_error(path, "tensor '" + t.name + "' is not a parameter of a '" + config->conditioner +
                                        "' model with this configuration");
        if (p->shape != t.shape)
            return file_error(path, "tensor '" + t.name + "' has shape " + shape_str(t.shape) +
                                        " but the configuration needs " + shape_str(p->shape));
        if (p->value.size() != t.value.size())
            return file_error(path, "tensor '" + t.name + "' has " + std::to_string(t.value.size()) +
                                        " values, the model " + std::to_string(p->value.size()));
        for (float v : t.value)
            if (!std::isfinite(v)) return file_error(path, "tensor '" + t.name + "' holds a non-finite value");
        p->value = t.value;
        filled.insert(t.name);
    }
    for (Parameter* p : model->parameters())
        if (!filled.count(p->name)) return file_error(path, "tensor '" + p->name + "' is missing from the model file");
    model->parameters_changed();
    return LoadedModel{std::move(*model), c.stats, c.meta, c.skeleton, c.posture_prior, c.style_metric};
}

Status save_model(const std::string& path, FlowModel& model, const Standardization& stats, const TrainingMeta& meta,
                  const PosturePrior& prior) {
    if (auto st = stats.validate(path); !st) return st.error();
    for (Parameter* p : model.parameters())
        for (float v : p->value)
            if (!std::isfinite(v)) return file_error(path, "refusing to save: parameter '" + p->name + "' is not finite");
    return write_file_atomic(path, encode_model_file(contents_of(model, stats, meta, prior)));
}

Result<ModelFileContents> read_model_file(const std::string& path) {
    auto bytes = read_file(path);
    if (!bytes) return in_file(bytes.error(), path);
    auto contents = decode_model_file(*bytes, path);
    if (!contents) return in_file(contents.error(), path);
    return contents;
}

Result<LoadedModel> load_model(const std::string& path) {
    auto contents = read_model_file(path);
    if (!contents) return contents.error();
    auto loaded = model_from_contents(*contents, path);
    if (!loaded) return in_file(loaded.error(), path);
    return loaded;
}

}  // namespace fs::flow
