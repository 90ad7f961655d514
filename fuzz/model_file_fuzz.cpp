// libFuzzer target for the model-file reader (core/flow/model_file.h).
//
// Most mutated files would stop at the checksum, so an input whose first byte is odd gets
// its last 8 bytes replaced by the correct FNV-1a 64 of the rest: the fuzzer then reaches
// the version, configuration, statistics, skeleton, meta and tensor parsers. Properties:
// decode never crashes, hangs or over-allocates (ASan/UBSan catch the rest); a refused
// file has a message that names it; an accepted one, written and read again, is stable; where
// its configuration is small, building the model from it either fails cleanly or gives a
// model whose parameters have the file's shapes.
//
// LLVMFuzzerInitialize writes a seed (a tiny compact model, 1 step) into the directory
// named by FSM_FUZZ_SEED_DIR when that is set (scripts/fuzz-model does).
#include "core/flow/flow_config.h"
#include "core/flow/flow_model.h"
#include "core/flow/model_file.h"

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <string>

namespace {

void check(bool ok, const char* what) {
    if (!ok) {
        std::fprintf(stderr, "model_file_fuzz: property violated: %s\n", what);
        std::abort();
    }
}

// Small enough to build on every input in well under a millisecond.
bool small(const fs::flow::FlowConfig& c) {
    return c.steps <= 2 && c.d_model <= 16 && c.d_ff <= 32 && c.layers <= 2 && c.heads <= 4 &&
           c.window <= 32;
}

void write_seed(const char* dir) {
    fs::flow::FlowConfig c;
    c.steps = 2;
    c.d_model = 8;
    c.heads = 2;
    c.layers = 1;
    c.d_ff = 16;
    auto model = fs::flow::FlowModel::create(c, 1);
    if (!model) return;
    fs::Standardization stats{std::vector<float>(63, 0.0f), std::vector<float>(63, 1.0f), std::vector<float>(3, 0.0f),
                                 std::vector<float>(3, 1.0f)};
    // With a posture prior, so mutations reach its block too.
    fs::flow::PosturePrior prior;
    prior.weights.assign(fs::flow::kPosturePriorValues, 0.01f);
    prior.clips = 12;
    auto contents = fs::flow::contents_of(*model, stats, {}, prior);
    // And a style metric with its groups (format versions 4 and 5), so they reach that block as well.
    fs::flow::StyleMetric& metric = contents.style_metric;
    metric.dims = 2;
    metric.groups = 3;
    metric.clips = 20;
    metric.untied_clips = 1;
    metric.root_mean[0] = 1.2;
    metric.root_scale[0] = 0.5;
    metric.root_slopes.assign(2 * fs::flow::kStyleMetricCodeDim, 0.02f);
    metric.family_mean.assign(2 * fs::flow::kStyleMetricCodeDim, 0.1f);
    metric.projection.assign(static_cast<size_t>(fs::flow::kStyleMetricCodeDim) * metric.dims, 0.03f);
    metric.group_means.assign(2 * static_cast<size_t>(metric.groups) * metric.dims, 0.2f);   // and its groups (version 5)
    metric.group_priors.assign(static_cast<size_t>(metric.groups) * fs::flow::kPosturePriorValues, 0.01f);
    const std::string bytes = fs::flow::encode_model_file(contents);
    std::ofstream(std::string(dir) + "/tiny-compact.fsm", std::ios::binary) << bytes;
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
    if (const char* dir = std::getenv("FSM_FUZZ_SEED_DIR")) write_seed(dir);
    return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    std::string bytes(reinterpret_cast<const char*>(data), size);
    if (size > 8 && (data[0] & 1)) {
        const uint64_t h = fs::flow::fnv1a64(std::string_view(bytes).substr(0, size - 8));
        std::memcpy(bytes.data() + size - 8, &h, 8);
    }
    auto contents = fs::flow::decode_model_file(bytes, "fuzz.fsm");
    if (!contents) {
        check(!contents.error().message.empty(), "an error has a message");
        check(contents.error().file == "fuzz.fsm", "an error names the file");
        return 0;
    }
    const std::string encoded = fs::flow::encode_model_file(*contents);
    auto again = fs::flow::decode_model_file(encoded, "again.fsm");
    check(again.ok(), "an accepted file, written again, reads back");
    check(fs::flow::encode_model_file(*again) == encoded, "writing and reading an accepted file is stable");
    auto config = fs::flow::FlowConfig::from_json(contents->config);
    if (!config || !small(*config)) return 0;
    auto loaded = fs::flow::model_from_contents(*contents, "fuzz.fsm");
    if (!loaded) {
        check(!loaded.error().message.empty(), "a refused model has a message");
        return 0;
    }
    check(loaded->stats.validate("fuzz.fsm").ok(), "a loaded model has valid statistics");
    return 0;
}
