#include "core/train/checkpoint.h"

#include "core/common/atomic_file.h"

#include <cstring>

namespace fs::train {

namespace {
constexpr char kMagic[8] = {'F', 'S', 'C', 'K', 'P', 'T', '\0', '\0'};
}

std::string encode_checkpoint(const flow::ModelFileContents& model, const TrainState& s, const Adam& adam) {
    flow::ByteWriter w;
    w.raw(kMagic, sizeof kMagic);
    w.u32(kCheckpointVersion);
    w.str(flow::encode_model_file(model));
    w.i64(s.step);
    w.i64(s.batches);
    w.i64(s.skipped);
    w.i32(s.consecutive_bad);
    w.f64(s.train_seconds);
    w.u8(s.actnorm_initialized ? 1 : 0);
    for (uint64_t x : s.rng) w.u64(x);
    w.u64(s.seed);
    w.i32(s.batch);
    w.u64(s.data_fingerprint);
    w.i64(s.last_eval_step);
    w.f64(s.last_test_nll);
    w.i64(s.last_test_frames);
    w.i64(adam.steps());
    w.u32(static_cast<uint32_t>(adam.params().size()));
    for (size_t i = 0; i < adam.params().size(); ++i) {
        w.str(adam.params()[i]->name);
        w.f32vec(adam.m[i]);
        w.f32vec(adam.v[i]);
    }
    w.u64(flow::fnv1a64(w.bytes));
    return std::move(w.bytes);
}

Result<Checkpoint> decode_checkpoint(std::string_view bytes, const std::string& path) {
    if (bytes.size() < sizeof kMagic || std::memcmp(bytes.data(), kMagic, sizeof kMagic) != 0)
        return file_error(path, "not a flowstyle training checkpoint (bad magic)");
    if (bytes.size() < sizeof kMagic + 4 + 8) return file_error(path, "truncated checkpoint");
    uint32_t version;
    std::memcpy(&version, bytes.data() + sizeof kMagic, 4);
    if (version != kCheckpointVersion)
        return file_error(path, "checkpoint version " + std::to_string(version) + " is not supported (this build: " +
                                    std::to_string(kCheckpointVersion) + ")");
    uint64_t stored;
    std::memcpy(&stored, bytes.data() + bytes.size() - 8, 8);
    std::string_view body = bytes.substr(0, bytes.size() - 8);
    if (flow::fnv1a64(body) != stored) return file_error(path, "checksum mismatch: the checkpoint is corrupted or truncated");

    flow::ByteReader r(body.substr(sizeof kMagic + 4));
    Checkpoint c;
    std::string model_bytes = r.str("embedded model", body.size());
    if (!r.ok()) return file_error(path, "malformed checkpoint: " + r.what());
    auto model = flow::decode_model_file(model_bytes, path + " (embedded model)");
    if (!model) return model.error();
    c.model = std::move(*model);
    TrainState& s = c.state;
    s.step = r.i64("step");
    s.batches = r.i64("batches");
    s.skipped = r.i64("skipped");
    s.consecutive_bad = r.i32("consecutive failures");
    s.train_seconds = r.f64("train seconds");
    s.actnorm_initialized = r.u8("actnorm flag") != 0;
    for (auto& x : s.rng) x = r.u64("rng state");
    s.seed = r.u64("seed");
    s.batch = r.i32("batch");
    s.data_fingerprint = r.u64("data fingerprint");
    s.last_eval_step = r.i64("last eval step");
    s.last_test_nll = r.f64("last test nll");
    s.last_test_frames = r.i64("last test frames");
    c.adam.t = r.i64("adam step");
    uint32_t n = r.u32("adam tensors");
    if (r.ok() && n > 1000000) r.fail("implausible Adam tensor count " + std::to_string(n));
    for (uint32_t i = 0; r.ok() && i < n; ++i) {
        c.adam.names.push_back(r.str("adam tensor name", 1024));
        c.adam.m.push_back(r.f32vec("adam m", body.size() / 4));
        c.adam.v.push_back(r.f32vec("adam v", body.size() / 4));
    }
    if (r.ok() && r.left() != 0) r.fail("unexpected bytes at the end");
    if (!r.ok()) return file_error(path, "malformed checkpoint: " + r.what());
    return c;
}

Status save_checkpoint(const std::string& path, flow::FlowModel& model, const Standardization& stats,
                       const flow::TrainingMeta& meta, const TrainState& state, const Adam& adam) {
    return write_file_atomic(path, encode_checkpoint(flow::contents_of(model, stats, meta), state, adam));
}

Result<Checkpoint> load_checkpoint(const std::string& path) {
    auto bytes = read_file(path);
    if (!bytes) return bytes.error();
    return decode_checkpoint(*bytes, path);
}

Status restore_adam(const AdamState& saved, Adam& adam, const std::string& path) {
    if (saved.names.size() != adam.params().size())
        return file_error(path, "checkpoint has optimiser state for " + std::to_string(saved.names.size()) +
                                    " tensors, the model has " + std::to_string(adam.params().size()));
    for (size_t i = 0; i < saved.names.size(); ++i) {
        const flow::Parameter& p = *adam.params()[i];
        if (saved.names[i] != p.name || saved.m[i].size() != p.value.size() || saved.v[i].size() != p.value.size())
            return file_error(path, "optimiser state for '" + saved.names[i] + "' does not match parameter '" + p.name + "'");
    }
    adam.m = saved.m;
    adam.v = saved.v;
    adam.set_steps(saved.t);
    return ok_status();
}

}  // namespace fs::train
