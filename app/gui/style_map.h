// The style map's geometry and its interpolation, without drawing (style_map_panel.h draws).
//
// Positions: t-SNE output (core/analysis/tsne.h) in arbitrary units, normalised here into
// [0, 1]^2 over the map's extent (x right, y down on screen), the same scale on both axes
// (a square map keeps t-SNE's distances), centred, with a margin so points are not on the
// border. The script's `map X Y` and the Choices' map cursor use these coordinates.
//
// Scrubbing: a cursor at c gets weights from a Gaussian kernel in map space,
//   w_i = exp(-|p_i - c|^2 / (2 h^2)),
// over the max_clips nearest points, normalised to sum 1. The style that drives synthesis
// is then the blend of those clips' encodings with these weights (style::blend_styles):
// near a clip it is that clip, between two it moves continuously from one to the other,
// and the result follows the cursor. The same weights interpolate the clips' codes
// (interpolate_codes), which places the cursor's style in the code space (the latent
// panel's PCA scores).
#pragma once

#include <vector>

namespace fs::gui {

// y: n x 2 row-major map units -> n x 2 in [margin, 1 - margin]^2 (a single point or
// coincident points land at the centre). Empty for n = 0.
std::vector<float> normalise_map(const std::vector<float>& y, float margin = 0.06f);

struct MapWeights {
    std::vector<int> index;      // points, by decreasing weight
    std::vector<float> weight;   // summing to 1
};

// The kernel weights above for the cursor (x, y) over the points xy (n x 2, [0, 1]).
// bandwidth h > 0 in map units; weights below 1% of the largest are dropped. When every
// point is so far that all weights underflow, the nearest point gets weight 1. Empty when
// there are no points.
MapWeights kernel_weights(const std::vector<float>& xy, float x, float y, float bandwidth, int max_clips = 4);

// A bandwidth for n points: about the typical spacing of n points spread over the map
// (0.5 / sqrt(n)), at least 0.03 and at most 0.2.
float default_bandwidth(int n);

// The weighted sum of the selected rows of codes (n x dim).
std::vector<float> interpolate_codes(const std::vector<float>& codes, int dim, const MapWeights& w);

}  // namespace fs::gui
