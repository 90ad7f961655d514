// renderer_info: which GL_RENDERER strings are software rasterisers (the editor then skips
// multisampling and draws its viewports straight into the window).
#include "render/renderer_info.h"

#include <catch2/catch.hpp>

using fs::render::is_software_renderer;

TEST_CASE("Mesa's CPU drivers are software renderers", "[render]") {
    CHECK(is_software_renderer("llvmpipe (LLVM 15.0.6, 256 bits)"));
    CHECK(is_software_renderer("softpipe"));
    CHECK(is_software_renderer("SWR (LLVM 12.0.0, 256 bits)"));
    CHECK(is_software_renderer("Mesa X11 Software Rasterizer"));
}

TEST_CASE("GPUs and an unknown renderer are not software renderers", "[render]") {
    CHECK_FALSE(is_software_renderer("NVIDIA GeForce RTX 3080/PCIe/SSE2"));
    CHECK_FALSE(is_software_renderer("AMD Radeon RX 6800 (navi21, LLVM 15.0.6, DRM 3.49, 6.1.0-13-amd64)"));
    CHECK_FALSE(is_software_renderer("Mesa Intel(R) UHD Graphics 620 (KBL GT2)"));
    CHECK_FALSE(is_software_renderer(""));
}
