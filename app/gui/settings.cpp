#include "app/gui/settings.h"

#include "core/common/atomic_file.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <system_error>

namespace fs::gui {

namespace {

// Line and column (1-based) of byte offset `byte` in `text`.
void line_column(const std::string& text, size_t byte, int& line, int& column) {
    line = 1;
    column = 1;
    for (size_t i = 0; i < byte && i < text.size(); ++i) {
        if (text[i] == '\n') {
            ++line;
            column = 1;
        } else {
            ++column;
        }
    }
}

Status read_strings(const nlohmann::json& j, const char* key, std::vector<std::string>& out, const std::string& path) {
    if (!j.contains(key)) return ok_status();
    const nlohmann::json& v = j[key];
    if (!v.is_array()) return file_error(path, std::string("'") + key + "' must be an array of paths");
    out.clear();
    for (const nlohmann::json& e : v) {
        if (!e.is_string()) return file_error(path, std::string("'") + key + "' must hold strings only");
        out.push_back(e.get<std::string>());
    }
    return ok_status();
}

template <class T>
Status read_number(const nlohmann::json& j, const char* key, T& out, double lo, double hi, const std::string& path) {
    if (!j.contains(key)) return ok_status();
    const nlohmann::json& v = j[key];
    if (!v.is_number() || !(v.get<double>() >= lo && v.get<double>() <= hi))
        return file_error(path, std::string("'") + key + "' must be a number in [" + std::to_string(static_cast<long long>(lo)) +
                                    ", " + std::to_string(static_cast<long long>(hi)) + "]");
    out = static_cast<T>(v.get<double>());
    return ok_status();
}

}  // namespace

std::string settings_path() {
    namespace stdfs = std::filesystem;
    const char* xdg = std::getenv("XDG_CONFIG_HOME");
    // The XDG spec: a relative XDG_CONFIG_HOME is invalid and must be ignored.
    if (xdg && *xdg && stdfs::path(xdg).is_absolute()) return (stdfs::path(xdg) / "flowstyle" / "settings.json").string();
    const char* home = std::getenv("HOME");
    if (home && *home) return (stdfs::path(home) / ".config" / "flowstyle" / "settings.json").string();
    return {};
}

std::string settings_to_json(const Settings& s) {
    nlohmann::ordered_json j;
    j["version"] = kSettingsVersion;
    j["recent_clips"] = s.recent_clips;
    j["recent_models"] = s.recent_models;
    j["library_folders"] = s.library_folders;
    j["browser_folder"] = s.browser_folder;
    j["window"] = {{"width", s.window_width}, {"height", s.window_height}};
    j["panels"] = {{"panel_width", s.panel_width}, {"timeline_height", s.timeline_height}};
    // Paths need not be UTF-8.
    return j.dump(2, ' ', false, nlohmann::ordered_json::error_handler_t::replace) + "\n";
}

Result<Settings> settings_from_json(const std::string& text, const std::string& path) {
    nlohmann::json j;
    try {
        j = nlohmann::json::parse(text);
    } catch (const nlohmann::json::parse_error& e) {
        Error err = file_error(path, "not valid JSON: " + std::string(e.what()));
        line_column(text, e.byte > 0 ? e.byte - 1 : 0, err.line, err.column);
        return err;
    }
    if (!j.is_object()) return file_error(path, "expected a JSON object of settings");
    if (j.contains("version") && (!j["version"].is_number_integer() || j["version"].get<int>() > kSettingsVersion))
        return file_error(path, "unknown settings version (this flowstyle reads version " + std::to_string(kSettingsVersion) + ")");
    Settings s;
    for (const Status& st : {read_strings(j, "recent_clips", s.recent_clips, path),
                             read_strings(j, "recent_models", s.recent_models, path),
                             read_strings(j, "library_folders", s.library_folders, path)})
        if (!st) return st.error();
    if (j.contains("browser_folder")) {
        if (!j["browser_folder"].is_string()) return file_error(path, "'browser_folder' must be a path");
        s.browser_folder = j["browser_folder"].get<std::string>();
    }
    if (j.contains("window")) {
        const nlohmann::json& w = j["window"];
        if (!w.is_object()) return file_error(path, "'window' must be an object {\"width\": W, \"height\": H}");
        for (const Status& st : {read_number(w, "width", s.window_width, 0, 16384, path),
                                 read_number(w, "height", s.window_height, 0, 16384, path)})
            if (!st) return st.error();
    }
    if (j.contains("panels")) {
        const nlohmann::json& p = j["panels"];
        if (!p.is_object()) return file_error(path, "'panels' must be an object");
        for (const Status& st : {read_number(p, "panel_width", s.panel_width, 0, 16384, path),
                                 read_number(p, "timeline_height", s.timeline_height, 0, 16384, path)})
            if (!st) return st.error();
    }
    for (auto* list : {&s.recent_clips, &s.recent_models})
        if (list->size() > kMaxRecent) list->resize(kMaxRecent);
    return s;
}

Result<Settings> read_settings(const std::string& path) {
    std::error_code ec;
    if (path.empty() || !std::filesystem::exists(path, ec)) return Settings{};
    auto text = read_file(path);
    if (!text) return text.error();
    return settings_from_json(*text, path);
}

Status write_settings(const std::string& path, const Settings& s) {
    if (path.empty()) return make_error("no settings folder: neither XDG_CONFIG_HOME nor HOME is set");
    std::error_code ec;
    const std::filesystem::path dir = std::filesystem::path(path).parent_path();
    if (!dir.empty()) std::filesystem::create_directories(dir, ec);
    if (ec) return file_error(dir.string(), "cannot create the settings folder: " + ec.message());
    return write_file_atomic(path, settings_to_json(s));
}

void add_recent(std::vector<std::string>& list, const std::string& item, size_t max) {
    if (item.empty()) return;
    std::erase(list, item);
    list.insert(list.begin(), item);
    if (list.size() > max) list.resize(max);
}

}  // namespace fs::gui
