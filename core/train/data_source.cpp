#include "core/train/data_source.h"

#include "core/common/atomic_file.h"
#include "core/flow/model_file.h"

#include <cstdio>
#include <filesystem>
#include <system_error>

namespace fs::train {

namespace stdfs = std::filesystem;

bool is_features_dir(const std::string& path) {
    std::error_code ec;
    return stdfs::is_directory(path, ec) && stdfs::is_regular_file(stdfs::path(path) / "poses.npy", ec);
}

Result<std::string> source_key(const std::vector<std::string>& files, const DatasetOptions& options) {
    std::string text = "flowstyle-features-cache-v1\n";
    char buf[128];
    std::snprintf(buf, sizeof buf, "test_fraction=%.17g min_frames=%d\n", options.test_fraction, options.min_frames);
    text += buf;
    for (const auto& f : files) {
        std::error_code ec;
        const stdfs::path abs = stdfs::absolute(f, ec);
        const auto size = stdfs::file_size(f, ec);
        if (ec) return file_error(f, "cannot stat: " + ec.message());
        const auto mtime = stdfs::last_write_time(f, ec);
        if (ec) return file_error(f, "cannot stat: " + ec.message());
        text += abs.string() + "\t" + std::to_string(size) + "\t" +
                std::to_string(static_cast<long long>(mtime.time_since_epoch().count())) + "\n";
    }
    std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(flow::fnv1a64(text)));
    return std::string(buf);
}

Result<Dataset> load_data(const std::vector<std::string>& paths, const std::string& cache_dir,
                          const DatasetOptions& options, DataSourceInfo* info) {
    DataSourceInfo local;
    DataSourceInfo& in = info ? *info : local;
    in = {};
    if (paths.empty()) return make_error("no data given");
    bool any_features = false;
    for (const auto& p : paths) any_features |= is_features_dir(p);
    if (any_features) {
        if (paths.size() != 1)
            return make_error("give either one features directory or BVH files and folders, not a mix of several");
        in.from_features_dir = true;
        return import_npy(paths[0]);
    }
    auto files = find_bvh_files(paths);
    if (!files) return files.error();
    if (files->empty()) return make_error("no .bvh files under the given paths (and no features directory with poses.npy)");
    in.files = static_cast<int>(files->size());
    if (cache_dir.empty()) return build_dataset(*files, options);

    auto key = source_key(*files, options);
    if (!key) return key.error();
    in.cache_dir = cache_dir;
    const std::string key_path = (stdfs::path(cache_dir) / "source.key").string();
    if (is_features_dir(cache_dir)) {
        auto stored = read_file(key_path);
        if (stored && *stored == *key + "\n") {
            auto cached = import_npy(cache_dir);
            if (cached) {
                in.cache_hit = true;
                return cached;
            }
        }
    }
    auto built = build_dataset(*files, options);
    if (!built) return built.error();
    std::error_code ec;
    stdfs::create_directories(cache_dir, ec);
    if (ec) return file_error(cache_dir, "cannot create the features cache: " + ec.message());
    // The key goes last: a half-written cache never matches.
    stdfs::remove(key_path, ec);
    if (auto st = export_npy(*built, cache_dir); !st) return st.error();
    if (auto st = write_file_atomic(key_path, *key + "\n"); !st) return st.error();
    auto back = import_npy(cache_dir);
    if (!back) return back.error();
    back->skipped = built->skipped;
    return back;
}

}  // namespace fs::train
