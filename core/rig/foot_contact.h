// What counts as a foot contact on a canonical motion (metres, +Y up, horizontal = XZ):
// a toe lower than `height` above its floor while moving horizontally slower than `speed`.
// One definition for the foot lock that plants contacts (core/style/foot_lock.h) and for
// the sliding figure that measures them (core/eval/foot_sliding.h), so the lock holds what
// the figure counts. They differ only in the floor: the lock uses the content clip's
// lowest toe, the figure the measured clip's own toe floor (below), which the posture
// analogy also keeps (core/style/posture_prior.h).
#pragma once

#include <vector>

namespace fs {

// A motion's own toe floor: the 5th percentile of the heights of both toes over every
// frame (metres, +Y up). A percentile, not the lowest, so a few frames of a toe through
// the floor do not set it. NaN for no heights; heights are taken by value (reordered).
double toe_floor(std::vector<double> toe_heights);

struct ContactThresholds {
    // Looser thresholds (4 cm, 1.5 m/s, tried on the 80 held-out transfer pairs of
    // bench/results/foot-lock.md) lock skating swing phases too: the re-posed legs then
    // lose the gait's own look (content recognition 0.70 -> 0.53 across content types).
    double height = 0.03;   // metres above the floor
    double speed = 1.0;     // metres / second
};

}  // namespace fs
