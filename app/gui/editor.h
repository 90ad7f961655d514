// Editor: the frame loop's steps, each a named function, so main() reads top to bottom
// like Dear ImGui's example_glfw_opengl3 (main.cpp). Owns the AppState, the three
// viewports, the script runner and the frame statistics; the GL scene and the window stay
// in main().
//
// Per frame, in this order:
//   poll_background   loads, the model, synthesis, training and the library that finished
//   run_script        the next script commands (--script)
//   advance_timeline  the playhead (held during --screenshot until everything is in)
//   draw_ui           menu, panels, the viewports' windows, splitters and dialogs (layout
//                     from the window size and the saved panel sizes)
//   sync_cameras      reset or link the viewports' cameras
//   take_drops        files and folders dropped on the window
//   render_viewports  the 3D views into their targets
//   capture           screenshots (--screenshot, the script's) after ImGui::Render
//   draw_window       the window cleared and ImGui's frame drawn (through the panel cache)
//   frame_done        statistics; whether the loop goes on
#pragma once

#include "app/gui/app_state.h"
#include "app/gui/options.h"
#include "app/gui/panel_cache.h"
#include "app/gui/persistence.h"
#include "app/gui/script_runner.h"
#include "app/gui/stats.h"
#include "app/gui/viewport.h"

#include <array>
#include <chrono>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace fs::gui {

class Editor {
public:
    // `startup`: the settings read before the window opened (persistence.h).
    Editor(const Options& options, const std::string& assets_dir, std::unique_ptr<ScriptRunner> script,
           const StartupSettings& startup);

    bool running() const { return exit_code_ == 0 && !app_.quit; }
    double frame_dt();
    void poll_background();
    void run_script();
    void advance_timeline(double dt);
    void draw_ui();
    void sync_cameras();
    void take_drops(std::vector<std::string>& dropped);
    void render_viewports(const Scene& scene);
    void capture(int fb_width, int fb_height);
    void draw_window(int fb_width, int fb_height);
    void frame_done(std::chrono::steady_clock::time_point frame_start);
    // After the loop: the settings saved (with the window's size), the --export check,
    // --dump-state, --stats, the script's status.
    int finish(int fb_width, int fb_height, int window_width, int window_height);

    void fail(int code) { exit_code_ = code; }   // GL set-up failed

private:
    bool loads_done() const;
    void on_slot_event(int slot, ClipSlot::Event e);
    void on_synth_event(Synthesizer::Event e);
    void update_range();

    Options opt_;
    AppState app_;
    std::array<Viewport, 3> views_;
    std::array<int, 3> frames_{};
    std::unique_ptr<ScriptRunner> script_;
    FrameStats stats_;
    PanelCache panels_;   // GL objects: the editor is destroyed while the context lives
    bool screenshot_ = false;           // --screenshot
    bool exported_ = true;              // --export done (or not asked)
    bool reset_cameras_ = false;
    bool range_changed_ = false;
    bool result_framed_ = false;        // the Result camera was put on the first result
    int frames_after_load_ = 0, frames_total_ = 0;
    int exit_code_ = 0;
    std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now(), last_ = start_;
};

}  // namespace fs::gui
