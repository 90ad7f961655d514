#include "app/gui/library.h"

#include "app/gui/choices.h"
#include "app/gui/clip_loader.h"
#include "app/gui/code_cache.h"
#include "app/gui/style_map.h"
#include "core/analysis/tsne.h"
#include "core/common/atomic_file.h"
#include "core/flow/model_file.h"
#include "core/style/style_code.h"
#include "core/style/style_metric.h"

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <map>
#include <optional>

namespace fs::gui {

namespace stdfs = std::filesystem;

// A finished embedding, for entry `index` under model generation `generation`.
struct Library::Done {
    int index = 0;
    int generation = 0;
    LibraryEntry::State state = LibraryEntry::State::Failed;
    std::string rig, error;
    int frames = 0;
    std::vector<float> code;
    style::RootMotion root;
    bool from_cache = false;
};

// What the UI and the worker share, under `mutex`.
struct Library::Shared {
    std::mutex mutex;
    std::condition_variable wake;
    bool stop = false;
    int generation = 0;                        // bumps with every set_model
    std::string model_path;                    // to load (generation's model)
    bool model_changed = false;
    struct Task { int index; std::string path; };
    std::deque<Task> tasks;
    std::vector<Done> done;
    struct Fit { std::vector<float> codes; std::vector<style::RootMotion> roots; };   // points x dim, points
    std::optional<Fit> fit;                    // a fit request
    std::optional<LibraryMap> fitted;
    std::string model_error, cache_path;
};

std::string Library::normal_path(const std::string& path) {
    std::error_code ec;
    const stdfs::path abs = stdfs::absolute(path, ec);
    return (ec ? stdfs::path(path) : abs).lexically_normal().string();
}

Library::Library() : shared_(std::make_unique<Shared>()) { thread_ = std::thread([this] { worker(); }); }

Library::~Library() {
    {
        std::lock_guard<std::mutex> lock(shared_->mutex);
        shared_->stop = true;
    }
    shared_->wake.notify_all();
    thread_.join();
}

void Library::set_model(const std::string& model_path) {
    std::lock_guard<std::mutex> lock(shared_->mutex);
    ++shared_->generation;
    shared_->model_path = model_path;
    shared_->model_changed = true;
    shared_->model_error.clear();
    shared_->tasks.clear();
    has_model_ = !model_path.empty();
    for (size_t i = 0; i < entries_.size(); ++i) {
        entries_[i].state = LibraryEntry::State::Waiting;
        entries_[i].code.clear();
        shared_->tasks.push_back({static_cast<int>(i), entries_[i].path});
    }
    pending_work_ = static_cast<int>(entries_.size());
    map_stale_ = true;
    shared_->wake.notify_all();
}

void Library::enqueue(int index) {
    {
        std::lock_guard<std::mutex> lock(shared_->mutex);
        shared_->tasks.push_back({index, entries_[static_cast<size_t>(index)].path});
    }
    ++pending_work_;
    map_stale_ = true;
    shared_->wake.notify_all();
}

int Library::find(const std::string& path) const {
    const std::string p = normal_path(path);
    for (size_t i = 0; i < entries_.size(); ++i)
        if (entries_[i].path == p) return static_cast<int>(i);
    return -1;
}

int Library::add_file(const std::string& path) {
    if (const int i = find(path); i >= 0) return i;
    LibraryEntry e;
    e.path = normal_path(path);
    e.name = stdfs::path(e.path).stem().string();
    e.labels = parse_clip_labels(e.path);
    entries_.push_back(std::move(e));
    const int index = static_cast<int>(entries_.size()) - 1;
    enqueue(index);
    return index;
}

Result<int> Library::add_folder(const std::string& folder) {
    const std::string dir = normal_path(folder);
    std::error_code ec;
    if (!stdfs::is_directory(dir, ec)) return file_error(folder, "not a folder");
    std::vector<std::string> files;
    for (stdfs::recursive_directory_iterator it(dir, stdfs::directory_options::skip_permission_denied, ec), end; !ec && it != end;
         it.increment(ec)) {
        std::string ext = it->path().extension().string();
        std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
        if (ext == ".bvh" && it->is_regular_file(ec)) files.push_back(it->path().string());
    }
    if (ec) return file_error(folder, "could not list the folder: " + ec.message());
    std::sort(files.begin(), files.end());
    if (std::find(folders_.begin(), folders_.end(), dir) == folders_.end()) folders_.push_back(dir);
    int added = 0;
    for (const std::string& f : files) {
        const size_t before = entries_.size();
        const int i = add_file(f);
        if (entries_.size() > before) {
            entries_[static_cast<size_t>(i)].folder = dir;
            ++added;
        }
    }
    return added;
}

int Library::resolved() const {
    return static_cast<int>(std::count_if(entries_.begin(), entries_.end(), [](const LibraryEntry& e) {
        return e.state != LibraryEntry::State::Waiting;
    }));
}

bool Library::poll() {
    bool changed = false;
    std::vector<Done> done;
    std::optional<LibraryMap> fitted;
    int generation = 0;
    {
        std::lock_guard<std::mutex> lock(shared_->mutex);
        done.swap(shared_->done);
        fitted.swap(shared_->fitted);
        generation = shared_->generation;
        model_error_ = shared_->model_error;
        cache_path_ = shared_->cache_path;
    }
    for (Done& d : done) {
        if (d.generation != generation) continue;   // embedded with a model since replaced
        LibraryEntry& e = entries_[static_cast<size_t>(d.index)];
        e.state = d.state;
        e.rig = std::move(d.rig);
        e.error = std::move(d.error);
        e.frames = d.frames;
        e.code = std::move(d.code);
        e.root = d.root;
        e.from_cache = d.from_cache;
        --pending_work_;
        changed = true;
    }
    if (fitted) {
        const int v = map_.version;
        map_ = std::move(*fitted);
        map_.version = v + 1;
        map_.entries = pending_entries_;
        fit_in_flight_ = false;
        changed = true;
    }
    if (!fit_in_flight_ && pending_work_ == 0 && map_stale_) {
        // Refit over every embedded clip, on the worker.
        Shared::Fit fit;
        pending_entries_.clear();
        for (size_t i = 0; i < entries_.size(); ++i)
            if (entries_[i].state == LibraryEntry::State::Embedded) {
                pending_entries_.push_back(static_cast<int>(i));
                fit.codes.insert(fit.codes.end(), entries_[i].code.begin(), entries_[i].code.end());
                fit.roots.push_back(entries_[i].root);
            }
        map_stale_ = false;
        fit_in_flight_ = true;
        std::lock_guard<std::mutex> lock(shared_->mutex);
        shared_->fit = std::move(fit);
        shared_->wake.notify_all();
    }
    return changed;
}

void Library::worker() {
    std::unique_ptr<flow::LoadedModel> model;
    std::unique_ptr<CodeCache> cache;
    bool cache_dirty = false;
    std::unique_lock<std::mutex> lock(shared_->mutex);
    for (;;) {
        shared_->wake.wait(lock, [&] {
            return shared_->stop || shared_->model_changed || (model && !shared_->tasks.empty()) || shared_->fit.has_value() ||
                   (!model && !shared_->tasks.empty() && !shared_->model_error.empty());
        });
        if (shared_->stop) return;
        const int generation = shared_->generation;
        if (shared_->model_changed) {
            shared_->model_changed = false;
            const std::string path = shared_->model_path;
            lock.unlock();
            std::string error;
            auto loaded = flow::load_model(path);
            std::unique_ptr<CodeCache> next_cache;
            if (loaded) {
                auto bytes = read_file(path);
                next_cache = std::make_unique<CodeCache>(cache_folder(), bytes ? flow::fnv1a64(*bytes) : 0);
            } else {
                error = loaded.error().str();
            }
            lock.lock();
            if (generation != shared_->generation) continue;   // replaced while loading
            model = loaded ? std::make_unique<flow::LoadedModel>(std::move(loaded).value()) : nullptr;
            cache = std::move(next_cache);
            cache_dirty = false;
            shared_->model_error = error;
            shared_->cache_path = cache ? cache->path() + (cache->load_error().empty() ? "" : " (" + cache->load_error() + ")") : "";
            continue;
        }
        if (!shared_->tasks.empty()) {
            const Shared::Task task = shared_->tasks.front();
            shared_->tasks.pop_front();
            lock.unlock();
            Done d;
            d.index = task.index;
            d.generation = generation;
            if (!model) {
                d.error = "no model to embed with";
            } else if (auto stamp = stamp_file(task.path); !stamp) {
                d.error = stamp.error().str();
            } else if (auto hit = cache->find(task.path, *stamp)) {
                d.state = LibraryEntry::State::Embedded;
                d.rig = hit->rig;
                d.frames = hit->frames;
                d.code = std::move(hit->code);
                d.root = hit->root;
                d.from_cache = true;
            } else if (auto clip = load_clip(task.path); !clip) {
                d.error = clip.error().str();
            } else {
                d.rig = clip->mapping.rig;
                d.frames = clip->source_frames;
                if (!clip->motion) {
                    d.error = task.path + ": does not map to the canonical skeleton: " + clip->canonical_error;
                } else if (auto code = style::embed_clip(model->model, model->stats, *clip->motion); !code) {
                    d.error = task.path + ": " + code.error().message;
                } else {
                    d.state = LibraryEntry::State::Embedded;
                    d.code = std::move(code).value();
                    d.root = style::root_motion(*clip->motion);
                    cache->put(task.path, CachedCode{*stamp, d.code, d.root, d.rig, d.frames});
                    cache_dirty = true;
                }
            }
            lock.lock();
            shared_->done.push_back(std::move(d));
            continue;
        }
        if (shared_->fit) {
            Shared::Fit fit = std::move(*shared_->fit);
            shared_->fit.reset();
            lock.unlock();
            LibraryMap m;
            const int d = style::kStyleCodeDim, n = static_cast<int>(fit.roots.size());
            std::vector<float> codes = std::move(fit.codes);
            // The map's positions come from the model's style metric where it has one
            // (core/style/style_metric.h); the sliders stay in the style space's codes.
            std::vector<float> placed;
            if (model && !model->style_metric.empty()) {
                if (auto mapped = style::apply_style_metric(model->style_metric, codes, fit.roots)) {
                    placed = std::move(mapped).value();
                    m.metric = true;
                } else {
                    m.error = mapped.error().str();
                }
            }
            if (auto space = style::library_style_space(codes, fit.roots)) {
                codes = std::move(space).value();
                m.root_motion_removed = n >= style::kMinRootMotionClips;
            } else {
                m.error = space.error().str();
            }
            m.codes = codes;
            if (n < 2) {
                m.error = "the map needs at least two embedded clips";
            } else if (m.error.empty()) {
                auto t = m.metric ? analysis::tsne(placed.data(), n, model->style_metric.dims) : analysis::tsne(codes.data(), n, d);
                if (!t)
                    m.error = "t-SNE: " + t.error().str();
                else
                    m.xy = normalise_map(t->y);
                auto p = analysis::fit_pca(codes.data(), n, d, std::min(kLatentSliders, n - 1));
                if (p) m.pca = std::move(p).value();
            }
            std::string save_error;
            if (cache && cache_dirty) {
                if (Status st = cache->save(); !st) save_error = st.error().str();
                cache_dirty = false;
            }
            lock.lock();
            if (!save_error.empty()) shared_->cache_path = "not saved: " + save_error;
            shared_->fitted = std::move(m);
            continue;
        }
    }
}

}  // namespace fs::gui
