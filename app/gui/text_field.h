// The editor's path fields are fixed char buffers (Dear ImGui's InputText edits them in
// place); copy_to puts a string into one, cut at the buffer's size and NUL-terminated.
#pragma once

#include <algorithm>
#include <array>
#include <cstring>
#include <string>

namespace fs::gui {

inline void copy_to(std::array<char, 1024>& buf, const std::string& s) {
    const size_t n = std::min(s.size(), buf.size() - 1);
    std::memcpy(buf.data(), s.data(), n);
    buf[n] = '\0';
}

}  // namespace fs::gui
