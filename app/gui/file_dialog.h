// FileDialog: a modal file picker on the FileBrowser listing, for opening a model or a
// mapping file, choosing a training folder, and saving an export. Dear ImGui has no
// native dialog; this is one popup window per dialog, drawn every frame while open.
//
// Save mode asks before overwriting: choosing an existing file opens a confirmation
// ("Replace it?") and only a yes returns the path. Folder mode returns the listed folder.
#pragma once

#include "app/gui/file_browser.h"

#include <array>
#include <string>
#include <vector>

namespace fs::gui {

class FileDialog {
public:
    enum class Mode { Open, Save, Folder };

    // `title` is also the popup's ImGui id (unique per dialog). `name`: Save mode's file
    // name field. Takes effect at the next draw().
    void show(const std::string& title, Mode mode, const std::string& folder, const std::vector<std::string>& extensions,
              const std::string& name = {});
    // Call every frame. True once, in the frame the user confirmed; the path is chosen().
    bool draw();
    const std::string& chosen() const { return chosen_; }
    bool visible() const { return visible_; }

private:
    std::string title_;
    Mode mode_ = Mode::Open;
    FileBrowser browser_;
    std::array<char, 1024> folder_edit_{}, name_edit_{};
    bool open_request_ = false, visible_ = false, confirm_request_ = false;
    std::string chosen_, pending_;   // pending_: the existing file a Save waits to replace
};

}  // namespace fs::gui
