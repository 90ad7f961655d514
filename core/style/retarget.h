// Retargeting: one clip's motion put on another rig (the animator's own character), with
// no style change.
//
// The source clip's canonical joints (to_canonical: FK, joint mapping, units and axes,
// 30 fps, the canonical body) go onto the target's skeleton by export_on_rig with the
// motion's own root path (RootPath::kMotion). The result has the target's hierarchy,
// names, channel layout, rotation orders, End Sites, units, up axis and "Frame Time:"
// text, the target's bone lengths and body (the motion undone by the target's own
// proportion parameters: leg_scale, floor_offset, foot_pitch), and the source's duration
// and path. The target's first frame supplies each bone's twist and the channels of its
// unmapped joints (fingers, props), held through the clip.
//
// Read back (to_canonical), a retarget gives the source's canonical joints again where the
// two rigs map the same joints: that is what lets a library clip be scored, judged or used
// as a style on any rig (bench/rig/foreign_nll.py measures the model's NLL on held-out
// Bandai walks retargeted onto every fixture rig).
#pragma once

#include "core/common/error.h"
#include "core/motion/motion.h"
#include "core/rig/canonical_motion.h"
#include "core/style/rig_export.h"

namespace fs::style {

// `source`: the motion; `target`: any clip on the rig to write onto (only its skeleton,
// first frame and frame time are used). Fails, naming the file, when either rig lacks
// joints the canonical skeleton needs or either clip has no frames.
Result<Clip> retarget(const Clip& source, const Clip& target);

// A transfer written on another character: export_transfer_on_rig (C's rig, feet planted
// on C's floor), then the joints that file holds (rig_positions: C's rate, the model's
// body) onto `rig` as retarget puts them. Errors name C's file or the rig's.
Result<Clip> export_transfer_onto(const CanonicalMotion& generated, const Clip& content, const Clip& rig,
                                  const RigExportOptions& options = {});

}  // namespace fs::style
