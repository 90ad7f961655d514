#include "render/mesh.h"

#include <cmath>
#include <numbers>

namespace fs::render {

MeshData make_quad() {
    MeshData m;
    for (const glm::vec2 c : {glm::vec2(-1, -1), glm::vec2(1, -1), glm::vec2(-1, 1), glm::vec2(1, 1)}) {
        m.positions.emplace_back(c, 0.0f);
        m.normals.emplace_back(0.0f, 0.0f, 1.0f);
    }
    m.indices = {0, 1, 2, 2, 1, 3};
    return m;
}

MeshData make_cylinder(int slices) {
    MeshData m;
    const float pi = std::numbers::pi_v<float>;
    for (int j = 0; j <= slices; ++j) {
        const float phi = 2.0f * pi * static_cast<float>(j) / slices;
        const glm::vec3 n(std::cos(phi), 0.0f, std::sin(phi));
        m.positions.push_back(n);
        m.normals.push_back(n);
        m.positions.push_back(n + glm::vec3(0, 1, 0));
        m.normals.push_back(n);
    }
    for (uint32_t j = 0; j < static_cast<uint32_t>(slices); ++j) {
        const uint32_t a = 2 * j;
        m.indices.insert(m.indices.end(), {a, a + 1, a + 2, a + 2, a + 1, a + 3});
    }
    return m;
}

Mesh& Mesh::operator=(Mesh&& other) noexcept {
    if (this != &other) {
        release();
        vao_ = other.vao_;
        vbo_ = other.vbo_;
        ibo_ = other.ibo_;
        instance_vbo_ = other.instance_vbo_;
        index_count_ = other.index_count_;
        instance_vec4s_ = other.instance_vec4s_;
        other.vao_ = other.vbo_ = other.ibo_ = other.instance_vbo_ = 0;
        other.index_count_ = other.instance_vec4s_ = 0;
    }
    return *this;
}

Mesh::~Mesh() { release(); }

void Mesh::release() {
    if (instance_vbo_) glDeleteBuffers(1, &instance_vbo_);
    if (ibo_) glDeleteBuffers(1, &ibo_);
    if (vbo_) glDeleteBuffers(1, &vbo_);
    if (vao_) glDeleteVertexArrays(1, &vao_);
    vao_ = vbo_ = ibo_ = instance_vbo_ = 0;
    index_count_ = instance_vec4s_ = 0;
}

void Mesh::upload(const MeshData& data) {
    release();
    // Interleaved position, normal.
    std::vector<float> interleaved;
    interleaved.reserve(data.positions.size() * 6);
    for (size_t i = 0; i < data.positions.size(); ++i) {
        const glm::vec3& p = data.positions[i];
        const glm::vec3 n = i < data.normals.size() ? data.normals[i] : glm::vec3(0, 1, 0);
        interleaved.insert(interleaved.end(), {p.x, p.y, p.z, n.x, n.y, n.z});
    }
    glGenVertexArrays(1, &vao_);
    glBindVertexArray(vao_);
    glGenBuffers(1, &vbo_);
    glBindBuffer(GL_ARRAY_BUFFER, vbo_);
    glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(interleaved.size() * sizeof(float)), interleaved.data(),
                 GL_STATIC_DRAW);
    glGenBuffers(1, &ibo_);
    glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, ibo_);
    glBufferData(GL_ELEMENT_ARRAY_BUFFER, static_cast<GLsizeiptr>(data.indices.size() * sizeof(uint32_t)),
                 data.indices.data(), GL_STATIC_DRAW);
    glEnableVertexAttribArray(0);
    glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 6 * sizeof(float), nullptr);
    glEnableVertexAttribArray(1);
    glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, 6 * sizeof(float), reinterpret_cast<void*>(3 * sizeof(float)));
    glBindVertexArray(0);
    index_count_ = static_cast<GLsizei>(data.indices.size());
}

void Mesh::draw() const {
    if (!vao_) return;
    glBindVertexArray(vao_);
    glDrawElements(GL_TRIANGLES, index_count_, GL_UNSIGNED_INT, nullptr);
    glBindVertexArray(0);
}

void Mesh::enable_instances(int vec4s_per_instance) {
    if (!vao_ || vec4s_per_instance <= 0 || instance_vbo_) return;
    instance_vec4s_ = vec4s_per_instance;
    glBindVertexArray(vao_);
    glGenBuffers(1, &instance_vbo_);
    glBindBuffer(GL_ARRAY_BUFFER, instance_vbo_);
    const GLsizei stride = static_cast<GLsizei>(vec4s_per_instance * 4 * sizeof(float));
    for (int k = 0; k < vec4s_per_instance; ++k) {
        const GLuint loc = static_cast<GLuint>(2 + k);
        glEnableVertexAttribArray(loc);
        glVertexAttribPointer(loc, 4, GL_FLOAT, GL_FALSE, stride, reinterpret_cast<void*>(k * 4 * sizeof(float)));
        glVertexAttribDivisor(loc, 1);
    }
    glBindVertexArray(0);
    glBindBuffer(GL_ARRAY_BUFFER, 0);
}

void Mesh::upload_instances(const float* instances, int count) const {
    if (!instance_vbo_ || count <= 0) return;
    glBindBuffer(GL_ARRAY_BUFFER, instance_vbo_);
    // Orphan and refill: the driver need not wait for earlier draws of this buffer.
    const GLsizeiptr bytes = static_cast<GLsizeiptr>(count) * instance_vec4s_ * 4 * static_cast<GLsizeiptr>(sizeof(float));
    glBufferData(GL_ARRAY_BUFFER, bytes, instances, GL_STREAM_DRAW);
    glBindBuffer(GL_ARRAY_BUFFER, 0);
}

void Mesh::draw_instanced(int count) const {
    if (!vao_ || !instance_vbo_ || count <= 0) return;
    glBindVertexArray(vao_);
    glDrawElementsInstanced(GL_TRIANGLES, index_count_, GL_UNSIGNED_INT, nullptr, count);
    glBindVertexArray(0);
}

}  // namespace fs::render
