// Model files: round trip (bit-identical tensors, same configuration JSON, stats, meta) and
// every kind of bad file (truncated, bit flip, wrong version, wrong magic, wrong shape,
// missing / unknown tensors, bad stats, foreign skeleton): always an Error, never a crash.
#include "core/common/atomic_file.h"
#include "core/flow/model_file.h"
#include "core/common/rng.h"
#include "core/rig/canonical_skeleton.h"

#include <catch2/catch.hpp>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <limits>
#include <unistd.h>

using namespace fs::flow;
namespace stdfs = std::filesystem;

namespace {

struct TempDir {
    stdfs::path path;
    TempDir() {
        path = stdfs::temp_directory_path() / ("fs_model_file_test_" + std::to_string(::getpid()));
        stdfs::create_directories(path);
    }
    ~TempDir() { stdfs::remove_all(path); }
    std::string file(const std::string& name) const { return (path / name).string(); }
};

FlowConfig tiny_config(const std::string& conditioner = "compact", int context = fs::kDefaultContextFrames) {
    auto c = conditioner == "lstm"
                 ? FlowConfig::from_json({{"conditioner", "lstm"}, {"steps", 2}, {"d_model", 16}, {"d_ff", 32}, {"context", context}})
                 : FlowConfig::from_json({{"conditioner", conditioner}, {"steps", 2}, {"d_model", 16}, {"heads", 2}, {"d_ff", 32},
                                          {"context", context}});
    REQUIRE(c.ok());
    return *c;
}

fs::Standardization some_stats() {
    fs::Standardization s;
    for (int i = 0; i < 63; ++i) s.pose_mean.push_back(0.01f * i), s.pose_std.push_back(0.5f + 0.01f * i);
    s.control_mean = {1.f, -0.1f, 0.2f};
    s.control_std = {0.3f, 0.4f, 0.5f};
    return s;
}

// A model whose every tensor (buffers too) holds distinct non-default values.
FlowModel perturbed_model(uint64_t seed, const std::string& conditioner = "compact", int context = fs::kDefaultContextFrames) {
    auto m = FlowModel::create(tiny_config(conditioner, context), seed);
    REQUIRE(m.ok());
    fs::Rng rng(seed);
    for (Parameter* p : m->parameters()) {
        if (!p->trainable) continue;
        for (float& v : p->value) v += static_cast<float>(0.01 * (rng.uniform() - 0.5));
    }
    if (Parameter* init = m->find("initialized")) init->value.assign(init->value.size(), 1.0f);
    m->parameters_changed();
    return std::move(*m);
}

std::string model_bytes(FlowModel& m) {
    TrainingMeta meta;
    meta.steps = 1234;
    meta.epochs = 5.5;
    meta.heldout_nll_per_dim = -0.75;
    meta.heldout_frames = 999;
    meta.seed = 77;
    meta.train_seconds = 61.5;
    meta.note = "unit test";
    return encode_model_file(contents_of(m, some_stats(), meta));
}

void reseal(std::string& bytes) {   // recompute the trailing checksum after an edit
    const uint64_t h = fnv1a64(std::string_view(bytes).substr(0, bytes.size() - 8));
    std::memcpy(&bytes[bytes.size() - 8], &h, 8);
}

void set_version(std::string& bytes, uint32_t version) {   // the header's version field, resealed
    std::memcpy(&bytes[8], &version, 4);
    reseal(bytes);
}
fs::Result<LoadedModel> load_bytes(const std::string& bytes, const TempDir& dir, const std::string& name) {
    const std::string path = dir.file(name);
    REQUIRE(fs::write_file_atomic(path, bytes).ok());
    return load_model(path);
}
// Where a version 3 file's posture prior block begins: right after the meta's note.
size_t prior_block_at(const std::string& bytes, const ModelFileContents& c) {
    REQUIRE_FALSE(c.meta.note.empty());
    const size_t note_at = bytes.find(c.meta.note);
    REQUIRE(note_at != std::string::npos);
    return note_at + c.meta.note.size();
}
std::string load_error(const std::string& bytes, const TempDir& dir, const std::string& name) {
    const std::string path = dir.file(name);
    REQUIRE(fs::write_file_atomic(path, bytes).ok());
    auto r = load_model(path);
    REQUIRE_FALSE(r.ok());
    INFO(r.error().str());
    CHECK(r.error().file == path);
    return r.error().message;
}

}  // namespace

TEST_CASE("model file round trip is bit-identical", "[model_file]") {
    for (auto [conditioner, context] : {std::pair<std::string, int>{"compact", 10}, {"lstm", 10}, {"compact", 20}}) {
        DYNAMIC_SECTION(conditioner << " context " << context) {
            TempDir dir;
            FlowModel m = perturbed_model(3, conditioner, context);
            REQUIRE(m.context() == context);
            TrainingMeta meta;
            meta.steps = 42;
            meta.epochs = 1.25;
            meta.heldout_nll_per_dim = -1.5;
            meta.heldout_frames = 321;
            meta.seed = 9;
            meta.train_seconds = 12.5;
            meta.note = "round trip";
            const std::string path = dir.file("m.fsm");
            REQUIRE(save_model(path, m, some_stats(), meta).ok());
            auto loaded = load_model(path);
            REQUIRE(loaded.ok());
            CHECK(loaded->model.config().to_json() == m.config().to_json());
            CHECK(loaded->model.context() == context);
            CHECK(loaded->model.initialized());
            auto a = m.parameters();
            auto b = loaded->model.parameters();
            REQUIRE(a.size() == b.size());
            for (size_t i = 0; i < a.size(); ++i) {
                CHECK(a[i]->name == b[i]->name);
                CHECK(a[i]->shape == b[i]->shape);
                CHECK(a[i]->trainable == b[i]->trainable);
                REQUIRE(a[i]->value.size() == b[i]->value.size());
                CHECK(std::memcmp(a[i]->value.data(), b[i]->value.data(), a[i]->value.size() * sizeof(float)) == 0);
            }
            const fs::Standardization s = some_stats();
            CHECK(loaded->stats.pose_mean == s.pose_mean);
            CHECK(loaded->stats.pose_std == s.pose_std);
            CHECK(loaded->stats.control_mean == s.control_mean);
            CHECK(loaded->stats.control_std == s.control_std);
            CHECK(loaded->meta.steps == 42);
            CHECK(loaded->meta.epochs == 1.25);
            CHECK(loaded->meta.heldout_nll_per_dim == -1.5);
            CHECK(loaded->meta.heldout_frames == 321);
            CHECK(loaded->meta.seed == 9);
            CHECK(loaded->meta.train_seconds == 12.5);
            CHECK(loaded->meta.note == "round trip");

            // The loaded model computes the same thing.
            const int N = context + 1;
            std::vector<float> poses(size_t(2 * N * 63)), controls(size_t(2 * N * 3));
            fs::Rng rng(5);
            for (float& v : poses) v = static_cast<float>(rng.uniform() * 2 - 1);
            for (float& v : controls) v = static_cast<float>(rng.uniform() * 2 - 1);
            WindowBatch wb{2, N, poses.data(), controls.data()};
            CHECK(loaded->model.nll(wb, false) == m.nll(wb, false));

            // Encoding the loaded model again gives the same bytes.
            auto bytes = fs::read_file(path);
            REQUIRE(bytes.ok());
            CHECK(encode_model_file(contents_of(loaded->model, loaded->stats, loaded->meta)) == *bytes);

            // The skeleton is the canonical one.
            auto c = decode_model_file(*bytes, path);
            REQUIRE(c.ok());
            REQUIRE(c->skeleton.names.size() == 21);
            CHECK(c->skeleton.names[0] == "Hips");
            CHECK(c->skeleton.parents[0] == -1);
            CHECK(c->skeleton.names[20] == "Toes_R");
        }
    }
}

TEST_CASE("a model file from before the context was configurable (no 'context' key) loads as context 10", "[model_file][context]") {
    TempDir dir;
    FlowModel m = perturbed_model(6);
    auto c = contents_of(m, some_stats(), TrainingMeta{});
    REQUIRE(c.config.at("context") == 10);
    c.config.erase("context");
    const std::string path = dir.file("old.fsm");
    REQUIRE(fs::write_file_atomic(path, encode_model_file(c)).ok());
    auto loaded = load_model(path);
    REQUIRE(loaded.ok());
    CHECK(loaded->model.context() == fs::kDefaultContextFrames);
    CHECK(loaded->model.config().to_json() == m.config().to_json());
    auto a = m.parameters(), b = loaded->model.parameters();
    REQUIRE(a.size() == b.size());
    for (size_t i = 0; i < a.size(); ++i) CHECK(a[i]->value == b[i]->value);
}

TEST_CASE("a context-20 file's tensors must have its shapes", "[model_file][context]") {
    TempDir dir;
    FlowModel m = perturbed_model(7, "compact", 20);
    auto c = contents_of(m, some_stats(), TrainingMeta{});
    c.config["context"] = 10;   // the tensors (pos: 21 x 16) are a context-20 model's
    const std::string path = dir.file("mixed.fsm");
    REQUIRE(fs::write_file_atomic(path, encode_model_file(c)).ok());
    auto r = load_model(path);
    REQUIRE_FALSE(r.ok());
    CHECK(r.error().file == path);
    CHECK(r.error().message.find("pos") != std::string::npos);
}

TEST_CASE("a truncated model file is a clear error", "[model_file]") {
    TempDir dir;
    FlowModel m = perturbed_model(4);
    const std::string bytes = model_bytes(m);
    for (size_t keep : {size_t(0), size_t(3), size_t(8), size_t(12), size_t(19), bytes.size() / 3, bytes.size() - 9,
                        bytes.size() - 1}) {
        INFO("kept " << keep << " of " << bytes.size() << " bytes");
        const std::string msg = load_error(bytes.substr(0, keep), dir, "trunc.fsm");
        CHECK((msg.find("truncated") != std::string::npos || msg.find("checksum") != std::string::npos ||
               msg.find("not a flowstyle model") != std::string::npos));
    }
}

TEST_CASE("a bit flip anywhere is detected", "[model_file]") {
    TempDir dir;
    FlowModel m = perturbed_model(5);
    const std::string bytes = model_bytes(m);
    fs::Rng rng(11);
    for (int k = 0; k < 40; ++k) {
        std::string bad = bytes;
        const size_t at = k == 0 ? bytes.size() / 2 : static_cast<size_t>(rng.below(bytes.size()));
        bad[at] = static_cast<char>(bad[at] ^ (1 << rng.below(8)));
        INFO("flipped a bit of byte " << at);
        auto r = decode_model_file(bad, "flip.fsm");
        CHECK_FALSE(r.ok());
    }
    const std::string msg = load_error([&] { std::string b = bytes; b[b.size() / 2] ^= 0x10; return b; }(), dir, "flip.fsm");
    CHECK(msg.find("checksum mismatch") != std::string::npos);
}

TEST_CASE("wrong magic and wrong version are named", "[model_file]") {
    TempDir dir;
    FlowModel m = perturbed_model(6);
    std::string bytes = model_bytes(m);
    std::string magic = bytes;
    magic[0] = 'X';
    CHECK(load_error(magic, dir, "magic.fsm").find("not a flowstyle model file") != std::string::npos);
    CHECK(load_error("{\"json\": true}", dir, "json.fsm").find("not a flowstyle model file") != std::string::npos);

    std::string version = bytes;
    const uint32_t v2 = kModelFileVersion + 1;
    set_version(version, v2);
    const std::string msg = load_error(version, dir, "version.fsm");
    CHECK(msg.find("version " + std::to_string(v2) + " is not supported") != std::string::npos);
}

TEST_CASE("a tensor whose shape does not match the configuration is rejected", "[model_file]") {
    TempDir dir;
    FlowModel m = perturbed_model(7);
    ModelFileContents c = contents_of(m, some_stats(), {});
    SECTION("wrong shape") {
        NamedTensor* t = nullptr;
        for (auto& x : c.tensors)
            if (x.shape.size() == 1 && x.shape[0] == 63 && x.trainable) { t = &x; break; }
        REQUIRE(t);
        t->shape = {62};
        t->value.resize(62);
        const std::string msg = load_error(encode_model_file(c), dir, "shape.fsm");
        CHECK(msg.find("has shape [62] but the configuration needs [63]") != std::string::npos);
    }
    SECTION("config of another size") {
        c.config["d_model"] = 32;
        c.config["heads"] = 4;
        const std::string msg = load_error(encode_model_file(c), dir, "config.fsm");
        CHECK(msg.find("but the configuration needs") != std::string::npos);
    }
    SECTION("missing tensor") {
        const std::string name = c.tensors.back().name;
        c.tensors.pop_back();
        const std::string msg = load_error(encode_model_file(c), dir, "missing.fsm");
        CHECK(msg.find("'" + name + "' is missing") != std::string::npos);
    }
    SECTION("unknown tensor") {
        c.tensors.push_back({"steps.99.actnorm.b", {63}, true, std::vector<float>(63, 0.f)});
        CHECK(load_error(encode_model_file(c), dir, "unknown.fsm").find("not a parameter") != std::string::npos);
    }
    SECTION("duplicate tensor") {
        c.tensors.push_back(c.tensors.front());
        CHECK(load_error(encode_model_file(c), dir, "dup.fsm").find("appears twice") != std::string::npos);
    }
    SECTION("size disagrees with shape") {
        c.tensors.front().value.pop_back();
        CHECK(load_error(encode_model_file(c), dir, "size.fsm").find("stores") != std::string::npos);
    }
    SECTION("non-finite value") {
        c.tensors.front().value[0] = std::numeric_limits<float>::quiet_NaN();
        CHECK(load_error(encode_model_file(c), dir, "nan.fsm").find("non-finite") != std::string::npos);
    }
    SECTION("unknown conditioner") {
        c.config["conditioner"] = "gru";
        CHECK(load_error(encode_model_file(c), dir, "cond.fsm").find("unknown conditioner") != std::string::npos);
    }
    SECTION("bad statistics") {
        c.stats.pose_std[5] = 0;
        CHECK(load_error(encode_model_file(c), dir, "stats.fsm").find("pose_std[5]") != std::string::npos);
        c.stats.pose_std.pop_back();
        CHECK(load_error(encode_model_file(c), dir, "stats2.fsm").find("has 62 values") != std::string::npos);
    }
    SECTION("foreign skeleton") {
        c.skeleton.parents[3] = 0;
        CHECK(load_error(encode_model_file(c), dir, "skel.fsm").find("skeleton") != std::string::npos);
    }
}

TEST_CASE("corrupted content behind a valid checksum never crashes the parser", "[model_file]") {
    FlowModel m = perturbed_model(8);
    const std::string bytes = model_bytes(m);
    fs::Rng rng(99);
    int rejected = 0;
    const int trials = std::getenv("FLOWSTYLE_SANITIZED") ? 150 : 400;
    for (int k = 0; k < trials; ++k) {
        std::string bad = bytes;
        // Corrupt the structured head (lengths, counts) most of the time.
        const size_t span = rng.below(4) ? std::min<size_t>(bytes.size() - 8, 3000) : bytes.size() - 8;
        for (int f = 0; f < 1 + static_cast<int>(rng.below(3)); ++f) {
            const size_t at = 12 + static_cast<size_t>(rng.below(span - 12));
            bad[at] = static_cast<char>(rng.below(256));
        }
        reseal(bad);
        auto c = decode_model_file(bad, "fuzz.fsm");
        if (!c) {
            ++rejected;
            continue;
        }
        auto r = model_from_contents(*c, "fuzz.fsm");   // ok or an error, never a crash
        if (!r) ++rejected;
    }
    CHECK(rejected > 0);
}

TEST_CASE("a missing file is an error naming it", "[model_file]") {
    auto r = load_model("/nonexistent/dir/model.fsm");
    REQUIRE_FALSE(r.ok());
    CHECK(r.error().file == "/nonexistent/dir/model.fsm");
}

TEST_CASE("save_model refuses non-finite parameters", "[model_file]") {
    TempDir dir;
    FlowModel m = perturbed_model(9);
    m.parameters().front()->value[0] = std::numeric_limits<float>::infinity();
    auto st = save_model(dir.file("inf.fsm"), m, some_stats(), {});
    REQUIRE_FALSE(st.ok());
    CHECK(st.error().message.find("not finite") != std::string::npos);
    CHECK_FALSE(stdfs::exists(dir.file("inf.fsm")));
}

TEST_CASE("a model file states the body it was trained on, and round trips it", "[model_file]") {
    TempDir dir;
    FlowModel m = perturbed_model(21);
    // Written by this build: the canonical (Bandai) body.
    auto c = decode_model_file(model_bytes(m), "m.fsm");
    REQUIRE(c.ok());
    CHECK(c->skeleton.rig == "bandai");
    REQUIRE(c->skeleton.offsets.size() == 63);
    CHECK(c->skeleton.offsets[3 * fs::kUpperLegL + 1] == Approx(-0.0646944));   // Bandai's hip joint, 6.47 cm across
    CHECK(c->skeleton.offsets[3 * fs::kFootL] == Approx(0.409854));              // and shin

    // Another body survives encode -> decode -> load exactly.
    ModelFileContents other = *c;
    other.skeleton.rig = "custom";
    for (size_t k = 0; k < other.skeleton.offsets.size(); ++k) other.skeleton.offsets[k] = 1.25 * other.skeleton.offsets[k] + 1e-3 * static_cast<double>(k);
    const std::string path = dir.file("other.fsm");
    REQUIRE(fs::write_file_atomic(path, encode_model_file(other)).ok());
    auto loaded = load_model(path);
    REQUIRE(loaded.ok());
    CHECK(loaded->skeleton.rig == "custom");
    CHECK(loaded->skeleton.offsets == other.skeleton.offsets);

    // A body with a non-finite offset is refused, naming the joint.
    ModelFileContents bad = *c;
    bad.skeleton.offsets[3 * fs::kHead + 1] = std::numeric_limits<double>::quiet_NaN();
    const std::string msg = load_error(encode_model_file(bad), dir, "bad_body.fsm");
    CHECK(msg.find("Head") != std::string::npos);
}

TEST_CASE("a version 1 model file (no stored body) still loads, with the Bandai body", "[model_file]") {
    TempDir dir;
    FlowModel m = perturbed_model(22);
    std::string bytes = model_bytes(m);
    auto c = decode_model_file(bytes, "m.fsm");
    REQUIRE(c.ok());
    // The version 1 layout is the current one without the body (the rig string and 63 doubles
    // right after the joint list), without the posture prior (an empty f32vec and an i64
    // after the meta's note) and without the style metric (an empty f32vec after that).
    ByteWriter head;
    head.raw(kModelFileMagic, sizeof kModelFileMagic);
    head.u32(kModelFileVersion);
    head.str(c->config.dump());
    head.f32vec(c->stats.pose_mean);
    head.f32vec(c->stats.pose_std);
    head.f32vec(c->stats.control_mean);
    head.f32vec(c->stats.control_std);
    head.u32(21);
    for (size_t j = 0; j < 21; ++j) head.str(c->skeleton.names[j]), head.i32(c->skeleton.parents[j]);
    const size_t body_at = head.bytes.size(), body_size = 4 + c->skeleton.rig.size() + 63 * 8;
    REQUIRE(bytes.compare(0, body_at, head.bytes) == 0);
    REQUIRE(c->posture_prior.empty());
    const size_t prior_at = prior_block_at(bytes, *c), prior_size = 4 + 8 + 4;
    std::string v1 = bytes.substr(0, body_at) + bytes.substr(body_at + body_size, prior_at - body_at - body_size) +
                     bytes.substr(prior_at + prior_size);
    set_version(v1, 1);
    auto loaded = load_bytes(v1, dir, "v1.fsm");
    INFO((loaded ? std::string("ok") : loaded.error().str()));
    REQUIRE(loaded.ok());
    CHECK(loaded->skeleton.rig == "bandai");
    CHECK(loaded->skeleton.offsets == SkeletonDesc::canonical().offsets);
    CHECK(loaded->meta.steps == 1234);
}

TEST_CASE("a model file keeps its posture prior, a version 2 file has none, a bad prior is refused", "[model_file]") {
    TempDir dir;
    FlowModel m = perturbed_model(23);
    auto c = decode_model_file(model_bytes(m), "m.fsm");
    REQUIRE(c.ok());
    CHECK(c->posture_prior.empty());
    ModelFileContents with = *c;
    with.posture_prior.weights.resize(kPosturePriorValues);
    for (size_t k = 0; k < with.posture_prior.weights.size(); ++k) with.posture_prior.weights[k] = 0.001f * static_cast<float>(k);
    with.posture_prior.clips = 1312;
    auto loaded = load_bytes(encode_model_file(with), dir, "prior.fsm");
    REQUIRE(loaded.ok());
    CHECK(loaded->posture_prior.weights == with.posture_prior.weights);
    CHECK(loaded->posture_prior.clips == 1312);

    // Version 2: the same bytes without the prior block (and the metric's), read as having none.
    const std::string v4 = encode_model_file(*c);
    // The prior block of an empty prior (u32 0, i64 0) follows the meta's note, then the
    // empty style metric (u32 0).
    const size_t prior_at = prior_block_at(v4, *c);
    REQUIRE(v4.compare(prior_at, 16, std::string(16, '\0')) == 0);
    std::string v2 = v4.substr(0, prior_at) + v4.substr(prior_at + 16);
    set_version(v2, 2);
    auto old = load_bytes(v2, dir, "v2.fsm");
    INFO((old ? std::string("ok") : old.error().str()));
    REQUIRE(old.ok());
    CHECK(old->posture_prior.empty());

    ModelFileContents short_prior = with;
    short_prior.posture_prior.weights.pop_back();
    CHECK(load_error(encode_model_file(short_prior), dir, "short_prior.fsm").find("posture prior") != std::string::npos);
    ModelFileContents nan_prior = with;
    nan_prior.posture_prior.weights[7] = std::numeric_limits<float>::quiet_NaN();
    CHECK(load_error(encode_model_file(nan_prior), dir, "nan_prior.fsm").find("posture prior") != std::string::npos);
    ModelFileContents no_clips = with;
    no_clips.posture_prior.clips = 0;
    CHECK(load_error(encode_model_file(no_clips), dir, "no_clips.fsm").find("posture prior") != std::string::npos);
}

namespace {

fs::flow::StyleMetric some_metric() {
    fs::flow::StyleMetric m;
    m.dims = 3;
    m.groups = 7;
    m.clips = 793;
    m.untied_clips = 25;
    m.root_mean[0] = 1.2, m.root_mean[1] = 0.01, m.root_scale[0] = 0.6, m.root_scale[1] = 0.3;
    for (int k = 0; k < 2 * kStyleMetricCodeDim; ++k) m.root_slopes.push_back(0.01f * static_cast<float>(k % 17));
    for (int k = 0; k < 2 * kStyleMetricCodeDim; ++k) m.family_mean.push_back(-0.02f * static_cast<float>(k % 13));
    for (int k = 0; k < 3 * kStyleMetricCodeDim; ++k) m.projection.push_back(0.5f - 0.003f * static_cast<float>(k));
    return m;
}

}  // namespace

TEST_CASE("a model file keeps its style metric, a version 3 file has none, a bad metric is refused", "[model_file]") {
    TempDir dir;
    FlowModel m = perturbed_model(24);
    auto c = decode_model_file(model_bytes(m), "m.fsm");
    REQUIRE(c.ok());
    CHECK(c->style_metric.empty());
    ModelFileContents with = *c;
    with.style_metric = some_metric();
    auto loaded = load_bytes(encode_model_file(with), dir, "metric.fsm");
    INFO((loaded ? std::string("ok") : loaded.error().str()));
    REQUIRE(loaded.ok());
    const fs::flow::StyleMetric& got = loaded->style_metric;
    CHECK(got.projection == with.style_metric.projection);
    CHECK(got.root_slopes == with.style_metric.root_slopes);
    CHECK(got.family_mean == with.style_metric.family_mean);
    CHECK(got.dims == 3);
    CHECK(got.groups == 7);
    CHECK(got.clips == 793);
    CHECK(got.untied_clips == 25);
    CHECK(got.root_mean[0] == 1.2);
    CHECK(got.root_scale[1] == 0.3);

    // Version 3: the same bytes without the metric block (an empty f32vec), read as none.
    const std::string v4 = encode_model_file(*c);
    const size_t metric_at = prior_block_at(v4, *c) + 12;
    REQUIRE(v4.compare(metric_at, 4, std::string(4, '\0')) == 0);
    std::string v3 = v4.substr(0, metric_at) + v4.substr(metric_at + 4);
    set_version(v3, 3);
    auto old = load_bytes(v3, dir, "v3.fsm");
    INFO((old ? std::string("ok") : old.error().str()));
    REQUIRE(old.ok());
    CHECK(old->style_metric.empty());

    const auto refused = [&](fs::flow::StyleMetric bad, const char* name) {
        ModelFileContents b = with;
        b.style_metric = std::move(bad);
        CHECK(load_error(encode_model_file(b), dir, name).find("style metric") != std::string::npos);
    };
    fs::flow::StyleMetric bad = some_metric();
    bad.projection.pop_back();   // not 126 x dims
    refused(bad, "short_metric.fsm");
    bad = some_metric();
    bad.family_mean[3] = std::numeric_limits<float>::infinity();
    refused(bad, "inf_metric.fsm");
    bad = some_metric();
    bad.untied_clips = 800;   // more than it was fit on
    refused(bad, "untied_metric.fsm");
    bad = some_metric();
    bad.root_scale[0] = -1;
    refused(bad, "scale_metric.fsm");
    bad = some_metric();
    bad.root_slopes.resize(10);
    refused(bad, "slopes_metric.fsm");
    // Truncated inside the metric block: the reader names it.
    std::string cut = encode_model_file(with);
    const size_t at = prior_block_at(cut, with) + 12 + 4 + 3 * kStyleMetricCodeDim * 4 + 6;
    cut = cut.substr(0, at) + cut.substr(at + 9);
    reseal(cut);
    CHECK_FALSE(load_bytes(cut, dir, "cut_metric.fsm").ok());
}

TEST_CASE("a model file keeps its style groups, a version 4 metric has none, mismatched groups are refused", "[model_file]") {
    TempDir dir;
    FlowModel m = perturbed_model(25);
    auto c = decode_model_file(model_bytes(m), "m.fsm");
    REQUIRE(c.ok());
    ModelFileContents with = *c;
    with.style_metric = some_metric();
    fs::flow::StyleMetric& g = with.style_metric;
    for (int k = 0; k < 2 * 7 * 3; ++k) g.group_means.push_back(0.1f * static_cast<float>(k % 5) - 0.2f);
    for (size_t k = 0; k < 7 * kPosturePriorValues; ++k) g.group_priors.push_back(0.001f * static_cast<float>(k % 23));
    REQUIRE(g.has_groups());
    auto loaded = load_bytes(encode_model_file(with), dir, "groups.fsm");
    INFO((loaded ? std::string("ok") : loaded.error().str()));
    REQUIRE(loaded.ok());
    CHECK(loaded->style_metric.group_means == g.group_means);
    CHECK(loaded->style_metric.group_priors == g.group_priors);

    // Version 4: a metric block ends after the family means (no two group f32vecs).
    ModelFileContents plain = *c;
    plain.style_metric = some_metric();
    const std::string v5 = encode_model_file(plain);
    const size_t groups_at = prior_block_at(v5, plain) + 12 + 4 + 3 * kStyleMetricCodeDim * 4 + 4 + 4 + 8 + 8 + 16 + 16 +
                             2 * (4 + 2 * kStyleMetricCodeDim * 4);
    REQUIRE(v5.compare(groups_at, 8, std::string(8, '\0')) == 0);
    std::string v4 = v5.substr(0, groups_at) + v5.substr(groups_at + 8);
    set_version(v4, 4);
    auto old = load_bytes(v4, dir, "v4.fsm");
    INFO((old ? std::string("ok") : old.error().str()));
    REQUIRE(old.ok());
    CHECK_FALSE(old->style_metric.empty());
    CHECK_FALSE(old->style_metric.has_groups());
    CHECK(old->style_metric.projection == plain.style_metric.projection);

    const auto refused = [&](fs::flow::StyleMetric bad, const char* name) {
        ModelFileContents b = with;
        b.style_metric = std::move(bad);
        CHECK(load_error(encode_model_file(b), dir, name).find("group") != std::string::npos);
    };
    fs::flow::StyleMetric bad = with.style_metric;
    bad.group_priors.clear();   // means without priors
    refused(bad, "no_priors.fsm");
    bad = with.style_metric;
    bad.group_means.pop_back();   // not 2 x groups x dims
    refused(bad, "short_means.fsm");
    bad = with.style_metric;
    bad.group_priors.resize(6 * kPosturePriorValues);   // one group's prior missing
    refused(bad, "short_priors.fsm");
    bad = with.style_metric;
    bad.groups = kMaxMetricGroups + 1;
    bad.group_means.assign(2 * static_cast<size_t>(bad.groups) * 3, 0.0f);
    bad.group_priors.assign(static_cast<size_t>(bad.groups) * kPosturePriorValues, 0.0f);
    refused(bad, "many_groups.fsm");
    bad = with.style_metric;
    bad.group_priors[5] = std::numeric_limits<float>::quiet_NaN();
    ModelFileContents b = with;
    b.style_metric = bad;
    CHECK(load_error(encode_model_file(b), dir, "nan_priors.fsm").find("non-finite") != std::string::npos);
}
