// style_caption: what the Style viewport says drives synthesis.
#include "app/gui/style_caption.h"

#include <catch2/catch.hpp>

using fs::gui::StyleMix;
using fs::gui::style_caption;

TEST_CASE("the Style clip alone needs no caption", "[gui][caption]") {
    CHECK(style_caption(StyleMix{}).empty());
    StyleMix zero;
    zero.blend_name = "active_001";
    zero.blend_weight = 0.0f;   // chosen but at weight 0: not used
    CHECK(style_caption(zero).empty());
}

TEST_CASE("a blend names both shares", "[gui][caption]") {
    StyleMix m;
    m.blend_name = "active_001";
    m.blend_weight = 0.3f;
    CHECK(style_caption(m) == "blend: 70% this, 30% active_001");
}

TEST_CASE("the map names its two heaviest clips and counts the rest", "[gui][caption]") {
    StyleMix m;
    m.map_names = {"elderly_001", "exhausted_001", "normal_001"};
    m.map_weights = {0.62f, 0.31f, 0.07f};
    CHECK(style_caption(m) == "style map: elderly_001 62%, exhausted_001 31% + 1 more");
    m.blend_name = "active_001";
    m.blend_weight = 0.25f;
    CHECK(style_caption(m) == "style map: elderly_001 62%, exhausted_001 31% + 1 more; blend: 75% map, 25% active_001");
    StyleMix one;
    one.map_names = {"elderly_001"};
    one.map_weights = {1.0f};
    CHECK(style_caption(one) == "style map: elderly_001 100%");
}
