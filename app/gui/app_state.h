// AppState: everything the editor's panels read and change, owned by main() on the UI
// thread. Viewports own their GL targets and cameras; this owns clips and choices.
#pragma once

#include "app/gui/clip_slot.h"
#include "app/gui/compare.h"
#include "app/gui/export_dialog.h"
#include "app/gui/file_browser.h"
#include "app/gui/mapping_panel.h"
#include "app/gui/model_panel.h"
#include "app/gui/settings.h"
#include "app/gui/synthesis.h"
#include "app/gui/timeline.h"
#include "app/gui/viewport.h"

#include <array>
#include <deque>
#include <string>

namespace fs::gui {

enum SlotIndex : int { kStyleSlot = 0, kContentSlot = 1, kNumSlots = 2 };

struct AppState {
    std::array<ClipSlot, kNumSlots> slots{ClipSlot("Style"), ClipSlot("Content")};
    std::array<std::array<char, 1024>, kNumSlots> path_edit{};   // the panel's path fields
    Timeline timeline;
    bool resume_after_scrub = false;
    FileBrowser browser;
    std::array<char, 1024> browser_edit{};
    int browser_target = kContentSlot;   // which slot the browser loads into
    ViewSettings view;
    bool link_cameras = false;
    std::deque<std::string> pending_errors;   // shown one by one in the error modal
    std::string shown_error;                  // the one in the modal now
    bool quit = false;

    // Synthesis: the model, the transfer job and its result (the Result viewport).
    Synthesizer synth;
    std::array<char, 1024> model_edit{};
    std::array<char, 1024> export_edit{};
    bool zero_init = false;
    float temperature = 1.0f;        // latent temperature (1 = the style as encoded)
    bool auto_synthesize = true;     // resynthesize when a clip, the model or an option changes
    bool synth_dirty = false;        // inputs changed since the last request
    bool export_canonical = false;   // export on the 21-joint canonical skeleton instead of the content's rig
    bool export_restore_fps = true;  // canonical export: at the content clip's frame rate
    std::string export_status;       // last export: "wrote ..." or the error
    bool export_ok = false;

    // Model tab, Compare view, export dialog, joint mappings, saved settings.
    ModelPanel model_panel;
    CompareSettings compare;
    ExportDialog export_dialog;
    std::array<MappingEdit, kNumSlots> mapping;
    Settings settings;
    std::string settings_path;
    bool settings_corrupt = false;   // the file read at start was not valid: kept aside on save

    // `mapping`: a JSON joint mapping file for the clip's rig (empty = automatic).
    void request(int slot, const std::string& path, const std::string& mapping = {});
    void request_model(const std::string& path);
    // Both clips canonical and a model loaded.
    bool can_synthesize() const;
    // Starts a transfer of the current clips (cancelling one in flight).
    void synthesize();
    // Writes the shown result (atomic; the content's rig unless export_canonical) and sets
    // export_status to where it went. No UI involved: scripts call it too.
    Status export_result(const std::string& path);
};

}  // namespace fs::gui
