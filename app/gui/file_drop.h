// What a file dropped on the window does, by its extension: a .fsm loads as the model,
// a .json applies as the joint mapping of `slot`'s clip (mapping_panel.h), anything else
// loads as a clip into `slot`. A broken file of any kind ends as its reader's error
// (file, line) in the error modal; the app carries on.
#pragma once

#include <string>

namespace fs::gui {

struct AppState;

enum class DropKind { Clip, Model, Mapping };
DropKind drop_kind(const std::string& path);

// Returns what it took the file for.
DropKind open_dropped(AppState& app, const std::string& path, int slot);

}  // namespace fs::gui
