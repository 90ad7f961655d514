// flowstyle: the editor. Read top to bottom like Dear ImGui's example_glfw_opengl3:
// options, GLFW + GL 3.3 core + ImGui, the shared GL scene, then the frame loop, whose
// steps are named functions of Editor (editor.h). Loading, embedding, synthesis and
// training run on worker threads (clip_slot.h, library.h, synthesis.h, training_job.h);
// this thread never parses and never waits on the flow.
#include "app/gui/editor.h"
#include "app/gui/options.h"
#include "app/gui/persistence.h"
#include "app/gui/script.h"
#include "app/gui/theme.h"
#include "app/gui/viewport.h"
#include "render/gl.h"

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>
#include <imgui.h>
#include <imgui_impl_glfw.h>
#include <imgui_impl_opengl3.h>

#include <chrono>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#ifndef FLOWSTYLE_ASSETS_DIR
#define FLOWSTYLE_ASSETS_DIR "assets"
#endif

namespace {

std::vector<std::string> g_dropped;   // filled by GLFW's drop callback, drained each frame

void on_drop(GLFWwindow*, int count, const char** paths) {
    for (int i = 0; i < count; ++i) g_dropped.emplace_back(paths[i]);
}

void on_glfw_error(int code, const char* description) { std::fprintf(stderr, "flowstyle: GLFW error %d: %s\n", code, description); }

}  // namespace

int main(int argc, char** argv) {
    using namespace fs::gui;
    // 1. Options, and the script (checked whole before a window opens).
    auto parsed = parse_options(std::vector<std::string>(argv + 1, argv + argc));
    if (!parsed) {
        std::fprintf(stderr, "flowstyle: %s\n(flowstyle --help lists the options)\n", parsed.error().str().c_str());
        return 2;
    }
    const Options opt = *parsed;
    if (!opt.help.empty()) {
        std::fputs(opt.help.c_str(), stdout);
        return 0;
    }
    std::unique_ptr<ScriptRunner> script;
    if (!opt.script_path.empty()) {
        auto commands = read_script(opt.script_path);
        if (!commands) {
            std::fprintf(stderr, "flowstyle: %s\n", commands.error().str().c_str());
            return 1;
        }
        script = std::make_unique<ScriptRunner>(opt.script_path, std::move(commands).value());
    }
    // The saved settings (a corrupt file is reported and ignored); the saved window size
    // unless --size was given.
    const StartupSettings startup = load_startup_settings();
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
    glfwWindowHint(GLFW_DEPTH_BITS, 24);   // viewports may draw straight into the window (viewport.h)
    glfwWindowHint(GLFW_STENCIL_BITS, 8);  // and their planar shadows use the stencil
    GLFWwindow* window = glfwCreateWindow(win_w, win_h, "flowstyle", nullptr, nullptr);
    if (!window) {
        std::fprintf(stderr, "flowstyle: could not create a %dx%d OpenGL 3.3 core window\n", win_w, win_h);
        glfwTerminate();
        return 1;
    }
    glfwMakeContextCurrent(window);
    glfwSwapInterval(opt.screenshot_path.empty() && !script ? 1 : 0);   // tests and --stats run unthrottled
    glfwSetDropCallback(window, on_drop);

    // 3. Dear ImGui.
    IMGUI_CHECKVERSION();
    ImGui::CreateContext();
    ImGui::GetIO().IniFilename = nullptr;   // the layout is computed, nothing to remember
    apply_theme();
    ImGui_ImplGlfw_InitForOpenGL(window, true);
    ImGui_ImplOpenGL3_Init("#version 330 core");

    // 4. GL resources shared by the viewports; without them there is nothing to show.
    int exit_code = 0;
    {
        auto scene = make_scene();
        if (!scene) {
            std::fprintf(stderr, "flowstyle: %s\n", scene.error().str().c_str());
            exit_code = 1;
        }
        // 5. The editor: state, viewports, the library, the start-up clips and model, the
        //    saved settings, a training run (--train-folder).
        Editor editor(opt, FLOWSTYLE_ASSETS_DIR, std::move(script), startup);
        int fb_w = 0, fb_h = 0;

        // 6. Frame loop.
        while (scene && editor.running() && !glfwWindowShouldClose(window)) {
            const auto frame_start = std::chrono::steady_clock::now();
            glfwPollEvents();
            const double dt = editor.frame_dt();
            editor.poll_background();
            editor.run_script();
            editor.advance_timeline(dt);

            ImGui_ImplOpenGL3_NewFrame();
            ImGui_ImplGlfw_NewFrame();
            ImGui::NewFrame();
            editor.draw_ui();
            editor.sync_cameras();
            editor.take_drops(g_dropped);
            editor.render_viewports(*scene);
            ImGui::Render();

            glfwGetFramebufferSize(window, &fb_w, &fb_h);
            editor.capture(fb_w, fb_h);
            editor.draw_window(fb_w, fb_h);
            glfwSwapBuffers(window);
            editor.frame_done(frame_start);
        }
        // 7. Shutdown: settings, --export / --dump-state / --stats, then GL objects while the
        //    context lives.
        int win_now_w = 0, win_now_h = 0;
        glfwGetWindowSize(window, &win_now_w, &win_now_h);
        glfwGetFramebufferSize(window, &fb_w, &fb_h);
        const int code = editor.finish(fb_w, fb_h, win_now_w, win_now_h);
        if (exit_code == 0) exit_code = code;
    }   // the editor (joins its worker threads), viewports and scene are destroyed here

    ImGui_ImplOpenGL3_Shutdown();
    ImGui_ImplGlfw_Shutdown();
    ImGui::DestroyContext();
    glfwDestroyWindow(window);
    glfwTerminate();
    return exit_code;
}
