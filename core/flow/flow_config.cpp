#include "core/flow/flow_config.h"

#include <fstream>
#include <sstream>

namespace fs::flow {

nlohmann::json FlowConfig::to_json() const {
    return {{"name", name},       {"conditioner", conditioner}, {"steps", steps},
            {"context", context},         {"d_model", d_model},         {"heads", heads},
            {"layers", layers},   {"d_ff", d_ff},               {"window", window}, {"positions", positions},
            {"batch", batch},     {"train_frames", train_frames}, {"lr", lr},
            {"warmup_steps", warmup_steps}, {"clip_value", clip_value}, {"clip_norm", clip_norm}};
}

std::optional<ConditionerKind> parse_conditioner(const std::string& name) {
    if (name == "compact") return ConditionerKind::compact;
    if (name == "wen2021") return ConditionerKind::wen2021;
    if (name == "baseline") return ConditionerKind::baseline;
    if (name == "lstm") return ConditionerKind::lstm;
    return std::nullopt;
}

ConditionerKind FlowConfig::kind() const {
    // from_json and named() admit only the four names; a hand-made config is checked
    // again by FlowModel::create.
    return parse_conditioner(conditioner).value_or(ConditionerKind::compact);
}

static FlowConfig defaults_for(const std::string& conditioner) {
    FlowConfig c;
    c.name = conditioner;
    c.conditioner = conditioner;
    const ConditionerKind kind = c.kind();
    if (kind == ConditionerKind::wen2021) {
        c.d_model = wen2021_width(c.context);   // [a'; cond], no input projection (694 at tau 10)
        c.heads = 2;
        c.layers = 2;
        c.d_ff = 512;
        c.window = 22;
        c.positions = 4096;   // 136 s at 30 fps (flow_config.h: trained at every position, not only 0..21)
        c.batch = 100;
        c.train_frames = 32;
        c.lr = 1e-4;
        c.warmup_steps = 1000;
        c.clip_value = 5;
        c.clip_norm = 100;
    } else if (kind == ConditionerKind::baseline) {
        c.d_model = 0;     // unused: the MLP has no tokens
        c.heads = 0;
        c.layers = 2;      // hidden layers
        c.d_ff = 512;      // hidden width
    } else if (kind == ConditionerKind::lstm) {
        // Sized against compact for the same CPU budget (Table 1 trains every row for the
        // same time): hidden 128 and head 256 give 2.6 M parameters and 2.0 MFLOP per frame
        // and flow step, against compact's 1.3 M and 1.1 MFLOP (hidden 256 would be 5.6 MFLOP,
        // so a third of compact's updates in the same time; MoGlow's 512 x 2 layers more).
        c.d_model = 128;   // LSTM hidden size
        c.heads = 0;       // unused
        c.layers = 1;      // one LSTM layer
        c.d_ff = 256;      // head hidden width
    }
    return c;
}

Result<FlowConfig> FlowConfig::from_json(const nlohmann::json& j) {
    if (!j.is_object()) return make_error("flow config: expected a JSON object");
    std::string cond = "compact";
    if (j.contains("conditioner")) {
        if (!j["conditioner"].is_string()) return make_error("flow config: 'conditioner' must be a string");
        cond = j["conditioner"].get<std::string>();
    }
    const std::optional<ConditionerKind> kind = parse_conditioner(cond);
    if (!kind)
        return make_error("flow config: unknown conditioner '" + cond + "' (compact, wen2021, baseline, lstm)");
    FlowConfig c = defaults_for(cond);
    bool has_d_model = false, has_train_frames = false;
    for (auto it = j.begin(); it != j.end(); ++it) {
        const std::string& k = it.key();
        const auto& v = it.value();
        auto need_int = [&](int& dst, int lo) -> Status {
            if (!v.is_number_integer()) return make_error("flow config: '" + k + "' must be an integer");
            const long long x = v.get<long long>();
            if (x < lo || x > 1000000) return make_error("flow config: '" + k + "' out of range: " + std::to_string(x));
            dst = static_cast<int>(x);
            return ok_status();
        };
        auto need_num = [&](double& dst) -> Status {
            if (!v.is_number()) return make_error("flow config: '" + k + "' must be a number");
            dst = v.get<double>();
            if (!(dst >= 0)) return make_error("flow config: '" + k + "' must be >= 0");
            return ok_status();
        };
        Status st = ok_status();
        if (k == "name") {
            if (!v.is_string()) return make_error("flow config: 'name' must be a string");
            c.name = v.get<std::string>();
        } else if (k == "conditioner") {
        } else if (k == "steps") st = need_int(c.steps, 1);
        else if (k == "context") {
            st = need_int(c.context, 1);
            if (st && c.context > kMaxContextFrames)
                return make_error("flow config: 'context' out of range: " + std::to_string(c.context) + " (1.." +
                                  std::to_string(kMaxContextFrames) + " frames)");
        }
        else if (k == "d_model") {
            st = need_int(c.d_model, 0);
            has_d_model = true;
        }
        else if (k == "heads") st = need_int(c.heads, 0);
        else if (k == "layers") st = need_int(c.layers, 1);
        else if (k == "d_ff") st = need_int(c.d_ff, 1);
        else if (k == "window") st = need_int(c.window, 1);
        else if (k == "positions") st = need_int(c.positions, 0);
        else if (k == "batch") st = need_int(c.batch, 1);
        else if (k == "train_frames") {
            st = need_int(c.train_frames, 2);
            has_train_frames = true;
        }
        else if (k == "lr") st = need_num(c.lr);
        else if (k == "warmup_steps") st = need_int(c.warmup_steps, 0);
        else if (k == "clip_value") st = need_num(c.clip_value);
        else if (k == "clip_norm") st = need_num(c.clip_norm);
        else return make_error("flow config: unknown key '" + k + "'");
        if (!st) return st.error();
    }
    // A configuration that names another context but no train_frames keeps the named
    // one's predicted frames per sample (compact: 1, wen2021: 22).
    if (!has_train_frames) c.train_frames += c.context - kDefaultContextFrames;
    if (c.train_frames <= c.context)
        return make_error("flow config: train_frames (" + std::to_string(c.train_frames) + ") must exceed the context (" +
                          std::to_string(c.context) + ")");
    if (*kind == ConditionerKind::compact) {
        if (c.d_model < 1 || c.heads < 1 || c.d_model % c.heads != 0)
            return make_error("flow config: compact needs d_model divisible by heads");
    } else if (*kind == ConditionerKind::wen2021) {
        // The tokens are [a'; cond] with no input projection: d_model follows from the context.
        const int width = wen2021_width(c.context);
        if (has_d_model && c.d_model != width)
            return make_error("flow config: wen2021's d_model is " + std::to_string(kDA) + " + " + std::to_string(kPoseDim) +
                              " context + " + std::to_string(kControlDim) + " (context + 1) = " + std::to_string(width) +
                              " at context " + std::to_string(c.context) + ", not " + std::to_string(c.d_model) +
                              " (its tokens are [a'; flattened context]; leave d_model out to have it follow)");
        c.d_model = width;
        if (c.heads < 1 || c.d_model % c.heads != 0)
            return make_error("flow config: wen2021 needs heads dividing d_model " + std::to_string(c.d_model) + " (heads " +
                              std::to_string(c.heads) + ")");
        if (c.positions != 0 && c.positions < c.train_frames - c.context)
            return make_error("flow config: wen2021 positions must be 0 or at least the predicted frames of a window (" +
                              std::to_string(c.train_frames - c.context) + ")");
    }
    if (*kind != ConditionerKind::wen2021 && c.positions != 0)
        return make_error("flow config: 'positions' applies to wen2021 only (the others have no absolute positions)");
    if (*kind == ConditionerKind::lstm) {
        if (c.d_model < 1) return make_error("flow config: lstm needs d_model (the hidden size) >= 1");
        if (c.layers != 1) return make_error("flow config: lstm has one LSTM layer (layers 1)");
    }
    return c;
}

Result<FlowConfig> FlowConfig::with_context(int frames) const {
    nlohmann::json j = to_json();
    j["context"] = frames;
    j["train_frames"] = train_frames + frames - context;   // the same predicted frames per sample
    if (kind() == ConditionerKind::wen2021) j.erase("d_model");   // follows the context
    return from_json(j);
}

Result<FlowConfig> FlowConfig::named(const std::string& name_or_path) {
    if (parse_conditioner(name_or_path)) return defaults_for(name_or_path);
    std::ifstream in(name_or_path);
    if (!in) return file_error(name_or_path, "cannot open flow config (not compact, wen2021, baseline, lstm or a readable file)");
    std::stringstream ss;
    ss << in.rdbuf();
    nlohmann::json j = nlohmann::json::parse(ss.str(), nullptr, false);
    if (j.is_discarded()) return file_error(name_or_path, "not valid JSON");
    auto r = from_json(j);
    if (!r) return file_error(name_or_path, r.error().message);
    return r;
}

Result<FlowConfig> FlowConfig::named(const std::string& name_or_path, int context) {
    auto c = named(name_or_path);
    if (!c || context == 0) return c;
    auto r = c->with_context(context);
    if (!r) return make_error("context " + std::to_string(context) + ": " + r.error().message);
    return r;
}

}  // namespace fs::flow
