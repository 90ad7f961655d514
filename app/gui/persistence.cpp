#include "app/gui/persistence.h"

#include "app/gui/app_state.h"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <system_error>

namespace fs::gui {

StartupSettings load_startup_settings() {
    StartupSettings s;
    s.path = settings_path();
    auto r = read_settings(s.path);
    if (r) {
        s.settings = std::move(r).value();
    } else {
        s.error = r.error().str();
        std::fprintf(stderr, "flowstyle: settings ignored: %s\n", s.error.c_str());
    }
    return s;
}

void apply_settings(AppState& app, const StartupSettings& startup, bool open_browser) {
    app.settings = startup.settings;
    app.settings_path = startup.path;
    app.settings_corrupt = !startup.error.empty();
    if (app.settings_corrupt) app.pending_errors.push_back("Settings ignored (defaults used): " + startup.error);
    std::error_code ec;
    if (open_browser && !app.settings.browser_folder.empty() && std::filesystem::is_directory(app.settings.browser_folder, ec)) {
        app.browser.open(app.settings.browser_folder);
        std::snprintf(app.browser_edit.data(), app.browser_edit.size(), "%s", app.browser.folder.c_str());
    }
}

namespace {
std::string absolute_path(const std::string& path) {
    std::error_code ec;
    const std::filesystem::path p = std::filesystem::absolute(path, ec);
    return ec ? path : p.lexically_normal().string();
}
}  // namespace

void remember_clip(AppState& app, const std::string& path) { add_recent(app.settings.recent_clips, absolute_path(path)); }
void remember_model(AppState& app, const std::string& path) { add_recent(app.settings.recent_models, absolute_path(path)); }
void remember_library_folder(AppState& app, const std::string& folder) {
    std::vector<std::string>& v = app.settings.library_folders;
    const std::string p = absolute_path(folder);
    if (std::find(v.begin(), v.end(), p) == v.end()) v.push_back(p);
}

Status save_settings(AppState& app, int window_width, int window_height) {
    Settings& s = app.settings;
    s.window_width = window_width;
    s.window_height = window_height;
    s.browser_folder = app.browser.folder;
    if (app.settings_corrupt) {
        std::error_code ec;
        std::filesystem::rename(app.settings_path, app.settings_path + ".corrupt", ec);
        app.settings_corrupt = false;
    }
    return write_settings(app.settings_path, s);
}

}  // namespace fs::gui
