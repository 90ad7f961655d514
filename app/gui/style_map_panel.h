// The Style map panel: the t-SNE map of the library's style codes (Library::map()),
// points coloured by style label with a legend. Hover names the clip; a click on a point
// makes its clip the style; dragging scrubs the map cursor (AppState::set_map_cursor,
// committed on release), and the result follows. Marked: the current style (the cursor
// while scrubbing, with lines to the clips it blends; else a ring on the style clip) and
// the content clip's own code (a square).
#pragma once

#include "app/gui/app_state.h"

#include <imgui.h>

namespace fs::gui {

void draw_style_map_panel(AppState& app, const ImVec2& pos, const ImVec2& size);

}  // namespace fs::gui
