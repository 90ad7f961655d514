// BVH reading and writing.
//
// The reader accepts the format as real exporters write it: HIERARCHY, ROOT/JOINT/End Site,
// OFFSET, CHANNELS with 0..6 channels in any order on any joint (a position channel on a
// non-root joint replaces that offset component), MOTION, Frames:, Frame Time:; CRLF, tabs,
// a UTF-8 BOM, exponents, no trailing newline. It parses from one buffer with
// std::from_chars and never recurses, so hostile nesting cannot overflow the stack.
//
// Errors name file, line and column: "walk.bvh:57:12: expected a number after OFFSET,
// found 'abc'". A file whose data ends a few frames short loads with a warning in
// Clip::warnings naming how many frames were read.
#pragma once

#include "core/common/error.h"
#include "core/motion/motion.h"

#include <string>
#include <string_view>

namespace fs {

struct BvhLimits {
    int max_joints = 10000;
    int max_depth = 1000;
    long long max_frames = 10'000'000;
    long long max_values = 400'000'000;   // frames x channels
};

// `source` names the file in error messages.
Result<Clip> parse_bvh(std::string_view text, const std::string& source, const BvhLimits& limits = {});
Result<Clip> read_bvh(const std::string& path, const BvhLimits& limits = {});

// Text of a BVH file that reads back to the same hierarchy, names, channel orders and
// values (values printed with up to 9 significant digits, shortest form).
std::string format_bvh(const Skeleton& skeleton, const Motion& motion);
// Atomic: temp file + rename.
Status write_bvh(const std::string& path, const Skeleton& skeleton, const Motion& motion);

}  // namespace fs
