// The latent panel's sliders as a latent edit (core/style/style_transfer.h, LatentEdit).
//
// The sliders move along the principal directions u_k of the library's style codes
// (core/analysis/pca.h; a code is 63 latent means then 63 latent spreads,
// core/style/style_code.h). Slider k at s_k standard deviations asks for the code change
//   dc = sum_k s_k sqrt(explained_variance_k) u_k        (126 numbers)
// which the edit z'_d = temperature * scale_d * z_d + offset_d delivers per latent
// dimension d as:
//   offset_d = dc_d                                     (moves the latents' mean)
//   scale_d  = clamp((sbar_d + dc_{63+d}) / sbar_d, 0.25, 4)   (stretches their spread)
// where sbar_d = pca.mean[63 + d] is the library's mean spread. The code's latents are the
// neutral-context ones and synthesis uses the style's own-context latents, so this moves
// the style in the library's directions of variation rather than hitting a code exactly;
// scale also scales the mean by the same factor (small: the means are near 0).
#pragma once

#include "app/gui/choices.h"
#include "core/analysis/pca.h"
#include "core/style/style_transfer.h"

#include <array>

namespace fs::gui {

constexpr float kSliderRange = 3.0f;   // sliders run over [-3, 3] standard deviations

// An identity edit (empty offset and scale) when every slider is 0 or the PCA is not of
// style codes (dim != 126); sliders beyond pca.k are ignored.
style::LatentEdit sliders_to_edit(const analysis::Pca& pca, const std::array<float, kLatentSliders>& sliders);

}  // namespace fs::gui
