// The UI state as JSON (--dump-state): which clips are loaded or failed and why, what
// each viewport shows, the timeline. Tests read it; it is also handy for bug reports.
#pragma once

#include "app/gui/app_state.h"
#include "core/common/error.h"

#include <string>

namespace fs::gui {

std::string state_json(const AppState& app, int window_width, int window_height, int frames_rendered);
Status write_state(const std::string& path, const AppState& app, int window_width, int window_height, int frames_rendered);

}  // namespace fs::gui
