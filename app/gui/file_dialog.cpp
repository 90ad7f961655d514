#include "app/gui/file_dialog.h"

#include "app/gui/text_field.h"

#include <imgui.h>

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <system_error>

namespace fs::gui {

void FileDialog::show(const std::string& title, Mode mode, const std::string& folder, const std::vector<std::string>& extensions,
                      const std::string& name) {
    title_ = title;
    mode_ = mode;
    browser_.extensions = extensions;
    browser_.open(folder);
    copy_to(folder_edit_, browser_.folder);
    copy_to(name_edit_, name);
    open_request_ = true;
    visible_ = true;
}

bool FileDialog::draw() {
    if (title_.empty()) return false;
    if (open_request_) {
        ImGui::OpenPopup(title_.c_str());
        open_request_ = false;
    }
    bool done = false;
    const ImVec2 display = ImGui::GetIO().DisplaySize;
    ImGui::SetNextWindowPos(ImGui::GetMainViewport()->GetCenter(), ImGuiCond_Always, ImVec2(0.5f, 0.5f));
    ImGui::SetNextWindowSize(ImVec2(std::min(640.0f, display.x - 40.0f), std::min(480.0f, display.y - 40.0f)), ImGuiCond_Always);
    if (!ImGui::BeginPopupModal(title_.c_str(), nullptr, ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoSavedSettings)) {
        visible_ = false;
        return false;
    }
    if (ImGui::Button("Up")) {
        browser_.up();
        copy_to(folder_edit_, browser_.folder);
    }
    ImGui::SameLine();
    ImGui::SetNextItemWidth(-1.0f);
    if (ImGui::InputText("##folder", folder_edit_.data(), folder_edit_.size(), ImGuiInputTextFlags_EnterReturnsTrue)) {
        browser_.open(folder_edit_.data());
        copy_to(folder_edit_, browser_.folder);
    }
    if (!browser_.error.empty()) ImGui::TextColored(ImVec4(1.0f, 0.45f, 0.40f, 1.0f), "%s", browser_.error.c_str());

    const float footer = ImGui::GetFrameHeightWithSpacing() * (mode_ == Mode::Save ? 2.0f : 1.0f) + 8.0f;
    std::string open_dir, picked;
    if (ImGui::BeginChild("entries", ImVec2(0, -footer), true)) {
        for (int i = 0; i < static_cast<int>(browser_.entries.size()); ++i) {
            const FileBrowser::Entry& e = browser_.entries[static_cast<size_t>(i)];
            char label[600];
            std::snprintf(label, sizeof(label), e.is_dir ? "[dir]  %s##%d" : "%s##%d", e.name.c_str(), i);
            if (ImGui::Selectable(label, browser_.selected == i, ImGuiSelectableFlags_AllowDoubleClick)) {
                browser_.selected = i;
                if (!e.is_dir && mode_ == Mode::Save) copy_to(name_edit_, e.name);
                if (ImGui::IsMouseDoubleClicked(ImGuiMouseButton_Left)) {
                    if (e.is_dir) open_dir = browser_.path_of(e);
                    else if (mode_ == Mode::Open) picked = browser_.path_of(e);
                }
            }
        }
        if (browser_.entries.empty() && browser_.error.empty()) ImGui::TextDisabled("Nothing to show here.");
    }
    ImGui::EndChild();
    if (!open_dir.empty()) {
        browser_.open(open_dir);
        copy_to(folder_edit_, browser_.folder);
    }

    bool accept = false;
    if (mode_ == Mode::Save) {
        ImGui::SetNextItemWidth(-1.0f);
        accept = ImGui::InputTextWithHint("##name", "file name", name_edit_.data(), name_edit_.size(),
                                          ImGuiInputTextFlags_EnterReturnsTrue);
    }
    const char* verb = mode_ == Mode::Save ? "Save" : mode_ == Mode::Folder ? "Use this folder" : "Open";
    const bool can_open = mode_ != Mode::Open || (browser_.selected >= 0 && !browser_.entries[static_cast<size_t>(browser_.selected)].is_dir);
    ImGui::BeginDisabled(!can_open);
    accept = ImGui::Button(verb, ImVec2(140, 0)) || accept;
    ImGui::EndDisabled();
    ImGui::SameLine();
    const bool cancel = ImGui::Button("Cancel", ImVec2(100, 0)) ||
                        (!ImGui::IsPopupOpen("Replace the file?") && ImGui::IsKeyPressed(ImGui::GetKeyIndex(ImGuiKey_Escape)));

    if (accept && picked.empty()) {
        if (mode_ == Mode::Folder) {
            picked = browser_.folder;
        } else if (mode_ == Mode::Open && can_open) {
            picked = browser_.path_of(browser_.entries[static_cast<size_t>(browser_.selected)]);
        } else if (mode_ == Mode::Save && name_edit_[0] != '\0') {
            const std::filesystem::path name(name_edit_.data());
            const std::string path = name.is_absolute() ? name.string() : (std::filesystem::path(browser_.folder) / name).string();
            std::error_code ec;
            if (std::filesystem::exists(path, ec)) {
                pending_ = path;   // ask first
                confirm_request_ = true;
            } else {
                picked = path;
            }
        }
    }
    if (confirm_request_) {
        ImGui::OpenPopup("Replace the file?");
        confirm_request_ = false;
    }
    if (ImGui::BeginPopupModal("Replace the file?", nullptr, ImGuiWindowFlags_AlwaysAutoResize)) {
        ImGui::Text("%s already exists.", pending_.c_str());
        ImGui::TextUnformatted("Replace it?");
        if (ImGui::Button("Replace", ImVec2(120, 0))) {
            picked = pending_;
            ImGui::CloseCurrentPopup();
        }
        ImGui::SameLine();
        if (ImGui::Button("Keep it", ImVec2(120, 0))) ImGui::CloseCurrentPopup();
        ImGui::EndPopup();
    }
    if (!picked.empty()) {
        chosen_ = picked;
        done = true;
    }
    if (done || cancel) {
        ImGui::CloseCurrentPopup();
        visible_ = false;
    }
    ImGui::EndPopup();
    return done;
}

}  // namespace fs::gui
