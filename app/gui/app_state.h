// AppState: everything the editor's panels read and change, owned by main() on the UI
// thread. Viewports own their GL targets and cameras; this owns clips and choices.
//
// Every choice that changes the result goes through apply() (the mouse, the keyboard, the
// script and undo alike): it diffs the new Choices against the current ones, starts the
// loads that a new clip needs and marks the result for resynthesis. commit() records the
// current choices in the undo history; a drag applies every step and commits once.
#pragma once

#include "app/gui/choices.h"
#include "app/gui/clip_slot.h"
#include "app/gui/compare.h"
#include "app/gui/edit_history.h"
#include "app/gui/export_dialog.h"
#include "app/gui/file_browser.h"
#include "app/gui/library.h"
#include "app/gui/mapping_panel.h"
#include "app/gui/model_panel.h"
#include "app/gui/settings.h"
#include "app/gui/style_map.h"
#include "app/gui/synthesis.h"
#include "app/gui/timeline.h"
#include "app/gui/viewport.h"

#include <array>
#include <deque>
#include <map>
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

    // The library, its map and the choices over them (undoable).
    Library library;
    std::array<char, 1024> folder_edit{};     // File > Add folder's path
    std::array<char, 256> library_filter{};
    bool open_add_folder = false;             // File > Add folder asks for the popup
    Choices choices;
    EditHistory history;
    bool map_dragging = false;

    // Synthesis: the model, the transfer job and its result (the Result viewport).
    Synthesizer synth;
    std::array<char, 1024> model_edit{};
    std::array<char, 1024> export_edit{};
    bool zero_init = false;
    bool posture_analogy = true;     // the posture analogy after synthesis (SynthRequest::posture_analogy)
    bool auto_synthesize = true;     // resynthesize when a clip, the model or an option changes
    bool synth_dirty = false;        // inputs changed since the last request
    std::string synth_caption;       // the last request's style beyond the Style clip (style_caption.h), or ""
    bool export_canonical = false;   // export on the 21-joint canonical skeleton instead of the content's rig
    std::array<char, 1024> export_rig_edit{};   // a BVH of the user's character to export onto; empty: the content's rig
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

    // Joint mapping files by clip path (the mapping panel's choice for that clip's rig), so
    // undo and redo reload a clip the way it was read.
    std::map<std::string, std::string> clip_mappings;

    // The user picks `path` for a slot: a choice (undoable) and a library entry. `mapping`:
    // a JSON joint mapping file for the clip's rig (empty = automatic). The same path
    // again reloads it.
    void request(int slot, const std::string& path, const std::string& mapping = {});
    void request_model(const std::string& path);
    std::string mapping_of(const std::string& clip_path) const;   // clip_mappings' entry, or ""
    // Makes `next` the current choices: loads what changed, marks the result dirty.
    void apply(const Choices& next);
    void commit() { history.commit(choices); }
    void undo() { apply(history.undo()); }
    void redo() { apply(history.redo()); }
    // The map cursor at (x, y) in 0..1 (scrubbing); commit on release.
    void set_map_cursor(float x, float y);
    // A map point clicked: its clip becomes the style (committed).
    void pick_map_style(int entry);
    // The library clips near the map cursor and their weights (style_map.h); empty without a map.
    MapWeights map_weights() const;
    // A content clip and a style (a clip, or the map cursor over a map) and a model.
    bool can_synthesize() const;
    // Starts a transfer of the current choices (cancelling one in flight).
    void synthesize();
    // Writes the shown result (atomic; the content's rig unless export_canonical) and sets
    // export_status to where it went. No UI involved: scripts call it too.
    Status export_result(const std::string& path);
    // The Result viewport's clip: the finished result, else the frames of the one running.
    const LoadedClip* result_clip() const;
};

}  // namespace fs::gui
