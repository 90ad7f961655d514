// panel_regions: the draw lists' grouping into disjoint regions that the panel cache
// copies or draws.
#include "app/gui/panel_regions.h"

#include <catch2/catch.hpp>

using fs::gui::group_regions;
using fs::gui::ListFacts;
using fs::gui::PixelRect;

namespace {

ListFacts list(int x0, int y0, int x1, int y1, uint64_t hash = 1, bool callback = false) {
    return ListFacts{PixelRect{x0, y0, x1, y1}, hash, callback};
}

}  // namespace

TEST_CASE("rectangles: overlap needs a shared pixel, add makes the bounding box", "[gui][panel_cache]") {
    const PixelRect a{0, 0, 10, 10};
    CHECK(a.overlaps(PixelRect{9, 9, 20, 20}));
    CHECK_FALSE(a.overlaps(PixelRect{10, 0, 20, 10}));   // touching edges share no pixel
    CHECK_FALSE(a.overlaps(PixelRect{}));
    CHECK(PixelRect{5, 5, 5, 9}.empty());
    PixelRect b;
    b.add(a);
    CHECK(b == a);
    b.add(PixelRect{20, -5, 30, 2});
    CHECK(b == PixelRect{0, -5, 30, 10});
    b.add(PixelRect{});
    CHECK(b == PixelRect{0, -5, 30, 10});
}

TEST_CASE("side by side panels are regions of their own, in draw order", "[gui][panel_cache]") {
    const auto r = group_regions({list(0, 0, 100, 800), list(100, 0, 400, 800, 2, true), list(400, 0, 500, 800)});
    REQUIRE(r.size() == 3);
    CHECK(r[0].lists == std::vector<int>{0});
    CHECK(r[0].cacheable);
    CHECK_FALSE(r[1].cacheable);   // the 3D viewport's callback
    CHECK(r[2].lists == std::vector<int>{2});
    CHECK(r[2].rect == PixelRect{400, 0, 500, 800});
}

TEST_CASE("overlaps join regions, also through a merged bounding box", "[gui][panel_cache]") {
    // 0 and 2 overlap; their bounding box then covers 1, which touches neither directly.
    const auto r = group_regions({list(0, 0, 10, 10), list(12, 12, 14, 14), list(9, 9, 20, 20), list(30, 30, 40, 40)});
    REQUIRE(r.size() == 2);
    CHECK(r[0].lists == std::vector<int>{0, 1, 2});
    CHECK(r[0].rect == PixelRect{0, 0, 20, 20});
    CHECK(r[1].lists == std::vector<int>{3});
    // A popup with a callback-free list over a viewport makes the joint region uncacheable.
    const auto v = group_regions({list(0, 0, 100, 100, 1, true), list(50, 50, 60, 60)});
    REQUIRE(v.size() == 1);
    CHECK_FALSE(v[0].cacheable);
}

TEST_CASE("lists that draw nothing are in no region", "[gui][panel_cache]") {
    const auto r = group_regions({list(0, 0, 0, 10), list(5, 5, 6, 6)});
    REQUIRE(r.size() == 1);
    CHECK(r[0].lists == std::vector<int>{1});
    CHECK(group_regions({}).empty());
}

TEST_CASE("a region's hash changes with any list's content, its order and the rectangle", "[gui][panel_cache]") {
    const auto base = group_regions({list(0, 0, 10, 10, 7), list(5, 5, 20, 20, 8)});
    REQUIRE(base.size() == 1);
    CHECK(group_regions({list(0, 0, 10, 10, 7), list(5, 5, 20, 20, 8)})[0].hash == base[0].hash);
    CHECK(group_regions({list(0, 0, 10, 10, 7), list(5, 5, 20, 20, 9)})[0].hash != base[0].hash);
    CHECK(group_regions({list(0, 0, 10, 10, 8), list(5, 5, 20, 20, 7)})[0].hash != base[0].hash);
    CHECK(group_regions({list(0, 0, 10, 10, 7), list(5, 5, 21, 20, 8)})[0].hash != base[0].hash);
}
