// FloorGrid: the ground plane y = 0 with a 1 m grid (0.25 m minor lines), the world X
// (red) and Z (blue) axes, fading out with distance from the camera so it reads as an
// endless floor. Drawn procedurally in the fragment shader on one large quad centred
// under the camera target, anti-aliased with screen-space derivatives.
//
// Draw it first after clearing: it blends over the background and does not write depth,
// so shadows and skeletons drawn afterwards sit on it.
#pragma once

#include "core/common/error.h"
#include "render/mesh.h"
#include "render/orbit_camera.h"
#include "render/shader_program.h"

#include <glm/glm.hpp>

namespace fs::render {

struct FloorGridStyle {
    float major_m = 1.0f;
    float minor_m = 0.25f;
    float fade_start_m = 6.0f;    // horizontal distance from the eye where the fade starts
    float fade_end_m = 22.0f;     // ... and where the floor is gone
    glm::vec4 floor_color{0.20f, 0.21f, 0.23f, 0.85f};
    glm::vec4 minor_color{0.30f, 0.31f, 0.34f, 0.55f};
    glm::vec4 major_color{0.42f, 0.43f, 0.47f, 0.85f};
    bool axes = true;
};

class FloorGrid {
public:
    static Result<FloorGrid> create();

    // `center` is where the quad is centred (only x, z are used), typically the camera
    // target, so the finite quad always covers what the fade leaves visible.
    void draw(const CameraMatrices& camera, const glm::vec3& center, const FloorGridStyle& style = {}) const;

private:
    ShaderProgram program_;
    Mesh quad_;
};

}  // namespace fs::render
