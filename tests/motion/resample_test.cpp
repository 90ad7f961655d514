// Frame-rate conversion (core/motion/resample.h): Euler conversion for every channel
// order, exact decimation, round-trip error, duration, angle continuity.
#include "core/motion/forward_kinematics.h"
#include "core/motion/resample.h"
#include "rig/rig_test_util.h"   // fixture paths and loading (the rig tests' helpers)

#include <cmath>
#include <random>

using namespace fs;

namespace {

constexpr double kDeg = 3.14159265358979323846 / 180.0;

Eigen::Quaterniond from_euler(const Eigen::Vector3d& deg, const int order[3]) {
    Eigen::Quaterniond q = Eigen::Quaterniond::Identity();
    for (int i = 0; i < 3; ++i) q = q * Eigen::Quaterniond(Eigen::AngleAxisd(deg[i] * kDeg, Eigen::Vector3d::Unit(order[i])));
    return q;
}

double max_position_error(const Skeleton& sk, const Motion& a, const Motion& b) {
    const auto pa = forward_kinematics_positions(sk, a), pb = forward_kinematics_positions(sk, b);
    double e = 0;
    for (size_t i = 0; i < std::min(pa.size(), pb.size()); ++i) e = std::max(e, (pa[i] - pb[i]).norm());
    return e;
}

}  // namespace

TEST_CASE("quaternion_to_euler_degrees round-trips in all six orders", "[resample]") {
    const int orders[6][3] = {{0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}};
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> outer(-179.0, 179.0), middle(-89.0, 89.0);
    for (const auto& order : orders) {
        INFO("order " << order[0] << order[1] << order[2]);
        for (int trial = 0; trial < 500; ++trial) {
            const Eigen::Vector3d e(outer(rng), middle(rng), outer(rng));
            const Eigen::Vector3d back = quaternion_to_euler_degrees(from_euler(e, order), order);
            REQUIRE((back - e).cwiseAbs().maxCoeff() < 1e-7);
        }
        // Gimbal lock: the angles differ but the rotation must be the same.
        for (double mid : {90.0, -90.0}) {
            const Eigen::Vector3d e(30.0, mid, -50.0);
            const Eigen::Quaterniond q = from_euler(e, order);
            const Eigen::Quaterniond q2 = from_euler(quaternion_to_euler_degrees(q, order), order);
            CHECK(std::abs(std::abs(q.dot(q2)) - 1.0) < 1e-9);
        }
    }
}

TEST_CASE("60 -> 30 fps keeps every other frame exactly, 30 -> 60 -> 30 is the identity", "[resample][real]") {
    if (!rigtest::have_shared_data()) { WARN("shared data absent: skipped"); return; }
    const Clip clip = rigtest::load(rigtest::shared_data() + "/foreign/cmu21-60fps/walk.bvh");
    const Motion half = resample(clip.skeleton, clip.motion, 30.0);
    CHECK(half.num_frames == clip.motion.num_frames / 2);
    CHECK(half.frame_time == Approx(1.0 / 30.0));
    for (int k = 0; k < half.num_frames; ++k)
        for (int c = 0; c < half.num_channels; ++c) REQUIRE(half.frame(k)[c] == clip.motion.frame(2 * k)[c]);

    const Clip bandai = rigtest::load(rigtest::first_bandai());
    const Motion up = resample(bandai.skeleton, bandai.motion, 60.0);
    CHECK(std::abs(up.num_frames - 2 * bandai.motion.num_frames) <= 1);
    const Motion down = resample(bandai.skeleton, up, 1.0 / bandai.motion.frame_time);
    REQUIRE(down.num_frames == bandai.motion.num_frames);
    CHECK(max_position_error(bandai.skeleton, bandai.motion, down) < 1e-9);
}

TEST_CASE("60 -> 30 -> 60 returns close to the original (measured on every cmu21 clip)", "[resample][real]") {
    if (!rigtest::have_shared_data()) { WARN("shared data absent: skipped"); return; }
    for (const char* name : {"walk", "jump", "kick", "OLD-1"}) {
        const Clip clip = rigtest::load(rigtest::shared_data() + "/foreign/cmu21-60fps/" + name + ".bvh");
        const Motion back = resample(clip.skeleton, resample(clip.skeleton, clip.motion, 30.0), 60.0);
        REQUIRE(back.num_frames == clip.motion.num_frames);
        CHECK(back.num_frames * back.frame_time == Approx(clip.motion.num_frames * clip.motion.frame_time).epsilon(1e-3));
        // Error relative to body size: positions in file units; the rig is ~170 units tall
        // (cm) or ~30 (CMU units). Mean error over all joints and frames, and the worst.
        const auto pa = forward_kinematics_positions(clip.skeleton, clip.motion);
        const auto pb = forward_kinematics_positions(clip.skeleton, back);
        double lo = 1e300, hi = -1e300, sum = 0, worst = 0;
        for (size_t i = 0; i < pa.size(); ++i) {
            lo = std::min(lo, pa[i].y());
            hi = std::max(hi, pa[i].y());
            const double e = (pa[i] - pb[i]).norm();
            sum += e;
            worst = std::max(worst, e);
        }
        const double size = hi - lo, mean = sum / static_cast<double>(pa.size());
        WARN(name << ": 60->30->60 mean joint error " << 100.0 * mean / size << "% of body height, worst " << 100.0 * worst / size << "%");
        CHECK(mean / size < 0.01);
        CHECK(worst / size < 0.12);   // fast kicks: a 30 fps frame misses part of the swing
    }
}

TEST_CASE("Resampling keeps duration for 24, 120 fps and odd lengths", "[resample]") {
    const Clip clip = rigtest::load(rigtest::fixture("cmu31_120fps.bvh"));
    for (double fps : {24.0, 30.0, 60.0, 120.0, 25.0}) {
        const Motion m = resample(clip.skeleton, clip.motion, fps);
        CHECK(m.frame_time == Approx(1.0 / fps));
        CHECK(std::abs(m.num_frames * m.frame_time - clip.motion.num_frames * clip.motion.frame_time) <= 0.5 * m.frame_time + 1e-4);   // frame times are printed rounded
        CHECK(m.values.size() == static_cast<size_t>(m.num_frames) * static_cast<size_t>(m.num_channels));
    }
    // 120 -> 30 -> 120 on the fixture walk.
    const Motion coarse = resample(clip.skeleton, clip.motion, 30.0);
    const Motion back = resample(clip.skeleton, coarse, 120.0);
    // Compare where the 30 fps clip has data: up to its last frame's time (the 121st frame
    // at 1.0 s lies past the 30th frame at 29/30 s and is held, not interpolated).
    Motion a = clip.motion, b = back;
    a.num_frames = b.num_frames = 4 * (coarse.num_frames - 1) + 1;
    a.values.resize(static_cast<size_t>(a.num_frames * a.num_channels));
    b.values.resize(static_cast<size_t>(b.num_frames * b.num_channels));
    const double err = max_position_error(clip.skeleton, a, b);
    WARN("cmu31 fixture 120->30->120 worst joint error " << err << " units (rig ~31 units tall)");
    CHECK(err < 0.15);
}

TEST_CASE("Rotations slerp the short way and stay continuous across +-180", "[resample]") {
    Skeleton sk;
    Joint root;
    root.name = "Hips";
    root.channels = {ChannelType::Xposition, ChannelType::Yposition, ChannelType::Zposition,
                     ChannelType::Zrotation, ChannelType::Xrotation, ChannelType::Yrotation};
    sk.joints.push_back(root);
    Joint spin;
    spin.name = "Spin";
    spin.parent = 0;
    spin.offset = {0, 10, 0};
    spin.channels = {ChannelType::Yrotation};   // a single rotation channel
    spin.first_channel = 6;
    sk.joints.push_back(spin);
    Joint end;
    end.name = "Spin_End";
    end.parent = 1;
    end.offset = {5, 0, 0};
    end.is_end_site = true;
    sk.joints.push_back(end);
    sk.num_channels = 7;
    Motion m;
    m.frame_time = 1.0 / 10.0;
    m.num_channels = 7;
    m.num_frames = 5;
    // Yaw turning through 180 written unwrapped (150, 170, 190, 210, 230), as exporters do.
    for (int f = 0; f < 5; ++f) {
        const double yaw = 150.0 + 20.0 * f;
        const double row[7] = {1.0 * f, 90.0, 0.0, 0.0, 5.0, yaw, 350.0 + 5.0 * f};
        m.values.insert(m.values.end(), row, row + 7);
    }
    const Motion r = resample(sk, m, 20.0);
    REQUIRE(r.num_frames == 10);
    for (int k = 0; k + 1 < r.num_frames - 1; ++k) {
        const double* a = r.frame(k);
        const double* b = r.frame(k + 1);
        CHECK(std::abs(b[5] - a[5]) < 11.0);   // no 360-degree jumps in the root yaw
        CHECK(std::abs(b[6] - a[6]) < 3.0);    // nor in the single channel
        CHECK(b[0] - a[0] == Approx(0.5));     // positions lerp
    }
    // Mid-frame between 170 and 190 is 180 (the short way), not 0.
    CHECK(r.frame(3)[5] == Approx(180.0).margin(1e-6));
    CHECK(r.frame(3)[6] == Approx(357.5).margin(1e-9));
}
