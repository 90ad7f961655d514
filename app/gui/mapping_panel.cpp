#include "app/gui/mapping_panel.h"

#include "app/gui/app_state.h"

#include <imgui.h>

#include <cstdio>
#include <filesystem>

namespace fs::gui {

void apply_mapping(AppState& app, int slot, const std::string& mapping_file) {
    ClipSlot& s = app.slots[static_cast<size_t>(slot)];
    const std::string clip = s.clip() ? s.clip()->path : s.requested_path();
    if (clip.empty()) {
        app.pending_errors.push_back(mapping_file + ": load a clip into the " + s.label() + " slot before its joint mapping");
        return;
    }
    app.request(slot, clip, mapping_file);
}

void draw_mapping_section(AppState& app, int slot) {
    const ClipSlot& s = app.slots[static_cast<size_t>(slot)];
    const LoadedClip* c = s.clip();
    if (!c) return;
    MappingEdit& m = app.mapping[static_cast<size_t>(slot)];
    const bool needs = !c->canonical || !c->mapping.complete() || !c->mapping_file.empty();
    if (!ImGui::TreeNodeEx("Joint mapping", needs ? ImGuiTreeNodeFlags_DefaultOpen : 0)) return;
    if (!c->mapping_file.empty()) ImGui::TextDisabled("From %s", c->mapping_file.c_str());
    if (ImGui::BeginTable("mapping", 2, ImGuiTableFlags_RowBg | ImGuiTableFlags_SizingStretchProp | ImGuiTableFlags_ScrollY,
                          ImVec2(0, ImGui::GetTextLineHeightWithSpacing() * 8.5f))) {
        ImGui::TableSetupScrollFreeze(0, 1);
        ImGui::TableSetupColumn("Canonical", ImGuiTableColumnFlags_WidthFixed, 92.0f);
        ImGui::TableSetupColumn("Source joint");
        ImGui::TableHeadersRow();
        for (int j = 0; j < kCanonicalJoints; ++j) {
            ImGui::TableNextRow();
            ImGui::TableSetColumnIndex(0);
            ImGui::TextUnformatted(kCanonicalJointNames[static_cast<size_t>(j)]);
            ImGui::TableSetColumnIndex(1);
            const int src = c->mapping.source[static_cast<size_t>(j)];
            if (src >= 0 && c->source && src < static_cast<int>(c->source->skeleton.joints.size()))
                ImGui::TextUnformatted(c->source->skeleton.joints[static_cast<size_t>(src)].name.c_str());
            else
                ImGui::TextColored(ImVec4(0.98f, 0.78f, 0.35f, 1.0f), "(missing)");
        }
        ImGui::EndTable();
    }
    ImGui::SetNextItemWidth(-150.0f);
    const bool enter = ImGui::InputTextWithHint("##mapping file", "mapping.json", m.path.data(), m.path.size(),
                                                ImGuiInputTextFlags_EnterReturnsTrue);
    ImGui::SameLine();
    if ((ImGui::Button("Apply", ImVec2(64, 0)) || enter) && m.path[0] != '\0') apply_mapping(app, slot, m.path.data());
    ImGui::SameLine();
    if (ImGui::Button("Browse...", ImVec2(-1, 0)))
        m.dialog.show("Open a joint mapping", FileDialog::Mode::Open, std::filesystem::path(c->path).parent_path().string(), {".json"});
    if (m.dialog.draw()) apply_mapping(app, slot, m.dialog.chosen());
    if (!c->mapping_file.empty() && ImGui::SmallButton("Automatic mapping")) apply_mapping(app, slot, {});
    ImGui::PushStyleColor(ImGuiCol_Text, ImGui::GetStyleColorVec4(ImGuiCol_TextDisabled));
    ImGui::TextWrapped("A JSON file {\"Hips\": \"pelvis\", \"Spine\": \"spine_01\", ...}: canonical -> source joint names.");
    ImGui::PopStyleColor();
    ImGui::TreePop();
}

}  // namespace fs::gui
