#include "app/gui/state_dump.h"

#include "core/common/atomic_file.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>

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
            o["unit"] = c->units.unit;   // core's name (UnitsAxes), the same the CLI prints
            o["display"] = c->display.source == DisplayMotion::Source::Canonical ? "canonical" : "raw_fk";
            o["display_frames"] = c->display.num_frames;
            o["display_fps"] = c->display.fps;
            o["canonical_error"] = c->canonical_error;
            o["mapping_file"] = c->mapping_file;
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
    const Synthesizer& sy = app.synth;
    nlohmann::json model;
    model["loaded"] = sy.has_model();
    model["path"] = sy.model_path();
    model["requested"] = sy.requested_model();
    model["loading"] = sy.model_loading();
    model["error"] = sy.model_error();
    if (const flow::LoadedModel* m = sy.model()) {
        model["config"] = m->model.config().name;
        model["conditioner"] = m->model.config().conditioner;
        model["parameters"] = m->model.num_trainable();
        model["train_steps"] = m->meta.steps;
    }
    j["model"] = model;
    nlohmann::json result;
    result["synthesized"] = sy.output() != nullptr;
    result["available"] = sy.output() != nullptr;
    result["busy"] = sy.busy();
    result["error"] = sy.error();
    result["completed"] = sy.completed();
    result["zero_init_option"] = app.zero_init;
    result["posture_analogy_option"] = app.posture_analogy;
    if (const SynthOutput* o = sy.output()) {
        result["name"] = o->description;
        result["frames"] = o->result.motion.num_frames;
        result["fps"] = o->result.motion.fps;
        result["zero_init"] = o->zero_init;
        result["temperature"] = o->temperature;
        result["cycled"] = o->result.cycled;
        result["style_latent_frames"] = o->style_latent_frames;
        result["style_nll_per_dim"] = o->style_nll_per_dim;
        result["seconds"] = o->seconds;
        bool finite = true;
        float extent = 0.0f;
        for (const glm::vec3& p : o->clip.display.positions) finite = finite && std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z);
        const glm::vec3 size = o->clip.display.bounds_max - o->clip.display.bounds_min;
        extent = std::max({size.x, size.y, size.z});
        result["finite"] = finite;
        result["extent_m"] = extent;
    } else {
        result["reason"] = !sy.has_model() ? "no trained flow model loaded"
                           : sy.busy()     ? "synthesizing"
                           : !sy.error().empty() ? sy.error()
                                                 : "needs style and content clips that map to the canonical skeleton";
    }
    result["export"] = {{"status", app.export_status}, {"ok", app.export_ok}};
    if (const SynthOutput* o = sy.output()) {
        result["contacts"] = o->contacts.size();
        result["contacts_error"] = o->contacts_error;
    }
    result["strength"] = sy.output() ? sy.output()->strength : 0.0f;
    result["styles_blended"] = sy.output() ? sy.output()->styles_blended : 0;
    result["style_start"] = sy.output() ? sy.output()->style_start : 0.0f;
    result["adapt_steps"] = sy.output() ? sy.output()->adapt_steps : 0;
    result["posture_analogy"] = sy.output() ? sy.output()->posture_analogy : false;
    result["group_analogy"] = sy.output() ? sy.output()->group_analogy : false;
    result["adapt_seconds"] = sy.output() ? sy.output()->adapt_seconds : 0.0;
    j["result"] = result;
    j["compare"] = {{"ghost_content", app.compare.ghost_content}, {"contacts", app.compare.contacts}};
    // The Model tab's training run.
    const ModelPanel& mp = app.model_panel;
    const TrainingSnapshot snap = mp.training.snapshot();
    nlohmann::json training = {{"busy", mp.training.busy()}, {"phase", snap.phase}, {"data", snap.data},
                               {"status", mp.train_status}, {"ok", mp.train_ok}, {"curve_steps", snap.curve_step},
                               {"curve_nll", snap.curve_nll}, {"step", snap.progress.step}};
    if (mp.outcome)
        training["outcome"] = {{"model", mp.outcome->model_path}, {"checkpoint", mp.outcome->checkpoint},
                               {"interrupted", mp.outcome->interrupted}, {"steps", mp.outcome->steps}};
    j["training"] = training;
    j["settings"] = {{"path", app.settings_path},
                     {"recent_clips", app.settings.recent_clips},
                     {"recent_models", app.settings.recent_models},
                     {"browser_folder", app.browser.folder},
                     {"panel_width", app.settings.panel_width},
                     {"timeline_height", app.settings.timeline_height},
                     {"library_folders", app.settings.library_folders}};
    const Choices& c = app.choices;
    j["choices"] = {{"style", c.style_path},   {"content", c.content_path}, {"map_active", c.map_active},
                    {"map_x", c.map_x},         {"map_y", c.map_y},           {"sliders", c.sliders},
                    {"strength", c.strength},   {"temperature", c.temperature}, {"style_start", c.style_start}, {"adapt_steps", c.adapt_steps}, {"latents", c.latents},
                    {"seed", c.seed},           {"blend", c.blend_path},      {"blend_weight", c.blend_weight}};
    j["history"] = {{"entries", app.history.size()}, {"can_undo", app.history.can_undo()}, {"can_redo", app.history.can_redo()}};
    nlohmann::json lib = nlohmann::json::array();
    for (const LibraryEntry& e : app.library.entries())
        lib.push_back({{"path", e.path}, {"style", e.labels.style}, {"content", e.labels.content}, {"rig", e.rig},
                       {"state", e.state == LibraryEntry::State::Embedded ? "embedded" : e.state == LibraryEntry::State::Failed ? "failed" : "waiting"},
                       {"error", e.error}, {"from_cache", e.from_cache},
                       {"root", {{"forward_mps", e.root.forward_mps}, {"turning_radps", e.root.turning_radps}}}});
    const LibraryMap& m = app.library.map();
    j["library"] = {{"clips", lib}, {"map_points", m.entries.size()}, {"map_error", m.error}, {"pca_k", m.pca.k},
                    {"map_root_motion_removed", m.root_motion_removed},
                    {"map_style_metric", m.metric},
                    {"cache", app.library.cache_path()}};
    // Error messages quote file bytes, which need not be UTF-8.
    return j.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) + "\n";
}

Status write_state(const std::string& path, const AppState& app, int window_width, int window_height, int frames_rendered) {
    return write_file_atomic(path, state_json(app, window_width, window_height, frames_rendered));
}

}  // namespace fs::gui
