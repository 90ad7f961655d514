// Choices: every choice of the animator that changes the Result, as one value. The
// undo history (edit_history.h) stores these; the Result is a function of them (and of
// the model and the library's map), so restoring a Choices restores the result.
#pragma once

#include "core/style/style_adaptation.h"

#include <array>
#include <cstdint>
#include <string>

namespace fs::gui {

constexpr int kLatentSliders = 6;   // principal directions of the library's codes shown as sliders

struct Choices {
    std::string style_path, content_path;   // the clips (empty: none)
    // The style map's cursor, in 0..1 over the map's extent (x right, y down). When
    // map_active, the style driving synthesis is the kernel blend of the library clips near
    // the cursor (style_map.h), not style_path.
    bool map_active = false;
    float map_x = 0.5f, map_y = 0.5f;
    // Latent sliders: standard deviations of the library's codes along each principal
    // direction (latent_directions.h); 0 = no edit.
    std::array<float, kLatentSliders> sliders{};
    float strength = 1.0f;      // 0 = the content's own latents, 1 = the style's (TransferOptions::strength)
    float temperature = style::kRecommendedTemperature;   // LatentEdit::temperature (the measured best)
    // TransferOptions::style_start: 1 = start from the style clip's first poses (the best
    // without adaptation), 0 = from the content's (the best with it).
    float style_start = 0.0f;
    // Adam steps fine-tuning the model on each style clip (core/style/style_adaptation.h;
    // 0 = off): the measured best transfer, as `flowstyle-cli transfer` does by default.
    int adapt_steps = style::kRecommendedAdaptSteps;
    int latents = 0;            // style::LatentSource: 0 sequence, 1 statistics, 2 sampled
    uint64_t seed = 0;          // the sampled mode's draws
    std::string blend_path;     // a second style clip (empty: none)
    float blend_weight = 0.0f;  // its weight in [0, 1]; the first style gets 1 - weight

    bool operator==(const Choices&) const = default;
};

}  // namespace fs::gui
