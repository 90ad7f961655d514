#include "app/gui/viewport.h"

#include "app/gui/panel_layout.h"
#include "app/gui/text_fit.h"
#include "render/renderer_info.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace fs::gui {

Result<Scene> make_scene() {
    auto stage = render::Stage::create();
    if (!stage) return stage.error();
    auto path = render::FloorPath::create();
    if (!path) return path.error();
    auto skeleton = render::SkeletonRenderer::create();
    if (!skeleton) return skeleton.error();
    return Scene{std::move(stage).value(), std::move(path).value(), std::move(skeleton).value()};
}

void clear_window() {
    const ImVec4 bg = ImGui::GetStyle().Colors[ImGuiCol_WindowBg];   // the panels' own (panel_layout.h)
    glClearColor(bg.x, bg.y, bg.z, 1.0f);
    glClearDepth(1.0);
    glClearStencil(0);
    glColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
    glDepthMask(GL_TRUE);
    glStencilMask(0xFF);
    glDisable(GL_SCISSOR_TEST);
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT | GL_STENCIL_BUFFER_BIT);
}

int choose_samples(int requested, const std::string& gl_renderer) {
    if (requested > 0) return requested;
    return render::is_software_renderer(gl_renderer) ? 1 : 4;
}

namespace {

const glm::vec3 kCentreColor(0.80f, 0.80f, 0.83f);
const glm::vec3 kLeftColor(0.96f, 0.56f, 0.24f);    // warm: left limbs
const glm::vec3 kRightColor(0.28f, 0.62f, 0.98f);   // cool: right limbs
const glm::vec3 kGhostColor(0.62f, 0.92f, 0.78f);    // the compared clip, translucent
const glm::vec3 kMarkerColor(1.0f, 0.88f, 0.22f);    // the overlay text of the markers

ImU32 to_u32(const glm::vec3& c, float a = 1.0f) { return ImGui::GetColorU32(ImVec4(c.r, c.g, c.b, a)); }

// wrap > 0: wrapped at that width (points).
void text_with_shadow(ImDrawList* dl, const ImVec2& p, ImU32 color, const char* text, float wrap = 0.0f) {
    dl->AddText(nullptr, 0.0f, ImVec2(p.x + 1, p.y + 1), IM_COL32(0, 0, 0, 160), text, nullptr, wrap);
    dl->AddText(nullptr, 0.0f, p, color, text, nullptr, wrap);
}

}  // namespace

void Viewport::frame_clip(const LoadedClip& clip, int frame) {
    const DisplayMotion& d = clip.display;
    if (d.num_frames <= 0) return;
    const glm::vec3 root = d.root_position(std::clamp(frame, 0, d.num_frames - 1));
    const float height = std::max(d.bounds_max.y - std::min(d.bounds_min.y, 0.0f), 0.5f);
    camera.target = glm::vec3(root.x, 0.5f * height, root.z);
    camera.distance = std::clamp(2.1f * height, 1.5f, 40.0f);
    camera.pitch_deg = 10.0f;
    const glm::vec3 fwd = d.facing(frame);
    camera.yaw_deg = glm::degrees(std::atan2(fwd.x, fwd.z)) + 40.0f;
}

bool Viewport::contains(const ImVec2& p) const {
    return p.x >= image_min_.x && p.y >= image_min_.y && p.x < image_max_.x && p.y < image_max_.y;
}

void Viewport::ui(const ImVec2& pos, const ImVec2& size, const LoadedClip* clip, int frame, const ViewSettings& view) {
    camera_moved_ = false;
    ImGui::SetNextWindowPos(pos);
    ImGui::SetNextWindowSize(size);
    ImGui::PushStyleVar(ImGuiStyleVar_WindowPadding, ImVec2(0, 0));
    ImGui::Begin(title_.c_str(), nullptr, kPanelFlags | ImGuiWindowFlags_NoScrollbar | ImGuiWindowFlags_NoScrollWithMouse);
    direct_ = view.samples <= 1;
    ImGui::PopStyleVar();

    // Toolbar row.
    ImGui::SetCursorPos(ImVec2(ImGui::GetCursorPosX() + 6, ImGui::GetCursorPosY() + 3));
    ImGui::BeginDisabled(clip == nullptr);
    ImGui::Checkbox("Follow", &follow);
    ImGui::SameLine();
    if (ImGui::SmallButton("Frame") && clip) frame_clip(*clip, frame);
    ImGui::EndDisabled();
    if (clip) {
        ImGui::SameLine();
        const bool canonical = clip->display.source == DisplayMotion::Source::Canonical;
        ImGui::TextDisabled("%s", canonical ? "canonical" : "raw FK");
        if (!canonical && ImGui::IsItemHovered())
            ImGui::SetTooltip("Shown with the file's own joints: %s", clip->canonical_error.c_str());
    }
    ImGui::SetCursorPosY(ImGui::GetCursorPosY() + 2);

    const ImVec2 avail = ImGui::GetContentRegionAvail();
    const int w = std::max(static_cast<int>(avail.x), 1), h = std::max(static_cast<int>(avail.y), 1);
    if (!direct_) {
        // Render at framebuffer resolution so HiDPI screens get sharp skeletons.
        const ImVec2 scale = ImGui::GetIO().DisplayFramebufferScale;
        if (Status st = target_.ensure(static_cast<int>(static_cast<float>(w) * std::max(scale.x, 1.0f)),
                                       static_cast<int>(static_cast<float>(h) * std::max(scale.y, 1.0f)), view.samples);
            !st)
            status_ = st.error().str();
    }

    image_min_ = ImGui::GetCursorScreenPos();
    image_max_ = ImVec2(image_min_.x + static_cast<float>(w), image_min_.y + static_cast<float>(h));
    ImGui::InvisibleButton("##view", ImVec2(static_cast<float>(w), static_cast<float>(h)),
                           ImGuiButtonFlags_MouseButtonLeft | ImGuiButtonFlags_MouseButtonRight |
                               ImGuiButtonFlags_MouseButtonMiddle);
    ImDrawList* dl = ImGui::GetWindowDrawList();
    if (direct_) {
        // The scene is drawn here, in draw-list order; ImGui's own state comes back after.
        dl->AddCallback(&Viewport::draw_callback, this);
        dl->AddCallback(ImDrawCallback_ResetRenderState, nullptr);
    } else {
        dl->AddImage(reinterpret_cast<ImTextureID>(static_cast<intptr_t>(target_.texture())), image_min_, image_max_,
                     ImVec2(0, 1), ImVec2(1, 0));
    }

    // Mouse: orbit, pan, zoom, reframe.
    const ImGuiIO& io = ImGui::GetIO();
    if (ImGui::IsItemActive()) {
        const ImVec2 d = io.MouseDelta;
        if (d.x != 0.0f || d.y != 0.0f) {
            if (ImGui::IsMouseDown(ImGuiMouseButton_Right) || ImGui::IsMouseDown(ImGuiMouseButton_Middle) || io.KeyShift) {
                camera.pan(d.x, d.y, static_cast<float>(h));
                follow = false;   // a pan means "look over there": stop pulling back
            } else {
                camera.orbit(d.x, d.y);
            }
            camera_moved_ = true;
        }
    }
    if (ImGui::IsItemHovered()) {
        if (io.MouseWheel != 0.0f) {
            camera.zoom(io.MouseWheel);
            camera_moved_ = true;
        }
        const bool frame_key = !io.WantTextInput && ImGui::IsKeyPressed('F', false);
        if ((ImGui::IsMouseDoubleClicked(ImGuiMouseButton_Left) || frame_key) && clip) {
            frame_clip(*clip, frame);
            follow = true;
        }
    }

    // Overlay.
    const float pad = 10.0f;
    ImVec2 p(image_min_.x + pad, image_min_.y + pad);
    if (clip) {
        // The name shares its row with the legend (top right): cut to end before it.
        const float legend_x = image_max_.x - pad - 60.0f;
        const std::string name = fit_to_width(clip->name, legend_x - 8.0f - p.x,
                                              [](const std::string& t) { return ImGui::CalcTextSize(t.c_str()).x; });
        text_with_shadow(dl, p, IM_COL32(235, 235, 240, 255), name.c_str());
        p.y += ImGui::GetTextLineHeightWithSpacing();
        char line[160];
        std::snprintf(line, sizeof(line), "%s  |  frame %d / %d  |  %.0f fps", clip->mapping.rig.c_str(), frame,
                      std::max(clip->display.num_frames - 1, 0), clip->display.fps);
        text_with_shadow(dl, p, IM_COL32(170, 172, 180, 255), line);
        if (!clip->mapping.complete()) {
            p.y += ImGui::GetTextLineHeightWithSpacing();
            std::snprintf(line, sizeof(line), "mapping: %zu of 21 joints missing", clip->mapping.missing.size());
            text_with_shadow(dl, p, IM_COL32(250, 200, 90, 255), line);
        }
        // Clip names are long: the ghost's line and the caption wrap at the viewport's edge.
        const float wrap = std::max(static_cast<float>(w) - 2.0f * pad, 60.0f);
        if (overlay.ghost) {
            p.y += ImGui::GetTextLineHeightWithSpacing();
            const std::string ghost = "ghost: " + overlay.ghost_label;
            text_with_shadow(dl, p, to_u32(kGhostColor), ghost.c_str(), wrap);
            p.y += ImGui::CalcTextSize(ghost.c_str(), nullptr, false, wrap).y - ImGui::GetTextLineHeight();
        }
        if (!overlay.marker_label.empty()) {
            p.y += ImGui::GetTextLineHeightWithSpacing();
            text_with_shadow(dl, p, to_u32(kMarkerColor), overlay.marker_label.c_str());
        }
        if (!overlay.caption.empty()) {
            p.y += ImGui::GetTextLineHeightWithSpacing();
            text_with_shadow(dl, p, to_u32(kGhostColor), overlay.caption.c_str(), wrap);
        }
        // Legend, top right.
        const char* l = "L";
        const char* r = "R";
        const float x = legend_x;
        dl->AddCircleFilled(ImVec2(x + 5, image_min_.y + pad + 8), 5.0f, to_u32(kLeftColor));
        text_with_shadow(dl, ImVec2(x + 14, image_min_.y + pad), IM_COL32(220, 220, 225, 255), l);
        dl->AddCircleFilled(ImVec2(x + 35, image_min_.y + pad + 8), 5.0f, to_u32(kRightColor));
        text_with_shadow(dl, ImVec2(x + 44, image_min_.y + pad), IM_COL32(220, 220, 225, 255), r);
    } else {
        const ImVec2 c((image_min_.x + image_max_.x) * 0.5f, (image_min_.y + image_max_.y) * 0.5f);
        const ImVec2 ts = ImGui::CalcTextSize(placeholder_.c_str());
        text_with_shadow(dl, ImVec2(c.x - ts.x * 0.5f, c.y - ts.y), IM_COL32(200, 200, 210, 255), placeholder_.c_str());
        if (!note.empty()) {
            const float wrap = std::max(static_cast<float>(w) - 40.0f, 60.0f);
            const ImVec2 ns = ImGui::CalcTextSize(note.c_str(), nullptr, false, wrap);
            dl->AddText(nullptr, 0.0f, ImVec2(c.x - ns.x * 0.5f, c.y + 6.0f), IM_COL32(140, 142, 150, 255), note.c_str(),
                        nullptr, wrap);
        }
    }
    if (!status_.empty())
        text_with_shadow(dl, ImVec2(image_min_.x + pad, image_max_.y - pad - ImGui::GetTextLineHeight()),
                         IM_COL32(255, 110, 100, 255), status_.c_str());
    ImGui::End();
}

void Viewport::render(const Scene& scene, const LoadedClip* clip, int frame, const ViewSettings& view) {
    pending_ = Pending();
    if (!direct_ && target_.texture() == 0) return;
    const DisplayMotion* d = clip && clip->display.num_frames > 0 ? &clip->display : nullptr;
    const int f = d ? std::clamp(frame, 0, d->num_frames - 1) : 0;
    // The camera sits on the motion's centred follow path (display_motion.h): smooth in
    // playback, exact after a seek, a loop or a new clip, and never behind the character.
    if (d && follow) camera.center_on(d->follow_point(f));
    if (direct_) {
        pending_ = Pending{&scene, d, f, view};
        return;
    }
    target_.bind();
    glDisable(GL_SCISSOR_TEST);
    draw_scene(scene, d, f, view, target_.width(), target_.height());
    target_.resolve();
}

void Viewport::draw_callback(const ImDrawList*, const ImDrawCmd* cmd) {
    Viewport& self = *static_cast<Viewport*>(cmd->UserCallbackData);
    const Pending& p = self.pending_;
    const ImDrawData* dd = ImGui::GetDrawData();
    if (!p.scene || !dd) return;
    // Screen (top-left origin, points) to framebuffer pixels (bottom-left origin).
    const ImVec2 o = dd->DisplayPos, s = dd->FramebufferScale;
    const float fb_h = dd->DisplaySize.y * s.y;
    auto px = [&](float v, float origin, float scale) { return static_cast<int>(std::lround((v - origin) * scale)); };
    const int x0 = px(self.image_min_.x, o.x, s.x), x1 = px(self.image_max_.x, o.x, s.x);
    const int y0 = px(self.image_min_.y, o.y, s.y), y1 = px(self.image_max_.y, o.y, s.y);
    const int cx0 = std::max(x0, px(cmd->ClipRect.x, o.x, s.x)), cx1 = std::min(x1, px(cmd->ClipRect.z, o.x, s.x));
    const int cy0 = std::max(y0, px(cmd->ClipRect.y, o.y, s.y)), cy1 = std::min(y1, px(cmd->ClipRect.w, o.y, s.y));
    if (x1 <= x0 || y1 <= y0 || cx1 <= cx0 || cy1 <= cy0) return;
    const int fb_hi = static_cast<int>(std::lround(fb_h));
    glViewport(x0, fb_hi - y1, x1 - x0, y1 - y0);
    glEnable(GL_SCISSOR_TEST);   // the scene stays inside the viewport's visible part
    glScissor(cx0, fb_hi - cy1, cx1 - cx0, cy1 - cy0);
    self.draw_scene(*p.scene, p.motion, p.frame, p.view, x1 - x0, y1 - y0);
}

void Viewport::draw_scene(const Scene& scene, const DisplayMotion* d, int f, const ViewSettings& view, int width, int height) {
    glColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
    glDepthMask(GL_TRUE);
    glStencilMask(0xFF);
    if (!direct_) {
        // (Straight into the window, the frame's one unscissored clear did this: a
        // scissored clear is a full-viewport draw on Mesa.) The stage covers the colour.
        glClearStencil(0);
        glClearDepth(1.0);
        glClear(GL_DEPTH_BUFFER_BIT | GL_STENCIL_BUFFER_BIT);
    }
    const float aspect = static_cast<float>(width) / static_cast<float>(std::max(height, 1));
    const render::CameraMatrices cam = camera.matrices(aspect);
    render::StageStyle stage_style;
    stage_style.axes = view.axes;
    scene.stage.draw(cam, stage_style);
    if (d && view.trajectory) scene.path.draw(d->root_path, f, cam);

    if (d) {
        colors_.resize(static_cast<size_t>(d->num_joints));
        for (size_t j = 0; j < colors_.size(); ++j)
            colors_[j] = d->sides[j] == Side::Left ? kLeftColor : d->sides[j] == Side::Right ? kRightColor : kCentreColor;
        render::SkeletonPose pose;
        pose.positions = d->frame(f);
        pose.parents = d->parents;
        pose.colors = colors_;
        pose.joint_radii = d->radii;
        render::SkeletonStyle style;
        style.shadow = view.shadows;
        scene.skeleton.draw(pose, cam, style);
    }
    // Overlays after the opaque skeleton: the ghost blends over it without writing depth.
    if (const DisplayMotion* g = overlay.ghost; g && g->num_frames > 0) {
        ghost_colors_.assign(static_cast<size_t>(g->num_joints), kGhostColor);
        render::SkeletonPose pose;
        pose.positions = g->frame(std::clamp(overlay.ghost_frame, 0, g->num_frames - 1));
        pose.parents = g->parents;
        pose.colors = ghost_colors_;
        pose.joint_radii = g->radii;
        render::SkeletonStyle style;
        style.shadow = false;
        style.opacity = 0.38f;
        scene.skeleton.draw(pose, cam, style);
    }
    if (!overlay.markers.empty()) {
        marker_parents_.assign(overlay.markers.size(), -1);
        render::SkeletonPose pose;
        pose.positions = overlay.markers;
        pose.parents = marker_parents_;
        pose.colors = overlay.marker_colors;
        pose.joint_radii = overlay.marker_radii;
        render::SkeletonStyle style;
        style.shadow = false;
        scene.skeleton.draw(pose, cam, style);
    }
}

}  // namespace fs::gui
