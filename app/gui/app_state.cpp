#include "app/gui/app_state.h"

#include "app/gui/latent_directions.h"
#include "app/gui/style_caption.h"
#include "app/gui/text_field.h"

#include <algorithm>
#include <cstring>
#include <filesystem>
#include <system_error>

namespace fs::gui {

void AppState::request(int slot, const std::string& path, const std::string& mapping_file) {
    const size_t i = static_cast<size_t>(slot);
    const std::string p = Library::normal_path(path);
    if (mapping_file.empty())
        clip_mappings.erase(p);
    else
        clip_mappings[p] = mapping_file;
    copy_to(mapping[i].path, mapping_file);
    Choices next = choices;
    std::string& chosen = slot == kStyleSlot ? next.style_path : next.content_path;
    const bool same = chosen == p;
    chosen = p;
    if (slot == kStyleSlot) next.map_active = false;   // a clip chosen outright ends the scrub
    library.add_file(path);
    if (same) {   // a reload, or the same clip with another mapping: apply() sees no change
        slots[i].request(p, mapping_file);
        copy_to(path_edit[i], p);
    }
    apply(next);
    commit();
}

void AppState::request_model(const std::string& path) {
    synth.request_model(path);
    library.set_model(path);
    copy_to(model_edit, path);
}

std::string AppState::mapping_of(const std::string& path) const {
    auto it = clip_mappings.find(path);
    return it == clip_mappings.end() ? std::string() : it->second;
}

void AppState::apply(const Choices& next) {
    const Choices prev = choices;
    choices = next;
    if (next.style_path != prev.style_path && !next.style_path.empty()) {
        slots[kStyleSlot].request(next.style_path, mapping_of(next.style_path));
        copy_to(path_edit[kStyleSlot], next.style_path);
    }
    if (next.content_path != prev.content_path && !next.content_path.empty()) {
        slots[kContentSlot].request(next.content_path, mapping_of(next.content_path));
        copy_to(path_edit[kContentSlot], next.content_path);
    }
    if (!(next == prev)) synth_dirty = true;
}

void AppState::set_map_cursor(float x, float y) {
    Choices next = choices;
    next.map_active = true;
    next.map_x = std::clamp(x, 0.0f, 1.0f);
    next.map_y = std::clamp(y, 0.0f, 1.0f);
    apply(next);
}

void AppState::pick_map_style(int entry) {
    const LibraryMap& m = library.map();
    Choices next = choices;
    next.style_path = library.entries()[static_cast<size_t>(entry)].path;
    next.map_active = false;
    for (size_t i = 0; i < m.entries.size(); ++i)
        if (m.entries[i] == entry) {
            next.map_x = m.xy[2 * i];
            next.map_y = m.xy[2 * i + 1];
        }
    apply(next);
    commit();
}

MapWeights AppState::map_weights() const {
    const LibraryMap& m = library.map();
    if (m.xy.empty()) return {};
    MapWeights w = kernel_weights(m.xy, choices.map_x, choices.map_y, default_bandwidth(static_cast<int>(m.entries.size())));
    for (int& i : w.index) i = m.entries[static_cast<size_t>(i)];   // points -> library entries
    return w;
}

bool AppState::can_synthesize() const {
    const LoadedClip* s = slots[kStyleSlot].clip();
    const LoadedClip* c = slots[kContentSlot].clip();
    const bool style = choices.map_active ? !library.map().xy.empty() : (s && s->motion);
    return synth.has_model() && c && c->motion && style;
}

void AppState::synthesize() {
    synth_dirty = false;
    if (!can_synthesize()) return;
    const LoadedClip* s = slots[kStyleSlot].clip();
    const LoadedClip* c = slots[kContentSlot].clip();
    // The UI's own copy of a clip when it has one (no second read).
    auto source = [&](const std::string& path, float w) {
        StyleSource src{path, nullptr, w};
        for (const ClipSlot& slot : slots)
            if (slot.clip() && slot.clip()->motion && Library::normal_path(slot.clip()->path) == path) src.motion = slot.clip()->motion;
        return src;
    };
    SynthRequest r;
    StyleMix mix;   // the same weights, by name, for the Style viewport's caption
    if (choices.map_active) {
        const MapWeights w = map_weights();
        for (size_t i = 0; i < w.index.size(); ++i) {
            const LibraryEntry& e = library.entries()[static_cast<size_t>(w.index[i])];
            r.styles.push_back(source(e.path, w.weight[i]));
            mix.map_names.push_back(e.name);
            mix.map_weights.push_back(w.weight[i]);
        }
    } else {
        r.styles.push_back(source(Library::normal_path(s->path), 1.0f));
    }
    r.style_name = r.styles.front().path;
    if (!choices.blend_path.empty() && choices.blend_weight > 0.0f) {
        for (StyleSource& src : r.styles) src.weight *= 1.0f - choices.blend_weight;
        r.styles.push_back(source(choices.blend_path, choices.blend_weight));
        mix.blend_name = std::filesystem::path(choices.blend_path).stem().string();
        mix.blend_weight = choices.blend_weight;
    }
    synth_caption = style_caption(mix);
    r.content = c->motion;
    r.content_clip = c->source;
    r.content_name = c->path;
    r.zero_init = zero_init;
    r.posture_analogy = posture_analogy;
    r.temperature = choices.temperature;
    r.strength = choices.strength;
    r.style_start = choices.style_start;
    r.adapt.steps = std::max(0, choices.adapt_steps);
    r.latents = static_cast<style::LatentSource>(std::clamp(choices.latents, 0, 2));
    r.seed = choices.seed;
    r.edit = sliders_to_edit(library.map().pca, choices.sliders);
    synth.request(std::move(r));
    // Default export name in the working folder (never next to the inputs, which may be
    // read-only or the app's own sample clips).
    if (export_edit[0] == '\0') copy_to(export_edit, c->name + "_as_" + (s ? s->name : std::string("map")) + ".bvh");
}

Status AppState::export_result(const std::string& path) {
    const std::string rig = export_canonical ? std::string() : std::string(export_rig_edit.data());
    Status st = synth.export_bvh(path, export_canonical, export_restore_fps, rig);
    export_ok = st.ok();
    std::error_code ec;
    const std::filesystem::path where = std::filesystem::absolute(path, ec);
    export_status = st ? "Wrote " + (ec ? path : where.string()) +
                             (export_canonical ? " (canonical skeleton)"
                              : rig.empty()    ? " (on the content's rig)"
                                               : " (on the rig of " + std::filesystem::path(rig).filename().string() + ")")
                       : st.error().str();
    return st;
}

const LoadedClip* AppState::result_clip() const {
    if (const LoadedClip* p = synth.partial()) return p;
    return synth.output() ? &synth.output()->clip : nullptr;
}

}  // namespace fs::gui
