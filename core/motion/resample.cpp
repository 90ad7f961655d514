// Resampling: output frame k sits at t = k / target_fps on the source time line
// (source frame f at f / source_fps), clamped to the last source frame. Output length is
// round(num_frames * target_fps / source_fps), so duration (frames x frame time) is kept
// and 60 -> 30 picks every other frame exactly. The last output frames may hold the last
// source frame when the output rate does not divide the clip (121 frames at 120 fps ->
// 30 frames at 30 fps end 1/120 s earlier).
//
// Positions lerp. A joint with three distinct rotation axes slerps its quaternion and is
// re-expressed in its own channel order, choosing among the two Euler solutions and the
// 360-degree turns the one nearest the source frame's angles, so curves stay continuous
// and a round trip returns the file's own angle convention. Joints with 1-2 rotation
// channels (or repeated axes) interpolate each angle along the shorter way round.
#include "core/motion/resample.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>

namespace fs {

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180.0;

double wrap_near(double angle, double reference) {   // angle + k*360 closest to reference
    return angle + 360.0 * std::round((reference - angle) / 360.0);
}

Eigen::Quaterniond euler_quaternion(const double deg[3], const int order[3]) {
    Eigen::Quaterniond q = Eigen::Quaterniond::Identity();
    for (int i = 0; i < 3; ++i) q = q * Eigen::Quaterniond(Eigen::AngleAxisd(deg[i] * kDeg, Eigen::Vector3d::Unit(order[i])));
    return q;
}

}  // namespace

// So 60 -> 30 lands exactly on every other frame of a "0.016667" file.
double nominal_fps(double fps) {
    const double r = std::round(fps);
    return (r >= 1 && std::abs(fps - r) <= 1e-4 * fps) ? r : fps;
}

Eigen::Vector3d quaternion_to_euler_degrees(const Eigen::Quaterniond& q, const int order[3]) {
    // R = R_i(a) R_j(b) R_k(c) for a permutation (i, j, k); s = +1 for cyclic orders.
    const int i = order[0], j = order[1], k = order[2];
    const double s = ((j - i + 3) % 3 == 1) ? 1.0 : -1.0;
    const Eigen::Matrix3d R = q.normalized().toRotationMatrix();
    const double sb = std::clamp(s * R(i, k), -1.0, 1.0);
    double a, b, c;
    b = std::asin(sb);
    if (std::abs(sb) < 1.0 - 1e-12) {
        a = std::atan2(-s * R(j, k), R(k, k));
        c = std::atan2(-s * R(i, j), R(i, i));
    } else {   // gimbal lock: only a +/- c is defined; put it all in a
        a = std::atan2(s * R(k, j), R(j, j));
        c = 0;
    }
    return Eigen::Vector3d(a, b, c) / kDeg;
}

// Both Tait-Bryan solutions, each angle moved by whole turns towards ref.
Eigen::Vector3d euler_degrees_near(const Eigen::Quaterniond& q, const int order[3], const double ref[3]) {
    const Eigen::Vector3d a = quaternion_to_euler_degrees(q, order);
    const Eigen::Vector3d b(a[0] + 180.0, 180.0 - a[1], a[2] + 180.0);
    Eigen::Vector3d best;
    double best_d = 1e300;
    for (const Eigen::Vector3d& c : {a, b}) {
        Eigen::Vector3d w;
        double d = 0;
        for (int i = 0; i < 3; ++i) {
            w[i] = wrap_near(c[i], ref[i]);
            d += (w[i] - ref[i]) * (w[i] - ref[i]);
        }
        if (d < best_d) { best_d = d; best = w; }
    }
    return best;
}

int resampled_frames(int frames, double from_fps, double to_fps) {
    const double want = std::round(static_cast<double>(frames) * nominal_fps(to_fps) / nominal_fps(from_fps));
    return static_cast<int>(std::clamp(want, 1.0, 2e9));
}

Motion resample(const Skeleton& skeleton, const Motion& motion, double target_fps) {
    Motion out;
    out.num_channels = motion.num_channels;
    if (!(target_fps > 0) || !std::isfinite(target_fps) || motion.num_frames <= 0 || !(motion.frame_time > 0)) {
        out = motion;
        return out;
    }
    out.frame_time = 1.0 / target_fps;
    const double ratio = nominal_fps(target_fps) / nominal_fps(motion.fps());   // output frames per source frame
    out.num_frames = resampled_frames(motion.num_frames, motion.fps(), target_fps);
    out.values.assign(static_cast<size_t>(out.num_frames) * static_cast<size_t>(out.num_channels), 0.0);
    const int last = motion.num_frames - 1;

    for (int k = 0; k < out.num_frames; ++k) {
        const double x = std::min(static_cast<double>(k) / ratio, static_cast<double>(last));
        const int f0 = std::clamp(static_cast<int>(std::floor(x)), 0, last);
        const int f1 = std::min(f0 + 1, last);
        const double t = x - f0;
        const double* a = motion.frame(f0);
        const double* b = motion.frame(f1);
        const double* near = t <= 0.5 ? a : b;
        double* o = out.frame(k);
        for (const Joint& jt : skeleton.joints) {
            int rot[3], rot_col[3], nrot = 0;
            bool distinct = true;
            for (size_t c = 0; c < jt.channels.size(); ++c) {
                const int col = jt.first_channel + static_cast<int>(c);
                if (is_position(jt.channels[c])) {
                    o[col] = a[col] + t * (b[col] - a[col]);
                    continue;
                }
                if (nrot < 3) {
                    for (int r = 0; r < nrot; ++r) distinct = distinct && rot[r] != channel_axis(jt.channels[c]);
                    rot[nrot] = channel_axis(jt.channels[c]);
                    rot_col[nrot] = col;
                } else {
                    distinct = false;
                }
                ++nrot;
            }
            if (nrot == 3 && distinct) {
                const double ea[3] = {a[rot_col[0]], a[rot_col[1]], a[rot_col[2]]};
                const double eb[3] = {b[rot_col[0]], b[rot_col[1]], b[rot_col[2]]};
                const double en[3] = {near[rot_col[0]], near[rot_col[1]], near[rot_col[2]]};
                Eigen::Vector3d e;
                if (t == 0.0) e = Eigen::Vector3d(ea[0], ea[1], ea[2]);   // exact source frame: keep it bit for bit
                else e = euler_degrees_near(euler_quaternion(ea, rot).slerp(t, euler_quaternion(eb, rot)), rot, en);
                for (int r = 0; r < 3; ++r) o[rot_col[r]] = e[r];
            } else {
                for (size_t c = 0; c < jt.channels.size(); ++c) {
                    if (is_position(jt.channels[c])) continue;
                    const int col = jt.first_channel + static_cast<int>(c);
                    const double bb = wrap_near(b[col], a[col]);
                    o[col] = a[col] + t * (bb - a[col]);
                }
            }
        }
    }
    return out;
}

}  // namespace fs
