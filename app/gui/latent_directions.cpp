#include "app/gui/latent_directions.h"

#include "core/style/style_code.h"

#include <algorithm>
#include <cmath>

namespace fs::gui {

style::LatentEdit sliders_to_edit(const analysis::Pca& pca, const std::array<float, kLatentSliders>& sliders) {
    style::LatentEdit edit;
    constexpr int half = style::kStyleCodeDim / 2;
    if (pca.dim != style::kStyleCodeDim || pca.mean.size() != static_cast<size_t>(pca.dim)) return edit;
    std::vector<double> dc(static_cast<size_t>(pca.dim), 0.0);
    bool any = false;
    for (int k = 0; k < std::min(pca.k, kLatentSliders); ++k) {
        const float s = sliders[static_cast<size_t>(k)];
        if (s == 0.0f) continue;
        any = true;
        const double step = static_cast<double>(s) * std::sqrt(std::max(pca.explained_variance[static_cast<size_t>(k)], 0.0));
        for (int d = 0; d < pca.dim; ++d) dc[static_cast<size_t>(d)] += step * pca.components[static_cast<size_t>(k * pca.dim + d)];
    }
    if (!any) return edit;
    edit.offset.resize(half);
    edit.scale.resize(half);
    for (int d = 0; d < half; ++d) {
        edit.offset[static_cast<size_t>(d)] = static_cast<float>(dc[static_cast<size_t>(d)]);
        const double sbar = std::max(static_cast<double>(pca.mean[static_cast<size_t>(half + d)]), 1e-3);
        edit.scale[static_cast<size_t>(d)] = static_cast<float>(std::clamp((sbar + dc[static_cast<size_t>(half + d)]) / sbar, 0.25, 4.0));
    }
    return edit;
}

}  // namespace fs::gui
