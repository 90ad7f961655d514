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
        CHECK(c.frames_per_sample() == fs::kContextFrames + 1);
        CHECK(c.synthesis_chunkable());
    }
    // the JSON spelling is what the file keeps
    CHECK(FlowConfig::from_json(wen.to_json())->kind() == ConditionerKind::wen2021);
    CHECK(wen.to_json()["conditioner"] == "wen2021");
}

TEST_CASE("FlowModel entry points return errors for bad sizes", "[flow][errors]") {
    auto m = FlowModel::create(*FlowConfig::named("compact"), 1).value();
    const int tau = fs::kContextFrames;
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

TEST_CASE("the context is the feature layout's: files state it, a config cannot change it", "[flow][config]") {
    const nlohmann::json j = FlowConfig::named("compact")->to_json();
    CHECK(j.at("context") == fs::kContextFrames);
    CHECK(FlowConfig::from_json(j).ok());
    nlohmann::json other = j;
    other["context"] = fs::kContextFrames + 1;
    auto r = FlowConfig::from_json(other);
    REQUIRE_FALSE(r.ok());
    CHECK(r.error().message.find("context must be 10") != std::string::npos);
    other["context"] = "ten";
    CHECK_FALSE(FlowConfig::from_json(other).ok());
    other.erase("context");
    CHECK(FlowConfig::from_json(other).ok());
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
