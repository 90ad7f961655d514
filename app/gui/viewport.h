// Viewport: one 3D view in its own ImGui window, an OrbitCamera driven by the mouse over
// it (left drag orbits, right or middle drag pans, wheel zooms, double-click or F
// reframes), and a text overlay.
//
// Two ways to put the scene on screen, by ViewSettings::samples:
// - samples > 1 (a GPU): an offscreen multisampled RenderTarget, resolved and shown with
//   ImGui::Image.
// - samples <= 1 (a software renderer): straight into the window, from an ImGui draw
//   callback in the viewport's draw list (so windows above it still cover it). This skips
//   the target's clear, resolve and textured copy, three full-viewport passes that a CPU
//   rasteriser pays per pixel.
//
// Per frame, in this order: ui() lays the window out and records the image or the
// callback; render() then draws into the target, or keeps what the callback will draw
// (before ImGui renders the frame, so either shows this frame's pose). The framebuffer
// ImGui renders into is cleared with clear_window() first: the viewports do not clear
// their part of it (they are disjoint, and share its depth and stencil).
#pragma once

#include "app/gui/clip_loader.h"
#include "render/floor_path.h"
#include "render/orbit_camera.h"
#include "render/render_target.h"
#include "render/stage.h"
#include "render/skeleton_renderer.h"

#include <imgui.h>

#include <string>
#include <vector>

namespace fs::gui {

// GL resources every viewport shares.
struct Scene {
    render::Stage stage;
    render::FloorPath path;
    render::SkeletonRenderer skeleton;
};

// Compiles the scene's shaders and buffers (needs the GL context); the first failure.
Result<Scene> make_scene();

struct ViewSettings {
    bool shadows = true;
    bool axes = true;
    bool trajectory = true;   // the root's path on the floor
    int samples = 4;          // MSAA samples per viewport; <= 1 draws straight into the window
};

// Clears the bound framebuffer (the window, or a screenshot's target): the theme's window
// background (the fixed panels draw none, panel_layout.h), depth 1, stencil 0.
// Unscissored, so the driver's fast clear.
void clear_window();

// The samples the editor uses: `requested` when it is > 0, else 4 on a GPU and 1 (no
// multisampling, viewports drawn into the window) on a software renderer (renderer_info.h).
int choose_samples(int requested, const std::string& gl_renderer);

// Extra things one viewport draws over its clip this frame (the Compare view, compare.h).
struct ViewOverlay {
    const DisplayMotion* ghost = nullptr;   // drawn translucent in one tint; null = none
    int ghost_frame = 0;
    std::string ghost_label;                 // named in the overlay text
    std::vector<glm::vec3> markers;          // spheres, metres, Y up (foot contacts)
    std::vector<glm::vec3> marker_colors;    // one per marker
    std::vector<float> marker_radii;         // one per marker, metres
    std::string marker_label;                // e.g. "contact: L", shown while markers are drawn
    std::string caption;                     // one more overlay line, wrapped (the Style viewport's blend, style_caption.h)
    void clear() { *this = ViewOverlay(); }
};

class Viewport {
public:
    // `placeholder`: what the viewport says when it has nothing to draw.
    Viewport(std::string title, std::string placeholder) : title_(std::move(title)), placeholder_(std::move(placeholder)) {}

    void ui(const ImVec2& pos, const ImVec2& size, const LoadedClip* clip, int frame, const ViewSettings& view);
    void render(const Scene& scene, const LoadedClip* clip, int frame, const ViewSettings& view);

    // Puts the camera on the clip: target on the hips at `frame`, distance from its height,
    // looking at the character from the front-left.
    void frame_clip(const LoadedClip& clip, int frame);

    const std::string& title() const { return title_; }
    bool contains(const ImVec2& screen_pos) const;   // for drag and drop
    bool camera_moved() const { return camera_moved_; }   // by the user, this frame

    render::OrbitCamera camera;
    bool follow = true;
    std::string note;   // extra line under the placeholder (e.g. why the slot is empty)
    ViewOverlay overlay;   // set each frame before ui() by whoever owns it (compare.h)

private:
    // The scene into the currently bound framebuffer's viewport (width x height pixels):
    // stage (backdrop and floor), path, skeleton, ghost, markers.
    void draw_scene(const Scene& scene, const DisplayMotion* d, int f, const ViewSettings& view, int width, int height);
    // ImGui draw callback (samples <= 1): draws what render() kept into the window's
    // pixels under the image rectangle, clipped to the command's clip rectangle.
    static void draw_callback(const ImDrawList* list, const ImDrawCmd* cmd);

    struct Pending {   // what the callback draws this frame; scene null = nothing
        const Scene* scene = nullptr;
        const DisplayMotion* motion = nullptr;
        int frame = 0;
        ViewSettings view;
    };

    std::string title_;
    std::string placeholder_;
    render::RenderTarget target_;   // samples > 1 only
    bool direct_ = false;            // this frame's ui() recorded the callback
    Pending pending_;
    ImVec2 image_min_{0, 0}, image_max_{0, 0};
    bool camera_moved_ = false;
    std::string status_;   // last render error, shown in the overlay
    std::vector<glm::vec3> colors_, ghost_colors_;
    std::vector<int> marker_parents_;
};

}  // namespace fs::gui
