// Backdrop: the viewport background, a vertical gradient (darker at the top) with a soft
// vignette, drawn as one full-screen triangle. Replaces a flat clear colour so the floor's
// fade into the distance reads as a horizon. Draw it right after clearing.
#pragma once

#include "core/common/error.h"
#include "render/shader_program.h"

#include <glm/glm.hpp>

namespace fs::render {

struct BackdropStyle {
    glm::vec3 top{0.075f, 0.080f, 0.090f};
    glm::vec3 bottom{0.150f, 0.155f, 0.170f};
    float vignette = 0.25f;   // 0 = none; darkening at the corners
};

class Backdrop {
public:
    static Result<Backdrop> create();
    Backdrop() = default;
    Backdrop(Backdrop&& other) noexcept { *this = std::move(other); }
    Backdrop& operator=(Backdrop&& other) noexcept;
    Backdrop(const Backdrop&) = delete;
    Backdrop& operator=(const Backdrop&) = delete;
    ~Backdrop();

    void draw(const BackdropStyle& style = {}) const;

private:
    ShaderProgram program_;
    GLuint vao_ = 0;   // core profile needs a VAO bound even for attribute-less draws
};

}  // namespace fs::render
