// Library: the clips the animator can pick styles and contents from: the bundled
// assets/clips, folders the user adds (File > Add folder, or a folder dropped on the
// window) and single clips (the script's `load`, clips opened as style or content).
//
// Each clip gets its style code (core/style/style_code.h, what `flowstyle-cli embed`
// writes) on the library's own worker thread, with its own copy of the model (a FlowModel
// is not thread-safe and the Synthesizer uses the other). Codes come from the on-disk
// cache (code_cache.h) when the file is unchanged, so a second start embeds nothing. When
// the queue runs dry the worker fits the map over the library's style space (the codes
// with what the clips' root motion explains taken out, core/style/style_space.h, once there
// are style::kMinRootMotionClips of them): t-SNE into the plane (core/analysis/tsne.h,
// normalised by style_map.h) and PCA (core/analysis/pca.h, the latent sliders), and saves
// the cache. The UI thread calls poll() once per frame and
// never waits; entries() and map() are its snapshot.
//
// Paths are kept absolute and lexically normal, so the same file added twice is one entry.
#pragma once

#include "app/gui/clip_labels.h"
#include "core/analysis/pca.h"
#include "core/common/error.h"
#include "core/style/style_space.h"

#include <condition_variable>
#include <deque>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

namespace fs::gui {

struct LibraryEntry {
    enum class State { Waiting, Embedded, Failed };
    std::string path;            // absolute
    std::string name;            // file name without .bvh
    ClipLabels labels;           // from the file name (clip_labels.h)
    std::string folder;          // the folder it was added with ("" for single clips)
    State state = State::Waiting;
    std::string rig;             // core's mapping name (JointMapping::rig), once read
    int frames = 0;              // at the file's rate
    std::string error;           // why it failed (the reader's file:line:col message)
    std::vector<float> code;     // kStyleCodeDim, once embedded
    style::RootMotion root;      // the clip's, once embedded
    bool from_cache = false;
};

// The map over the embedded entries (in entry order).
struct LibraryMap {
    std::vector<int> entries;    // entry index of each point
    std::vector<float> xy;       // points x 2, [0, 1] over the map's extent (style_map.h)
    std::vector<float> codes;    // points x kStyleCodeDim: the style space's (root motion out), or the
                                 // codes as they are below style::kMinRootMotionClips points
    bool root_motion_removed = false;   // codes is the style space's
    bool metric = false;         // xy from the codes through the model's style metric (core/style/style_metric.h)
    analysis::Pca pca;           // of those codes; k = 0 when fewer than 3 points
    std::string error;           // why there is no map (too few clips, t-SNE failed)
    int version = 0;             // bumps each time the map is refitted
};

class Library {
public:
    Library();
    ~Library();
    Library(const Library&) = delete;
    Library& operator=(const Library&) = delete;

    // The model that embeds; every entry is embedded again with it (from its cache).
    void set_model(const std::string& model_path);
    // Every *.bvh under `folder` (recursively, sorted); returns how many were new.
    Result<int> add_folder(const std::string& folder);
    // One clip; returns its entry index (the existing one when it is there already).
    int add_file(const std::string& path);

    // Takes what the worker finished; true when entries or the map changed.
    bool poll();

    const std::vector<LibraryEntry>& entries() const { return entries_; }
    const LibraryMap& map() const { return map_; }
    const std::vector<std::string>& folders() const { return folders_; }
    int find(const std::string& path) const;   // entry index, -1 when not there
    // Entries resolved (embedded or failed) out of all, and whether work is left.
    int resolved() const;
    // Whether embedding or a map fit is still to come (false without a model: nothing will be).
    bool busy() const { return has_model_ && (pending_work_ > 0 || map_stale_ || fit_in_flight_); }
    bool has_model() const { return has_model_; }
    const std::string& model_error() const { return model_error_; }
    const std::string& cache_path() const { return cache_path_; }
    static std::string normal_path(const std::string& path);

private:
    struct Shared;
    struct Done;
    void worker();
    void enqueue(int index);

    std::vector<LibraryEntry> entries_;
    std::vector<std::string> folders_;
    LibraryMap map_;
    std::string model_error_, cache_path_;
    int pending_work_ = 0;    // embeddings queued or running on the worker
    bool map_stale_ = false;  // codes changed since the last map
    std::vector<int> pending_entries_;   // the points of the fit in flight
    bool fit_in_flight_ = false;
    bool has_model_ = false;
    std::unique_ptr<Shared> shared_;
    std::thread thread_;      // last: starts after the members above exist
};

}  // namespace fs::gui
