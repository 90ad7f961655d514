// The Style viewport's caption when the style that drives synthesis is more than its clip:
// the style map's kernel blend of library clips, a blend with a second clip, or both.
// The viewport shows one skeleton; this line says what the Result was actually given.
#pragma once

#include <string>
#include <vector>

namespace fs::gui {

struct StyleMix {
    std::vector<std::string> map_names;   // the map's clips by decreasing weight (empty: map not used)
    std::vector<float> map_weights;       // same length, summing to 1
    std::string blend_name;               // the second clip (empty: none)
    float blend_weight = 0.0f;            // its weight in [0, 1]
};

// "" when the Style clip alone drives synthesis; else e.g.
// "style map: elderly_001 62%, exhausted_001 31% + 1 more" or
// "blend: 70% this, 30% active_001", joined by "; " when both apply. At most two map
// clips are named; percentages are rounded.
std::string style_caption(const StyleMix& mix);

}  // namespace fs::gui
