// BVH reading and writing.
//
// The reader accepts the format as real exporters write it: HIERARCHY, ROOT/JOINT/End Site,
// OFFSET, CHANNELS with 0..6 channels in any order on any joint (a position channel on a
// non-root joint replaces that offset component), MOTION, Frames:, Frame Time:; CRLF, tabs,
// a UTF-8 BOM, exponents, no trailing newline. It parses from one buffer with
// std::from_chars and never recurses, so hostile nesting cannot overflow the stack.
//
// Errors name file, line and column: "walk.bvh:57:12: expected a number after OFFSET,
// found 'abc'" (1-based; columns count bytes, a BOM does not count).
//
// Rules the reader enforces, beyond the grammar:
// - MOTION data is one frame per line, num_channels values each (every exporter writes
//   it so); a line with too few or too many values is an error at that line.
// - More data than "Frames:" declares is an error. Data that ends early (end of file)
//   loads when at least one full frame is present: a partial last frame is dropped,
//   Motion::num_frames is the number of full frames, and Clip::warnings says
//   "Frames: says N but the data ends after F full frames ...; read F frames".
//   No full frame at all is an error. "Frames: 0" with no data is a valid empty clip.
// - Values and offsets must be finite (NaN, Inf and overflow such as 1e400 are refused;
//   underflow such as 1e-400 reads as the nearest double). Frame Time must be > 0.
// - 0..6 distinct channels per joint; End Sites have none ("CHANNELS 0" is accepted).
// - Several ROOTs are supported: each is a joint with parent -1.
// - Keywords and channel names are case-insensitive; '{' and '}' need no spaces around
//   them; a joint name is the rest of its line (names may contain spaces), trimmed.
// - Sizes are checked against BvhLimits before anything is allocated from them, and the
//   value buffer is reserved from what the remaining bytes could hold, not from Frames:.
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
// values: numbers are printed in the shortest form that reads back to the same double
// (std::to_chars), so the round trip is exact. Joints are written depth-first from the
// parent links, each with its own columns (via Joint::first_channel), so any
// parents-first Skeleton writes a consistent file.
std::string format_bvh(const Skeleton& skeleton, const Motion& motion);
// Atomic: temp file + rename.
Status write_bvh(const std::string& path, const Skeleton& skeleton, const Motion& motion);

}  // namespace fs
