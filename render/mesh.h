// Mesh: an indexed triangle mesh on the GPU (VAO + vertex and index buffers), position and
// normal per vertex at attribute locations 0 and 1, and optionally a per-instance buffer
// of vec4s at the locations after them. MeshData is the CPU side; the generators build
// the unit primitives the skeleton renderer scales into place.
#pragma once

#include "render/gl.h"

#include <glm/glm.hpp>

#include <cstdint>
#include <vector>

namespace fs::render {

struct MeshData {
    std::vector<glm::vec3> positions;
    std::vector<glm::vec3> normals;
    std::vector<uint32_t> indices;   // triangles, counter-clockwise seen from outside
};

// The square [-1, 1]^2 at z = 0, facing +z: two triangles (the skeleton's sphere impostors).
MeshData make_quad();
// Open cylinder of radius 1 from y = 0 to y = 1 (the ends are covered by joint spheres).
MeshData make_cylinder(int slices);

class Mesh {
public:
    Mesh() = default;
    explicit Mesh(const MeshData& data) { upload(data); }
    Mesh(Mesh&& other) noexcept { *this = std::move(other); }
    Mesh& operator=(Mesh&& other) noexcept;
    Mesh(const Mesh&) = delete;
    Mesh& operator=(const Mesh&) = delete;
    ~Mesh();

    void upload(const MeshData& data);
    void draw() const;   // glDrawElements with whatever program is bound
    bool valid() const { return vao_ != 0; }

    // Gives the mesh an instance buffer of `vec4s_per_instance` vec4s per instance, read
    // at attribute locations 2, 3, ... with divisor 1 (a mat4 takes four). After upload().
    void enable_instances(int vec4s_per_instance);
    // Replaces the instance buffer's contents: count x vec4s_per_instance x 4 floats. (GL
    // state only, like draw(): const.)
    void upload_instances(const float* instances, int count) const;
    // The first `count` uploaded instances in one draw call (a CPU rasteriser pays per call).
    void draw_instanced(int count) const;

private:
    void release();
    GLuint vao_ = 0, vbo_ = 0, ibo_ = 0, instance_vbo_ = 0;
    GLsizei index_count_ = 0;
    int instance_vec4s_ = 0;
};

}  // namespace fs::render
