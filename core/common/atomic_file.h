// Atomic file writes: data goes to "<path>.tmp.<pid>.<n>", is flushed, then renamed over
// <path>. A reader never sees a half-written file; a crash leaves the old file intact.
#pragma once

#include "core/common/error.h"

#include <string>
#include <string_view>

namespace fs {

Status write_file_atomic(const std::string& path, std::string_view bytes);

// Whole file into memory. Errors name the path and the OS reason.
Result<std::string> read_file(const std::string& path);

}  // namespace fs
