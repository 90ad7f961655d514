#include "app/gui/clip_slot.h"

namespace fs::gui {

void ClipSlot::request(const std::string& path, const std::string& mapping_file) {
    requested_ = path;
    requested_mapping_ = mapping_file;
    error_.clear();
    // A parse is bounded by the file's size and not cancellable: the control is unused.
    job_.start([path, mapping_file](JobControl&) { return load_clip(path, mapping_file); }, path);
}

ClipSlot::Event ClipSlot::poll() {
    std::optional<Result<LoadedClip>> r = job_.poll();
    if (!r) return Event::None;
    if (!*r) {
        error_ = r->error().str();
        return Event::Failed;
    }
    clip_ = std::make_unique<LoadedClip>(std::move(*r).value());
    error_.clear();
    return Event::Loaded;
}

}  // namespace fs::gui
