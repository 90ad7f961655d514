#include "core/eval/transfer_eval.h"

#include "style/style_util.h"

#include <catch2/catch.hpp>

#include <atomic>
#include <cmath>

namespace {

// Six labeled clips (names only matter for the labels): walk/run x normal/elderly/exhausted,
// from the three shipped clips, 60 frames each.
std::vector<fs::eval::EvalClip> clips_for(const style_test::Fixture& fx) {
    std::vector<fs::eval::EvalClip> out;
    const char* files[3] = {"dataset-2_walk_normal_001.bvh", "dataset-2_walk_elderly_001.bvh", "dataset-2_walk_exhausted_001.bvh"};
    const char* styles[3] = {"normal", "elderly", "exhausted"};
    for (const char* content : {"walk", "run"})
        for (int s = 0; s < 3; ++s) {
            // The "run" copies start later in the clip: a different motion, same style.
            fs::CanonicalMotion m = style_test::load_canonical(files[s]);
            const int start = std::string(content) == "run" ? 60 : 0;
            const fs::CanonicalMotion cut = style_test::segment_of(m, start, 60);
            const std::string path = std::string("/nowhere/dataset-2_") + content + "_" + styles[s] + "_001.bvh";
            auto c = fs::eval::prepare_clip(fx.model, fx.stats, path, cut);
            REQUIRE(c.ok());
            out.push_back(std::move(c).value());
        }
    return out;
}

}  // namespace

TEST_CASE("evaluate_pairs scores the flow and the baselines on the same pairs", "[eval][pairs]") {
    const style_test::Fixture fx = style_test::make_fixture();
    const auto clips = clips_for(fx);
    REQUIRE(clips[0].label.style == "normal");
    REQUIRE(clips[4].label.content == "run");
    CHECK(std::isfinite(clips[0].nll));
    std::vector<int> judge_clips = {0, 1, 2, 3, 4, 5};
    // (walk normal, walk elderly): same content; (walk normal, run exhausted): across.
    const std::vector<fs::eval::EvalPair> pairs = {{0, 1}, {0, 5}};
    const fs::style::PosturePrior prior = style_test::bundled_posture_prior();
    fs::eval::EvalOptions opt;
    opt.leave_pair_out = false;
    CHECK_FALSE(fs::eval::evaluate_pairs(fx.model, fx.stats, clips, judge_clips, pairs, opt).ok());   // no prior
    opt.posture_prior = &prior;
    int calls = 0;
    opt.progress = [&](int done, int total) { calls = done; CHECK(total == 2); };
    auto r = fs::eval::evaluate_pairs(fx.model, fx.stats, clips, judge_clips, pairs, opt);
    REQUIRE(r.ok());
    REQUIRE(r->size() == 2);
    CHECK(calls == 2);
    CHECK((*r)[0].same_content);
    CHECK_FALSE((*r)[1].same_content);
    for (const auto& p : *r) {
        const auto& content = p.methods[fs::eval::kContent];
        const auto& style = p.methods[fs::eval::kStyle];
        // Judges trained on these very clips recognise them.
        CHECK(content.content_ok);
        CHECK(content.content_judged == clips[static_cast<size_t>(p.pair.content)].label.content);
        CHECK(style.style_ok);
        CHECK(content.sliding == clips[static_cast<size_t>(p.pair.content)].sliding);
        for (const auto& m : p.methods) {
            CHECK_FALSE(m.failed);
            CHECK(std::isfinite(m.nll));
            CHECK(m.sc >= 0);
            CHECK(m.sc <= 1);
            CHECK(std::isfinite(m.jitter));
        }
    }
    const auto summary = fs::eval::summarize(*r, clips);
    REQUIRE(summary.size() == 3 * fs::eval::kMethods);
    for (const auto& s : summary) {
        CHECK(s.pairs == (s.group == "all" ? 2 : 1));
        if (s.method == "content") {
            CHECK(s.sliding_ratio == Approx(1.0));
            CHECK(s.jitter_ratio == Approx(1.0));
            CHECK(s.content_accuracy == 1.0);
        }
        if (s.method == "style") {
            CHECK(s.sra == 1.0);
            CHECK(s.content_accuracy == (s.group == "same" ? 1.0 : s.group == "across" ? 0.0 : 0.5));
        }
    }
    // Leaving the pair out keeps two labels of each kind here; a bad index is refused.
    opt.leave_pair_out = true;
    opt.progress = nullptr;
    CHECK(fs::eval::evaluate_pairs(fx.model, fx.stats, clips, judge_clips, {{0, 1}}, opt).ok());
    CHECK_FALSE(fs::eval::evaluate_pairs(fx.model, fx.stats, clips, {0, 9}, pairs, opt).ok());
    CHECK_FALSE(fs::eval::evaluate_pairs(fx.model, fx.stats, clips, judge_clips, {{0, 7}}, opt).ok());
}

TEST_CASE("a transfer that fails is a failed output, a cancel is an error", "[eval][pairs]") {
    const style_test::Fixture fx = style_test::make_fixture();
    const auto clips = clips_for(fx);
    const std::vector<int> judge_clips = {0, 1, 2, 3, 4, 5};
    const std::vector<fs::eval::EvalPair> pairs = {{0, 1}, {0, 5}};
    const fs::style::PosturePrior prior = style_test::bundled_posture_prior();
    fs::eval::EvalOptions opt;
    opt.posture_prior = &prior;
    opt.leave_pair_out = false;
    // A latent offset of the wrong width makes every flow synthesis fail.
    opt.transfer.edit.offset.assign(5, 0.0f);
    auto r = fs::eval::evaluate_pairs(fx.model, fx.stats, clips, judge_clips, pairs, opt);
    REQUIRE(r.ok());
    for (const auto& p : *r) {
        const auto& flow = p.methods[fs::eval::kFlow];
        CHECK(p.methods[fs::eval::kFlowAnalogy].failed);   // built on the flow's output
        CHECK_FALSE(p.methods[fs::eval::kMatchAnalogy].failed);
        CHECK(flow.failed);
        CHECK_FALSE(flow.style_ok);
        CHECK_FALSE(flow.content_ok);
        CHECK(flow.failure.find("/nowhere/dataset-2_walk_normal_001.bvh") != std::string::npos);
        CHECK(flow.failure.find("63 values") != std::string::npos);
        CHECK_FALSE(p.methods[fs::eval::kContent].failed);
    }
    for (const auto& s : fs::eval::summarize(*r, clips)) {
        if (s.method == "flow" || s.method == "flow_analogy") {
            CHECK(s.failed == s.pairs);
            CHECK(s.sra == 0.0);
            CHECK(s.sliding == 0.0);   // no output to measure
        } else {
            CHECK(s.failed == 0);
        }
    }
    // Cancelling is not a failure of the method: the evaluation stops.
    opt.transfer.edit.offset.clear();
    std::atomic<bool> cancel{true};
    opt.transfer.cancel = &cancel;
    auto stopped = fs::eval::evaluate_pairs(fx.model, fx.stats, clips, judge_clips, pairs, opt);
    REQUIRE_FALSE(stopped.ok());
    CHECK(stopped.error().cancelled());
}

TEST_CASE("prepare_judge_clip gives the judges what prepare_clip gives them, and nothing the model computes", "[eval][pairs]") {
    const style_test::Fixture fx = style_test::make_fixture();
    const fs::CanonicalMotion cut = style_test::segment_of(style_test::load_canonical("dataset-2_walk_elderly_001.bvh"), 0, 60);
    const std::string path = "/nowhere/dataset-2_run_elderly_007.bvh";
    auto full = fs::eval::prepare_clip(fx.model, fx.stats, path, cut);
    auto judge = fs::eval::prepare_judge_clip(path, cut);
    REQUIRE(full.ok());
    REQUIRE(judge.ok());
    CHECK(judge->path == path);
    CHECK(judge->label.style == "elderly");
    CHECK(judge->label.content == "run");
    CHECK(judge->statistics == full->statistics);
    CHECK(judge->poses == full->poses);
    CHECK(judge->motion.num_frames == 60);
    CHECK(judge->nll == 0);
    CHECK(judge->sliding == 0);
    CHECK(judge->jitter == 0);
    CHECK(full->nll != 0);
}
