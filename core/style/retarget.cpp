#include "core/style/retarget.h"

#include "core/motion/resample.h"

#include <algorithm>

namespace fs::style {
namespace {

// `motion`: canonical joints at any rate on the model's body, carrying its proportion
// parameters; onto the target's rig, along its own path, at the target's rate.
Result<Clip> put_on_rig(CanonicalMotion motion, const Clip& target, const std::string& source) {
    const Motion& tm = target.motion;
    if (tm.num_frames <= 0 || tm.num_channels != target.skeleton.num_channels ||
        tm.values.size() != static_cast<size_t>(tm.num_frames) * tm.num_channels || !(tm.frame_time > 0))
        return file_error(target.source, "the target rig's clip has no frames to take its pose and frame time from");
    auto rig = to_canonical(target);   // the target's mapping, units and body parameters
    if (!rig) return rig.error();
    carry_rig_of(motion, *rig);

    // The target's first frame, held for the motion's duration at the target's rate.
    Clip held = target;
    Motion& hm = held.motion;
    hm.num_frames = resampled_frames(motion.num_frames, motion.fps, tm.fps());
    hm.values.resize(static_cast<size_t>(hm.num_frames) * hm.num_channels);
    for (int f = 1; f < hm.num_frames; ++f) std::copy(tm.frame(0), tm.frame(0) + tm.num_channels, hm.frame(f));
    auto out = export_on_rig(motion, held, RootPath::kMotion);
    if (!out) return out.error();
    out->source = source;
    out->warnings.clear();
    return out;
}

}  // namespace

Result<Clip> retarget(const Clip& source, const Clip& target) {
    auto motion = to_canonical(source);
    if (!motion) return motion.error();
    return put_on_rig(std::move(motion).value(), target, source.source);
}

Result<Clip> export_transfer_onto(const CanonicalMotion& generated, const Clip& content, const Clip& rig,
                                  const RigExportOptions& options) {
    auto on_content = export_transfer_on_rig(generated, content, options);
    if (!on_content) return on_content.error();
    // The joints the file on C's rig holds, at C's rate on the model's body, as they are:
    // not read back through to_canonical, whose 30 fps resampling and re-estimated body
    // parameters would move them a second time.
    auto planted = rig_positions(on_content->clip, generated);
    if (!planted) return planted.error();
    return put_on_rig(std::move(planted).value(), rig, content.source);
}

}  // namespace fs::style
