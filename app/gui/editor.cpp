#include "app/gui/editor.h"

#include "app/gui/compare.h"
#include "app/gui/export_dialog.h"
#include "app/gui/file_drop.h"
#include "app/gui/library_panel.h"
#include "app/gui/latent_panel.h"
#include "app/gui/model_panel.h"
#include "app/gui/panel_layout.h"
#include "app/gui/panels.h"
#include "app/gui/state_dump.h"
#include "app/gui/style_map_panel.h"
#include "render/capture.h"
#include "render/gl.h"
#include "render/renderer_info.h"

#include <imgui.h>
#include <imgui_impl_opengl3.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <system_error>

namespace fs::gui {

namespace {

std::string sample_clip(const std::string& assets_dir, const char* file) {
    const std::filesystem::path p = std::filesystem::path(assets_dir) / "clips" / file;
    std::error_code ec;
    return std::filesystem::exists(p, ec) ? p.string() : std::string();
}

// Draws ImGui's frame into an offscreen target and writes it as PNG: the window's own
// pixels may be clipped by the X server, this never is.
Status write_screenshot(const std::string& path, int w, int h) {
    render::RenderTarget capture;
    if (Status st = capture.ensure(w, h, 1); !st) return st;
    capture.bind();
    clear_window();
    ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
    const render::Image img = render::read_framebuffer(capture.resolved_framebuffer(), w, h);
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
    return render::write_png(path, img);
}

}  // namespace

Editor::Editor(const Options& options, const std::string& assets_dir, std::unique_ptr<ScriptRunner> script,
               const StartupSettings& startup)
    : opt_(options),
      views_{Viewport("Style", "No style clip"), Viewport("Content", "No content clip"), Viewport("Result", "No result yet")},
      script_(std::move(script)) {
    screenshot_ = !opt_.screenshot_path.empty();
    exported_ = opt_.export_path.empty();
    app_.view.samples = choose_samples(opt_.samples, render::renderer_name());
    app_.zero_init = opt_.zero_init;
    app_.choices.adapt_steps = opt_.adapt_steps;
    // The bundled library first, so the map has points before the user adds any.
    const std::string clips_dir = (std::filesystem::path(assets_dir) / "clips").string();
    std::error_code ec;
    if (std::filesystem::is_directory(clips_dir, ec)) (void)app_.library.add_folder(clips_dir);
    const std::string model = !opt_.model_path.empty() ? opt_.model_path : default_model_path(assets_dir);
    if (!model.empty() && !opt_.no_model) app_.request_model(model);
    std::string style = opt_.style_path, content = opt_.content_path;
    if (style.empty() && content.empty()) {
        style = sample_clip(assets_dir, "dataset-2_walk_elderly_001.bvh");
        content = sample_clip(assets_dir, "dataset-2_walk_normal_001.bvh");
    }
    if (!style.empty()) app_.request(kStyleSlot, style);
    if (!content.empty()) app_.request(kContentSlot, content, opt_.mapping_path);
    app_.history.reset(app_.choices);   // nothing to undo at start-up
    app_.browser.open(!content.empty() ? std::filesystem::path(content).parent_path().string()
                      : std::filesystem::is_directory(clips_dir, ec) ? clips_dir
                                                                      : std::string());
    std::snprintf(app_.browser_edit.data(), app_.browser_edit.size(), "%s", app_.browser.folder.c_str());
    // The saved settings: recent files, panel sizes, the browser's folder (when no clip was
    // asked for), and the folders added to the library in earlier sessions.
    apply_settings(app_, startup, opt_.style_path.empty() && opt_.content_path.empty());
    // A saved folder that is gone is dropped (said on stderr) rather than reported each start.
    std::vector<std::string> folders;
    folders.swap(app_.settings.library_folders);
    for (const std::string& folder : folders)
        if (std::filesystem::is_directory(folder, ec))
            add_library_folder(app_, folder);
        else
            std::fprintf(stderr, "flowstyle: library: saved folder %s is gone, dropped\n", folder.c_str());
    app_.compare.ghost_content = app_.compare.contacts = opt_.compare;
    if (!opt_.train_folder.empty()) start_training(app_, opt_.train_folder, opt_.train_out, opt_.train_minutes, opt_.train_steps);
}

double Editor::frame_dt() {
    const auto now = std::chrono::steady_clock::now();
    // Screenshots use a fixed step so the same inputs give the same picture.
    const double dt = screenshot_ ? 1.0 / 30.0 : std::min(std::chrono::duration<double>(now - last_).count(), 0.1);
    last_ = now;
    return dt;
}

void Editor::on_slot_event(int i, ClipSlot::Event e) {
    ClipSlot& slot = app_.slots[static_cast<size_t>(i)];
    if (e == ClipSlot::Event::Failed) {
        std::fprintf(stderr, "flowstyle: could not load %s clip: %s\n", slot.label().c_str(), slot.error().c_str());
        app_.pending_errors.push_back(slot.error());
    } else if (e == ClipSlot::Event::Loaded) {
        const LoadedClip* c = slot.clip();
        std::fprintf(stderr, "flowstyle: %s clip %s: %d frames @ %.4g fps, rig %s, units %s, shown as %s\n", slot.label().c_str(),
                     c->path.c_str(), c->source_frames, c->source_fps, c->mapping.rig.c_str(), c->units.unit.c_str(),
                     c->canonical ? "canonical" : "raw FK");
        views_[static_cast<size_t>(i)].frame_clip(*c, 0);
        remember_clip(app_, c->path);
        range_changed_ = true;
        app_.synth_dirty = true;
    }
}

void Editor::on_synth_event(Synthesizer::Event e) {
    Synthesizer& sy = app_.synth;
    switch (e) {
    case Synthesizer::Event::ModelLoaded: {
        const flow::FlowConfig& c = sy.model()->model.config();
        std::fprintf(stderr, "flowstyle: model %s: %s, %lld parameters\n", sy.model_path().c_str(), c.name.c_str(),
                     static_cast<long long>(sy.model()->model.num_trainable()));
        app_.synth_dirty = true;
        remember_model(app_, sy.model_path());
        break;
    }
    case Synthesizer::Event::ModelFailed:
        std::fprintf(stderr, "flowstyle: could not load the model: %s\n", sy.model_error().c_str());
        app_.pending_errors.push_back(sy.model_error());
        break;
    case Synthesizer::Event::SynthFailed:
        std::fprintf(stderr, "flowstyle: synthesis failed: %s\n", sy.error().c_str());
        break;
    case Synthesizer::Event::Partial:
        if (!result_framed_ && sy.partial()) {   // the first result ever: frame it
            views_[2].frame_clip(*sy.partial(), 0);
            result_framed_ = true;
        }
        break;
    case Synthesizer::Event::Synthesized: {
        const SynthOutput* o = sy.output();
        std::fprintf(stderr, "flowstyle: synthesized %s: %d frames in %.0f ms\n", o->description.c_str(), o->result.motion.num_frames,
                     o->seconds * 1000.0);
        if (!result_framed_) {
            views_[2].frame_clip(o->clip, 0);
            result_framed_ = true;
        }
        range_changed_ = true;
        if (!exported_) {
            exported_ = true;
            if (Status st = app_.export_result(opt_.export_path); !st) {
                std::fprintf(stderr, "flowstyle: --export: %s\n", st.error().str().c_str());
                exit_code_ = 1;
            } else {
                std::fprintf(stderr, "flowstyle: exported %s\n", opt_.export_path.c_str());
            }
        }
        break;
    }
    case Synthesizer::Event::None:
        break;
    }
}

void Editor::update_range() {
    double duration = 0.0, fps = 0.0;
    for (const ClipSlot& s : app_.slots)
        if (const LoadedClip* c = s.clip()) {
            duration = std::max(duration, c->display.duration_s());
            fps = std::max(fps, c->display.fps);
        }
    if (const SynthOutput* o = app_.synth.output()) {
        duration = std::max(duration, o->clip.display.duration_s());
        fps = std::max(fps, o->clip.display.fps);
    }
    app_.timeline.set_range(duration, fps);
}

void Editor::poll_background() {
    range_changed_ = false;
    for (int i = 0; i < kNumSlots; ++i) on_slot_event(i, app_.slots[static_cast<size_t>(i)].poll());
    for (Synthesizer::Event e; (e = app_.synth.poll()) != Synthesizer::Event::None;) on_synth_event(e);
    poll_training(app_);
    if (app_.library.poll() && app_.choices.map_active) app_.synth_dirty = true;   // the map moved under the cursor
    if (app_.synth_dirty && app_.auto_synthesize && app_.can_synthesize()) app_.synthesize();
    if (range_changed_) update_range();
}

void Editor::run_script() {
    if (script_ && !script_->finished()) script_->step(app_);
}

bool Editor::loads_done() const {
    // Synthesis and training count as loading: the Result viewport and the Model tab are
    // part of the picture.
    return std::none_of(app_.slots.begin(), app_.slots.end(), [](const ClipSlot& s) { return s.loading(); }) &&
           !app_.synth.model_loading() && !app_.synth.busy() && !app_.model_panel.training.busy() &&
           !(app_.synth_dirty && app_.auto_synthesize && app_.can_synthesize());
}

void Editor::advance_timeline(double dt) {
    // Screenshots hold the playhead until every clip is in, so frame N is frame N.
    if (!screenshot_ || loads_done()) app_.timeline.advance(dt);
}

void Editor::draw_ui() {
    // Layout from the window size: menu bar; Library/Clips/Browse/Model panel left (its
    // width and the timeline's height from the splitters, saved in the settings); the style
    // map and the latent panel right; the three viewports between them; the timeline below.
    reset_cameras_ = false;
    const float menu_h = draw_main_menu(app_, reset_cameras_);
    const ImVec2 display = ImGui::GetIO().DisplaySize;
    const PanelLayout layout = panel_layout(app_.settings, display);
    const float timeline_h = layout.timeline_h;
    const float left_w = layout.panel_w;
    const float right_w = std::clamp(display.x * 0.21f, 260.0f, 380.0f);
    const float views_w = std::max(display.x - left_w - right_w, 3.0f);
    const float views_h = std::max(display.y - menu_h - timeline_h, 1.0f);
    draw_clip_panel(app_, ImVec2(0, menu_h), ImVec2(left_w, views_h));
    const float map_h = std::min(right_w + 40.0f, views_h * 0.52f);   // the latent panel below fits at 900 px
    draw_style_map_panel(app_, ImVec2(display.x - right_w, menu_h), ImVec2(right_w, map_h));
    draw_latent_panel(app_, ImVec2(display.x - right_w, menu_h + map_h), ImVec2(right_w, views_h - map_h));

    const LoadedClip* result = app_.result_clip();
    const Synthesizer& sy = app_.synth;
    if (!result)
        views_[2].note = sy.busy()                      ? "Synthesizing ..."
                         : !sy.error().empty()          ? sy.error()
                         : sy.model_loading()           ? "Loading model " + sy.requested_model() + " ..."
                         : !sy.model_error().empty()    ? sy.model_error()
                         : !sy.has_model()              ? std::string("No flow model: put one at assets/models/flowstyle.fsm or load one in the Clips panel.")
                                                        : std::string("Load a style and a content clip that map to the canonical skeleton.");
    // The Compare overlay belongs to a finished result (its contacts): none while frames stream in.
    update_compare(app_.compare, app_.slots[kContentSlot].clip(), sy.partial() ? nullptr : sy.output(), app_.timeline.time_s, views_[2]);
    views_[kStyleSlot].overlay.caption = app_.synth_caption;
    for (size_t v = 0; v < views_.size(); ++v) {
        const LoadedClip* clip = v < kNumSlots ? app_.slots[v].clip() : result;
        frames_[v] = clip ? clip->display.frame_at(app_.timeline.time_s) : 0;
        if (v < kNumSlots && !clip)
            views_[v].note = app_.slots[v].loading()        ? "Loading " + app_.slots[v].requested_path() + " ..."
                             : !app_.slots[v].error().empty() ? app_.slots[v].error()
                                                             : "Drop a .bvh file here or pick one in the Library.";
        const float x0 = std::floor(left_w + views_w * static_cast<float>(v) / 3.0f);
        const float x1 = std::floor(left_w + views_w * static_cast<float>(v + 1) / 3.0f);
        views_[v].ui(ImVec2(x0, menu_h), ImVec2(x1 - x0, views_h), clip, frames_[v], app_.view);
    }
    draw_timeline(app_, ImVec2(0, menu_h + views_h), ImVec2(display.x, timeline_h));
    draw_splitters(app_.settings, layout, menu_h, display);
    draw_export_dialog(app_);
    draw_add_folder_popup(app_);
    draw_error_modal(app_);
    handle_shortcuts(app_);
}

void Editor::sync_cameras() {
    if (reset_cameras_)
        for (size_t v = 0; v < views_.size(); ++v) {
            views_[v].camera = render::OrbitCamera();
            views_[v].follow = true;
            const LoadedClip* clip = v < kNumSlots ? app_.slots[v].clip() : app_.result_clip();
            if (clip) views_[v].frame_clip(*clip, frames_[v]);
        }
    if (app_.link_cameras)
        for (const Viewport& src : views_)
            if (src.camera_moved()) {
                for (Viewport& dst : views_) {
                    dst.camera.yaw_deg = src.camera.yaw_deg;
                    dst.camera.pitch_deg = src.camera.pitch_deg;
                    dst.camera.distance = src.camera.distance;
                }
                break;
            }
}

void Editor::take_drops(std::vector<std::string>& dropped) {
    // A folder joins the library; a file onto a viewport goes to that slot, elsewhere it
    // fills style, then content (a clip loads, a .fsm becomes the model, a .json the slot's
    // joint mapping: file_drop.h).
    if (dropped.empty()) return;
    const ImVec2 mouse = ImGui::GetIO().MousePos;
    int next = views_[kContentSlot].contains(mouse) ? kContentSlot : kStyleSlot;
    for (const std::string& path : dropped) {
        std::error_code ec;
        if (std::filesystem::is_directory(path, ec)) {
            add_library_folder(app_, path);
            continue;
        }
        open_dropped(app_, path, next);
        next = next == kStyleSlot ? kContentSlot : kStyleSlot;
    }
    dropped.clear();
}

void Editor::render_viewports(const Scene& scene) {
    for (size_t v = 0; v < views_.size(); ++v)
        views_[v].render(scene, v < kNumSlots ? app_.slots[v].clip() : app_.result_clip(), frames_[v], app_.view);
}

void Editor::draw_window(int fb_w, int fb_h) {
    glViewport(0, 0, fb_w, fb_h);
    clear_window();
    panels_.draw(*ImGui::GetDrawData(), fb_w, fb_h);
    if (opt_.check_panel_cache) panels_.check(*ImGui::GetDrawData(), fb_w, fb_h);
}

void Editor::capture(int fb_w, int fb_h) {
    if (script_ && !script_->capture_request().empty()) {
        const std::string path = script_->capture_request();
        script_->capture_done(write_screenshot(path, fb_w, fb_h), fb_w, fb_h);
        if (script_->exit_code() != 0) exit_code_ = script_->exit_code();
    }
    // --screenshot: once every requested load is done (or 120 s passed), after N frames.
    const double waited = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    if (loads_done() || waited > 120.0) ++frames_after_load_;
    if (!screenshot_ || frames_after_load_ < opt_.frames) return;
    if (Status st = write_screenshot(opt_.screenshot_path, fb_w, fb_h); !st) {
        std::fprintf(stderr, "flowstyle: screenshot: %s\n", st.error().str().c_str());
        exit_code_ = 1;
    } else {
        std::fprintf(stderr, "flowstyle: wrote %s (%dx%d) after %d frames\n", opt_.screenshot_path.c_str(), fb_w, fb_h, frames_total_ + 1);
    }
    app_.quit = true;
}

void Editor::frame_done(std::chrono::steady_clock::time_point frame_start) {
    if (frames_total_++ == 0) stats_.first_frame_drawn();
    stats_.frame(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - frame_start).count(), app_.timeline.playing,
                 !loads_done() || app_.library.busy());
}

int Editor::finish(int fb_w, int fb_h, int win_w, int win_h) {
    if (script_ && script_->exit_code() != 0) exit_code_ = script_->exit_code();
    if (Status st = save_settings(app_, win_w, win_h); !st)
        std::fprintf(stderr, "flowstyle: settings not saved: %s\n", st.error().str().c_str());
    if (!exported_) {
        const Synthesizer& sy = app_.synth;
        std::fprintf(stderr, "flowstyle: --export %s: nothing was synthesized (%s)\n", opt_.export_path.c_str(),
                     !sy.error().empty()         ? sy.error().c_str()
                     : !sy.model_error().empty() ? sy.model_error().c_str()
                     : !sy.has_model()           ? "no model"
                                                 : "no style and content clips");
        exit_code_ = 1;
    }
    if (!opt_.dump_state_path.empty())
        if (Status st = write_state(opt_.dump_state_path, app_, fb_w, fb_h, frames_total_); !st) {
            std::fprintf(stderr, "flowstyle: --dump-state: %s\n", st.error().str().c_str());
            exit_code_ = 1;
        }
    if (opt_.stats) std::printf("%s\n", stats_.json(app_.synth, render::renderer_name(), app_.view.samples, panels_).c_str());
    return exit_code_;
}

}  // namespace fs::gui
