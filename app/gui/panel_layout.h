// The editor's fixed layout (Dear ImGui 1.86 has no docking): the left panel's width and
// the timeline's height, from the saved settings or the defaults, and the two splitters
// that let the user drag them (saved on exit with the other settings).
#pragma once

#include "app/gui/settings.h"

#include <imgui.h>

namespace fs::gui {

struct PanelLayout {
    float panel_w = 0;      // left panel, pixels
    float timeline_h = 0;   // bottom timeline, pixels
};

constexpr float kDefaultTimelineHeight = 86.0f;

// The fixed panels' window flags. No background: clear_window() (viewport.h) paints the
// window in the theme's WindowBg with one fast clear, where every
// panel's background quad would cost a software renderer a pass over its pixels.
constexpr ImGuiWindowFlags kPanelFlags = ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoCollapse |
                                         ImGuiWindowFlags_NoSavedSettings | ImGuiWindowFlags_NoBringToFrontOnFocus |
                                         ImGuiWindowFlags_NoBackground;

// Saved sizes clamped to what fits `display`; 0 (not saved) gives the defaults:
// 24% of the width within 300..420 px, and kDefaultTimelineHeight.
PanelLayout panel_layout(const Settings& s, const ImVec2& display);

// Thin drag handles on the panel's right edge and the timeline's top edge; a drag writes
// the new size into `s` (takes effect next frame). Call after the panels.
void draw_splitters(Settings& s, const PanelLayout& layout, float menu_h, const ImVec2& display);

}  // namespace fs::gui
