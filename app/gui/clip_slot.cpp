#include "app/gui/clip_slot.h"

#include <algorithm>

namespace fs::gui {

void ClipSlot::request(const std::string& path) {
    if (job_) retired_.push_back(std::move(job_));
    requested_ = path;
    error_.clear();
    job_ = std::make_unique<LoadJob>(path);
}

ClipSlot::Event ClipSlot::poll() {
    // Superseded jobs are only joined once they are done, so this never waits.
    std::erase_if(retired_, [](const std::unique_ptr<LoadJob>& j) { return j->state() == LoadJob::State::Done; });
    if (!job_ || job_->state() != LoadJob::State::Done) return Event::None;
    Result<LoadedClip> r = job_->take();
    job_.reset();
    if (!r) {
        error_ = r.error().str();
        return Event::Failed;
    }
    clip_ = std::make_unique<LoadedClip>(std::move(r).value());
    error_.clear();
    return Event::Loaded;
}

}  // namespace fs::gui
