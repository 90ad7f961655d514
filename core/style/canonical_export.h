// Canonical 21-joint positions -> a BVH file a DCC tool (Blender, MotionBuilder) opens.
//
// Skeleton: the 21 canonical joints (core/rig/canonical_skeleton.h names and parents) plus
// an End Site after Head, Hand_* and Toes_*. Rest pose, in the internal frame (metres,
// Y up, facing +Z, +X = the character's left), T-pose-ish:
//   - Hips' children (Spine, UpperLeg_*) and Chest's children (Neck, Shoulder_*) keep the
//     geometry they have in the reference motion, expressed in the joint's own frame
//     (up = primary direction, +X = the hip / shoulder line), averaged over frames;
//   - every other bone points along a fixed direction with the reference motion's mean
//     bone length: spine and neck up, arms out sideways (+X left, -X right), legs down,
//     toes forward (+Z).
// Channels: root Xposition Yposition Zposition, then Zrotation Xrotation Yrotation on
// every joint (ZXY, degrees; End Sites have none). Root offset is zero: the position
// channels hold the absolute root position.
//
// Rotations per frame from the positions: Hips and Chest align two rest directions with
// the target ones (spine + hip line, neck + shoulder line), which fixes their twist; every
// other joint takes its parent's world rotation and adds the minimal swing that points its
// rest child direction at the target child; leaves (Head, Hand_*, Toes_*) carry their
// parent's rotation. FK of the file reproduces the input exactly where the input's bone
// lengths equal the skeleton's (and the Hips/Chest children are rigid); otherwise joint
// directions are exact and only lengths differ.
//
// Units and axes: file = units.from_metres_y_up(internal) for positions and offsets, the
// rotations conjugated likewise, so a Z-up centimetre source exports Z-up centimetres.
#pragma once

#include "core/common/error.h"
#include "core/motion/motion.h"
#include "core/rig/canonical_motion.h"
#include "core/rig/units_axes.h"

#include <string>

namespace fs::style {

struct ExportOptions {
    UnitsAxes units;                 // target units / up axis (default: cm, Y up)
    double target_fps = 0;           // 0: keep 30 fps; else resample() to this rate
};

// The rest skeleton from a reference motion (its bone lengths and Hips/Chest geometry),
// in the units of `units`. Fails on a motion without frames.
Result<Skeleton> canonical_export_skeleton(const CanonicalMotion& reference, const UnitsAxes& units);

// `positions` is the motion to export (num_frames x 21, metres, Y up, at motion.fps);
// `reference` supplies the rest skeleton (pass the content clip's canonical motion so the
// bone lengths are the content's). Both must hold complete frames.
Result<Clip> export_canonical(const CanonicalMotion& motion, const CanonicalMotion& reference, const ExportOptions& options);

// export_canonical + write_bvh (atomic). Errors name `path`.
Status write_canonical_bvh(const std::string& path, const CanonicalMotion& motion, const CanonicalMotion& reference,
                           const ExportOptions& options);

// Options restoring a content clip's units and axes (and its frame rate when
// `restore_fps`).
ExportOptions export_options_for(const CanonicalMotion& content, bool restore_fps);

}  // namespace fs::style
