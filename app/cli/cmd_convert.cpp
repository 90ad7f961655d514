// flowstyle-cli convert IN.bvh --out OUT.bvh [--rig RIG.bvh] [--fps 30]
// Read a BVH file, optionally put its motion on another rig (core/style/retarget.h: RIG's
// hierarchy, names, units, axes, bone lengths and frame rate, IN's motion and path),
// optionally resample it to another frame rate (positions lerp, rotations slerp in each
// joint's own channel order, duration kept), write it atomically. Without --rig the
// hierarchy, names, channel orders and units stay as they were.
#include "app/cli/command.h"
#include "app/cli/inputs.h"

#include "core/motion/bvh.h"
#include "core/motion/resample.h"
#include "core/style/retarget.h"

#include <cstdio>

namespace fs::cli {
namespace {

struct Options {
    std::string in, out, rig;   // rig: empty = keep IN's
    double fps = 0;             // 0: keep the file's rate (RIG's with --rig)
};

int run_convert(const Options& o) {
    auto clip = read_bvh(o.in);
    if (!clip) return fail(clip.error().str());
    print_warnings(clip->warnings);
    const int in_frames = clip->motion.num_frames;
    const double in_fps = clip->motion.fps();
    if (!o.rig.empty()) {
        auto rig = read_bvh(o.rig);
        if (!rig) return fail(rig.error().str());
        auto moved = style::retarget(*clip, *rig);
        if (!moved) return fail(moved.error().str());
        clip = std::move(moved);
    }
    Motion motion = o.fps > 0 ? resample(clip->skeleton, clip->motion, o.fps) : clip->motion;
    Status s = write_bvh(o.out, clip->skeleton, motion);
    if (!s) return fail(s.error().str());
    std::printf("wrote %s: %d frames at %g fps%s (from %d at %g fps)\n", o.out.c_str(), motion.num_frames, nominal_fps(motion.fps()),
                o.rig.empty() ? "" : (" on the rig of " + o.rig).c_str(), in_frames, nominal_fps(in_fps));
    return 0;
}

void declare_convert(CLI::App& app, Options& o) {
    app.add_option("IN.bvh", o.in, "the BVH file to read")->required();
    add_out(app, o.out, "OUT.bvh, written atomically");
    app.add_option("--rig", o.rig, "RIG.bvh: write the motion on this file's rig (its joints, units, bone lengths, frame rate)")
        ->check(CLI::ExistingFile);
    app.add_option("--fps", o.fps, "resample to this frame rate (default: keep the file's)")
        ->check(number_in(0, 10000, true));
}

const Register reg(command<Options>("convert", "read, optionally resample to another frame rate, write (atomic)", declare_convert, run_convert));

}  // namespace
}  // namespace fs::cli
