// ShaderProgram: one linked GLSL 3.30 program (vertex + fragment), owned and deleted here.
//
// Building returns an fs::Error carrying the driver's compile or link log, so a broken
// shader is a readable message, not a black viewport. Uniform setters look locations up
// by name each call: a handful of uniforms per draw, cheaper to read than a cache.
// Needs a current GL 3.3 context for every call, including the destructor.
#pragma once

#include "core/common/error.h"
#include "render/gl.h"

#include <glm/glm.hpp>

#include <string>
#include <string_view>

namespace fs::render {

class ShaderProgram {
public:
    // `name` only labels error messages ("grid shader: vertex: 0:12(3): error: ...").
    static Result<ShaderProgram> build(std::string_view name, std::string_view vertex_src,
                                       std::string_view fragment_src);

    ShaderProgram() = default;
    ShaderProgram(ShaderProgram&& other) noexcept : id_(other.id_) { other.id_ = 0; }
    ShaderProgram& operator=(ShaderProgram&& other) noexcept;
    ShaderProgram(const ShaderProgram&) = delete;
    ShaderProgram& operator=(const ShaderProgram&) = delete;
    ~ShaderProgram();

    bool valid() const { return id_ != 0; }
    GLuint id() const { return id_; }
    void use() const;

    // Silently ignore uniforms the compiler optimised away (location -1), as GL does.
    void set(const char* name, int v) const;
    void set(const char* name, float v) const;
    void set(const char* name, const glm::vec2& v) const;
    void set(const char* name, const glm::vec3& v) const;
    void set(const char* name, const glm::vec4& v) const;
    void set(const char* name, const glm::mat3& m) const;
    void set(const char* name, const glm::mat4& m) const;

private:
    explicit ShaderProgram(GLuint id) : id_(id) {}
    GLuint id_ = 0;
};

}  // namespace fs::render
