#include "core/eval/style_space_scores.h"

#include "core/analysis/cluster_scores.h"
#include "core/style/style_code.h"
#include "core/style/style_space.h"
#include "style/style_util.h"

#include <catch2/catch.hpp>

#include <cmath>

namespace {

// Two 60-frame cuts of each of three shipped clips, labeled by the clip's style.
std::vector<fs::eval::EvalClip> clips_for(const style_test::Fixture& fx) {
    std::vector<fs::eval::EvalClip> out;
    const char* styles[3] = {"normal", "elderly", "exhausted"};
    for (int s = 0; s < 3; ++s)
        for (int start : {0, 60}) {
            const fs::CanonicalMotion m = style_test::load_canonical(std::string("dataset-2_walk_") + styles[s] + "_001.bvh");
            const fs::CanonicalMotion cut = style_test::segment_of(m, start, 60);
            const std::string path = std::string("/nowhere/dataset-2_walk_") + styles[s] + "_00" + (start ? "2" : "1") + ".bvh";
            auto c = fs::eval::prepare_clip(fx.model, fx.stats, path, cut);
            REQUIRE(c.ok());
            out.push_back(std::move(c).value());
        }
    return out;
}

}  // namespace

TEST_CASE("score_style_space: silhouette and CHI of the style codes and of the statistics, by style", "[eval][space]") {
    const style_test::Fixture fx = style_test::make_fixture();
    const auto clips = clips_for(fx);
    auto s = fs::eval::score_style_space(fx.model, fx.stats, clips);
    REQUIRE(s.ok());
    CHECK(s->clips == 6);
    CHECK(s->styles == 3);
    // the same numbers as scoring embed_clip's codes directly (raw_*) and with root motion
    // taken out over the six (the map's), labels in first-seen order
    std::vector<float> codes;
    std::vector<fs::style::RootMotion> roots;
    for (const auto& c : clips) {
        auto code = fs::style::embed_clip(fx.model, fx.stats, c.motion);
        REQUIRE(code.ok());
        codes.insert(codes.end(), code->begin(), code->end());
        roots.push_back(fs::style::root_motion(c.motion));
    }
    const std::vector<int> labels = {0, 0, 1, 1, 2, 2};
    CHECK(s->raw_silhouette == fs::analysis::silhouette(codes.data(), 6, fs::style::kStyleCodeDim, labels));
    CHECK(s->raw_chi == fs::analysis::calinski_harabasz(codes.data(), 6, fs::style::kStyleCodeDim, labels));
    auto space = fs::style::remove_root_motion(codes, roots);
    REQUIRE(space.ok());
    CHECK(s->silhouette == fs::analysis::silhouette(space->data(), 6, fs::style::kStyleCodeDim, labels));
    CHECK(s->chi == fs::analysis::calinski_harabasz(space->data(), 6, fs::style::kStyleCodeDim, labels));
    CHECK(s->silhouette != s->raw_silhouette);
    CHECK(s->silhouette >= -1);
    CHECK(s->silhouette <= 1);
    CHECK(s->chi > 0);
    CHECK(std::isfinite(s->statistics_silhouette));
    CHECK(s->statistics_chi > 0);
    // relabelling changes the scores: they do read the labels
    auto swapped = clips;
    std::swap(swapped[1].label.style, swapped[2].label.style);
    auto t = fs::eval::score_style_space(fx.model, fx.stats, swapped);
    REQUIRE(t.ok());
    CHECK(t->silhouette != s->silhouette);
}

TEST_CASE("score_style_space refuses one style, one clip per style and unlabeled clips", "[eval][space][errors]") {
    const style_test::Fixture fx = style_test::make_fixture();
    auto clips = clips_for(fx);
    std::vector<fs::eval::EvalClip> one_style(clips.begin(), clips.begin() + 2);
    CHECK_FALSE(fs::eval::score_style_space(fx.model, fx.stats, one_style).ok());
    std::vector<fs::eval::EvalClip> singletons = {clips[0], clips[2], clips[4]};
    CHECK_FALSE(fs::eval::score_style_space(fx.model, fx.stats, singletons).ok());
    // two styles in three clips score, on the codes as they are (too few to take root
    // motion out)
    std::vector<fs::eval::EvalClip> three = {clips[0], clips[1], clips[2]};
    auto few = fs::eval::score_style_space(fx.model, fx.stats, three);
    REQUIRE(few.ok());
    CHECK(few->silhouette == few->raw_silhouette);
    CHECK(few->chi == few->raw_chi);
    clips[3].label = fs::ClipLabel{};
    auto r = fs::eval::score_style_space(fx.model, fx.stats, clips);
    REQUIRE_FALSE(r.ok());
    CHECK(r.error().file == clips[3].path);
}
