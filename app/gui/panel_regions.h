// Panel regions: a frame's ImGui draw lists grouped into disjoint pixel rectangles, the
// unit that PanelCache (panel_cache.h) either copies from its last frame or draws again.
// Pure: no GL, no ImGui, so the grouping has unit tests of its own.
#pragma once

#include <cstdint>
#include <vector>

namespace fs::gui {

// [x0, x1) x [y0, y1) in framebuffer pixels (GL's bottom-left origin, though nothing here
// depends on the origin). Empty when x1 <= x0 or y1 <= y0.
struct PixelRect {
    int x0 = 0, y0 = 0, x1 = 0, y1 = 0;
    bool empty() const { return x1 <= x0 || y1 <= y0; }
    bool overlaps(const PixelRect& o) const { return !empty() && !o.empty() && x0 < o.x1 && o.x0 < x1 && y0 < o.y1 && o.y0 < y1; }
    void add(const PixelRect& o);   // grows to the bounding box of both (an empty one adds nothing)
    bool operator==(const PixelRect&) const = default;
};

// What the grouping needs of one draw list, in draw order.
struct ListFacts {
    PixelRect rect;         // every pixel the list can touch (its clip rectangles' union); empty = draws nothing
    uint64_t hash = 0;      // its vertices, indices and commands
    bool callback = false;  // draws through a user callback (the 3D viewports): never the same twice
};

struct Region {
    PixelRect rect;          // the bounding box of its lists' rectangles
    uint64_t hash = 0;       // its rectangle and its lists' hashes, in draw order (FNV-1a 64, model_file.h's)
    bool cacheable = false;  // none of its lists has a callback
    std::vector<int> lists;  // indices into the input, ascending
};

// Lists whose rectangles overlap, directly or through others, or whose regions' bounding
// boxes would overlap, share a region; the regions' rectangles are pairwise disjoint, so
// what one region's pixels show depends on its own lists alone (and the clear colour under
// them). A popup over a panel joins the panel's region; a tooltip over a 3D viewport makes
// that region uncacheable. Lists with an empty rectangle are in no region. Regions come in
// the order of their first list.
std::vector<Region> group_regions(const std::vector<ListFacts>& lists);

}  // namespace fs::gui
