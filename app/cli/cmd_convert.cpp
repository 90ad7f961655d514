// flowstyle-cli convert IN.bvh --out OUT.bvh [--fps 30]
// Read a BVH file, optionally resample it to another frame rate (positions lerp, rotations
// slerp in each joint's own channel order, duration kept), write it atomically. The
// hierarchy, names, channel orders and units stay as they were.
#include "app/cli/command.h"

#include "core/motion/bvh.h"
#include "core/motion/resample.h"

#include <charconv>
#include <cmath>
#include <cstdio>

namespace fs::cli {
namespace {

int run_convert(const std::vector<std::string>& argv) {
    Args args(argv);
    const std::string out = args.value("out");
    const std::string fps_text = args.value("fps");
    if (!args.error.empty()) return fail(args.error);
    const std::vector<std::string> pos = args.positional();
    if (pos.size() != 1 || out.empty()) return fail("usage: flowstyle-cli convert IN.bvh --out OUT.bvh [--fps 30]", 2);
    double fps = 0;
    if (!fps_text.empty()) {
        const char* b = fps_text.data();
        const char* e = b + fps_text.size();
        auto [p, ec] = std::from_chars(b, e, fps);
        if (ec != std::errc() || p != e || !std::isfinite(fps) || fps <= 0 || fps > 10000)
            return fail("--fps: expected a frame rate in (0, 10000], found '" + fps_text + "'", 2);
    }

    auto clip = read_bvh(pos[0]);
    if (!clip) return fail(clip.error().str());
    for (const auto& w : clip->warnings) std::fprintf(stderr, "flowstyle-cli: warning: %s\n", w.c_str());
    Motion motion = fps > 0 ? resample(clip->skeleton, clip->motion, fps) : clip->motion;
    Status s = write_bvh(out, clip->skeleton, motion);
    if (!s) return fail(s.error().str());
    std::printf("wrote %s: %d frames at %g fps (from %d at %g fps)\n", out.c_str(), motion.num_frames, nominal_fps(motion.fps()),
                clip->motion.num_frames, nominal_fps(clip->motion.fps()));
    return 0;
}

Register reg({"convert", "IN.bvh --out OUT.bvh [--fps 30]",
              "read, optionally resample to another frame rate, write (atomic)", run_convert});

}  // namespace
}  // namespace fs::cli
