// Settings: what the editor remembers between runs: recent files, library folders, the
// file browser's folder, the window size and the panel sizes. One small JSON file,
// $XDG_CONFIG_HOME/flowstyle/settings.json (else ~/.config/flowstyle/settings.json),
// written atomically (core/common/atomic_file.h) on exit.
//
// Reading never fails the app: a missing file gives the defaults; a corrupt one (not
// JSON, wrong types) is an Error naming the file and line, which the caller reports
// before going on with the defaults. Unknown keys are ignored; a key of the wrong type
// is an error (a hand-edited file should say what is wrong, not be half read).
// No GL or ImGui here: the logic is unit-tested (tests/gui/settings_test.cpp).
#pragma once

#include "core/common/error.h"

#include <string>
#include <vector>

namespace fs::gui {

constexpr int kSettingsVersion = 1;
constexpr size_t kMaxRecent = 10;

struct Settings {
    std::vector<std::string> recent_clips;      // newest first, at most kMaxRecent
    std::vector<std::string> recent_models;     // newest first, at most kMaxRecent
    std::vector<std::string> library_folders;   // folders the user added to the library
    std::string browser_folder;                 // the Browse tab's folder; empty = the sample clips
    int window_width = 0, window_height = 0;    // screen pixels; 0 = not saved (use the default)
    float panel_width = 0;                      // the left panel, pixels; 0 = from the window width
    float timeline_height = 0;                  // pixels; 0 = the default
};

// Where the file lives: $XDG_CONFIG_HOME/flowstyle/settings.json when XDG_CONFIG_HOME is
// set and absolute, else $HOME/.config/flowstyle/settings.json; empty when neither is known.
std::string settings_path();

std::string settings_to_json(const Settings& s);
// `path` names the source in errors; parse errors carry its line and column.
Result<Settings> settings_from_json(const std::string& text, const std::string& path);

// Missing file: the defaults. Unreadable or corrupt: an Error (the caller reports it).
Result<Settings> read_settings(const std::string& path);
// Creates the folder when needed; atomic.
Status write_settings(const std::string& path, const Settings& s);

// Moves `item` to the front of `list` (removing an older copy), keeping at most `max`.
void add_recent(std::vector<std::string>& list, const std::string& item, size_t max = kMaxRecent);

}  // namespace fs::gui
