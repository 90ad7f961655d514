// RendererInfo: what the current GL context renders with, for choices that depend on it.
//
// Why: on a software rasteriser (Mesa's llvmpipe, softpipe, swr; what CI and Xvfb give)
// every pixel costs CPU time, so the editor skips multisampling there and draws its
// viewports straight into the window; on a GPU the same pixels are free.
#pragma once

#include <string>

namespace fs::render {

// GL_RENDERER of the current context ("" without one).
std::string renderer_name();

// True when `renderer` (a GL_RENDERER string) names a software rasteriser.
bool is_software_renderer(const std::string& renderer);

}  // namespace fs::render
