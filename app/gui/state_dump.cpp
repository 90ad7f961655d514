#include "app/gui/state_dump.h"

#include "core/common/atomic_file.h"

#include <nlohmann/json.hpp>

namespace fs::gui {

std::string state_json(const AppState& app, int window_width, int window_height, int frames_rendered) {
    nlohmann::json j;
    j["window"] = {{"width", window_width}, {"height", window_height}};
    j["frames_rendered"] = frames_rendered;
    nlohmann::json slots = nlohmann::json::object();
    for (const ClipSlot& s : app.slots) {
        nlohmann::json o;
        o["requested"] = s.requested_path();
        o["loading"] = s.loading();
        o["error"] = s.error();
        if (const LoadedClip* c = s.clip()) {
            o["loaded"] = true;
            o["path"] = c->path;
            o["name"] = c->name;
            o["frames"] = c->source_frames;
            o["fps"] = c->source_fps;
            o["joints"] = c->source_joints;
            o["rig"] = c->mapping.rig;
            o["mapping_complete"] = c->mapping.complete();
            o["missing"] = c->mapping.missing;
            o["unmapped"] = c->mapping.unmapped;
            o["up_axis"] = up_axis_name(c->units);
            o["metres_per_unit"] = c->units.metres_per_unit;
            o["display"] = c->display.source == DisplayMotion::Source::Canonical ? "canonical" : "raw_fk";
            o["display_frames"] = c->display.num_frames;
            o["display_fps"] = c->display.fps;
            o["canonical_error"] = c->canonical_error;
            o["warnings"] = c->warnings;
        } else {
            o["loaded"] = false;
        }
        std::string key = s.label();
        for (char& ch : key) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
        slots[key] = o;
    }
    j["slots"] = slots;
    nlohmann::json errors = nlohmann::json::array();
    if (!app.shown_error.empty()) errors.push_back(app.shown_error);
    for (const std::string& e : app.pending_errors) errors.push_back(e);
    j["error_modal"] = errors;
    j["timeline"] = {{"time_s", app.timeline.time_s},   {"duration_s", app.timeline.duration_s},
                     {"fps", app.timeline.fps},         {"frame", app.timeline.frame()},
                     {"num_frames", app.timeline.num_frames()}, {"playing", app.timeline.playing},
                     {"loop", app.timeline.loop}};
    j["result"] = {{"available", false}, {"reason", "no trained flow model loaded"}};
    // Error messages quote file bytes, which need not be UTF-8.
    return j.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) + "\n";
}

Status write_state(const std::string& path, const AppState& app, int window_width, int window_height, int frames_rendered) {
    return write_file_atomic(path, state_json(app, window_width, window_height, frames_rendered));
}

}  // namespace fs::gui
