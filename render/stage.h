// Stage: everything behind the skeletons, in one full-viewport pass: a vertical gradient
// (darker at the top) with a soft vignette, and where the pixel's view ray meets the
// floor y = 0, a 1 m grid (0.25 m minor lines) with the world X (red) and Z (blue) axes,
// fading out with horizontal distance from the eye so it reads as an endless floor.
//
// Why one pass: drawn as a gradient and then a blended floor quad, half the viewport was
// shaded twice and blended, which a software rasteriser pays per pixel. Here every pixel
// is shaded once, without blending: the floor is mixed over the gradient in the shader.
// The lines are anti-aliased with screen-space derivatives of the ray's floor point.
//
// Draw it first into a viewport (it covers every pixel, so the viewport needs no colour
// clear); it neither tests nor writes depth, so shadows and skeletons sit on it.
#pragma once

#include "core/common/error.h"
#include "render/orbit_camera.h"
#include "render/shader_program.h"

#include <glm/glm.hpp>

namespace fs::render {

struct StageStyle {
    glm::vec3 top{0.075f, 0.080f, 0.090f};      // gradient, display RGB
    glm::vec3 bottom{0.150f, 0.155f, 0.170f};
    float vignette = 0.25f;                      // 0 = none; darkening at the corners
    float major_m = 1.0f;                        // grid spacing, metres
    float minor_m = 0.25f;
    float fade_start_m = 6.0f;                   // horizontal distance from the eye where the fade starts
    float fade_end_m = 22.0f;                    // ... and where the floor is gone
    glm::vec4 floor_color{0.20f, 0.21f, 0.23f, 0.85f};   // alpha: how much it covers the gradient
    glm::vec4 minor_color{0.30f, 0.31f, 0.34f, 0.55f};
    glm::vec4 major_color{0.42f, 0.43f, 0.47f, 0.85f};
    bool axes = true;
};

class Stage {
public:
    static Result<Stage> create();
    Stage() = default;
    Stage(Stage&& other) noexcept { *this = std::move(other); }
    Stage& operator=(Stage&& other) noexcept;
    Stage(const Stage&) = delete;
    Stage& operator=(const Stage&) = delete;
    ~Stage();

    // Over the whole current GL viewport, seen by `camera` (metres, Y up).
    void draw(const CameraMatrices& camera, const StageStyle& style = {}) const;

private:
    ShaderProgram program_;
    GLuint vao_ = 0;   // core profile needs a VAO bound even for attribute-less draws
};

}  // namespace fs::render
