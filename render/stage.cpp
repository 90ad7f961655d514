#include "render/stage.h"

#include <cmath>

namespace fs::render {

namespace {

constexpr const char* kVertex = R"(#version 330 core
uniform mat3 u_screen_to_floor;
out vec2 v_ndc;
out vec3 v_floor;   // the pixel's floor point (x, z, 1) / clip w: linear over the screen
void main() {
    // Vertices (-1,-1), (3,-1), (-1,3): one triangle covering the viewport.
    vec2 p = vec2(gl_VertexID == 1 ? 3.0 : -1.0, gl_VertexID == 2 ? 3.0 : -1.0);
    v_ndc = p;
    v_floor = u_screen_to_floor * vec3(p, 1.0);
    gl_Position = vec4(p, 0.0, 1.0);
}
)";

constexpr const char* kFragment = R"(#version 330 core
in vec2 v_ndc;
in vec3 v_floor;
uniform vec3 u_eye;
uniform vec3 u_top, u_bottom;
uniform float u_vignette;
uniform float u_major, u_minor, u_fade_start, u_fade_end;
uniform vec4 u_floor, u_minor_color, u_major_color;
uniform int u_axes;
out vec4 o_color;

// Coverage of lines of the given spacing, about `width` pixels wide; inv_dp = 1 / fwidth(p).
float grid(vec2 p, vec2 inv_dp, float spacing, float width) {
    vec2 g = abs(fract(p / spacing - 0.5) - 0.5) * spacing * inv_dp;
    return 1.0 - min(min(g.x, g.y) / width, 1.0);
}

void main() {
    vec2 uv = 0.5 * v_ndc + 0.5;
    vec3 back = mix(u_bottom, u_top, smoothstep(0.0, 1.0, uv.y));
    vec2 d = uv - 0.5;
    back *= 1.0 - u_vignette * dot(d, d) * 2.0;

    // Finite everywhere, as fwidth needs it in every pixel of a quad; used only where
    // v_floor.z > 0, the pixels whose view ray meets the floor in front of the eye.
    vec2 p = v_floor.xy / max(v_floor.z, 1e-7);
    vec2 inv_dp = 1.0 / max(fwidth(p), vec2(1e-6));
    vec2 e = p - u_eye.xz;
    float dist2 = dot(e, e);
    vec3 rgb = back;
    // Sky and the faded-out distance skip the grid: most of a viewport, on a CPU rasteriser.
    if (v_floor.z > 0.0 && dist2 < u_fade_end * u_fade_end) {
        vec4 color = u_floor;
        color = mix(color, u_minor_color, grid(p, inv_dp, u_minor, 1.0) * u_minor_color.a);
        color = mix(color, u_major_color, grid(p, inv_dp, u_major, 1.4) * u_major_color.a);
        if (u_axes != 0) {
            vec2 ax = 1.0 - min(abs(p) * inv_dp / 1.6, 1.0);
            color = mix(color, vec4(0.80, 0.30, 0.30, 1.0), ax.y);   // X axis: z = 0
            color = mix(color, vec4(0.30, 0.45, 0.85, 1.0), ax.x);   // Z axis: x = 0
        }
        // Lines shimmer at grazing angles far away; the fade hides that too.
        float fade = 1.0 - smoothstep(u_fade_start, u_fade_end, sqrt(dist2));
        rgb = mix(back, color.rgb, color.a * fade);
    }
    o_color = vec4(rgb, 1.0);
}
)";

// NDC (x, y, 1) -> homogeneous floor point (x, z, w) with w = 1 / clip w, so w > 0 in
// front of the eye. The inverse of the map floor (x, 0, z, 1) -> clip (x, y, w), which is
// view_proj's columns 0, 2, 3 in rows x, y, w. An eye on the floor's plane sees it edge
// on (singular): then w = -1 everywhere, no floor.
glm::mat3 screen_to_floor(const glm::mat4& view_proj) {
    const glm::vec4 c0 = view_proj[0], c2 = view_proj[2], c3 = view_proj[3];
    const glm::mat3 floor_to_screen(glm::vec3(c0.x, c0.y, c0.w), glm::vec3(c2.x, c2.y, c2.w),
                                    glm::vec3(c3.x, c3.y, c3.w));
    const float det = glm::determinant(floor_to_screen);
    if (!(std::abs(det) > 1e-12f)) return glm::mat3(glm::vec3(0.0f), glm::vec3(0.0f), glm::vec3(0.0f, 0.0f, -1.0f));
    return glm::inverse(floor_to_screen);
}

}  // namespace

Result<Stage> Stage::create() {
    auto program = ShaderProgram::build("stage shader", kVertex, kFragment);
    if (!program) return program.error();
    Stage s;
    s.program_ = std::move(program).value();
    glGenVertexArrays(1, &s.vao_);
    return s;
}

Stage& Stage::operator=(Stage&& other) noexcept {
    if (this != &other) {
        if (vao_) glDeleteVertexArrays(1, &vao_);
        program_ = std::move(other.program_);
        vao_ = other.vao_;
        other.vao_ = 0;
    }
    return *this;
}

Stage::~Stage() {
    if (vao_) glDeleteVertexArrays(1, &vao_);
}

void Stage::draw(const CameraMatrices& camera, const StageStyle& style) const {
    if (!vao_) return;
    glDisable(GL_DEPTH_TEST);
    glDisable(GL_BLEND);
    glDisable(GL_CULL_FACE);
    glDepthMask(GL_FALSE);
    program_.use();
    program_.set("u_screen_to_floor", screen_to_floor(camera.projection * camera.view));
    program_.set("u_eye", camera.eye);
    program_.set("u_top", style.top);
    program_.set("u_bottom", style.bottom);
    program_.set("u_vignette", style.vignette);
    program_.set("u_major", style.major_m);
    program_.set("u_minor", style.minor_m);
    program_.set("u_fade_start", style.fade_start_m);
    program_.set("u_fade_end", style.fade_end_m);
    program_.set("u_floor", style.floor_color);
    program_.set("u_minor_color", style.minor_color);
    program_.set("u_major_color", style.major_color);
    program_.set("u_axes", style.axes ? 1 : 0);
    glBindVertexArray(vao_);
    glDrawArrays(GL_TRIANGLES, 0, 3);
    glBindVertexArray(0);
    glDepthMask(GL_TRUE);
    glUseProgram(0);
}

}  // namespace fs::render
