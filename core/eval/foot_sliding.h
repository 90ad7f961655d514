// Toe contact sliding: how far the feet skate while they should be planted.
//
// Input: a CanonicalMotion (world positions, metres, +Y up, 30 fps). For each of Toes_L
// and Toes_R, frame t >= 1: height h_t = y above the clip's floor (the 5th percentile of
// both toes' heights over the clip, so a rig standing on a raised or sunken floor is judged
// the same) and horizontal speed v_t = |(x, z)_t - (x, z)_{t-1}| * fps (m/s). The toe is in
// contact by core/rig/foot_contact.h: h_t < height and v_t < speed (a toe lifting off or
// swinging through is fast; one planted but skating is slow and low). Sliding = the mean
// v_t over the contact frames of both toes, m/s: 0 for perfectly planted feet.
#pragma once

#include "core/common/error.h"
#include "core/rig/canonical_motion.h"
#include "core/rig/foot_contact.h"

namespace fs::eval {

struct FootSliding {
    double sliding = 0;           // m/s, mean horizontal toe speed in contact
    double contact_fraction = 0;  // of the toe-frames (2 (n-1)) judged in contact
    int contact_frames = 0;
};

// Fails when the motion has < 2 frames, the wrong number of positions or a bad fps.
// A clip without any contact frame has sliding 0 and contact_fraction 0.
Result<FootSliding> toe_sliding(const CanonicalMotion& motion, const ContactThresholds& contact = {});

}  // namespace fs::eval
