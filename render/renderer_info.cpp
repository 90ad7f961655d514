#include "render/renderer_info.h"

#include "render/gl.h"

namespace fs::render {

std::string renderer_name() {
    const GLubyte* s = glGetString(GL_RENDERER);
    return s ? std::string(reinterpret_cast<const char*>(s)) : std::string();
}

bool is_software_renderer(const std::string& renderer) {
    // Mesa names its CPU drivers in GL_RENDERER, e.g. "llvmpipe (LLVM 15.0.6, 256 bits)".
    for (const char* name : {"llvmpipe", "softpipe", "SWR", "Software Rasterizer"})
        if (renderer.find(name) != std::string::npos) return true;
    return false;
}

}  // namespace fs::render
