// The Latent panel: sliders along the top principal directions of the library's codes
// (each labelled with the share of variance it explains; latent_directions.h says how a
// slider becomes a latent edit), style strength, temperature, the latent mode, the seed
// with "Another take", and a blend with a second style clip. Every change is applied at
// once (the result resynthesizes on the worker while dragging) and committed to the undo
// history on release.
#pragma once

#include "app/gui/app_state.h"

#include <imgui.h>

namespace fs::gui {

void draw_latent_panel(AppState& app, const ImVec2& pos, const ImVec2& size);

}  // namespace fs::gui
