#include "render/floor_path.h"

#include <algorithm>
#include <cmath>

namespace fs::render {

namespace {

constexpr const char* kVertex = R"(#version 330 core
layout(location = 0) in vec3 a_position;
layout(location = 1) in vec4 a_color;
uniform mat4 u_view_proj;
out vec4 v_color;
void main() {
    v_color = a_color;
    gl_Position = u_view_proj * vec4(a_position, 1.0);
}
)";

constexpr const char* kFragment = R"(#version 330 core
in vec4 v_color;
out vec4 o_color;
void main() { o_color = v_color; }
)";

}  // namespace

Result<FloorPath> FloorPath::create() {
    auto program = ShaderProgram::build("floor path shader", kVertex, kFragment);
    if (!program) return program.error();
    FloorPath p;
    p.program_ = std::move(program).value();
    glGenVertexArrays(1, &p.vao_);
    glBindVertexArray(p.vao_);
    glGenBuffers(1, &p.vbo_);
    glBindBuffer(GL_ARRAY_BUFFER, p.vbo_);
    glEnableVertexAttribArray(0);
    glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 7 * sizeof(float), nullptr);
    glEnableVertexAttribArray(1);
    glVertexAttribPointer(1, 4, GL_FLOAT, GL_FALSE, 7 * sizeof(float), reinterpret_cast<void*>(3 * sizeof(float)));
    glBindVertexArray(0);
    return p;
}

FloorPath& FloorPath::operator=(FloorPath&& other) noexcept {
    if (this != &other) {
        if (vbo_) glDeleteBuffers(1, &vbo_);
        if (vao_) glDeleteVertexArrays(1, &vao_);
        program_ = std::move(other.program_);
        vao_ = other.vao_;
        vbo_ = other.vbo_;
        other.vao_ = other.vbo_ = 0;
    }
    return *this;
}

FloorPath::~FloorPath() {
    if (vbo_) glDeleteBuffers(1, &vbo_);
    if (vao_) glDeleteVertexArrays(1, &vao_);
}

void FloorPath::draw(std::span<const glm::vec3> points, int current, const CameraMatrices& camera,
                     const FloorPathStyle& style) const {
    if (!vao_ || points.size() < 2) return;
    current = std::clamp(current, 0, static_cast<int>(points.size()) - 1);
    scratch_.clear();
    const float half = 0.5f * style.width_m;
    glm::vec2 last_side(1.0f, 0.0f);
    auto push = [&](const glm::vec2& p, const glm::vec4& c) {
        scratch_.insert(scratch_.end(), {p.x, 0.003f, p.y, c.r, c.g, c.b, c.a});
    };
    // A triangle strip; the side vector of a point is the normal of its neighbours' chord.
    for (size_t i = 0; i < points.size(); ++i) {
        const glm::vec3& a = points[i == 0 ? 0 : i - 1];
        const glm::vec3& b = points[std::min(i + 1, points.size() - 1)];
        glm::vec2 d(b.x - a.x, b.z - a.z);
        const float len = std::sqrt(d.x * d.x + d.y * d.y);
        if (len > 1e-6f) last_side = glm::vec2(-d.y, d.x) / len;   // standing still keeps the last side
        const glm::vec2 p(points[i].x, points[i].z);
        const glm::vec4 c = static_cast<int>(i) <= current ? style.past_color : style.future_color;
        push(p + half * last_side, c);
        push(p - half * last_side, c);
    }
    glEnable(GL_BLEND);
    glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
    glDepthMask(GL_FALSE);
    glDisable(GL_DEPTH_TEST);
    glDisable(GL_CULL_FACE);
    program_.use();
    program_.set("u_view_proj", camera.projection * camera.view);
    glBindVertexArray(vao_);
    glBindBuffer(GL_ARRAY_BUFFER, vbo_);
    glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(scratch_.size() * sizeof(float)), scratch_.data(), GL_STREAM_DRAW);
    glDrawArrays(GL_TRIANGLE_STRIP, 0, static_cast<GLsizei>(scratch_.size() / 7));
    glBindVertexArray(0);
    glDepthMask(GL_TRUE);
    glUseProgram(0);
}

}  // namespace fs::render
