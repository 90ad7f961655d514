// flowstyle: the editor. One window: a Clips panel on the left, three viewports (style,
// content, result) and a timeline below them. Read top to bottom like Dear ImGui's
// example_glfw_opengl3: options, GLFW + GL 3.3 core + ImGui, then per frame: poll
// events and loads, build the UI, render the viewports into their targets, render ImGui,
// swap. Loading and synthesis run on worker threads (clip_loader.h, synthesis.h); this
// thread never parses and never waits on the flow.
#include "app/gui/app_state.h"
#include "app/gui/file_drop.h"
#include "app/gui/options.h"
#include "app/gui/panel_layout.h"
#include "app/gui/panels.h"
#include "app/gui/persistence.h"
#include "app/gui/state_dump.h"
#include "app/gui/theme.h"
#include "app/gui/viewport.h"
#include "render/capture.h"
#include "render/gl.h"

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>
#include <imgui.h>
#include <imgui_impl_glfw.h>
#include <imgui_impl_opengl3.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <string>
#include <system_error>
#include <vector>

#ifndef FLOWSTYLE_ASSETS_DIR
#define FLOWSTYLE_ASSETS_DIR "assets"
#endif

namespace {

using namespace fs::gui;

std::vector<std::string> g_dropped;   // filled by GLFW's drop callback, drained each frame

void on_drop(GLFWwindow*, int count, const char** paths) {
    for (int i = 0; i < count; ++i) g_dropped.emplace_back(paths[i]);
}

void on_glfw_error(int code, const char* description) {
    std::fprintf(stderr, "flowstyle: GLFW error %d: %s\n", code, description);
}

std::string sample_clip(const char* file) {
    const std::filesystem::path p = std::filesystem::path(FLOWSTYLE_ASSETS_DIR) / "clips" / file;
    std::error_code ec;
    return std::filesystem::exists(p, ec) ? p.string() : std::string();
}

}  // namespace

int main(int argc, char** argv) {
    // 1. Options.
    auto parsed = parse_options(std::vector<std::string>(argv + 1, argv + argc));
    if (!parsed) {
        std::fprintf(stderr, "flowstyle: %s\n%s", parsed.error().str().c_str(), usage());
        return 2;
    }
    const Options opt = *parsed;
    if (opt.help) {
        std::fputs(usage(), stdout);
        return 0;
    }
    const bool screenshot = !opt.screenshot_path.empty();
    const StartupSettings startup = load_startup_settings();   // a corrupt file is reported and ignored
    const bool saved_size = !opt.size_given && startup.settings.window_width >= 320 && startup.settings.window_height >= 240;
    const int win_w = saved_size ? startup.settings.window_width : opt.width;
    const int win_h = saved_size ? startup.settings.window_height : opt.height;

    // 2. Window and GL 3.3 core context.
    glfwSetErrorCallback(on_glfw_error);
    if (!glfwInit()) {
        std::fprintf(stderr, "flowstyle: could not initialise GLFW (is DISPLAY set? try xvfb-run)\n");
        return 1;
    }
    glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 3);
    glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 3);
    glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
    glfwWindowHint(GLFW_OPENGL_FORWARD_COMPAT, GL_TRUE);
    GLFWwindow* window = glfwCreateWindow(win_w, win_h, "flowstyle", nullptr, nullptr);
    if (!window) {
        std::fprintf(stderr, "flowstyle: could not create a %dx%d OpenGL 3.3 core window\n", win_w, win_h);
        glfwTerminate();
        return 1;
    }
    glfwMakeContextCurrent(window);
    glfwSwapInterval(screenshot ? 0 : 1);
    glfwSetDropCallback(window, on_drop);

    // 3. Dear ImGui.
    IMGUI_CHECKVERSION();
    ImGui::CreateContext();
    ImGui::GetIO().IniFilename = nullptr;   // the layout is computed, nothing to remember
    apply_theme();
    ImGui_ImplGlfw_InitForOpenGL(window, true);
    ImGui_ImplOpenGL3_Init("#version 330 core");

    // 4. GL resources shared by the viewports. Failure is reported and ends the app
    //    cleanly: without shaders there is nothing to show.
    int exit_code = 0;
    {
        auto backdrop = fs::render::Backdrop::create();
        auto grid = fs::render::FloorGrid::create();
        auto path = fs::render::FloorPath::create();
        auto skel = fs::render::SkeletonRenderer::create();
        for (const fs::Error* e : {backdrop ? nullptr : &backdrop.error(), grid ? nullptr : &grid.error(),
                                   path ? nullptr : &path.error(), skel ? nullptr : &skel.error()})
            if (e) {
                std::fprintf(stderr, "flowstyle: %s\n", e->str().c_str());
                exit_code = 1;
            }
        Scene scene{backdrop ? std::move(backdrop).value() : fs::render::Backdrop(),
                    grid ? std::move(grid).value() : fs::render::FloorGrid(),
                    path ? std::move(path).value() : fs::render::FloorPath(),
                    skel ? std::move(skel).value() : fs::render::SkeletonRenderer()};

        // 5. State: two clip slots, three viewports, the browser on the sample clips.
        AppState app;
        app.view.samples = opt.samples;
        std::array<Viewport, 3> views{Viewport("Style", "No style clip"), Viewport("Content", "No content clip"),
                                      Viewport("Result", "No result yet")};
        app.zero_init = opt.zero_init;
        {
            const std::string model = !opt.model_path.empty() ? opt.model_path : default_model_path(FLOWSTYLE_ASSETS_DIR);
            if (!model.empty() && !opt.no_model) app.request_model(model);
        }
        bool exported = opt.export_path.empty();
        std::string style = opt.style_path, content = opt.content_path;
        if (style.empty() && content.empty()) {
            style = sample_clip("dataset-2_walk_elderly_001.bvh");
            content = sample_clip("dataset-2_walk_normal_001.bvh");
        }
        if (!style.empty()) app.request(kStyleSlot, style);
        if (!content.empty()) app.request(kContentSlot, content, opt.mapping_path);
        {
            std::error_code ec;
            const std::string clips_dir = std::filesystem::path(FLOWSTYLE_ASSETS_DIR) / "clips";
            app.browser.open(!content.empty() ? std::filesystem::path(content).parent_path().string()
                             : std::filesystem::is_directory(clips_dir, ec) ? clips_dir
                                                                             : std::string());
            std::snprintf(app.browser_edit.data(), app.browser_edit.size(), "%s", app.browser.folder.c_str());
        }
        apply_settings(app, startup, opt.style_path.empty() && opt.content_path.empty());
        app.compare.ghost_content = app.compare.contacts = opt.compare;
        if (!opt.train_folder.empty()) start_training(app, opt.train_folder, opt.train_out, opt.train_minutes, opt.train_steps);

        // 6. Frame loop.
        int frames_after_load = 0, frames_total = 0;
        const auto start = std::chrono::steady_clock::now();
        auto last = start;
        while (exit_code == 0 && !glfwWindowShouldClose(window) && !app.quit) {
            glfwPollEvents();
            const auto now = std::chrono::steady_clock::now();
            // Screenshots use a fixed step so the same inputs give the same picture.
            const double dt = screenshot ? 1.0 / 30.0 : std::min(std::chrono::duration<double>(now - last).count(), 0.1);
            last = now;

            // Loads that finished since the last frame.
            bool range_changed = false;
            for (int i = 0; i < kNumSlots; ++i) {
                const ClipSlot::Event e = app.slots[static_cast<size_t>(i)].poll();
                if (e == ClipSlot::Event::Failed) {
                    const std::string& err = app.slots[static_cast<size_t>(i)].error();
                    std::fprintf(stderr, "flowstyle: could not load %s clip: %s\n",
                                 app.slots[static_cast<size_t>(i)].label().c_str(), err.c_str());
                    app.pending_errors.push_back(err);
                } else if (e == ClipSlot::Event::Loaded) {
                    const LoadedClip* c = app.slots[static_cast<size_t>(i)].clip();
                    std::fprintf(stderr, "flowstyle: %s clip %s: %d frames @ %.4g fps, rig %s, shown as %s\n",
                                 app.slots[static_cast<size_t>(i)].label().c_str(), c->path.c_str(), c->source_frames,
                                 c->source_fps, c->mapping.rig.c_str(), c->canonical ? "canonical" : "raw FK");
                    views[static_cast<size_t>(i)].frame_clip(*c, 0);
                    remember_clip(app, c->path);
                    range_changed = true;
                    app.synth_dirty = true;
                }
            }
            // Model loads and transfers that finished since the last frame.
            for (Synthesizer::Event e; (e = app.synth.poll()) != Synthesizer::Event::None;) {
                if (e == Synthesizer::Event::ModelLoaded) {
                    const fs::flow::FlowConfig& c = app.synth.model()->model.config();
                    std::fprintf(stderr, "flowstyle: model %s: %s, %lld parameters\n", app.synth.model_path().c_str(),
                                 c.name.c_str(), static_cast<long long>(app.synth.model()->model.num_trainable()));
                    app.synth_dirty = true;
                    remember_model(app, app.synth.model_path());
                } else if (e == Synthesizer::Event::ModelFailed) {
                    std::fprintf(stderr, "flowstyle: could not load the model: %s\n", app.synth.model_error().c_str());
                    app.pending_errors.push_back(app.synth.model_error());
                } else if (e == Synthesizer::Event::SynthFailed) {
                    std::fprintf(stderr, "flowstyle: synthesis failed: %s\n", app.synth.error().c_str());
                } else if (e == Synthesizer::Event::Synthesized) {
                    const SynthOutput* o = app.synth.output();
                    std::fprintf(stderr, "flowstyle: synthesized %s: %d frames in %.0f ms\n", o->description.c_str(),
                                 o->result.motion.num_frames, o->seconds * 1000.0);
                    if (app.synth.completed() == 1) views[2].frame_clip(o->clip, 0);
                    range_changed = true;
                    if (!exported) {
                        exported = true;
                        if (fs::Status st = app.export_result(opt.export_path); !st) {
                            std::fprintf(stderr, "flowstyle: --export: %s\n", st.error().str().c_str());
                            exit_code = 1;
                        } else {
                            std::fprintf(stderr, "flowstyle: exported %s\n", opt.export_path.c_str());
                        }
                    }
                }
            }
            poll_training(app);
            if (app.synth_dirty && app.auto_synthesize && app.can_synthesize()) app.synthesize();
            if (range_changed) {
                double duration = 0.0, fps = 0.0;
                for (const ClipSlot& s : app.slots)
                    if (const LoadedClip* c = s.clip()) {
                        duration = std::max(duration, c->display.duration_s());
                        fps = std::max(fps, c->display.fps);
                    }
                if (const SynthOutput* o = app.synth.output()) {
                    duration = std::max(duration, o->clip.display.duration_s());
                    fps = std::max(fps, o->clip.display.fps);
                }
                app.timeline.set_range(duration, fps);
            }
            // Screenshots hold the playhead until every clip is in, so frame N is frame N.
            // Synthesis counts as loading: the Result viewport is part of the picture.
            const bool loads_done = std::none_of(app.slots.begin(), app.slots.end(), [](const ClipSlot& s) { return s.loading(); }) &&
                                    !app.synth.model_loading() && !app.synth.busy() && !app.model_panel.training.busy() &&
                                    !(app.synth_dirty && app.auto_synthesize && app.can_synthesize());
            const double waited = std::chrono::duration<double>(now - start).count();
            if (!screenshot || loads_done) app.timeline.advance(dt);

            ImGui_ImplOpenGL3_NewFrame();
            ImGui_ImplGlfw_NewFrame();
            ImGui::NewFrame();

            // Layout from the window size: menu bar, clips panel left, viewports, timeline.
            bool reset_cameras = false;
            const float menu_h = draw_main_menu(app, reset_cameras);
            const ImVec2 display = ImGui::GetIO().DisplaySize;
            const PanelLayout layout = panel_layout(app.settings, display);
            const float timeline_h = layout.timeline_h, panel_w = layout.panel_w;
            const float views_w = std::max(display.x - panel_w, 3.0f);
            const float views_h = std::max(display.y - menu_h - timeline_h, 1.0f);
            draw_clip_panel(app, ImVec2(0, menu_h), ImVec2(panel_w, views_h));
            std::array<int, 3> frames{};
            const SynthOutput* result = app.synth.output();
            const LoadedClip* result_clip = result ? &result->clip : nullptr;
            if (!result_clip)
                views[2].note = app.synth.busy()            ? "Synthesizing ..."
                                : !app.synth.error().empty() ? app.synth.error()
                                : app.synth.model_loading() ? "Loading model " + app.synth.requested_model() + " ..."
                                : !app.synth.model_error().empty() ? app.synth.model_error()
                                : !app.synth.has_model()
                                    ? std::string("No flow model: put one at assets/models/flowstyle.fsm or load one in the Clips panel.")
                                    : std::string("Load a style and a content clip that map to the canonical skeleton.");
            update_compare(app.compare, app.slots[kContentSlot].clip(), result, app.timeline.time_s, views[2]);
            for (size_t v = 0; v < views.size(); ++v) {
                const LoadedClip* clip = v < kNumSlots ? app.slots[v].clip() : result_clip;
                frames[v] = clip ? clip->display.frame_at(app.timeline.time_s) : 0;
                if (v < kNumSlots && !clip)
                    views[v].note = app.slots[v].loading()  ? "Loading " + app.slots[v].requested_path() + " ..."
                                    : !app.slots[v].error().empty() ? app.slots[v].error()
                                                                    : "Drop a .bvh file here or open one in the Clips panel.";
                const float x0 = std::floor(panel_w + views_w * static_cast<float>(v) / 3.0f);
                const float x1 = std::floor(panel_w + views_w * static_cast<float>(v + 1) / 3.0f);
                views[v].ui(ImVec2(x0, menu_h), ImVec2(x1 - x0, views_h), clip, frames[v], app.view);
            }
            draw_timeline(app, ImVec2(0, menu_h + views_h), ImVec2(display.x, timeline_h));
            draw_splitters(app.settings, layout, menu_h, display);
            draw_export_dialog(app);
            draw_error_modal(app);
            handle_shortcuts(app);

            // Cameras: reset, or copy the one the user moved onto the others.
            if (reset_cameras)
                for (size_t v = 0; v < views.size(); ++v) {
                    views[v].camera = fs::render::OrbitCamera();
                    views[v].follow = true;
                    if (v < kNumSlots && app.slots[v].clip()) views[v].frame_clip(*app.slots[v].clip(), frames[v]);
                    if (v == 2 && result_clip) views[v].frame_clip(*result_clip, frames[v]);
                }
            if (app.link_cameras)
                for (const Viewport& src : views)
                    if (src.camera_moved()) {
                        for (Viewport& dst : views) {
                            dst.camera.yaw_deg = src.camera.yaw_deg;
                            dst.camera.pitch_deg = src.camera.pitch_deg;
                            dst.camera.distance = src.camera.distance;
                        }
                        break;
                    }

            // Drops: onto a viewport loads that slot; elsewhere fills style, then content.
            if (!g_dropped.empty()) {
                const ImVec2 mouse = ImGui::GetIO().MousePos;
                int next = views[kContentSlot].contains(mouse) ? kContentSlot : kStyleSlot;
                for (const std::string& path : g_dropped) {
                    open_dropped(app, path, next);
                    next = next == kStyleSlot ? kContentSlot : kStyleSlot;
                }
                g_dropped.clear();
            }

            // Viewports into their targets, then the UI on top of the window.
            for (size_t v = 0; v < views.size(); ++v)
                views[v].render(scene, v < kNumSlots ? app.slots[v].clip() : result_clip, frames[v], app.view,
                                static_cast<float>(dt));
            ImGui::Render();
            int fb_w = 0, fb_h = 0;
            glfwGetFramebufferSize(window, &fb_w, &fb_h);

            // Screenshot: once every requested load is done (or 120 s passed), after N frames.
            if (loads_done || waited > 120.0) ++frames_after_load;
            if (screenshot && frames_after_load >= opt.frames) {
                // Draw the UI into an offscreen target: the window's own pixels may be
                // clipped by the X server, this never is.
                fs::render::RenderTarget capture;
                if (fs::Status st = capture.ensure(fb_w, fb_h, 1); !st) {
                    std::fprintf(stderr, "flowstyle: screenshot: %s\n", st.error().str().c_str());
                    exit_code = 1;
                } else {
                    capture.bind();
                    glClearColor(0.07f, 0.07f, 0.08f, 1.0f);
                    glClear(GL_COLOR_BUFFER_BIT);
                    ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
                    const fs::render::Image img = fs::render::read_framebuffer(capture.resolved_framebuffer(), fb_w, fb_h);
                    if (fs::Status st2 = fs::render::write_png(opt.screenshot_path, img); !st2) {
                        std::fprintf(stderr, "flowstyle: screenshot: %s\n", st2.error().str().c_str());
                        exit_code = 1;
                    } else {
                        std::fprintf(stderr, "flowstyle: wrote %s (%dx%d) after %d frames\n", opt.screenshot_path.c_str(),
                                     fb_w, fb_h, frames_total + 1);
                    }
                    glBindFramebuffer(GL_FRAMEBUFFER, 0);
                }
                app.quit = true;
            }

            glViewport(0, 0, fb_w, fb_h);
            glClearColor(0.07f, 0.07f, 0.08f, 1.0f);
            glClear(GL_COLOR_BUFFER_BIT);
            ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
            glfwSwapBuffers(window);
            ++frames_total;
        }

        if (!exported) {
            std::fprintf(stderr, "flowstyle: --export %s: nothing was synthesized (%s)\n", opt.export_path.c_str(),
                         !app.synth.error().empty()       ? app.synth.error().c_str()
                         : !app.synth.model_error().empty() ? app.synth.model_error().c_str()
                         : !app.synth.has_model()          ? "no model"
                                                           : "no style and content clips");
            exit_code = 1;
        }
        // 7. Shutdown: settings, state for tests, then GL objects (scene, targets) while the context lives.
        {
            int w = 0, h = 0;
            glfwGetWindowSize(window, &w, &h);
            if (fs::Status st = save_settings(app, w, h); !st)
                std::fprintf(stderr, "flowstyle: settings not saved: %s\n", st.error().str().c_str());
        }
        if (!opt.dump_state_path.empty()) {
            int w = 0, h = 0;
            glfwGetFramebufferSize(window, &w, &h);
            if (fs::Status st = write_state(opt.dump_state_path, app, w, h, frames_total); !st) {
                std::fprintf(stderr, "flowstyle: --dump-state: %s\n", st.error().str().c_str());
                exit_code = 1;
            }
        }
    }   // app (joins loader threads), views and scene are destroyed here

    ImGui_ImplOpenGL3_Shutdown();
    ImGui_ImplGlfw_Shutdown();
    ImGui::DestroyContext();
    glfwDestroyWindow(window);
    glfwTerminate();
    return exit_code;
}
