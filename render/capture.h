// Capture: read a framebuffer back to memory and save it as PNG (stb_image_write), for
// screenshots and the GUI tests.
//
// Image rows are top row first (GL reads bottom-up; read_framebuffer flips), 8-bit RGBA,
// alpha forced to 255 so the PNG looks like the screen. write_png goes through
// fs::write_file_atomic: a test never sees half a file.
#pragma once

#include "core/common/error.h"
#include "render/gl.h"

#include <cstdint>
#include <string>
#include <vector>

namespace fs::render {

struct Image {
    int width = 0;
    int height = 0;
    std::vector<uint8_t> rgba;   // width * height * 4, row-major, top row first
};

// Reads the colour attachment of `framebuffer` (0 = the window), rectangle from (0, 0).
Image read_framebuffer(GLuint framebuffer, int width, int height);

Result<std::string> encode_png(const Image& image);
Status write_png(const std::string& path, const Image& image);

}  // namespace fs::render
