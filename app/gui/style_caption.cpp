#include "app/gui/style_caption.h"

#include <algorithm>
#include <cmath>

namespace fs::gui {

namespace {
std::string percent(float w) { return std::to_string(static_cast<int>(std::lround(100.0f * std::clamp(w, 0.0f, 1.0f)))) + "%"; }
}  // namespace

std::string style_caption(const StyleMix& mix) {
    std::string out;
    const size_t n = std::min(mix.map_names.size(), mix.map_weights.size());
    if (n > 0) {
        out = "style map: ";
        const size_t named = std::min<size_t>(n, 2);
        for (size_t i = 0; i < named; ++i) out += (i ? ", " : "") + mix.map_names[i] + " " + percent(mix.map_weights[i]);
        if (n > named) out += " + " + std::to_string(n - named) + " more";
    }
    if (!mix.blend_name.empty() && mix.blend_weight > 0.0f) {
        if (!out.empty()) out += "; ";
        out += "blend: " + percent(1.0f - mix.blend_weight) + (n > 0 ? " map, " : " this, ") + percent(mix.blend_weight) + " " +
               mix.blend_name;
    }
    return out;
}

}  // namespace fs::gui
