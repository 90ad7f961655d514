#include "core/style/foot_lock.h"

#include "core/rig/canonical_skeleton.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace fs::style {
namespace {

using Eigen::Vector3d;

constexpr int kUpper[2] = {kUpperLegL, kUpperLegR};
constexpr int kLower[2] = {kLowerLegL, kLowerLegR};
constexpr int kFoot[2] = {kFootL, kFootR};
constexpr int kToes[2] = {kToesL, kToesR};

bool complete(const CanonicalMotion& m) {
    return m.num_frames > 0 && m.positions.size() >= static_cast<size_t>(m.num_frames) * kCanonicalJoints;
}

double horizontal_speed(const CanonicalMotion& m, int f, int joint) {
    const int a = f + 1 < m.num_frames ? f : f - 1;   // forward difference, backward at the end
    if (a < 0) return 0;
    const Vector3d d = m.at(a + 1, joint) - m.at(a, joint);
    return std::hypot(d.x(), d.z()) * m.fps;
}

// Whether the ankle, moved with the toe onto `toe_at`, is within the leg's reach (with a
// millimetre to spare) from the hip.
bool reachable(const CanonicalMotion& m, int f, int s, const Vector3d& toe_at) {
    const Vector3d H = m.at(f, kUpper[s]), K = m.at(f, kLower[s]), A = m.at(f, kFoot[s]);
    const Vector3d ankle = A + (toe_at - m.at(f, kToes[s]));
    const double d = (ankle - H).norm(), a = (K - H).norm(), b = (A - K).norm();
    return d <= a + b - 1e-3 && d >= std::abs(a - b) + 1e-3;
}

double smoothstep(double x) {
    x = std::clamp(x, 0.0, 1.0);
    return x * x * (3 - 2 * x);
}

}  // namespace

Result<FootFloor> foot_floor(const CanonicalMotion& content) {
    if (!complete(content)) return make_error("the content motion has no complete frames to find its floor");
    FootFloor fl{std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity()};
    for (int f = 0; f < content.num_frames; ++f)
        for (int s = 0; s < 2; ++s) {
            fl.toe = std::min(fl.toe, content.at(f, kToes[s]).y());
            fl.foot = std::min(fl.foot, content.at(f, kFoot[s]).y());
        }
    if (!std::isfinite(fl.toe) || !std::isfinite(fl.foot)) return make_error("the content motion holds non-finite foot heights");
    return fl;
}

void two_bone_ik(const Vector3d& H, const Vector3d& K, const Vector3d& A, const Vector3d& T, const Vector3d& fallback_pole,
                 Vector3d& knee_out, Vector3d& ankle_out) {
    const double a = (K - H).norm(), b = (A - K).norm();
    Vector3d to = T - H;
    double d = to.norm();
    if (!(d > 1e-9) || !(a > 1e-9) || !(b > 1e-9)) {   // degenerate: leave the leg as it is
        knee_out = K;
        ankle_out = A;
        return;
    }
    const Vector3d u = to / d;
    d = std::clamp(d, std::abs(a - b) + 1e-9, a + b - 1e-9);
    // Pole: the knee's offset from the hip-ankle line now, else the fallback.
    const Vector3d ha = A - H;
    Vector3d pole = K - H;
    if (ha.norm() > 1e-9) pole -= pole.dot(ha.normalized()) * ha.normalized();
    if (pole.norm() < 1e-4 * a) pole = fallback_pole;
    pole -= pole.dot(u) * u;
    if (!(pole.norm() > 1e-9)) {   // pole along the target line: any perpendicular
        pole = std::abs(u.y()) < 0.9 ? Vector3d::UnitY().cross(u) : Vector3d::UnitX().cross(u);
    }
    pole.normalize();
    const double x = (a * a - b * b + d * d) / (2 * d);   // law of cosines: along u
    const double h = std::sqrt(std::max(a * a - x * x, 0.0));
    knee_out = H + x * u + h * pole;
    ankle_out = H + d * u;
}

namespace {

// `shift` of side s's foot raised so that neither its ankle nor (with_toe) its toe ends
// below the floor (where C ever has them).
Vector3d floored(const Vector3d* row, int s, Vector3d shift, const FootFloor& floor, bool with_toe = true) {
    shift.y() = std::max(shift.y(), floor.foot - row[kFoot[s]].y());
    if (with_toe) shift.y() = std::max(shift.y(), floor.toe - row[kToes[s]].y());
    return shift;
}

// Moves side s's ankle by `shift` with two-bone IK on the leg, the toe with it; false
// (nothing changed) for a zero shift.
bool move_foot(Vector3d* row, int s, const Vector3d& shift) {
    if (shift.squaredNorm() == 0) return false;
    const Vector3d H = row[kUpper[s]], K = row[kLower[s]], A = row[kFoot[s]];
    const Vector3d across = row[kUpperLegL] - row[kUpperLegR];
    const Vector3d forward(-across.z(), 0, across.x());
    Vector3d knee, ankle;
    two_bone_ik(H, K, A, A + shift, forward, knee, ankle);
    row[kLower[s]] = knee;
    row[kFoot[s]] = ankle;
    row[kToes[s]] += ankle - A;
    return true;
}

}  // namespace

Result<FootLockResult> lock_feet(const CanonicalMotion& motion, const FootFloor& floor, const FootLockOptions& options) {
    if (!complete(motion)) return make_error("the motion to lock the feet of has no complete frames");
    if (!(motion.fps > 0) || !std::isfinite(motion.fps)) return make_error("the motion to lock the feet of has no valid frame rate");
    for (const Vector3d& p : motion.positions)
        if (!p.allFinite()) return make_error("the motion to lock the feet of holds non-finite positions");
    if (!(options.contact.height >= 0) || !(options.contact.speed > 0) || !(options.gap_seconds >= 0) || !(options.blend_seconds >= 0) ||
        !std::isfinite(options.contact.height + options.contact.speed + options.gap_seconds + options.blend_seconds))
        return make_error("foot lock: thresholds must be finite and non-negative (contact speed > 0)");
    if (!std::isfinite(floor.toe) || !std::isfinite(floor.foot)) return make_error("foot lock: the floor is not finite");

    const int n = motion.num_frames;
    FootLockResult out;
    out.motion = motion;
    out.floor = floor;
    CanonicalMotion& m = out.motion;
    const int gap = static_cast<int>(std::lround(options.gap_seconds * motion.fps));
    const int blend = std::max(1, static_cast<int>(std::lround(options.blend_seconds * motion.fps)));

    // Contacts per side, on the input.
    for (int s = 0; s < 2; ++s) {
        std::vector<char> c(static_cast<size_t>(n));
        for (int f = 0; f < n; ++f)
            c[f] = motion.at(f, kToes[s]).y() < floor.toe + options.contact.height &&
                   horizontal_speed(motion, f, kToes[s]) < options.contact.speed;
        int f = 0;
        while (f < n) {
            if (!c[f]) { ++f; continue; }
            int last = f;
            for (int g = f + 1; g < n && g <= last + gap + 1; ++g)
                if (c[g]) last = g;
            FootContact fc;
            fc.side = s;
            fc.first = f;
            fc.last = last;
            // Held at the toe's mean position (a sliding foot is pulled least far), high
            // enough that neither the toe nor the ankle carried with it is below the floor.
            Vector3d mean = Vector3d::Zero();
            double lowest = floor.toe;
            for (int g = f; g <= last; ++g) {
                mean += motion.at(g, kToes[s]);
                lowest = std::max(lowest, floor.foot - motion.at(g, kFoot[s]).y() + motion.at(g, kToes[s]).y());
            }
            mean /= (last - f + 1);
            mean.y() = std::max(mean.y(), lowest);
            fc.planted = mean;
            // Held: the run without the end frames where the leg cannot reach the point
            // (those are still pulled as far as the leg goes).
            fc.held_first = f;
            fc.held_last = last;
            while (fc.held_first <= last && !reachable(motion, fc.held_first, s, fc.planted)) ++fc.held_first;
            while (fc.held_last >= fc.held_first && !reachable(motion, fc.held_last, s, fc.planted)) --fc.held_last;
            out.contacts.push_back(fc);
            f = last + 1;
        }
    }

    // Per side and frame: the weight and the point the toe is pulled to (nearest contact).
    for (int s = 0; s < 2; ++s) {
        std::vector<double> w(static_cast<size_t>(n), 0.0);
        std::vector<Vector3d> target(static_cast<size_t>(n), Vector3d::Zero());
        for (const FootContact& fc : out.contacts) {
            if (fc.side != s) continue;
            for (int f = std::max(0, fc.first - blend); f <= std::min(n - 1, fc.last + blend); ++f) {
                const int away = f < fc.first ? fc.first - f : (f > fc.last ? f - fc.last : 0);
                const double wf = smoothstep(1.0 - static_cast<double>(away) / (blend + 1));
                if (wf > w[f]) {
                    w[f] = wf;
                    target[f] = fc.planted;
                }
            }
        }
        for (int f = 0; f < n; ++f) {
            Vector3d* row = m.positions.data() + static_cast<size_t>(f) * kCanonicalJoints;
            move_foot(row, s, floored(row, s, w[f] * (target[f] - row[kToes[s]]), floor));
        }
    }
    return out;
}

int raise_to_floor(CanonicalMotion& motion, const FootFloor& floor) {
    if (!complete(motion) || !std::isfinite(floor.toe) || !std::isfinite(floor.foot)) return 0;
    int changed = 0;
    for (int f = 0; f < motion.num_frames; ++f) {
        Vector3d* row = motion.positions.data() + static_cast<size_t>(f) * kCanonicalJoints;
        bool moved = false;
        for (int s = 0; s < 2; ++s)
            moved |= move_foot(row, s, floored(row, s, Vector3d::Zero(), floor, motion.mapping.source[static_cast<size_t>(kToes[s])] >= 0));
        changed += moved ? 1 : 0;
    }
    return changed;
}

}  // namespace fs::style
