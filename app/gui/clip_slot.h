// ClipSlot: one input of the editor (the style clip, the content clip): the clip shown
// now, the load in flight, and the last error. Owned by the UI thread.
//
// request() starts a load (a BackgroundJob, Retire: background_job.h) and returns at
// once. poll() (once per frame) picks up a finished load: a good clip replaces the shown
// one, a bad one leaves it and sets `error`. Asking again while a load runs supersedes
// it: the old load finishes on its own and its result is dropped, so the newest request
// always wins.
#pragma once

#include "app/gui/background_job.h"
#include "app/gui/clip_loader.h"

#include <memory>
#include <string>

namespace fs::gui {

class ClipSlot {
public:
    enum class Event { None, Loaded, Failed };

    explicit ClipSlot(std::string label) : label_(std::move(label)) {}

    // `mapping_file`: a JSON joint mapping for the clip's rig (empty = automatic).
    void request(const std::string& path, const std::string& mapping_file = {});
    Event poll();

    const std::string& label() const { return label_; }
    bool loading() const { return job_.running(); }
    double loading_seconds() const { return job_.elapsed_s(); }
    const LoadedClip* clip() const { return clip_.get(); }
    const std::string& error() const { return error_; }
    const std::string& requested_path() const { return requested_; }
    const std::string& requested_mapping() const { return requested_mapping_; }
    void clear_error() { error_.clear(); }

private:
    std::string label_;
    std::string requested_, requested_mapping_;
    BackgroundJob<LoadedClip> job_{BackgroundJob<LoadedClip>::Overlap::Retire};
    std::unique_ptr<LoadedClip> clip_;
    std::string error_;
};

}  // namespace fs::gui
