// Generated canonical positions -> a Clip on the content clip C's own rig.
//
// The output has C's Skeleton unchanged (joints, names, order, OFFSETs, channel layout and
// rotation orders, End Sites, units, up axis), C's frame count and frame time, and C's
// "Frame Time:" text (Motion::frame_time_text), so the file reads in any tool exactly
// like C does. Only channel values change:
//   - Time: synthesis runs at 30 fps; C's frame k (at k / fps_C) takes the generated
//     positions at that instant, interpolated linearly (clamped to the last frame), on the
//     same nominal-rate time line as core/motion/resample.h (a 60 fps "0.016667" clip
//     lands exactly on every other generated frame).
//   - Mapped joints with three rotation axes turn so that each of their bones points
//     along the generated bone: one child bone -> the minimal swing applied on top of C's
//     own local rotation at that frame (the twist stays C's); several (hips, chest) ->
//     the rotation best aligning all of them (Kabsch). A bone is the vector from the joint
//     to its nearest mapped descendant in C's pose at that frame, so unmapped joints in
//     between (CMU's LHipJoint, Mixamo's Spine1) keep their own motion.
//   - A foot without toes turns its stand-in toe (stand_in_toe_offsets, a fixed offset in
//     the foot's frame, core/rig/canonical_motion.h) onto the generated toe, the minimal
//     swing on top of C's rotation, so that a read-back places the toe where it was made.
//   - Mapped joints with no mapped descendant (head, hands), mapped joints with fewer than
//     three rotation axes, and every unmapped joint (fingers, props, Bandai's joint_Root)
//     keep C's own channel values frame for frame, but for the position channels that
//     move the hips (below). The other stand-in canonical joints
//     (JointMapping::synthesized) are not on C's rig and drive nothing.
//   - Body: a generated motion on the model's body (proportions_applied, as every motion
//     from a foreign C is) first goes back onto C's own body, frame for frame at C's frame
//     times, by denormalise_proportions (core/rig/proportions.h) against C's own joints:
//     floor_offset off, the feet turned back by foot_pitch, limb bones at C's lengths, and
//     C's own pelvis and thorax turned by the generated groups' rotations. Everything
//     below works on that motion.
//   - The hips go to C's own trajectory (horizontal position in C's frame) at the height
//     of the motion on C's body (divided by leg_scale when that motion still has one: a
//     motion not normalised but scaled); with RootPath::kMotion (a retarget,
//     core/style/retarget.h) to the motion's own path on C's body. The position channels
//     that move them are the hips' own, or, on rigs whose hips only rotate (UE4's pelvis
//     under root, 3ds Max's Bip01 Pelvis under Bip01), those of their nearest ancestor.
//     Directions are scale-free.
// Angles are the Euler solution nearest C's own values at that frame (no flips).
//
// Fidelity: a fresh read + FK puts each mapped joint's bone along the generated bone
// direction (to rounding) and at C's bone length; positions equal the generated ones
// exactly where the generated bone lengths are C's (e.g. generated = C's own canonical
// motion, a round trip).
#pragma once

#include "core/common/error.h"
#include "core/motion/motion.h"
#include "core/rig/canonical_motion.h"
#include "core/style/foot_lock.h"

#include <string>

namespace fs::style {

// Where the exported hips travel: C's own trajectory (a transfer keeps C's path and
// control), or the exported motion's (a retarget: the motion walks where it walked).
enum class RootPath { kContent, kMotion };

// `generated`: num_frames x 21 positions, metres, Y up, at generated.fps, carrying C's
// mapping and units (StyleResult::motion does); `content`: C as read from its file.
// Fails (messages name C's file via content.source) on an empty or inconsistent C, a
// mapping that does not belong to C's skeleton, or non-finite / incomplete positions.
Result<Clip> export_on_rig(const CanonicalMotion& generated, const Clip& content, RootPath root = RootPath::kContent);

// The transfer's export: with lock_feet, the generated motion is first put on C's bones
// (export_on_rig, then rig_positions: C's bone lengths, C's rate), so that the feet are
// planted (core/style/foot_lock.h, C's floor from C's own FK) on the very positions the
// file will hold, and exported again. Without, export_on_rig alone.
struct RigExportOptions {
    bool lock_feet = true;
    FootLockOptions foot;
};
struct RigExport {
    Clip clip;
    std::vector<FootContact> contacts;   // in C's frames; empty without lock_feet
    FootFloor floor;
};
Result<RigExport> export_transfer_on_rig(const CanonicalMotion& generated, const Clip& content, const RigExportOptions& options = {});

// export_transfer_on_rig + write_bvh (atomic); nothing is written on error. Errors name
// `path` or C's file.
Status write_rig_bvh(const std::string& path, const CanonicalMotion& generated, const Clip& content,
                     const RigExportOptions& options = {});

// The 21 canonical joints of a clip on C's rig (e.g. an export_on_rig result), at the
// clip's own frame rate, in the space of `like` (C's canonical motion or one generated
// from it): FK of its mapped joints into `like`'s internal frame (metres, Y up), stand-ins
// placed as to_source_body does, then brought to the model's body with C's own parameters
// (apply_proportions with like's leg_scale, foot_pitch, floor_offset) when
// like.proportions_applied, else scaled by like.leg_scale. `like` supplies mapping, units
// and those parameters; the result carries them.
Result<CanonicalMotion> rig_positions(const Clip& clip, const CanonicalMotion& like);

// `motion` at the instants of `frames` frames of `fps`, positions interpolated linearly
// on the nominal-rate time line (see above); keeps mapping, units and the proportion
// parameters (leg_scale, floor_offset, foot_pitch, proportions_applied).
CanonicalMotion resample_positions(const CanonicalMotion& motion, int frames, double fps);

}  // namespace fs::style
