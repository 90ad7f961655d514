#include "app/gui/clip_labels.h"

#include <catch2/catch.hpp>

using fs::gui::parse_clip_labels;

TEST_CASE("Bandai file names give style and content", "[gui][labels]") {
    auto a = parse_clip_labels("dataset-2_walk_elderly_001.bvh");
    CHECK(a.style == "elderly");
    CHECK(a.content == "walk");
    auto b = parse_clip_labels("/data/bandai/dataset-2/dataset-2_walk-turn-left_feminine_024.BVH");
    CHECK(b.style == "feminine");
    CHECK(b.content == "walk-turn-left");
    auto c = parse_clip_labels("dataset-1_dance-long_happy_003");
    CHECK(c.style == "happy");
    CHECK(c.content == "dance-long");
    CHECK(c.labelled());
    auto d = parse_clip_labels("dataset-1_walk-back_not-confident_001.bvh");
    CHECK(d.style == "not-confident");
    CHECK(d.content == "walk-back");
}

TEST_CASE("other names are unlabelled", "[gui][labels]") {
    for (const char* name : {"cmu21_walk.bvh", "walk.bvh", "", "dataset-2_walk_elderly.bvh", "dataset-x_walk_elderly_001.bvh",
                             "dataset-2_walk_Elderly_001.bvh", "dataset-2_walk_elderly_00a.bvh", "dataset-2__elderly_001.bvh",
                             "dataset-2_-walk_elderly_001.bvh", "dataset-2_walk_old-_001.bvh", "dataset-2_walk--turn_old_001.bvh", "dataset-2_walk_elderly_001_extra.bvh", "dataset-_walk_elderly_001.bvh"}) {
        INFO(name);
        auto l = parse_clip_labels(name);
        CHECK_FALSE(l.labelled());
        CHECK(l.content.empty());
    }
}
