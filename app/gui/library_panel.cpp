#include "app/gui/library_panel.h"

#include "app/gui/persistence.h"
#include "app/gui/text_fit.h"

#include <imgui.h>

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <string>
#include <vector>

namespace fs::gui {

namespace {

std::string lower(std::string s) {
    std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    return s;
}

bool matches(const LibraryEntry& e, const std::string& filter) {
    if (filter.empty()) return true;
    return lower(e.name + " " + e.labels.style + " " + e.labels.content + " " + e.rig).find(filter) != std::string::npos;
}

// "dataset-2_walk_elderly_001" -> "2 #001" (the set and the take); other names as they are.
std::string short_name(const LibraryEntry& e) {
    if (!e.labels.labelled()) return e.name;
    const size_t first = e.name.find('_'), last = e.name.rfind('_');
    return e.name.substr(8, first - 8) + " #" + e.name.substr(last + 1);
}

// A cell's text cut in the middle to the cell's width: a clipped "walk-turn-l" hid whether
// a turn was left or right. The row's tooltip has the whole name.
std::string fitted(const std::string& text) {
    return fit_to_width(text, ImGui::GetContentRegionAvail().x, [](const std::string& t) { return ImGui::CalcTextSize(t.c_str()).x; });
}

}  // namespace

void add_library_folder(AppState& app, const std::string& folder) {
    auto added = app.library.add_folder(folder);
    if (!added) {
        std::fprintf(stderr, "flowstyle: library: %s\n", added.error().str().c_str());
        app.pending_errors.push_back(added.error().str());
    } else {
        std::fprintf(stderr, "flowstyle: library: %d clips from %s\n", *added, folder.c_str());
        remember_library_folder(app, folder);   // added again at the next start
    }
}

void draw_add_folder_popup(AppState& app) {
    if (app.open_add_folder) {
        ImGui::OpenPopup("Add folder");
        app.open_add_folder = false;
    }
    ImGui::SetNextWindowPos(ImGui::GetMainViewport()->GetCenter(), ImGuiCond_Always, ImVec2(0.5f, 0.5f));
    if (ImGui::BeginPopupModal("Add folder", nullptr, ImGuiWindowFlags_AlwaysAutoResize)) {
        ImGui::TextUnformatted("Every .bvh under this folder joins the library:");
        ImGui::SetNextItemWidth(520.0f);
        if (ImGui::IsWindowAppearing()) ImGui::SetKeyboardFocusHere();
        const bool enter = ImGui::InputTextWithHint("##folder", "/path/to/clips", app.folder_edit.data(), app.folder_edit.size(),
                                                    ImGuiInputTextFlags_EnterReturnsTrue);
        if ((ImGui::Button("Add", ImVec2(120, 0)) || enter) && app.folder_edit[0] != '\0') {
            add_library_folder(app, app.folder_edit.data());
            ImGui::CloseCurrentPopup();
        }
        ImGui::SameLine();
        if (ImGui::Button("Cancel", ImVec2(120, 0)) || ImGui::IsKeyPressed(ImGui::GetKeyIndex(ImGuiKey_Escape))) ImGui::CloseCurrentPopup();
        ImGui::EndPopup();
    }
}

void draw_library_panel(AppState& app) {
    Library& lib = app.library;
    const int total = static_cast<int>(lib.entries().size()), done = lib.resolved();
    if (ImGui::Button("Add folder...")) app.open_add_folder = true;
    ImGui::SameLine();
    ImGui::SetNextItemWidth(-1.0f);
    ImGui::InputTextWithHint("##filter", "filter: name, style, content, rig", app.library_filter.data(), app.library_filter.size());
    if (lib.busy()) {
        char overlay[64];
        std::snprintf(overlay, sizeof(overlay), "embedding %d / %d", done, total);
        ImGui::ProgressBar(total ? static_cast<float>(done) / static_cast<float>(total) : 0.0f, ImVec2(-1, 0), overlay);
    } else {
        const int cached = static_cast<int>(std::count_if(lib.entries().begin(), lib.entries().end(), [](const LibraryEntry& e) { return e.from_cache; }));
        ImGui::TextDisabled("%d clips, %d on the map, %d codes cached", total, static_cast<int>(lib.map().entries.size()), cached);
        if (ImGui::IsItemHovered() && !lib.cache_path().empty()) ImGui::SetTooltip("%s", lib.cache_path().c_str());
    }
    if (!lib.has_model()) ImGui::TextDisabled("No model: clips are not embedded.");
    if (!lib.model_error().empty()) ImGui::TextColored(ImVec4(1.0f, 0.45f, 0.4f, 1.0f), "%s", lib.model_error().c_str());

    const std::string filter = lower(app.library_filter.data());
    constexpr ImGuiTableFlags flags = ImGuiTableFlags_RowBg | ImGuiTableFlags_ScrollY | ImGuiTableFlags_BordersInnerV |
                                      ImGuiTableFlags_SizingStretchProp | ImGuiTableFlags_Resizable;
    if (!ImGui::BeginTable("library", 4, flags, ImVec2(0, std::max(ImGui::GetContentRegionAvail().y, 120.0f)))) return;
    ImGui::TableSetupScrollFreeze(0, 1);
    ImGui::TableSetupColumn("Set/take", ImGuiTableColumnFlags_WidthStretch, 1.1f);
    ImGui::TableSetupColumn("Style / content", ImGuiTableColumnFlags_WidthStretch, 2.2f);
    ImGui::TableSetupColumn("Rig", ImGuiTableColumnFlags_WidthStretch, 0.8f);
    // Two small buttons and the 4 points between them (a fixed 48 cut the second one off).
    const float use_as = ImGui::CalcTextSize("S").x + ImGui::CalcTextSize("C").x + 4.0f * ImGui::GetStyle().FramePadding.x + 4.0f;
    ImGui::TableSetupColumn("Use as", ImGuiTableColumnFlags_WidthFixed, std::max(use_as, ImGui::CalcTextSize("Use as").x));
    ImGui::TableHeadersRow();
    const std::string& style_path = app.choices.style_path;
    const std::string& content_path = app.choices.content_path;
    // Only the visible rows are laid out (a folder of the dataset is thousands of clips).
    std::vector<int> shown_rows;
    for (int i = 0; i < total; ++i)
        if (matches(lib.entries()[static_cast<size_t>(i)], filter)) shown_rows.push_back(i);
    ImGuiListClipper clipper;
    clipper.Begin(static_cast<int>(shown_rows.size()));
    while (clipper.Step())
    for (int row = clipper.DisplayStart; row < clipper.DisplayEnd; ++row) {
        const int i = shown_rows[static_cast<size_t>(row)];
        const LibraryEntry& e = lib.entries()[static_cast<size_t>(i)];
        ImGui::PushID(i);
        ImGui::TableNextRow();
        ImGui::TableSetColumnIndex(0);
        const bool failed = e.state == LibraryEntry::State::Failed;
        const bool current = e.path == style_path || e.path == content_path;
        // Labelled clips show the rest of their name (set and take): the labels have columns.
        const std::string shown = fitted(short_name(e));
        if (failed)
            ImGui::TextColored(ImVec4(1.0f, 0.45f, 0.4f, 1.0f), "%s", shown.c_str());
        else if (current)
            ImGui::TextColored(ImVec4(0.98f, 0.78f, 0.35f, 1.0f), "%s", shown.c_str());
        else
            ImGui::TextUnformatted(shown.c_str());
        if (ImGui::IsItemHovered()) {
            ImGui::BeginTooltip();
            ImGui::PushTextWrapPos(520.0f);
            ImGui::TextUnformatted(e.name.c_str());
            ImGui::TextDisabled("%s", e.path.c_str());
            if (failed) ImGui::TextColored(ImVec4(1.0f, 0.45f, 0.4f, 1.0f), "%s", e.error.c_str());
            if (e.frames > 0) ImGui::Text("%d frames", e.frames);
            ImGui::PopTextWrapPos();
            ImGui::EndTooltip();
        }
        ImGui::TableSetColumnIndex(1);
        if (e.labels.labelled())
            ImGui::TextUnformatted(fitted(e.labels.style + "  " + e.labels.content).c_str());
        else
            ImGui::TextDisabled("unlabelled");
        ImGui::TableSetColumnIndex(2);
        if (e.state == LibraryEntry::State::Waiting)
            ImGui::TextDisabled("...");
        else
            ImGui::TextUnformatted(e.rig.empty() ? "?" : fitted(e.rig).c_str());
        ImGui::TableSetColumnIndex(3);
        ImGui::BeginDisabled(failed);
        if (ImGui::SmallButton("S")) app.request(kStyleSlot, e.path);
        if (ImGui::IsItemHovered(ImGuiHoveredFlags_AllowWhenDisabled)) ImGui::SetTooltip("Use as the style");
        ImGui::SameLine(0, 4);
        if (ImGui::SmallButton("C")) app.request(kContentSlot, e.path);
        if (ImGui::IsItemHovered(ImGuiHoveredFlags_AllowWhenDisabled)) ImGui::SetTooltip("Use as the content");
        ImGui::EndDisabled();
        ImGui::PopID();
    }
    ImGui::EndTable();
}

}  // namespace fs::gui
