// Configuration of a flow model: data, not code branches. Stored as JSON in model files.
//
// The named configurations are those of ../shared/spec/reference-model.md ("wen2021",
// "compact") plus "baseline" (an MLP conditioner on [a'; flattened context], the paper's
// Table 1 ablation).
#pragma once

#include "core/common/error.h"

#include <nlohmann/json.hpp>

#include <string>

namespace fs::flow {

struct FlowConfig {
    std::string name = "compact";        // free text
    std::string conditioner = "compact"; // "compact" | "wen2021" | "baseline"
    int steps = 16;                      // K flow steps
    int context = 10;                    // tau: frames of pose context
    int d_model = 64;
    int heads = 4;
    int layers = 2;
    int d_ff = 128;                      // feed-forward width (baseline: hidden width)
    int window = 22;                     // wen2021: attention band W (= predicted frames per training window)

    // Training defaults (the spec's), used by core/train unless overridden.
    int batch = 256;                     // frames (compact, baseline) or windows (wen2021)
    int train_frames = 11;               // frames per training sample: context + predicted
    double lr = 1e-3;
    int warmup_steps = 0;                // Noam warm-up; 0 = constant lr
    double clip_value = 0;               // 0 = off
    double clip_norm = 0;                // 0 = off

    nlohmann::json to_json() const;
    static Result<FlowConfig> from_json(const nlohmann::json& j);
    // "compact", "wen2021", "baseline", or a path to a JSON file.
    static Result<FlowConfig> named(const std::string& name_or_path);
};

}  // namespace fs::flow
