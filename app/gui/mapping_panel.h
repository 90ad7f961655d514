// The joint mapping of a clip whose rig does not map completely (or was never read as
// canonical): the canonical joint -> source joint table the loader found, and a JSON
// mapping file to apply (core/rig/joint_mapping.h's format, what `flowstyle-cli info
// --mapping` takes), which reloads the clip with it. Dropping a .json on a viewport does
// the same (file_drop.h).
#pragma once

#include "app/gui/file_dialog.h"

#include <array>

namespace fs::gui {

struct AppState;

struct MappingEdit {
    std::array<char, 1024> path{};
    FileDialog dialog;
};

// Inside the slot's section of the Clips panel, under its clip info.
void draw_mapping_section(AppState& app, int slot);
// Reloads the slot's clip with a mapping file (empty: the automatic mapping again).
void apply_mapping(AppState& app, int slot, const std::string& mapping_file);

}  // namespace fs::gui
