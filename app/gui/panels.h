// The editor's ImGui panels, each a function of AppState laid out at a fixed place
// (Dear ImGui 1.86 without docking: positions come from the window size each frame).
#pragma once

#include "app/gui/app_state.h"

#include <imgui.h>

namespace fs::gui {

// Returns the height of the bar in pixels.
float draw_main_menu(AppState& app, bool& reset_cameras);
void draw_clip_panel(AppState& app, const ImVec2& pos, const ImVec2& size);
void draw_timeline(AppState& app, const ImVec2& pos, const ImVec2& size);
// Pops the oldest pending error into a modal; call after the other panels.
void draw_error_modal(AppState& app);
// One row of a two-column info table (label, formatted value wrapped); inside BeginTable.
void row(const char* label, const char* fmt, ...) IM_FMTARGS(2);
// Space toggles play, Left/Right step, Home/End jump (when no text field has focus).
void handle_shortcuts(AppState& app);

}  // namespace fs::gui
