// CodeCache: the library's style codes on disk, so a second start is instant.
//
// One JSON file per model, $XDG_CACHE_HOME/flowstyle/style-codes-<model key>.json
// (~/.cache when XDG_CACHE_HOME is unset or not absolute): the model key is a 64-bit
// FNV-1a hash of the model file's bytes (flow::fnv1a64, core/flow/model_file.h), so a retrained model never reuses old codes. Per
// clip it stores the clip file's FNV-1a hash and modification time (ns) next to the code
// (core/style/style_code.h, 126 floats), the clip's root motion (core/style/style_space.h:
// forward speed and turning rate, which the map takes out), the rig name and frame count the
// Library shows. An entry is used only when both hash and mtime match the file now; an entry
// of an older cache without the root motion is not used (that clip is embedded again). Written with
// write_file_atomic (core/common/atomic_file.h); a missing, unreadable or malformed cache
// is treated as empty (it is only a cache) and the reason kept in load_error().
#pragma once

#include "core/common/error.h"
#include "core/style/style_space.h"

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace fs::gui {

// The folder: $XDG_CACHE_HOME/flowstyle, else $HOME/.cache/flowstyle; empty when neither is set.
std::string cache_folder();

// A file's identity for the cache: FNV-1a of its bytes and its mtime (ns since the epoch).
struct FileStamp {
    uint64_t hash = 0;
    int64_t mtime_ns = 0;
    bool operator==(const FileStamp&) const = default;
};
Result<FileStamp> stamp_file(const std::string& path);

struct CachedCode {
    FileStamp stamp;
    std::vector<float> code;
    style::RootMotion root;
    std::string rig;
    int frames = 0;
};

class CodeCache {
public:
    // Opens (reads) the cache of `model_key` in `folder`; empty folder: memory only.
    CodeCache(std::string folder, uint64_t model_key);

    const std::string& path() const { return path_; }
    const std::string& load_error() const { return load_error_; }
    size_t size() const { return entries_.size(); }

    // The entry for `clip_path` when its stamp matches.
    std::optional<CachedCode> find(const std::string& clip_path, const FileStamp& stamp) const;
    void put(const std::string& clip_path, CachedCode c);
    // Writes the file atomically (creating the folder); ok when memory only.
    Status save() const;

private:
    std::string path_;
    std::string load_error_;
    std::map<std::string, CachedCode> entries_;
};

}  // namespace fs::gui
