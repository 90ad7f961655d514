#include "app/gui/panel_layout.h"

#include <algorithm>

namespace fs::gui {

namespace {
float panel_range_max(const ImVec2& d) { return std::max(260.0f, d.x * 0.6f); }
float timeline_range_max(const ImVec2& d) { return std::max(kDefaultTimelineHeight, d.y * 0.4f); }

// One invisible window over the handle, so it is hit before the panels under it.
bool splitter(const char* id, const ImVec2& pos, const ImVec2& size, ImGuiMouseCursor cursor, ImVec2& delta) {
    ImGui::SetNextWindowPos(pos);
    ImGui::SetNextWindowSize(size);
    ImGui::PushStyleVar(ImGuiStyleVar_WindowPadding, ImVec2(0, 0));
    ImGui::PushStyleVar(ImGuiStyleVar_WindowMinSize, ImVec2(1, 1));
    ImGui::Begin(id, nullptr,
                 ImGuiWindowFlags_NoDecoration | ImGuiWindowFlags_NoBackground | ImGuiWindowFlags_NoSavedSettings |
                     ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoFocusOnAppearing | ImGuiWindowFlags_NoNav);
    ImGui::PopStyleVar(2);
    ImGui::InvisibleButton("##handle", size);
    const bool active = ImGui::IsItemActive();
    if (ImGui::IsItemHovered() || active) {
        ImGui::SetMouseCursor(cursor);
        ImGui::GetWindowDrawList()->AddRectFilled(pos, ImVec2(pos.x + size.x, pos.y + size.y),
                                                  ImGui::GetColorU32(active ? ImGuiCol_SeparatorActive : ImGuiCol_SeparatorHovered));
    }
    delta = active ? ImGui::GetIO().MouseDelta : ImVec2(0, 0);
    ImGui::End();
    return active;
}
}  // namespace

PanelLayout panel_layout(const Settings& s, const ImVec2& display) {
    PanelLayout l;
    l.panel_w = s.panel_width > 0 ? std::clamp(s.panel_width, 260.0f, panel_range_max(display))
                                  : std::clamp(display.x * 0.24f, 300.0f, 420.0f);
    l.timeline_h = s.timeline_height > 0 ? std::clamp(s.timeline_height, kDefaultTimelineHeight, timeline_range_max(display))
                                         : kDefaultTimelineHeight;
    return l;
}

void draw_splitters(Settings& s, const PanelLayout& layout, float menu_h, const ImVec2& display) {
    constexpr float kGrip = 6.0f;
    const float views_h = std::max(display.y - menu_h - layout.timeline_h, 1.0f);
    ImVec2 d;
    if (splitter("##split panel", ImVec2(layout.panel_w - kGrip * 0.5f, menu_h), ImVec2(kGrip, views_h), ImGuiMouseCursor_ResizeEW, d) &&
        d.x != 0.0f)
        s.panel_width = std::clamp(layout.panel_w + d.x, 260.0f, panel_range_max(display));
    if (splitter("##split timeline", ImVec2(0, menu_h + views_h - kGrip * 0.5f), ImVec2(display.x, kGrip), ImGuiMouseCursor_ResizeNS, d) &&
        d.y != 0.0f)
        s.timeline_height = std::clamp(layout.timeline_h - d.y, kDefaultTimelineHeight, timeline_range_max(display));
}

}  // namespace fs::gui
