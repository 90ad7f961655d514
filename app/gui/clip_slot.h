// ClipSlot: one input of the editor (the style clip, the content clip): the clip shown
// now, the load in flight, and the last error. Owned by the UI thread.
//
// request() starts a LoadJob and returns at once. poll() (once per frame) picks up a
// finished job: a good clip replaces the shown one, a bad one leaves it and sets `error`.
// Asking again while a load runs supersedes it: the old job finishes in `retired_` and
// its result is dropped, so the newest request always wins.
#pragma once

#include "app/gui/clip_loader.h"

#include <memory>
#include <string>
#include <vector>

namespace fs::gui {

class ClipSlot {
public:
    enum class Event { None, Loaded, Failed };

    explicit ClipSlot(std::string label) : label_(std::move(label)) {}

    void request(const std::string& path);
    Event poll();

    const std::string& label() const { return label_; }
    bool loading() const { return job_ != nullptr; }
    const LoadJob* job() const { return job_.get(); }
    const LoadedClip* clip() const { return clip_.get(); }
    const std::string& error() const { return error_; }
    const std::string& requested_path() const { return requested_; }
    void clear_error() { error_.clear(); }

private:
    std::string label_;
    std::string requested_;
    std::unique_ptr<LoadJob> job_;
    std::vector<std::unique_ptr<LoadJob>> retired_;
    std::unique_ptr<LoadedClip> clip_;
    std::string error_;
};

}  // namespace fs::gui
