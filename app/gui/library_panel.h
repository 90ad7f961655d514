// The Library panel: every library clip with its style and content labels and its rig, a
// text filter, the embedding progress, and one-click Style / Content buttons per clip.
// Drawn inside the left panel's "Library" tab.
#pragma once

#include "app/gui/app_state.h"

namespace fs::gui {

void draw_library_panel(AppState& app);
// File > Add folder's popup (a path field); call once per frame after the menu bar.
void draw_add_folder_popup(AppState& app);
// Adds a folder to the library, the error (if any) to the error modal.
void add_library_folder(AppState& app, const std::string& folder);

}  // namespace fs::gui
