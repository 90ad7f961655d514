#include "render/backdrop.h"

namespace fs::render {

namespace {

constexpr const char* kVertex = R"(#version 330 core
out vec2 v_uv;
void main() {
    // Vertices (-1,-1), (3,-1), (-1,3): one triangle covering the screen.
    vec2 p = vec2(gl_VertexID == 1 ? 3.0 : -1.0, gl_VertexID == 2 ? 3.0 : -1.0);
    v_uv = 0.5 * p + 0.5;
    gl_Position = vec4(p, 0.0, 1.0);
}
)";

constexpr const char* kFragment = R"(#version 330 core
in vec2 v_uv;
uniform vec3 u_top, u_bottom;
uniform float u_vignette;
out vec4 o_color;
void main() {
    vec3 c = mix(u_bottom, u_top, smoothstep(0.0, 1.0, v_uv.y));
    vec2 d = v_uv - 0.5;
    c *= 1.0 - u_vignette * dot(d, d) * 2.0;
    o_color = vec4(c, 1.0);
}
)";

}  // namespace

Result<Backdrop> Backdrop::create() {
    auto program = ShaderProgram::build("backdrop shader", kVertex, kFragment);
    if (!program) return program.error();
    Backdrop b;
    b.program_ = std::move(program).value();
    glGenVertexArrays(1, &b.vao_);
    return b;
}

Backdrop& Backdrop::operator=(Backdrop&& other) noexcept {
    if (this != &other) {
        if (vao_) glDeleteVertexArrays(1, &vao_);
        program_ = std::move(other.program_);
        vao_ = other.vao_;
        other.vao_ = 0;
    }
    return *this;
}

Backdrop::~Backdrop() {
    if (vao_) glDeleteVertexArrays(1, &vao_);
}

void Backdrop::draw(const BackdropStyle& style) const {
    if (!vao_) return;
    glDisable(GL_DEPTH_TEST);
    glDisable(GL_BLEND);
    glDisable(GL_CULL_FACE);
    glDepthMask(GL_FALSE);
    program_.use();
    program_.set("u_top", style.top);
    program_.set("u_bottom", style.bottom);
    program_.set("u_vignette", style.vignette);
    glBindVertexArray(vao_);
    glDrawArrays(GL_TRIANGLES, 0, 3);
    glBindVertexArray(0);
    glDepthMask(GL_TRUE);
    glUseProgram(0);
}

}  // namespace fs::render
