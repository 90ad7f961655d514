// Planted feet: foot contacts detected on a generated motion, held in place with two-bone
// IK on the legs, and the floor of the content clip enforced.
//
// All on canonical positions (21 joints, metres, Y up, any frame rate; canonical
// proportions when leg_scale != 1, as both motions passed in are). The floor is the
// content clip's own: for the toe and the foot (ankle) joint, the lowest height that joint
// reaches in C (either side), so a joint centre never sinks below where C ever put it.
//
// Contacts, per side and frame: the toe within contact.height of its floor and moving
// horizontally slower than contact.speed (core/rig/foot_contact.h, the definition the
// sliding figure counts by); runs of contact frames closer than gap_seconds
// merge into one contact. In a contact the toe is held at one point (its mean position
// over the contact, raised so that neither it nor the ankle is below the floor); the
// correction fades in and out over blend_seconds outside the contact. Where the leg cannot
// reach that point (a foot skating far), it is pulled as far as the leg goes. The foot and toe move together (a translation), and
// the hip-knee-ankle chain is re-solved analytically: the knee stays in the plane of the
// current pose's knee bend (its pole), both bone lengths are kept. A target out of reach
// leaves the leg straight towards it. Hips, spine and arms never move.
#pragma once

#include "core/common/error.h"
#include "core/rig/canonical_motion.h"
#include "core/rig/foot_contact.h"

#include <vector>

namespace fs::style {

struct FootLockOptions {
    ContactThresholds contact;      // above the toe's floor (FootFloor::toe)
    double gap_seconds = 0.07;      // contacts this close merge
    double blend_seconds = 0.1;     // fade in before / out after a contact
};

struct FootFloor {
    double toe = 0;                 // lowest toe height in the content clip, metres
    double foot = 0;                // lowest foot (ankle) height
};

struct FootContact {
    int side = 0;                   // 0 = left, 1 = right
    int first = 0, last = 0;        // frames of the contact, inclusive: the toe pulled fully to `planted`
    // Frames from the first to the last the leg can reach `planted` (the toe is exactly
    // there); empty (held_first > held_last) when it reaches it nowhere.
    int held_first = 0, held_last = -1;
    Eigen::Vector3d planted{0, 0, 0};   // where the toe is held
};

struct FootLockResult {
    CanonicalMotion motion;         // the input with legs re-posed
    std::vector<FootContact> contacts;
    FootFloor floor;
};

// The content's floor. Fails on a motion without complete frames.
Result<FootFloor> foot_floor(const CanonicalMotion& content);

// Fails on an empty or non-finite motion or bad options.
Result<FootLockResult> lock_feet(const CanonicalMotion& motion, const FootFloor& floor, const FootLockOptions& options = {});

// lock_feet's floor alone, without contacts: per frame and side, a foot whose ankle or toe
// is below `floor` is raised (two-bone IK on the leg, the toe moved with the ankle). A toe
// the rig does not have (motion.mapping.source < 0: a stand-in) does not count.
// Returns the number of frames changed (0 for an incomplete motion or a non-finite floor).
// The rig export's last pass, on C's own body.
int raise_to_floor(CanonicalMotion& motion, const FootFloor& floor);

// Two-bone IK: hip H, knee K, ankle A (current pose) and an ankle target T; returns the
// new knee and ankle with |K'-H| = |K-H|, |A'-K'| = |A-K|, the knee bent towards the
// current pole (K's offset from the H-A line; `fallback_pole` when the leg is straight).
void two_bone_ik(const Eigen::Vector3d& H, const Eigen::Vector3d& K, const Eigen::Vector3d& A, const Eigen::Vector3d& T,
                 const Eigen::Vector3d& fallback_pole, Eigen::Vector3d& knee_out, Eigen::Vector3d& ankle_out);

}  // namespace fs::style
