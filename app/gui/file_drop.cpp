#include "app/gui/file_drop.h"

#include "app/gui/app_state.h"
#include "app/gui/mapping_panel.h"

#include <algorithm>
#include <cctype>
#include <filesystem>

namespace fs::gui {

DropKind drop_kind(const std::string& path) {
    std::string ext = std::filesystem::path(path).extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    return ext == ".fsm" ? DropKind::Model : ext == ".json" ? DropKind::Mapping : DropKind::Clip;
}

DropKind open_dropped(AppState& app, const std::string& path, int slot) {
    const DropKind kind = drop_kind(path);
    switch (kind) {
        case DropKind::Model: app.request_model(path); break;
        case DropKind::Mapping: apply_mapping(app, slot, path); break;
        case DropKind::Clip: app.request(slot, path); break;
    }
    return kind;
}

}  // namespace fs::gui
