// RenderTarget: an offscreen framebuffer a viewport draws into, shown as a texture.
//
// Owns a multisampled colour + depth/stencil framebuffer (where the scene is drawn) and a
// single-sampled RGBA8 texture it resolves into (what ImGui::Image shows and what
// capture reads). Pixel sizes; GL's bottom-left origin, so an ImGui::Image of texture()
// needs uv0 = (0,1), uv1 = (1,0). The stencil is there for single-blend planar shadows.
#pragma once

#include "core/common/error.h"
#include "render/gl.h"

namespace fs::render {

class RenderTarget {
public:
    RenderTarget() = default;
    RenderTarget(const RenderTarget&) = delete;
    RenderTarget& operator=(const RenderTarget&) = delete;
    ~RenderTarget();

    // (Re)allocates when the size or sample count changed; cheap otherwise. Sizes are
    // clamped to at least 1x1. samples <= 1 draws straight into the texture.
    Status ensure(int width, int height, int samples = 4);

    // Binds the draw framebuffer and sets the viewport to the whole target.
    void bind() const;
    // Resolves the multisampled image into texture() (no-op without multisampling) and
    // leaves framebuffer 0 bound.
    void resolve() const;

    GLuint texture() const { return color_tex_; }
    GLuint resolved_framebuffer() const { return resolve_fbo_; }   // for glReadPixels
    int width() const { return width_; }
    int height() const { return height_; }

private:
    void release();

    int width_ = 0, height_ = 0, samples_ = 0;
    GLuint msaa_fbo_ = 0, msaa_color_ = 0, msaa_depth_ = 0;   // used when samples_ > 1
    GLuint resolve_fbo_ = 0, color_tex_ = 0, depth_rb_ = 0;   // depth_rb_ only when samples_ <= 1
};

}  // namespace fs::render
