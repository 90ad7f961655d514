// The editor's side of settings.h: read at start-up (a corrupt file is reported on stderr
// and in the error modal, then ignored), applied to AppState, collected and written on exit.
#pragma once

#include "app/gui/settings.h"

#include <string>

namespace fs::gui {

struct AppState;

struct StartupSettings {
    Settings settings;     // the defaults when the file is missing or corrupt
    std::string path;      // settings_path()
    std::string error;     // why the file was ignored; empty when it was read (or absent)
};

StartupSettings load_startup_settings();
// Into app.settings; a read error into the error modal; with `open_browser` the Browse
// tab goes back to the saved folder (when it still exists).
void apply_settings(AppState& app, const StartupSettings& startup, bool open_browser);
// A file opened successfully, to the front of the recent list (as an absolute path).
void remember_clip(AppState& app, const std::string& path);
void remember_model(AppState& app, const std::string& path);
// A folder added to the library, kept (absolute, once) so the next start adds it again.
void remember_library_folder(AppState& app, const std::string& folder);
// The window size and the browser's folder into app.settings, then written atomically.
// A file that was corrupt at start is kept as <path>.corrupt before it is replaced.
Status save_settings(AppState& app, int window_width, int window_height);

}  // namespace fs::gui
