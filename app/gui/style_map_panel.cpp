#include "app/gui/style_map_panel.h"

#include "app/gui/panel_layout.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <string>
#include <vector>

namespace fs::gui {

namespace {

// Distinct colours for up to 20 labels (Tableau 20: ten hues, dark and light), then
// repeats; unlabelled clips are grey.
ImU32 label_colour(int i) {
    static const ImU32 palette[] = {
        IM_COL32(78, 161, 255, 255),  IM_COL32(255, 158, 74, 255),  IM_COL32(103, 201, 97, 255),  IM_COL32(237, 82, 83, 255),
        IM_COL32(173, 139, 224, 255), IM_COL32(196, 140, 100, 255), IM_COL32(240, 130, 200, 255), IM_COL32(205, 204, 73, 255),
        IM_COL32(70, 210, 220, 255),  IM_COL32(255, 214, 102, 255), IM_COL32(174, 199, 232, 255), IM_COL32(255, 187, 120, 255),
        IM_COL32(152, 223, 138, 255), IM_COL32(255, 152, 150, 255), IM_COL32(210, 190, 240, 255), IM_COL32(140, 86, 75, 255),
        IM_COL32(247, 182, 210, 255), IM_COL32(140, 140, 40, 255),  IM_COL32(23, 140, 160, 255),  IM_COL32(120, 90, 200, 255)};
    return i < 0 ? IM_COL32(150, 150, 150, 255) : palette[static_cast<size_t>(i) % (sizeof(palette) / sizeof(palette[0]))];
}

}  // namespace

void draw_style_map_panel(AppState& app, const ImVec2& pos, const ImVec2& size) {
    ImGui::SetNextWindowPos(pos);
    ImGui::SetNextWindowSize(size);
    ImGui::Begin("Style map", nullptr, kPanelFlags | ImGuiWindowFlags_NoScrollbar | ImGuiWindowFlags_NoScrollWithMouse);
    const Library& lib = app.library;
    const LibraryMap& m = lib.map();
    const int n = static_cast<int>(m.entries.size());

    // Labels -> colours, in sorted order (stable as the library grows).
    std::map<std::string, int> labels;
    for (int e : m.entries)
        if (const std::string& l = lib.entries()[static_cast<size_t>(e)].labels.style; !l.empty()) labels.emplace(l, 0);
    int next = 0;
    for (auto& [name, index] : labels) index = next++;
    auto colour_of = [&](int entry) {
        const std::string& l = lib.entries()[static_cast<size_t>(entry)].labels.style;
        return label_colour(l.empty() ? -1 : labels[l]);
    };

    // The legend's height: labels flow in rows under the map.
    const float avail_w = ImGui::GetContentRegionAvail().x;
    const float line_h = ImGui::GetTextLineHeightWithSpacing();
    float legend_rows = 1, x = 0;
    for (const auto& [name, index] : labels) {
        const float w = ImGui::CalcTextSize(name.c_str()).x + 26.0f;
        if (x + w > avail_w && x > 0) {
            ++legend_rows;
            x = 0;
        }
        x += w;
    }
    const float legend_h = legend_rows * line_h + line_h;   // + the hint line
    const float side = std::max(std::min(avail_w, ImGui::GetContentRegionAvail().y - legend_h), 60.0f);
    const ImVec2 p0 = ImGui::GetCursorScreenPos();
    const ImVec2 p1(p0.x + side, p0.y + side);
    ImDrawList* dl = ImGui::GetWindowDrawList();
    dl->AddRectFilled(p0, p1, IM_COL32(24, 26, 30, 255), 4.0f);
    dl->AddRect(p0, p1, IM_COL32(70, 74, 82, 255), 4.0f);
    auto to_screen = [&](float u, float v) { return ImVec2(p0.x + u * side, p0.y + v * side); };

    ImGui::InvisibleButton("map", ImVec2(side, side));
    const bool hovered = ImGui::IsItemHovered();
    const ImVec2 mouse = ImGui::GetIO().MousePos;
    const float mu = (mouse.x - p0.x) / side, mv = (mouse.y - p0.y) / side;
    // The point under the mouse (within 8 px).
    int hover_point = -1;
    float best = 64.0f;
    for (int i = 0; i < n; ++i) {
        const ImVec2 s = to_screen(m.xy[2 * static_cast<size_t>(i)], m.xy[2 * static_cast<size_t>(i) + 1]);
        const float d2 = (s.x - mouse.x) * (s.x - mouse.x) + (s.y - mouse.y) * (s.y - mouse.y);
        if (d2 < best) {
            best = d2;
            hover_point = i;
        }
    }
    if (n > 0) {
        if (ImGui::IsItemActive() && ImGui::IsMouseDragging(ImGuiMouseButton_Left, 3.0f)) {
            app.map_dragging = true;
            app.set_map_cursor(mu, mv);
        }
        if (ImGui::IsItemDeactivated()) {
            if (app.map_dragging)
                app.commit();
            else if (hover_point >= 0)
                app.pick_map_style(m.entries[static_cast<size_t>(hover_point)]);
            else {
                app.set_map_cursor(mu, mv);
                app.commit();
            }
            app.map_dragging = false;
        }
    }

    // Lines from the cursor to the clips it blends, then the points, then the marks.
    const bool scrub = app.choices.map_active && n > 0;
    const ImVec2 cursor = to_screen(app.choices.map_x, app.choices.map_y);
    if (scrub) {
        const MapWeights w = app.map_weights();
        for (size_t j = 0; j < w.index.size(); ++j)
            for (int i = 0; i < n; ++i)
                if (m.entries[static_cast<size_t>(i)] == w.index[j])
                    dl->AddLine(cursor, to_screen(m.xy[2 * static_cast<size_t>(i)], m.xy[2 * static_cast<size_t>(i) + 1]),
                                IM_COL32(255, 255, 255, static_cast<int>(40 + 200 * w.weight[j])), 1.0f + 2.0f * w.weight[j]);
    }
    const float r = std::clamp(side / 60.0f, 4.0f, 7.0f);
    for (int i = 0; i < n; ++i) {
        const ImVec2 s = to_screen(m.xy[2 * static_cast<size_t>(i)], m.xy[2 * static_cast<size_t>(i) + 1]);
        dl->AddCircleFilled(s, i == hover_point ? r + 2.0f : r, colour_of(m.entries[static_cast<size_t>(i)]));
    }
    for (int i = 0; i < n; ++i) {
        const LibraryEntry& e = lib.entries()[static_cast<size_t>(m.entries[static_cast<size_t>(i)])];
        const ImVec2 s = to_screen(m.xy[2 * static_cast<size_t>(i)], m.xy[2 * static_cast<size_t>(i) + 1]);
        if (e.path == app.choices.content_path) {
            dl->AddRect(ImVec2(s.x - r - 4, s.y - r - 4), ImVec2(s.x + r + 4, s.y + r + 4), IM_COL32(255, 255, 255, 230), 0.0f, 0, 2.0f);
            dl->AddText(ImVec2(s.x + r + 6, s.y - r - 8), IM_COL32(255, 255, 255, 230), "content");
        }
        if (!scrub && e.path == app.choices.style_path) {
            dl->AddCircle(s, r + 6.0f, IM_COL32(255, 220, 90, 255), 20, 2.5f);
            dl->AddText(ImVec2(s.x + r + 8, s.y + 2), IM_COL32(255, 220, 90, 255), "style");
        }
    }
    if (scrub) {
        dl->AddCircle(cursor, 9.0f, IM_COL32(255, 220, 90, 255), 24, 2.5f);
        dl->AddLine(ImVec2(cursor.x - 14, cursor.y), ImVec2(cursor.x + 14, cursor.y), IM_COL32(255, 220, 90, 255), 1.5f);
        dl->AddLine(ImVec2(cursor.x, cursor.y - 14), ImVec2(cursor.x, cursor.y + 14), IM_COL32(255, 220, 90, 255), 1.5f);
    }
    if (n == 0) {
        const char* msg = lib.busy() ? "Embedding the library ..." : !m.error.empty() ? m.error.c_str() : "No clips on the map yet.";
        const ImVec2 ts = ImGui::CalcTextSize(msg);
        dl->AddText(ImVec2(p0.x + (side - ts.x) / 2, p0.y + (side - ts.y) / 2), IM_COL32(170, 170, 170, 255), msg);
    }
    if (hovered && hover_point >= 0) {
        const LibraryEntry& e = lib.entries()[static_cast<size_t>(m.entries[static_cast<size_t>(hover_point)])];
        ImGui::SetTooltip("%s\nstyle %s, content %s\nclick: use its style", e.name.c_str(), e.labels.style.empty() ? "-" : e.labels.style.c_str(),
                          e.labels.content.empty() ? "-" : e.labels.content.c_str());
    }

    // Legend.
    x = 0;
    const float start_x = ImGui::GetCursorPosX();
    for (const auto& [name, index] : labels) {
        const float w = ImGui::CalcTextSize(name.c_str()).x + 26.0f;
        if (x > 0 && x + w <= avail_w)
            ImGui::SameLine(start_x + x);
        else
            x = 0;
        const ImVec2 c = ImGui::GetCursorScreenPos();
        dl->AddCircleFilled(ImVec2(c.x + 6, c.y + line_h * 0.45f), 5.0f, label_colour(index));
        ImGui::SetCursorScreenPos(ImVec2(c.x + 16, c.y));
        ImGui::TextUnformatted(name.c_str());
        x += w;
    }
    ImGui::TextDisabled(scrub ? "Scrubbing: drag to move, click a point to pick it" : "Drag to scrub styles, click a point to pick it");
    ImGui::End();
}

}  // namespace fs::gui
