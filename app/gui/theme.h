// The editor's look: a dark, low-contrast theme in the manner of DCC tools, and a UI font.
#pragma once

namespace fs::gui {

// Call once after ImGui::CreateContext(). Loads DejaVu Sans when the system has it
// (fonts-dejavu-core), ImGui's built-in font otherwise.
void apply_theme(float font_px = 15.0f);

}  // namespace fs::gui
