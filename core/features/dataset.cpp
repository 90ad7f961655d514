// Datasets: file discovery, labels, split, statistics, windows, .npy export/import.
#include "core/features/dataset.h"

#include "core/common/atomic_file.h"
#include "core/common/finite.h"
#include "core/common/npy.h"
#include "core/motion/bvh.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <atomic>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <map>
#include <mutex>
#include <set>
#include <sstream>
#include <thread>

namespace fs {

namespace stdfs = std::filesystem;

// ---------------------------------------------------------------------------------------
// Files and labels

namespace {

bool has_bvh_extension(const stdfs::path& p) {
    std::string ext = p.extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
    return ext == ".bvh";
}

std::string base_name(const std::string& path) {
    const size_t slash = path.find_last_of("/\\");
    return slash == std::string::npos ? path : path.substr(slash + 1);
}

bool all_of_chars(const std::string& s, bool hyphen) {
    if (s.empty()) return false;
    for (unsigned char c : s)
        if (!(std::isalnum(c) || (hyphen && c == '-'))) return false;
    return true;
}

// Styles lists found beside the data, cached by file path ("" = looked, not there).
struct StylesCache {
    std::mutex mutex;
    std::map<std::string, std::set<std::string>> lists;   // styles file -> styles
    std::map<std::string, std::string> found;             // folder + dataset -> styles file or ""
};

StylesCache& styles_cache() {
    static StylesCache cache;
    return cache;
}

// nullptr when no list applies; otherwise the set of styles of `dataset`.
const std::set<std::string>* styles_for(const std::string& path, const std::string& dataset) {
    std::error_code ec;
    stdfs::path dir = stdfs::path(path).parent_path();
    if (dir.empty()) dir = ".";
    StylesCache& cache = styles_cache();
    std::lock_guard<std::mutex> lock(cache.mutex);
    const std::string key = dir.string() + "\n" + dataset;
    auto it = cache.found.find(key);
    if (it == cache.found.end()) {
        std::string file;
        stdfs::path d = dir;
        for (int up = 0; up < 3 && file.empty(); ++up) {
            const stdfs::path candidate = d / (dataset + ".styles.txt");
            if (stdfs::is_regular_file(candidate, ec)) file = candidate.string();
            if (!d.has_parent_path() || d.parent_path() == d) break;
            d = d.parent_path();
        }
        it = cache.found.emplace(key, file).first;
        if (!file.empty() && !cache.lists.count(file)) {
            std::set<std::string> styles;
            if (auto text = read_file(file)) {
                std::istringstream in(*text);
                std::string line;
                const std::string prefix = dataset + "_";
                while (std::getline(in, line)) {
                    while (!line.empty() && std::isspace(static_cast<unsigned char>(line.back()))) line.pop_back();
                    size_t b = 0;
                    while (b < line.size() && std::isspace(static_cast<unsigned char>(line[b]))) ++b;
                    line = line.substr(b);
                    if (line.empty()) continue;
                    styles.insert(line.rfind(prefix, 0) == 0 ? line.substr(prefix.size()) : line);
                }
            }
            cache.lists.emplace(file, std::move(styles));
        }
    }
    if (it->second.empty()) return nullptr;
    return &cache.lists.at(it->second);   // std::map nodes are stable
}

}  // namespace

ClipLabel parse_label(const std::string& path) {
    std::string stem = base_name(path);
    if (stem.size() > 4) {
        std::string ext = stem.substr(stem.size() - 4);
        std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
        if (ext == ".bvh") stem.resize(stem.size() - 4);
    }
    std::vector<std::string> parts;
    size_t b = 0;
    for (size_t i = 0; i <= stem.size(); ++i)
        if (i == stem.size() || stem[i] == '_') {
            parts.push_back(stem.substr(b, i - b));
            b = i + 1;
        }
    if (parts.size() != 4) return {};
    const std::string& ds = parts[0];
    if (ds.size() <= 8 || ds.compare(0, 8, "dataset-") != 0) return {};
    for (size_t i = 8; i < ds.size(); ++i)
        if (!std::isdigit(static_cast<unsigned char>(ds[i]))) return {};
    if (!all_of_chars(parts[1], true) || !all_of_chars(parts[2], true) || !all_of_chars(parts[3], false)) return {};
    if (const auto* styles = styles_for(path, ds); styles && !styles->count(parts[2])) return {};
    return ClipLabel{parts[0], parts[1], parts[2], parts[3]};
}

Result<std::vector<std::string>> find_bvh_files(const std::vector<std::string>& paths) {
    std::vector<std::string> files;
    for (const std::string& p : paths) {
        std::error_code ec;
        const stdfs::file_status st = stdfs::status(p, ec);
        if (ec || !stdfs::exists(st)) return file_error(p, "no such file or folder");
        if (stdfs::is_directory(st)) {
            stdfs::recursive_directory_iterator it(p, stdfs::directory_options::skip_permission_denied, ec), end;
            if (ec) return file_error(p, "cannot list folder: " + ec.message());
            for (; it != end; it.increment(ec)) {
                if (ec) return file_error(p, "cannot list folder: " + ec.message());
                std::error_code fec;
                if (has_bvh_extension(it->path()) && it->is_regular_file(fec)) files.push_back(it->path().string());
            }
        } else {
            files.push_back(p);
        }
    }
    std::sort(files.begin(), files.end());
    files.erase(std::unique(files.begin(), files.end()), files.end());
    return files;
}

// ---------------------------------------------------------------------------------------
// Split

double split_hash(const std::string& path) {
    // FNV-1a over the file name, then the splitmix64 finaliser so every bit is mixed.
    uint64_t h = 14695981039346656037ull;
    for (unsigned char c : base_name(path)) {
        h ^= c;
        h *= 1099511628211ull;
    }
    h ^= h >> 30; h *= 0xbf58476d1ce4e5b9ull;
    h ^= h >> 27; h *= 0x94d049bb133111ebull;
    h ^= h >> 31;
    return static_cast<double>(h >> 11) * 0x1.0p-53;
}

bool is_test_clip(const std::string& path, double test_fraction) { return split_hash(path) < test_fraction; }

// ---------------------------------------------------------------------------------------
// Statistics

Standardization compute_standardization(const std::vector<float>& poses, const std::vector<float>& controls,
                                        const std::vector<int64_t>& clip_starts, const std::vector<uint8_t>& split) {
    const int64_t frames = static_cast<int64_t>(std::min(poses.size() / kPoseDim, controls.size() / kControlDim));
    std::vector<double> sp(kPoseDim), sp2(kPoseDim), sc(kControlDim), sc2(kControlDim);
    // Two passes (mean, then squared deviations) for accuracy over 10^5..10^6 frames.
    auto for_train_rows = [&](auto&& fn) {
        for (size_t c = 0; c < clip_starts.size(); ++c) {
            if (c < split.size() && split[c] != 0) continue;
            const int64_t b = std::clamp<int64_t>(clip_starts[c], 0, frames);
            const int64_t e = c + 1 < clip_starts.size() ? std::clamp<int64_t>(clip_starts[c + 1], b, frames) : frames;
            for (int64_t r = b; r < e; ++r) fn(r);
        }
    };
    int64_t count = 0;
    for_train_rows([&](int64_t r) {
        ++count;
        for (int k = 0; k < kPoseDim; ++k) sp[k] += poses[r * kPoseDim + k];
        for (int k = 0; k < kControlDim; ++k) sc[k] += controls[r * kControlDim + k];
    });
    Standardization s;
    s.pose_mean.assign(kPoseDim, 0.0f);
    s.pose_std.assign(kPoseDim, 1.0f);
    s.control_mean.assign(kControlDim, 0.0f);
    s.control_std.assign(kControlDim, 1.0f);
    if (count == 0) return s;
    for (auto& v : sp) v /= static_cast<double>(count);
    for (auto& v : sc) v /= static_cast<double>(count);
    for_train_rows([&](int64_t r) {
        for (int k = 0; k < kPoseDim; ++k) { const double d = poses[r * kPoseDim + k] - sp[k]; sp2[k] += d * d; }
        for (int k = 0; k < kControlDim; ++k) { const double d = controls[r * kControlDim + k] - sc[k]; sc2[k] += d * d; }
    });
    for (int k = 0; k < kPoseDim; ++k) {
        s.pose_mean[k] = static_cast<float>(sp[k]);
        s.pose_std[k] = std::max(kStdFloor, static_cast<float>(std::sqrt(sp2[k] / static_cast<double>(count))));
    }
    for (int k = 0; k < kControlDim; ++k) {
        s.control_mean[k] = static_cast<float>(sc[k]);
        s.control_std[k] = std::max(kStdFloor, static_cast<float>(std::sqrt(sc2[k] / static_cast<double>(count))));
    }
    return s;
}

// ---------------------------------------------------------------------------------------
// Building

Result<CanonicalMotion> load_canonical(const std::string& path) { return load_canonical(path, nullptr); }

Result<CanonicalMotion> load_canonical(const std::string& path, Clip* keep) {
    auto clip = read_bvh(path);
    if (!clip) return clip.error();
    auto c = to_canonical(*clip);
    if (keep) *keep = std::move(clip).value();
    if (!c) return in_file(c.error(), path);
    return c;
}

namespace {

struct Loaded {
    bool ok = false;
    std::string reason;
    std::vector<std::string> warnings;
    PoseFeatures features;
};

Loaded load_one(const std::string& path, const DatasetOptions& options) {
    Loaded out;
    Clip read;
    auto motion = options.loader ? options.loader(path) : load_canonical(path, &read);
    out.warnings = std::move(read.warnings);
    if (!motion) {
        const Error& e = motion.error();
        out.reason = e.file.empty() ? path + ": " + e.str() : e.str();
        return out;
    }
    out.features = compute_features(*motion);
    if (out.features.num_frames < options.min_frames) {
        out.reason = path + ": " + std::to_string(out.features.num_frames) + " frames, fewer than the minimum " +
                     std::to_string(options.min_frames);
        return out;
    }
    if (!all_finite(out.features.poses) || !all_finite(out.features.controls)) {
        out.reason = path + ": non-finite joint positions";
        return out;
    }
    out.ok = true;
    return out;
}

}  // namespace

Result<Dataset> build_dataset(const std::vector<std::string>& paths, const DatasetOptions& options) {
    auto files = find_bvh_files(paths);
    if (!files) return files.error();
    if (files->empty()) return make_error("no .bvh files found");
    std::vector<std::string> excluded;
    if (!options.exclude_styles.empty()) {
        std::vector<std::string> kept;
        std::vector<int> hits(options.exclude_styles.size(), 0);
        for (const std::string& f : *files) {
            const ClipLabel label = parse_label(f);
            const auto it = std::find(options.exclude_styles.begin(), options.exclude_styles.end(), label.style);
            if (label.labeled() && it != options.exclude_styles.end()) {
                ++hits[static_cast<size_t>(it - options.exclude_styles.begin())];
                excluded.push_back(f);
            } else {
                kept.push_back(f);
            }
        }
        for (size_t i = 0; i < hits.size(); ++i)
            if (hits[i] == 0)
                return make_error("exclude style '" + options.exclude_styles[i] + "': no labeled clip has this style");
        if (kept.empty()) return make_error("every clip is of an excluded style");
        *files = std::move(kept);
    }

    // Workers take files by index from a shared counter; results land by index, so the
    // order (and everything downstream) does not depend on the thread count or timing.
    std::vector<Loaded> loaded(files->size());
    std::atomic<size_t> next{0};
    auto work = [&] {
        for (size_t i; (i = next.fetch_add(1)) < files->size();) loaded[i] = load_one((*files)[i], options);
    };
    const int threads = std::clamp(options.threads, 1, 64);
    std::vector<std::thread> pool;
    for (int k = 1; k < threads && static_cast<size_t>(k) < files->size(); ++k) pool.emplace_back(work);
    work();
    for (auto& t : pool) t.join();

    Dataset data;
    data.excluded = std::move(excluded);
    std::vector<double> hashes;
    int64_t rows = 0;
    for (size_t i = 0; i < files->size(); ++i) {
        if (!loaded[i].ok) { data.skipped.push_back(loaded[i].reason); continue; }
        for (std::string& w : loaded[i].warnings) data.warnings.push_back(std::move(w));
        rows += loaded[i].features.num_frames;
    }
    data.poses.reserve(static_cast<size_t>(rows) * kPoseDim);
    data.controls.reserve(static_cast<size_t>(rows) * kControlDim);
    for (size_t i = 0; i < files->size(); ++i) {
        if (!loaded[i].ok) continue;
        const std::string& path = (*files)[i];
        PoseFeatures& f = loaded[i].features;
        data.paths.push_back(path);
        data.labels.push_back(parse_label(path));
        data.clip_starts.push_back(data.num_frames());
        data.split.push_back(is_test_clip(path, options.test_fraction) ? 1 : 0);
        hashes.push_back(split_hash(path));
        data.poses.insert(data.poses.end(), f.poses.begin(), f.poses.end());
        data.controls.insert(data.controls.end(), f.controls.begin(), f.controls.end());
        f = PoseFeatures{};
    }
    if (data.num_clips() == 0) {
        std::string why = "no usable clip among " + std::to_string(files->size()) + " file(s)";
        if (!data.skipped.empty()) why += "; first: " + data.skipped.front();
        return make_error(why);
    }

    // Keep both sides non-empty when there is anything to split.
    const int m = data.num_clips();
    const int tests = static_cast<int>(std::count(data.split.begin(), data.split.end(), 1));
    if (m >= 2 && options.test_fraction > 0 && tests == 0)
        data.split[std::min_element(hashes.begin(), hashes.end()) - hashes.begin()] = 1;
    if (tests == m)
        data.split[std::max_element(hashes.begin(), hashes.end()) - hashes.begin()] = 0;

    data.stats = compute_standardization(data.poses, data.controls, data.clip_starts, data.split);
    data.stats.standardize(data.poses.data(), data.controls.data(), data.num_frames());
    return data;
}

// ---------------------------------------------------------------------------------------
// Windows

int64_t count_windows(const Dataset& data, int length, int overlap) {
    if (length < 1 || overlap < 0 || overlap >= length) return 0;
    const int stride = length - overlap;
    int64_t n = 0;
    for (int c = 0; c < data.num_clips(); ++c) {
        const int64_t frames = data.clip_end(c) - data.clip_starts[static_cast<size_t>(c)];
        if (frames >= length) n += (frames - length) / stride + 1;
    }
    return n;
}

// ---------------------------------------------------------------------------------------
// .npy export / import

namespace {

Status check_consistent(const Dataset& d) {
    const int64_t n = d.num_frames();
    const size_t m = d.clip_starts.size();
    if (d.poses.size() != static_cast<size_t>(n) * kPoseDim) return make_error("dataset: poses and controls disagree on the frame count");
    if (d.split.size() != m || d.paths.size() != m || d.labels.size() != m)
        return make_error("dataset: per-clip arrays have different lengths");
    for (size_t c = 0; c < m; ++c)
        if ((c == 0 && d.clip_starts[0] != 0) || (c > 0 && d.clip_starts[c] <= d.clip_starts[c - 1]) || d.clip_starts[c] >= n)
            return make_error("dataset: clip_starts must start at 0 and increase strictly below the frame count");
    if (d.stats.pose_mean.size() != kPoseDim || d.stats.pose_std.size() != kPoseDim ||
        d.stats.control_mean.size() != kControlDim || d.stats.control_std.size() != kControlDim)
        return make_error("dataset: standardization statistics have the wrong sizes");
    return ok_status();
}

std::string join(const std::string& dir, const char* name) { return (stdfs::path(dir) / name).string(); }

}  // namespace

Status export_npy(const Dataset& d, const std::string& dir) {
    if (d.num_clips() == 0) return make_error("dataset: nothing to export (no clips)");
    if (auto s = check_consistent(d); !s) return s;
    std::error_code ec;
    stdfs::create_directories(dir, ec);
    if (ec || !stdfs::is_directory(dir, ec)) return file_error(dir, "cannot create folder: " + ec.message());

    const int64_t n = d.num_frames(), m = d.num_clips();
    Status s = write_npy(join(dir, "poses.npy"), {n, kPoseDim}, d.poses.data());
    if (s) s = write_npy(join(dir, "controls.npy"), {n, kControlDim}, d.controls.data());
    if (s) s = write_npy(join(dir, "pose_mean.npy"), {kPoseDim}, d.stats.pose_mean.data());
    if (s) s = write_npy(join(dir, "pose_std.npy"), {kPoseDim}, d.stats.pose_std.data());
    if (s) s = write_npy(join(dir, "control_mean.npy"), {kControlDim}, d.stats.control_mean.data());
    if (s) s = write_npy(join(dir, "control_std.npy"), {kControlDim}, d.stats.control_std.data());
    if (s) s = write_npy(join(dir, "clip_starts.npy"), {m}, d.clip_starts.data());
    if (s) s = write_npy(join(dir, "split.npy"), {m}, d.split.data());
    if (!s) return s;

    nlohmann::json clips = nlohmann::json::array();
    for (int c = 0; c < m; ++c) {
        const ClipLabel& l = d.labels[c];
        clips.push_back({{"path", d.paths[c]}, {"dataset", l.dataset}, {"content", l.content}, {"style", l.style},
                         {"id", l.id}, {"frames", d.clip_end(c) - d.clip_starts[c]}, {"start", d.clip_starts[c]},
                         {"split", d.split[c] ? "test" : "train"}});
    }
    nlohmann::json doc = {{"fps", kCanonicalFps}, {"clips", clips}, {"skipped", d.skipped}};
    return write_file_atomic(join(dir, "labels.json"), doc.dump(1) + "\n");
}

Result<Dataset> import_npy(const std::string& dir) {
    Dataset d;
    auto read_float = [&](const char* name, std::vector<int64_t> want, std::vector<float>& out, bool required) -> Status {
        const std::string path = join(dir, name);
        std::error_code ec;
        if (!required && !stdfs::exists(path, ec)) return ok_status();
        auto a = read_npy(path);
        if (!a) return a.error();
        if (a->type != NpyType::F32 && a->type != NpyType::F64) return file_error(path, "expected a float array");
        for (size_t k = 0; k < want.size(); ++k)
            if (want[k] < 0) want[k] = a->shape.size() == want.size() ? a->shape[k] : -1;
        if (a->shape != want) {
            std::string got;
            for (size_t k = 0; k < a->shape.size(); ++k) {
                if (k) got.push_back(',');
                got.append(std::to_string(a->shape[k]));
            }
            return file_error(path, "unexpected shape (" + got + ")");
        }
        out = a->to_f32();
        return ok_status();
    };
    if (auto s = read_float("poses.npy", {-1, kPoseDim}, d.poses, true); !s) return s.error();
    const int64_t n = static_cast<int64_t>(d.poses.size() / kPoseDim);
    if (auto s = read_float("controls.npy", {n, kControlDim}, d.controls, true); !s) return s.error();

    const std::string starts_path = join(dir, "clip_starts.npy");
    auto starts = read_npy(starts_path);
    if (!starts) return starts.error();
    if (starts->shape.size() != 1 || (starts->type != NpyType::I64 && starts->type != NpyType::I32))
        return file_error(starts_path, "expected a 1-d integer array");
    d.clip_starts = starts->to_i64();
    const int64_t m = static_cast<int64_t>(d.clip_starts.size());
    for (int64_t c = 0; c < m; ++c)
        if ((c == 0 && d.clip_starts[0] != 0) || (c > 0 && d.clip_starts[c] <= d.clip_starts[c - 1]) || d.clip_starts[c] >= n)
            return file_error(starts_path, "clip starts must begin at 0 and increase strictly below " + std::to_string(n));

    const std::string split_path = join(dir, "split.npy");
    std::error_code ec;
    if (stdfs::exists(split_path, ec)) {
        auto sp = read_npy(split_path);
        if (!sp) return sp.error();
        if (sp->shape != std::vector<int64_t>{m} || sp->type != NpyType::U8)
            return file_error(split_path, "expected (" + std::to_string(m) + ",) uint8");
        d.split = sp->bytes;
        for (uint8_t v : d.split)
            if (v > 1) return file_error(split_path, "split values must be 0 (train) or 1 (test)");
    } else {
        d.split.resize(static_cast<size_t>(m));
        for (int64_t c = 0; c < m; ++c) d.split[c] = c % 10 == 9 ? 1 : 0;
        if (m > 0 && m < 10) d.split[m - 1] = 1;
    }

    d.stats.pose_mean.assign(kPoseDim, 0.0f);
    d.stats.pose_std.assign(kPoseDim, 1.0f);
    d.stats.control_mean.assign(kControlDim, 0.0f);
    d.stats.control_std.assign(kControlDim, 1.0f);
    if (auto s = read_float("pose_mean.npy", {kPoseDim}, d.stats.pose_mean, false); !s) return s.error();
    if (auto s = read_float("pose_std.npy", {kPoseDim}, d.stats.pose_std, false); !s) return s.error();
    if (auto s = read_float("control_mean.npy", {kControlDim}, d.stats.control_mean, false); !s) return s.error();
    if (auto s = read_float("control_std.npy", {kControlDim}, d.stats.control_std, false); !s) return s.error();
    for (float v : d.stats.pose_std)
        if (!(v > 0) || !std::isfinite(v)) return file_error(join(dir, "pose_std.npy"), "standard deviations must be positive");
    for (float v : d.stats.control_std)
        if (!(v > 0) || !std::isfinite(v)) return file_error(join(dir, "control_std.npy"), "standard deviations must be positive");

    d.paths.assign(static_cast<size_t>(m), "");
    d.labels.assign(static_cast<size_t>(m), ClipLabel{});
    const std::string labels_path = join(dir, "labels.json");
    if (stdfs::exists(labels_path, ec)) {
        auto text = read_file(labels_path);
        if (!text) return text.error();
        const nlohmann::json doc = nlohmann::json::parse(*text, nullptr, false);
        if (doc.is_discarded() || !doc.is_object()) return file_error(labels_path, "not a JSON object");
        auto clips = doc.find("clips");
        if (clips == doc.end() || !clips->is_array() || static_cast<int64_t>(clips->size()) != m)
            return file_error(labels_path, "expected \"clips\": an array of " + std::to_string(m) + " entries");
        auto str = [](const nlohmann::json& o, const char* key) {
            auto it = o.find(key);
            return it != o.end() && it->is_string() ? it->get<std::string>() : std::string();
        };
        for (int64_t c = 0; c < m; ++c) {
            const nlohmann::json& e = (*clips)[static_cast<size_t>(c)];
            if (!e.is_object()) return file_error(labels_path, "clip " + std::to_string(c) + " is not an object");
            d.paths[c] = str(e, "path");
            d.labels[c] = ClipLabel{str(e, "dataset"), str(e, "content"), str(e, "style"), str(e, "id")};
        }
        if (auto sk = doc.find("skipped"); sk != doc.end() && sk->is_array())
            for (const auto& v : *sk)
                if (v.is_string()) d.skipped.push_back(v.get<std::string>());
    }
    return d;
}

}  // namespace fs
