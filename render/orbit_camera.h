// OrbitCamera: a turntable camera around a target point, the way animation tools orbit.
//
// World frame: metres, Y up, right-handed (the internal frame of core/rig). The eye sits
// at `distance` from `target`, rotated `yaw` degrees about +Y (0 = looking down -Z from
// +Z) and `pitch` degrees above the horizon. Pitch is clamped short of the poles so the
// view never flips. center_on() moves the target over a point (the viewports give it the
// character's smoothed path, app/gui/display_motion.h), so a moving clip stays framed.
#pragma once

#include <glm/glm.hpp>

namespace fs::render {

// What a draw call needs from a camera for one viewport.
struct CameraMatrices {
    glm::mat4 view{1.0f};
    glm::mat4 projection{1.0f};
    glm::vec3 eye{0.0f};
};

struct OrbitCamera {
    glm::vec3 target{0.0f, 0.9f, 0.0f};   // metres
    float yaw_deg = 35.0f;
    float pitch_deg = 12.0f;
    float distance = 4.5f;                // metres
    float fov_y_deg = 40.0f;
    float near_m = 0.05f;
    float far_m = 300.0f;

    static constexpr float kMinPitch = -80.0f, kMaxPitch = 85.0f;
    static constexpr float kMinDistance = 0.3f, kMaxDistance = 100.0f;

    // Mouse drag in pixels: 0.35 degree per pixel, dragging right turns the view right.
    void orbit(float dx_px, float dy_px);
    // Wheel steps (positive = towards the target): each step is 12% closer.
    void zoom(float steps);
    // Drag in pixels moves the target in the view plane, scaled so the point under the
    // cursor follows the cursor (needs the viewport height in pixels).
    void pan(float dx_px, float dy_px, float viewport_height_px);
    // The target's x and z to `point`'s: the height stays put, so a jump reads as a jump.
    void center_on(const glm::vec3& point);

    glm::vec3 eye() const;
    CameraMatrices matrices(float aspect) const;
};

}  // namespace fs::render
