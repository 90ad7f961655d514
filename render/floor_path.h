// FloorPath: a polyline drawn flat on the floor (y = 0) as a ribbon of constant width in
// metres, e.g. the root trajectory of a clip. Core-profile GL has no wide lines, so the
// ribbon is triangles, rebuilt on the CPU per draw (a few thousand points at most).
//
// Points are world positions in metres, Y up; their y is ignored. Points up to `current`
// are drawn with `past_color`, the rest with `future_color`, so the path reads as where
// the character has been and where it is going. Blended, no depth write: draw it after
// the grid and before the skeleton.
#pragma once

#include "core/common/error.h"
#include "render/orbit_camera.h"
#include "render/shader_program.h"

#include <glm/glm.hpp>

#include <span>
#include <vector>

namespace fs::render {

struct FloorPathStyle {
    float width_m = 0.025f;
    glm::vec4 past_color{0.85f, 0.85f, 0.90f, 0.55f};
    glm::vec4 future_color{0.85f, 0.85f, 0.90f, 0.18f};
};

class FloorPath {
public:
    static Result<FloorPath> create();
    FloorPath() = default;
    FloorPath(FloorPath&& other) noexcept { *this = std::move(other); }
    FloorPath& operator=(FloorPath&& other) noexcept;
    FloorPath(const FloorPath&) = delete;
    FloorPath& operator=(const FloorPath&) = delete;
    ~FloorPath();

    // `current`: index of the point the character is at now (clamped).
    void draw(std::span<const glm::vec3> points, int current, const CameraMatrices& camera,
              const FloorPathStyle& style = {}) const;

private:
    ShaderProgram program_;
    GLuint vao_ = 0, vbo_ = 0;
    mutable std::vector<float> scratch_;   // x, y, z, r, g, b, a per vertex
};

}  // namespace fs::render
