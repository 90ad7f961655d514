#include "rig_test_util.h"

#include "core/rig/canonical_motion.h"
#include "core/rig/canonical_skeleton.h"

using namespace fs;

namespace {

CanonicalMotion turn_left() {
    auto c = to_canonical(rigtest::load(std::string(FLOWSTYLE_SOURCE_DIR) + "/assets/clips/dataset-2_walk-turn-left_feminine_024.bvh"));
    REQUIRE(c.ok());
    return std::move(c).value();
}

// Total heading change of the hip line over the clip, radians, counter-clockwise seen
// from above (+Y) positive.
double heading_change(const CanonicalMotion& m) {
    auto heading = [&](int f) {
        const Eigen::Vector3d across = m.at(f, kUpperLegR) - m.at(f, kUpperLegL);
        return std::atan2(-across.x(), -across.z());   // the forward direction's angle, up to a constant
    };
    double total = 0;
    for (int f = 1; f < m.num_frames; ++f) total += std::remainder(heading(f) - heading(f - 1), 2 * M_PI);
    return total;
}

}  // namespace

TEST_CASE("mirror_left_right swaps the sides, negates X and keeps the body", "[rig][mirror]") {
    const CanonicalMotion m = turn_left();
    const CanonicalMotion r = mirror_left_right(m);
    REQUIRE(r.num_frames == m.num_frames);
    REQUIRE(r.positions.size() == m.positions.size());
    const int f = m.num_frames / 2;
    CHECK(r.at(f, kHandL).x() == -m.at(f, kHandR).x());
    CHECK(r.at(f, kHandL).y() == m.at(f, kHandR).y());
    CHECK(r.at(f, kToesR).z() == m.at(f, kToesL).z());
    CHECK(r.at(f, kHead).x() == -m.at(f, kHead).x());
    // Bone lengths, every joint, every frame (the twin side's, up to the body's asymmetry).
    double worst = 0;
    for (int t = 0; t < m.num_frames; ++t)
        for (int j = 1; j < kCanonicalJoints; ++j) {
            const int p = kCanonicalParents[static_cast<size_t>(j)];
            worst = std::max(worst, std::abs((r.at(t, j) - r.at(t, p)).norm() - (m.at(t, j) - m.at(t, p)).norm()));
        }
    CHECK(worst < 1e-5);   // the two sides of the canonical body differ by a few micrometres
    // Twice is the identity; a left turn becomes a right one.
    const CanonicalMotion back = mirror_left_right(r);
    CHECK(back.positions == m.positions);
    const double turn = heading_change(m);
    INFO("heading change " << turn << " rad, mirrored " << heading_change(r));
    CHECK(turn > 0.5);
    CHECK(heading_change(r) == Approx(-turn).margin(1e-9));
}

TEST_CASE("stand-in shoulders sit where a Bandai walk's clavicles put them", "[rig][stand-in]") {
    // The walk read with its own shoulders, and again as a rig without them (Kinect's).
    const Clip clip = rigtest::load(std::string(FLOWSTYLE_SOURCE_DIR) + "/assets/clips/dataset-2_walk_normal_001.bvh");
    auto full = to_source_body(clip);
    REQUIRE(full.ok());
    JointMapping without = full->mapping;
    without.source[kShoulderL] = without.source[kShoulderR] = -1;
    const auto p = source_joint_positions(clip.skeleton, clip.motion, without, full->units);
    double mean_mm = 0, line_mm = 0;
    int n = 0;
    for (int f = 0; f < full->num_frames; ++f)
        for (auto [sh, ua] : {std::pair{kShoulderL, kUpperArmL}, std::pair{kShoulderR, kUpperArmR}}) {
            const Eigen::Vector3d stand_in = p[static_cast<size_t>(f) * kCanonicalJoints + sh];
            const Eigen::Vector3d chest = full->at(f, kChest);
            mean_mm += 1000 * (stand_in - full->at(f, sh)).norm();
            line_mm += 1000 * (chest + 0.72 * (full->at(f, ua) - chest) - full->at(f, sh)).norm();   // on the line Chest -> UpperArm
            ++n;
        }
    mean_mm /= n;
    line_mm /= n;
    std::printf("stand-in shoulders on a Bandai walk: %.1f mm from its own on average (on the line Chest -> UpperArm: %.1f mm)\n",
                mean_mm, line_mm);
    CHECK(mean_mm < 10);
    CHECK(mean_mm < 0.5 * line_mm);
}

TEST_CASE("a stand-in spine bows as a Bandai walk's does", "[rig][stand-in]") {
    // The walk read with its Spine, and again as a rig with one spine bone (Kinect's).
    const Clip clip = rigtest::load(std::string(FLOWSTYLE_SOURCE_DIR) + "/assets/clips/dataset-2_walk_normal_001.bvh");
    auto full = to_source_body(clip);
    REQUIRE(full.ok());
    JointMapping without = full->mapping;
    without.source[kSpine] = -1;
    const auto p = source_joint_positions(clip.skeleton, clip.motion, without, full->units);
    double mean_mm = 0, worst_mm = 0, line_mm = 0;
    for (int f = 0; f < full->num_frames; ++f) {
        const double mm = 1000 * (p[static_cast<size_t>(f) * kCanonicalJoints + kSpine] - full->at(f, kSpine)).norm();
        mean_mm += mm;
        worst_mm = std::max(worst_mm, mm);
        const Eigen::Vector3d hips = full->at(f, kHips), chest = full->at(f, kChest);
        line_mm += 1000 * (hips + 0.33 / 0.52 * (chest - hips) - full->at(f, kSpine)).norm();   // straight up the line
        for (int j = 0; j < kCanonicalJoints; ++j)   // nothing else moves
            if (j != kSpine) REQUIRE(p[static_cast<size_t>(f) * kCanonicalJoints + j] == full->at(f, j));
    }
    mean_mm /= full->num_frames;
    line_mm /= full->num_frames;
    std::printf("stand-in spine on a Bandai walk: %.2f mm from its own on average, %.2f worst (on the line Hips -> Chest: %.2f mm)\n",
                mean_mm, worst_mm, line_mm);
    CHECK(mean_mm < 0.6);
    CHECK(worst_mm < 2);
    CHECK(mean_mm < 0.3 * line_mm);
}
