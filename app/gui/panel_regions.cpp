#include "app/gui/panel_regions.h"

#include "core/flow/model_file.h"

#include <algorithm>
#include <string_view>

namespace fs::gui {

void PixelRect::add(const PixelRect& o) {
    if (o.empty()) return;
    if (empty()) {
        *this = o;
        return;
    }
    x0 = std::min(x0, o.x0);
    y0 = std::min(y0, o.y0);
    x1 = std::max(x1, o.x1);
    y1 = std::max(y1, o.y1);
}

std::vector<Region> group_regions(const std::vector<ListFacts>& lists) {
    std::vector<Region> regions;
    for (int i = 0; i < static_cast<int>(lists.size()); ++i) {
        if (lists[static_cast<size_t>(i)].rect.empty()) continue;
        Region r;
        r.rect = lists[static_cast<size_t>(i)].rect;
        r.lists = {i};
        regions.push_back(std::move(r));
    }
    // Merge until no two bounding boxes overlap (a merged box can reach a third region).
    // A frame has tens of lists: the quadratic passes cost nothing.
    for (bool merged = true; merged;) {
        merged = false;
        for (size_t a = 0; a < regions.size() && !merged; ++a) {
            for (size_t b = a + 1; b < regions.size(); ++b) {
                if (!regions[a].rect.overlaps(regions[b].rect)) continue;
                regions[a].rect.add(regions[b].rect);
                regions[a].lists.insert(regions[a].lists.end(), regions[b].lists.begin(), regions[b].lists.end());
                std::sort(regions[a].lists.begin(), regions[a].lists.end());
                regions.erase(regions.begin() + static_cast<std::ptrdiff_t>(b));
                merged = true;
                break;
            }
        }
    }
    for (Region& r : regions) {
        r.cacheable = true;
        std::vector<uint64_t> words = {static_cast<uint32_t>(r.rect.x0), static_cast<uint32_t>(r.rect.y0),
                                       static_cast<uint32_t>(r.rect.x1), static_cast<uint32_t>(r.rect.y1)};
        for (int i : r.lists) {
            const ListFacts& l = lists[static_cast<size_t>(i)];
            words.push_back(l.hash);
            if (l.callback) r.cacheable = false;
        }
        r.hash = flow::fnv1a64(std::string_view(reinterpret_cast<const char*>(words.data()), words.size() * sizeof(uint64_t)));
    }
    std::sort(regions.begin(), regions.end(), [](const Region& a, const Region& b) { return a.lists.front() < b.lists.front(); });
    return regions;
}

}  // namespace fs::gui
