#include "render/shader_program.h"

#include <glm/gtc/type_ptr.hpp>

#include <vector>

namespace fs::render {

namespace {

std::string shader_log(GLuint shader) {
    GLint len = 0;
    glGetShaderiv(shader, GL_INFO_LOG_LENGTH, &len);
    std::vector<char> log(static_cast<size_t>(len > 1 ? len : 1), '\0');
    glGetShaderInfoLog(shader, len, nullptr, log.data());
    return std::string(log.data());
}

std::string program_log(GLuint program) {
    GLint len = 0;
    glGetProgramiv(program, GL_INFO_LOG_LENGTH, &len);
    std::vector<char> log(static_cast<size_t>(len > 1 ? len : 1), '\0');
    glGetProgramInfoLog(program, len, nullptr, log.data());
    return std::string(log.data());
}

Result<GLuint> compile(GLenum type, std::string_view src, std::string_view name) {
    GLuint shader = glCreateShader(type);
    const char* text = src.data();
    const GLint length = static_cast<GLint>(src.size());
    glShaderSource(shader, 1, &text, &length);
    glCompileShader(shader);
    GLint ok = GL_FALSE;
    glGetShaderiv(shader, GL_COMPILE_STATUS, &ok);
    if (ok != GL_TRUE) {
        std::string msg = std::string(name) + (type == GL_VERTEX_SHADER ? ": vertex: " : ": fragment: ") +
                          shader_log(shader);
        glDeleteShader(shader);
        return make_error(std::move(msg));
    }
    return shader;
}

}  // namespace

Result<ShaderProgram> ShaderProgram::build(std::string_view name, std::string_view vertex_src,
                                           std::string_view fragment_src) {
    auto vs = compile(GL_VERTEX_SHADER, vertex_src, name);
    if (!vs) return vs.error();
    auto fs = compile(GL_FRAGMENT_SHADER, fragment_src, name);
    if (!fs) {
        glDeleteShader(*vs);
        return fs.error();
    }
    GLuint program = glCreateProgram();
    glAttachShader(program, *vs);
    glAttachShader(program, *fs);
    glLinkProgram(program);
    glDeleteShader(*vs);   // flagged for deletion; freed with the program
    glDeleteShader(*fs);
    GLint ok = GL_FALSE;
    glGetProgramiv(program, GL_LINK_STATUS, &ok);
    if (ok != GL_TRUE) {
        std::string msg = std::string(name) + ": link: " + program_log(program);
        glDeleteProgram(program);
        return make_error(std::move(msg));
    }
    return ShaderProgram(program);
}

ShaderProgram& ShaderProgram::operator=(ShaderProgram&& other) noexcept {
    if (this != &other) {
        if (id_) glDeleteProgram(id_);
        id_ = other.id_;
        other.id_ = 0;
    }
    return *this;
}

ShaderProgram::~ShaderProgram() {
    if (id_) glDeleteProgram(id_);
}

void ShaderProgram::use() const { glUseProgram(id_); }

void ShaderProgram::set(const char* name, int v) const { glUniform1i(glGetUniformLocation(id_, name), v); }
void ShaderProgram::set(const char* name, float v) const { glUniform1f(glGetUniformLocation(id_, name), v); }
void ShaderProgram::set(const char* name, const glm::vec2& v) const {
    glUniform2fv(glGetUniformLocation(id_, name), 1, glm::value_ptr(v));
}
void ShaderProgram::set(const char* name, const glm::vec3& v) const {
    glUniform3fv(glGetUniformLocation(id_, name), 1, glm::value_ptr(v));
}
void ShaderProgram::set(const char* name, const glm::vec4& v) const {
    glUniform4fv(glGetUniformLocation(id_, name), 1, glm::value_ptr(v));
}
void ShaderProgram::set(const char* name, const glm::mat3& m) const {
    glUniformMatrix3fv(glGetUniformLocation(id_, name), 1, GL_FALSE, glm::value_ptr(m));
}
void ShaderProgram::set(const char* name, const glm::mat4& m) const {
    glUniformMatrix4fv(glGetUniformLocation(id_, name), 1, GL_FALSE, glm::value_ptr(m));
}

}  // namespace fs::render
