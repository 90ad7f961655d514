#include "render/stage.h"

namespace fs::render {

namespace {

constexpr const char* kVertex = R"(#version 330 core
uniform mat4 u_inv_view_proj;
out vec2 v_ndc;
out vec4 v_near, v_far;   // the pixel's ray ends, homogeneous: linear over the screen
void main() {
    // Vertices (-1,-1), (3,-1), (-1,3): one triangle covering the viewport.
    vec2 p = vec2(gl_VertexID == 1 ? 3.0 : -1.0, gl_VertexID == 2 ? 3.0 : -1.0);
    v_ndc = p;
    v_near = u_inv_view_proj * vec4(p, -1.0, 1.0);
    v_far = u_inv_view_proj * vec4(p, 1.0, 1.0);
    gl_Position = vec4(p, 0.0, 1.0);
}
)";

constexpr const char* kFragment = R"(#version 330 core
in vec2 v_ndc;
in vec4 v_near, v_far;
uniform vec3 u_eye;
uniform vec3 u_top, u_bottom;
uniform float u_vignette;
uniform float u_major, u_minor, u_fade_start, u_fade_end;
uniform vec4 u_floor, u_minor_color, u_major_color;
uniform int u_axes;
out vec4 o_color;

// Coverage of lines of the given spacing, about `width` pixels wide; dp = fwidth(p).
float grid(vec2 p, vec2 dp, float spacing, float width) {
    vec2 g = abs(fract(p / spacing - 0.5) - 0.5) * spacing / dp;
    return 1.0 - min(min(g.x, g.y) / width, 1.0);
}

void main() {
    vec2 uv = 0.5 * v_ndc + 0.5;
    vec3 back = mix(u_bottom, u_top, smoothstep(0.0, 1.0, uv.y));
    vec2 d = uv - 0.5;
    back *= 1.0 - u_vignette * dot(d, d) * 2.0;

    // The pixel's view ray from the near to the far plane, and where it crosses y = 0.
    vec3 p0 = v_near.xyz / v_near.w, p1 = v_far.xyz / v_far.w;
    bool hit = (p0.y > 0.0) != (p1.y > 0.0);
    float t = clamp(p0.y / (abs(p0.y - p1.y) < 1e-9 ? 1e-9 : p0.y - p1.y), 0.0, 1.0);   // finite everywhere: fwidth below
    vec2 p = mix(p0, p1, t).xz;
    vec2 dp = max(fwidth(p), vec2(1e-6));

    vec4 color = u_floor;
    color = mix(color, u_minor_color, grid(p, dp, u_minor, 1.0) * u_minor_color.a);
    color = mix(color, u_major_color, grid(p, dp, u_major, 1.4) * u_major_color.a);
    if (u_axes != 0) {
        vec2 ax = 1.0 - min(abs(p) / dp / 1.6, 1.0);
        color = mix(color, vec4(0.80, 0.30, 0.30, 1.0), ax.y);   // X axis: z = 0
        color = mix(color, vec4(0.30, 0.45, 0.85, 1.0), ax.x);   // Z axis: x = 0
    }
    // Lines shimmer at grazing angles far away; the fade hides that too.
    float fade = 1.0 - smoothstep(u_fade_start, u_fade_end, length(p - u_eye.xz));
    o_color = vec4(hit ? mix(back, color.rgb, color.a * fade) : back, 1.0);
}
)";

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
    program_.set("u_inv_view_proj", glm::inverse(camera.projection * camera.view));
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
