// Export: Ctrl+E (or File > Export result...) opens a save dialog on the export folder
// with the result's default name; choosing an existing file asks before replacing it
// (file_dialog.h). The write is AppState::export_result: atomic, on the content clip's
// own rig (core/style/rig_export.h) unless the canonical export is ticked; the Clips
// panel and the viewport note say where it went. Scripts call export_result directly.
#pragma once

#include "app/gui/file_dialog.h"

namespace fs::gui {

struct AppState;

struct ExportDialog {
    FileDialog dialog;       // where to write
    FileDialog rig_dialog;   // which character's BVH to write onto
};

// Opens the dialog when there is a result to export; otherwise sets the export status
// to why not.
void open_export_dialog(AppState& app);
// Picks the BVH of the character to export onto (AppState::export_rig_edit).
void open_export_rig_dialog(AppState& app);
// Every frame, after the panels.
void draw_export_dialog(AppState& app);

}  // namespace fs::gui
