// The conditioner kind parsed from its JSON name, and the capabilities callers ask the
// configuration about instead of comparing names.
#include "core/flow/flow_config.h"
#include "core/flow/flow_model.h"

#include <catch2/catch.hpp>

#include <vector>

using namespace fs::flow;

TEST_CASE("the conditioner is parsed once, callers ask capabilities", "[flow][config]") {
    CHECK(parse_conditioner("compact") == ConditionerKind::compact);
    CHECK(parse_conditioner("wen2021") == ConditionerKind::wen2021);
    CHECK(parse_conditioner("baseline") == ConditionerKind::baseline);
    CHECK(parse_conditioner("lstm") == ConditionerKind::lstm);
    CHECK(!parse_conditioner("Wen2021"));
    CHECK(!parse_conditioner(""));

    const FlowConfig wen = *FlowConfig::named("wen2021");
    CHECK(wen.kind() == ConditionerKind::wen2021);
    CHECK(wen.causal_sequences());
    CHECK(wen.frames_per_sample() == 32);
    CHECK(!wen.synthesis_chunkable());
    for (const char* name : {"compact", "baseline", "lstm"}) {
        const FlowConfig c = *FlowConfig::named(name);
        CHECK(!c.causal_sequences());
        CHECK(c.frames_per_sample() == fs::kDefaultContextFrames + 1);
        CHECK(c.synthesis_chunkable());
    }
    // the JSON spelling is what the file keeps
    CHECK(FlowConfig::from_json(wen.to_json())->kind() == ConditionerKind::wen2021);
    CHECK(wen.to_json()["conditioner"] == "wen2021");
}

TEST_CASE("FlowModel entry points return errors for bad sizes", "[flow][errors]") {
    auto m = FlowModel::create(*FlowConfig::named("compact"), 1).value();
    const int tau = m.context();
    std::vector<float> x(size_t(tau + 5) * 63, 0.1f), c(size_t(tau + 5) * 3, 0.0f), z(5 * 63), lp(5);
    CHECK(!m.data_init({0, tau + 1, x.data(), c.data()}));          // empty batch
    CHECK(!m.data_init({1, tau, x.data(), c.data()}));              // no predicted frame
    CHECK(!m.data_init({1, tau + 1, nullptr, c.data()}));
    CHECK(!m.initialized());
    CHECK(m.data_init({1, tau + 5, x.data(), c.data()}));
    CHECK(m.initialized());
    const auto short_clip = m.encode(x.data(), c.data(), tau, z.data(), lp.data());
    REQUIRE(!short_clip);
    CHECK(short_clip.error().message.find("more than the context") != std::string::npos);
    CHECK(!m.encode(x.data(), c.data(), tau + 5, nullptr, lp.data()));
    CHECK(m.encode(x.data(), c.data(), tau + 5, z.data(), nullptr));   // log_p is optional
    std::vector<float> out(size_t(tau + 5) * 63);
    CHECK(!m.synthesize(z.data(), -1, x.data(), c.data(), out.data()));
    CHECK(!m.synthesize(z.data(), 5, nullptr, c.data(), out.data()));
    CHECK(m.synthesize(z.data(), 5, x.data(), c.data(), out.data()));
    // T = 0: the output is the initial poses
    std::vector<float> init(out.begin(), out.begin() + tau * 63), out0(size_t(tau) * 63, -1.0f);
    CHECK(m.synthesize(nullptr, 0, init.data(), c.data(), out0.data()));
    CHECK(out0 == init);
}

TEST_CASE("the context is the configuration's: in the JSON, absent means 10, 1..120 frames", "[flow][config][context]") {
    const nlohmann::json j = FlowConfig::named("compact")->to_json();
    CHECK(j.at("context") == fs::kDefaultContextFrames);
    for (const char* name : {"compact", "wen2021", "baseline", "lstm"}) CHECK(FlowConfig::named(name)->context == 10);
    // a file without the key (older models) reads as the default
    nlohmann::json old = j;
    old.erase("context");
    CHECK(FlowConfig::from_json(old)->to_json() == j);
    // round trip of another context
    const FlowConfig c20 = FlowConfig::named("compact")->with_context(20).value();
    CHECK(c20.context == 20);
    CHECK(c20.to_json().at("context") == 20);
    auto back = FlowConfig::from_json(c20.to_json());
    REQUIRE(back.ok());
    CHECK(back->context == 20);
    CHECK(back->to_json() == c20.to_json());
    // range
    for (int bad : {0, -3, fs::kMaxContextFrames + 1}) {
        auto e = FlowConfig::from_json({{"conditioner", "compact"}, {"context", bad}});
        REQUIRE_FALSE(e.ok());
        CHECK(e.error().message.find("'context' out of range") != std::string::npos);
    }
    CHECK(FlowConfig::from_json({{"context", fs::kMaxContextFrames}})->context == fs::kMaxContextFrames);
    CHECK(FlowConfig::from_json({{"context", 1}})->context == 1);
    CHECK_FALSE(FlowConfig::from_json({{"context", "ten"}}).ok());
    CHECK_FALSE(FlowConfig::from_json({{"context", 2.5}}).ok());
    CHECK_FALSE(FlowConfig::named("compact")->with_context(0).ok());
    CHECK_FALSE(FlowConfig::named("lstm")->with_context(fs::kMaxContextFrames + 1).ok());
}

TEST_CASE("train_frames follows the context unless given, and must exceed it", "[flow][config][context]") {
    // without train_frames: the named configuration's predicted frames per sample
    const FlowConfig c = *FlowConfig::from_json({{"conditioner", "compact"}, {"context", 20}});
    CHECK(c.train_frames == 21);
    CHECK(c.frames_per_sample() == 21);
    const FlowConfig w = *FlowConfig::from_json({{"conditioner", "wen2021"}, {"context", 20}});
    CHECK(w.train_frames == 42);   // 22 predicted frames, as at context 10
    CHECK(w.frames_per_sample() == 42);
    CHECK(FlowConfig::named("wen2021")->with_context(4)->train_frames == 26);
    CHECK(FlowConfig::named("baseline")->with_context(60)->frames_per_sample() == 61);
    // given: kept, and checked
    CHECK(FlowConfig::from_json({{"conditioner", "wen2021"}, {"context", 20}, {"train_frames", 25}})->train_frames == 25);
    auto e = FlowConfig::from_json({{"conditioner", "compact"}, {"context", 20}, {"train_frames", 11}});
    REQUIRE_FALSE(e.ok());
    CHECK(e.error().message.find("train_frames (11) must exceed the context (20)") != std::string::npos);
    CHECK_FALSE(FlowConfig::from_json({{"conditioner", "wen2021"}, {"context", 32}, {"train_frames", 32}}).ok());
}

TEST_CASE("wen2021's d_model follows from the context", "[flow][config][context]") {
    CHECK(wen2021_width(10) == 694);
    CHECK(cond_width(10) == 663);
    CHECK(FlowConfig::named("wen2021")->d_model == 694);
    // 31 + 63 tau + 3 (tau + 1)
    for (int tau : {1, 4, 17, 60}) {
        const FlowConfig w = FlowConfig::named("wen2021")->with_context(tau).value();
        CHECK(w.d_model == 31 + 63 * tau + 3 * (tau + 1));
        CHECK(FlowConfig::from_json({{"conditioner", "wen2021"}, {"context", tau}})->d_model == w.d_model);
        // the other fields stay the named configuration's
        CHECK(w.window == 22);
        CHECK(w.batch == 100);
        CHECK(w.heads == 2);
    }
    // a JSON that states it: the right value (older files write 694), else an error naming both
    CHECK(FlowConfig::from_json({{"conditioner", "wen2021"}, {"d_model", 694}}).ok());
    CHECK(FlowConfig::from_json({{"conditioner", "wen2021"}, {"context", 4}, {"d_model", 298}}).ok());
    auto e = FlowConfig::from_json({{"conditioner", "wen2021"}, {"context", 4}, {"d_model", 694}});
    REQUIRE_FALSE(e.ok());
    CHECK(e.error().message.find("wen2021's d_model is") != std::string::npos);
    CHECK(e.error().message.find("= 298 at context 4, not 694") != std::string::npos);
    CHECK_FALSE(FlowConfig::from_json({{"conditioner", "wen2021"}, {"d_model", 64}}).ok());
    // heads must divide it: 694 = 2 x 347, 1156 (context 17) = 4 x 289
    auto h = FlowConfig::from_json({{"conditioner", "wen2021"}, {"heads", 4}});
    REQUIRE_FALSE(h.ok());
    CHECK(h.error().message.find("heads dividing d_model 694") != std::string::npos);
    CHECK(FlowConfig::from_json({{"conditioner", "wen2021"}, {"context", 17}, {"heads", 4}})->d_model == 1156);
    CHECK_FALSE(FlowConfig::from_json({{"conditioner", "wen2021"}, {"context", 17}, {"heads", 3}}).ok());
    // the model's shapes follow: one coupling's first layer is d_model x d_model
    auto m = FlowModel::create(*FlowConfig::from_json({{"conditioner", "wen2021"}, {"context", 4}, {"steps", 1},
                                                       {"layers", 1}, {"d_ff", 8}}),
                               0);
    REQUIRE(m.ok());
    CHECK(m->context() == 4);
    CHECK(m->find("steps.0.coupling.T.encoder.layers.0.self_attn.out_proj.weight")->shape == std::vector<int64_t>{298, 298});
}

TEST_CASE("every conditioner's shapes follow the context", "[flow][config][context]") {
    const int tau = 17;
    auto shape = [&](const std::string& name, const std::string& param) {
        FlowConfig c = FlowConfig::named(name)->with_context(tau).value();
        c.steps = 1;
        auto m = FlowModel::create(c, 0);
        REQUIRE(m.ok());
        CHECK(m->context() == tau);
        const Parameter* p = m->find("steps.0.coupling.T." + param);
        REQUIRE(p != nullptr);
        return p->shape;
    };
    CHECK(shape("compact", "pos") == std::vector<int64_t>{tau + 1, 64});
    CHECK(shape("baseline", "mlp.0.weight") == std::vector<int64_t>{512, 31 + 63 * tau + 3 * (tau + 1)});
    // lstm: the LSTM's weights do not depend on the number of steps it runs
    CHECK(shape("lstm", "lstm.weight_ih") == std::vector<int64_t>{4 * 128, 66});
}

TEST_CASE("wen2021 positions: trained at every position by default, wen2021 only, at least one window", "[flow][config]") {
    CHECK(FlowConfig::named("wen2021")->positions == 4096);
    for (const char* n : {"compact", "baseline", "lstm"}) CHECK(FlowConfig::named(n)->positions == 0);
    nlohmann::json j = FlowConfig::named("wen2021")->to_json();
    j["positions"] = 64;
    auto r = FlowConfig::from_json(j);
    REQUIRE(r.ok());
    CHECK(r->positions == 64);
    CHECK(FlowConfig::from_json(r->to_json())->positions == 64);
    j["positions"] = 0;   // the reference's: every window at 0
    CHECK(FlowConfig::from_json(j).ok());
    j["positions"] = 21;   // fewer than the 22 predicted frames of a window
    auto small = FlowConfig::from_json(j);
    REQUIRE_FALSE(small.ok());
    CHECK(small.error().message.find("at least the predicted frames") != std::string::npos);
    j["positions"] = -1;
    CHECK_FALSE(FlowConfig::from_json(j).ok());
    auto compact = FlowConfig::from_json({{"conditioner", "compact"}, {"positions", 64}});
    REQUIRE_FALSE(compact.ok());
    CHECK(compact.error().message.find("wen2021 only") != std::string::npos);
    // A file written before the key existed loads with the default.
    j.erase("positions");
    CHECK(FlowConfig::from_json(j)->positions == 4096);
}
