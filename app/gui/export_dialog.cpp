#include "app/gui/export_dialog.h"

#include "app/gui/app_state.h"

#include <cstdio>
#include <filesystem>

namespace fs::gui {

void open_export_dialog(AppState& app) {
    if (!app.synth.output()) {
        app.export_ok = false;
        app.export_status = "Nothing to export yet: synthesize a result first.";
        return;
    }
    const std::filesystem::path current(app.export_edit.data());
    std::error_code ec;
    const std::string folder = current.has_parent_path() ? current.parent_path().string() : std::filesystem::current_path(ec).string();
    const std::string name = current.has_filename() ? current.filename().string() : std::string("stylized.bvh");
    app.export_dialog.dialog.show("Export the result as BVH", FileDialog::Mode::Save, folder, {".bvh"}, name);
}

void open_export_rig_dialog(AppState& app) {
    const std::filesystem::path current(app.export_rig_edit.data());
    std::error_code ec;
    const std::string folder = current.has_parent_path() ? current.parent_path().string() : std::filesystem::current_path(ec).string();
    app.export_dialog.rig_dialog.show("Export onto the rig of", FileDialog::Mode::Open, folder, {".bvh"});
}

void draw_export_dialog(AppState& app) {
    if (app.export_dialog.rig_dialog.draw())
        std::snprintf(app.export_rig_edit.data(), app.export_rig_edit.size(), "%s", app.export_dialog.rig_dialog.chosen().c_str());
    if (!app.export_dialog.dialog.draw()) return;
    const std::string& path = app.export_dialog.dialog.chosen();
    std::snprintf(app.export_edit.data(), app.export_edit.size(), "%s", path.c_str());
    if (Status st = app.export_result(path); !st)
        std::fprintf(stderr, "flowstyle: export: %s\n", st.error().str().c_str());
    else
        std::fprintf(stderr, "flowstyle: %s\n", app.export_status.c_str());
}

}  // namespace fs::gui
