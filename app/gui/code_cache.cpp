#include "app/gui/code_cache.h"

#include "core/common/atomic_file.h"
#include "core/flow/model_file.h"

#include <nlohmann/json.hpp>

#include <array>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <system_error>

namespace fs::gui {

std::string cache_folder() {
    const char* xdg = std::getenv("XDG_CACHE_HOME");
    if (xdg && xdg[0] == '/') return std::string(xdg) + "/flowstyle";
    const char* home = std::getenv("HOME");
    if (home && home[0] != '\0') return std::string(home) + "/.cache/flowstyle";
    return {};
}

Result<FileStamp> stamp_file(const std::string& path) {
    auto bytes = read_file(path);
    if (!bytes) return bytes.error();
    std::error_code ec;
    const auto t = std::filesystem::last_write_time(path, ec);
    if (ec) return file_error(path, "could not read its modification time: " + ec.message());
    FileStamp s;
    s.hash = flow::fnv1a64(*bytes);
    s.mtime_ns = std::chrono::duration_cast<std::chrono::nanoseconds>(t.time_since_epoch()).count();
    return s;
}

CodeCache::CodeCache(std::string folder, uint64_t model_key) {
    if (folder.empty()) return;
    char name[64];
    std::snprintf(name, sizeof(name), "style-codes-%016llx.json", static_cast<unsigned long long>(model_key));
    path_ = (std::filesystem::path(folder) / name).string();
    std::error_code ec;
    if (!std::filesystem::exists(path_, ec)) return;
    auto text = read_file(path_);
    if (!text) {
        load_error_ = text.error().str();
        return;
    }
    try {
        const nlohmann::json j = nlohmann::json::parse(*text);
        for (const auto& [clip, e] : j.at("clips").items()) {
            if (!e.contains("root")) continue;   // written before the map took root motion out
            CachedCode c;
            c.stamp.hash = std::stoull(e.at("hash").get<std::string>(), nullptr, 16);
            c.stamp.mtime_ns = e.at("mtime_ns").get<int64_t>();
            c.code = e.at("code").get<std::vector<float>>();
            const auto root = e.at("root").get<std::array<double, 2>>();
            c.root = {root[0], root[1]};
            c.rig = e.at("rig").get<std::string>();
            c.frames = e.at("frames").get<int>();
            entries_[clip] = std::move(c);
        }
    } catch (const std::exception& ex) {
        entries_.clear();
        load_error_ = path_ + ": not a style-code cache (" + ex.what() + "); it is rebuilt";
    }
}

std::optional<CachedCode> CodeCache::find(const std::string& clip_path, const FileStamp& stamp) const {
    const auto it = entries_.find(clip_path);
    if (it == entries_.end() || !(it->second.stamp == stamp)) return std::nullopt;
    return it->second;
}

void CodeCache::put(const std::string& clip_path, CachedCode c) { entries_[clip_path] = std::move(c); }

Status CodeCache::save() const {
    if (path_.empty()) return ok_status();
    nlohmann::json clips = nlohmann::json::object();
    for (const auto& [clip, c] : entries_) {
        char hash[24];
        std::snprintf(hash, sizeof(hash), "%016llx", static_cast<unsigned long long>(c.stamp.hash));
        clips[clip] = {{"hash", hash}, {"mtime_ns", c.stamp.mtime_ns}, {"code", c.code},
                       {"root", nlohmann::json::array({c.root.forward_mps, c.root.turning_radps})}, {"rig", c.rig}, {"frames", c.frames}};
    }
    std::error_code ec;
    std::filesystem::create_directories(std::filesystem::path(path_).parent_path(), ec);
    if (ec) return file_error(path_, "could not create the cache folder: " + ec.message());
    return write_file_atomic(path_, nlohmann::json{{"format", 1}, {"clips", clips}}.dump());
}

}  // namespace fs::gui
