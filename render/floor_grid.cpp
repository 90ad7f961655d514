#include "render/floor_grid.h"

#include <glm/gtc/matrix_transform.hpp>

namespace fs::render {

namespace {

constexpr const char* kVertex = R"(#version 330 core
layout(location = 0) in vec3 a_position;
uniform mat4 u_view_proj;
uniform vec3 u_center;
uniform float u_half_size;
out vec3 v_world;
void main() {
    v_world = vec3(u_center.x, 0.0, u_center.z) + a_position * u_half_size;
    gl_Position = u_view_proj * vec4(v_world, 1.0);
}
)";

constexpr const char* kFragment = R"(#version 330 core
in vec3 v_world;
uniform vec3 u_eye;
uniform float u_major, u_minor, u_fade_start, u_fade_end;
uniform vec4 u_floor, u_minor_color, u_major_color;
uniform int u_axes;
out vec4 o_color;

// Coverage of grid lines of the given spacing, about `width` pixels wide.
float grid(vec2 p, float spacing, float width) {
    vec2 c = p / spacing;
    vec2 d = fwidth(c);
    vec2 g = abs(fract(c - 0.5) - 0.5) / max(d, vec2(1e-6));
    return 1.0 - min(min(g.x, g.y) / width, 1.0);
}

float axis_line(float coord, float width) {
    float d = fwidth(coord);
    return 1.0 - min(abs(coord) / max(d, 1e-6) / width, 1.0);
}

void main() {
    vec2 p = v_world.xz;
    vec4 color = u_floor;
    color = mix(color, u_minor_color, grid(p, u_minor, 1.0) * u_minor_color.a);
    color = mix(color, u_major_color, grid(p, u_major, 1.4) * u_major_color.a);
    if (u_axes != 0) {
        color = mix(color, vec4(0.80, 0.30, 0.30, 1.0), axis_line(p.y, 1.6));   // X axis: z = 0
        color = mix(color, vec4(0.30, 0.45, 0.85, 1.0), axis_line(p.x, 1.6));   // Z axis: x = 0
    }
    float dist = length(v_world.xz - u_eye.xz);
    float fade = 1.0 - smoothstep(u_fade_start, u_fade_end, dist);
    // Lines shimmer at grazing angles far away; the fade hides that too.
    o_color = vec4(color.rgb, color.a * fade);
}
)";

}  // namespace

Result<FloorGrid> FloorGrid::create() {
    auto program = ShaderProgram::build("floor grid shader", kVertex, kFragment);
    if (!program) return program.error();
    FloorGrid g;
    g.program_ = std::move(program).value();
    g.quad_.upload(make_floor_quad());
    return g;
}

void FloorGrid::draw(const CameraMatrices& camera, const glm::vec3& center, const FloorGridStyle& style) const {
    glEnable(GL_BLEND);
    glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
    glDepthMask(GL_FALSE);
    glDisable(GL_CULL_FACE);
    program_.use();
    program_.set("u_view_proj", camera.projection * camera.view);
    program_.set("u_center", center);
    program_.set("u_half_size", style.fade_end_m + glm::length(glm::vec2(camera.eye.x - center.x, camera.eye.z - center.z)));
    program_.set("u_eye", camera.eye);
    program_.set("u_major", style.major_m);
    program_.set("u_minor", style.minor_m);
    program_.set("u_fade_start", style.fade_start_m);
    program_.set("u_fade_end", style.fade_end_m);
    program_.set("u_floor", style.floor_color);
    program_.set("u_minor_color", style.minor_color);
    program_.set("u_major_color", style.major_color);
    program_.set("u_axes", style.axes ? 1 : 0);
    quad_.draw();
    glDepthMask(GL_TRUE);
    glUseProgram(0);
}

}  // namespace fs::render
