#include "render/orbit_camera.h"

#include <glm/gtc/matrix_transform.hpp>

#include <algorithm>
#include <cmath>

namespace fs::render {

void OrbitCamera::orbit(float dx_px, float dy_px) {
    yaw_deg -= 0.35f * dx_px;
    yaw_deg = std::fmod(yaw_deg, 360.0f);
    pitch_deg = std::clamp(pitch_deg + 0.35f * dy_px, kMinPitch, kMaxPitch);
}

void OrbitCamera::zoom(float steps) {
    distance = std::clamp(distance * std::pow(0.88f, steps), kMinDistance, kMaxDistance);
}

void OrbitCamera::pan(float dx_px, float dy_px, float viewport_height_px) {
    if (viewport_height_px <= 0.0f) return;
    // Metres per pixel at the target's depth.
    const float m_per_px = 2.0f * distance * std::tan(glm::radians(fov_y_deg) * 0.5f) / viewport_height_px;
    const glm::vec3 forward = glm::normalize(target - eye());
    const glm::vec3 right = glm::normalize(glm::cross(forward, glm::vec3(0, 1, 0)));
    const glm::vec3 up = glm::cross(right, forward);
    target += (-dx_px * right + dy_px * up) * m_per_px;
}

void OrbitCamera::center_on(const glm::vec3& point) {
    target.x = point.x;
    target.z = point.z;
}

glm::vec3 OrbitCamera::eye() const {
    const float yaw = glm::radians(yaw_deg), pitch = glm::radians(pitch_deg);
    const glm::vec3 dir(std::cos(pitch) * std::sin(yaw), std::sin(pitch), std::cos(pitch) * std::cos(yaw));
    return target + distance * dir;
}

CameraMatrices OrbitCamera::matrices(float aspect) const {
    CameraMatrices m;
    m.eye = eye();
    m.view = glm::lookAt(m.eye, target, glm::vec3(0, 1, 0));
    m.projection = glm::perspective(glm::radians(fov_y_deg), aspect > 0.0f ? aspect : 1.0f, near_m, far_m);
    return m;
}

}  // namespace fs::render
