// Joint mapping, units and to_canonical on the real data in ../shared/data.
#include "core/motion/forward_kinematics.h"
#include "core/rig/canonical_motion.h"
#include "rig_test_util.h"

#include <filesystem>

using namespace fs;
using rigtest::mapped;

TEST_CASE("Bandai rig maps completely, Hips below joint_Root", "[rig][real]") {
    if (!rigtest::have_shared_data()) { WARN("shared data absent: skipped"); return; }
    const Clip clip = rigtest::load(rigtest::first_bandai());
    auto m = map_joints(clip.skeleton);
    REQUIRE(m.ok());
    CHECK(m->rig == "bandai");
    CHECK(m->complete());
    for (int c = 0; c < kCanonicalJoints; ++c)
        CHECK(mapped(clip.skeleton, *m, c) == kCanonicalJointNames[static_cast<size_t>(c)]);
    REQUIRE(m->unmapped.size() == 1);
    CHECK(m->unmapped[0] == "joint_Root");
}

TEST_CASE("Bandai units: Y up, centimetres", "[rig][real]") {
    if (!rigtest::have_shared_data()) { WARN("shared data absent: skipped"); return; }
    const Clip clip = rigtest::load(rigtest::first_bandai());
    auto m = map_joints(clip.skeleton);
    REQUIRE(m.ok());
    const UnitsAxes u = detect_units_axes(clip.skeleton, clip.motion, *m);
    CHECK(u.up == UpAxis::Y);
    CHECK(u.up_sign == 1);
    CHECK(u.metres_per_unit == Approx(0.01));
    CHECK(up_axis_name(u) == "Y");
    CHECK(u.height_m > 1.4);
    CHECK(u.height_m < 2.0);
}

TEST_CASE("cmu21 rig maps completely on every clip", "[rig][real]") {
    if (!rigtest::have_shared_data()) { WARN("shared data absent: skipped"); return; }
    int files = 0;
    for (const auto& e : std::filesystem::directory_iterator(rigtest::shared_data() + "/foreign/cmu21-60fps")) {
        if (e.path().extension() != ".bvh") continue;
        ++files;
        const Clip clip = rigtest::load(e.path().string());
        auto m = map_joints(clip.skeleton);
        REQUIRE(m.ok());
        INFO(e.path().string());
        CHECK(m->rig == "cmu21");
        CHECK(m->complete());
        CHECK(m->unmapped.empty());
        const Skeleton& sk = clip.skeleton;
        CHECK(mapped(sk, *m, kHips) == "Hips");
        CHECK(mapped(sk, *m, kSpine) == "Spine");
        CHECK(mapped(sk, *m, kChest) == "Spine1");
        CHECK(mapped(sk, *m, kNeck) == "Neck1");
        CHECK(mapped(sk, *m, kHead) == "Head");
        CHECK(mapped(sk, *m, kShoulderL) == "LeftShoulder");
        CHECK(mapped(sk, *m, kUpperArmR) == "RightArm");
        CHECK(mapped(sk, *m, kLowerArmL) == "LeftForeArm");
        CHECK(mapped(sk, *m, kHandR) == "RightHand");
        CHECK(mapped(sk, *m, kUpperLegL) == "LeftUpLeg");
        CHECK(mapped(sk, *m, kLowerLegR) == "RightLeg");
        CHECK(mapped(sk, *m, kFootL) == "LeftFoot");
        CHECK(mapped(sk, *m, kToesR) == "RightToeBase");
        const UnitsAxes u = detect_units_axes(sk, clip.motion, *m);
        CHECK(u.up == UpAxis::Y);
        CHECK(u.height_m > 1.3);
        CHECK(u.height_m < 2.1);
    }
    CHECK(files == 6);
}

TEST_CASE("to_canonical of a Bandai clip: a standing person in metres", "[rig][real]") {
    if (!rigtest::have_shared_data()) { WARN("shared data absent: skipped"); return; }
    const Clip clip = rigtest::load(rigtest::first_bandai());
    auto cm = to_canonical(clip);
    REQUIRE(cm.ok());
    CHECK(cm->num_frames == clip.motion.num_frames);   // already 30 fps
    CHECK(cm->fps == 30.0);
    REQUIRE(cm->positions.size() == static_cast<size_t>(cm->num_frames) * kCanonicalJoints);
    // Head above the feet by most of a body height; feet near the floor.
    const auto& p = *cm;
    double min_foot = 1e9, max_head = -1e9;
    for (int f = 0; f < p.num_frames; ++f) {
        min_foot = std::min({min_foot, p.at(f, kFootL).y(), p.at(f, kFootR).y(), p.at(f, kToesL).y(), p.at(f, kToesR).y()});
        max_head = std::max(max_head, p.at(f, kHead).y());
    }
    CHECK(min_foot > -0.05);
    CHECK(min_foot < 0.12);
    CHECK(max_head > 1.3);
    CHECK(max_head < 1.9);
    CHECK(cm->units.height_m > 1.5);
    CHECK(cm->units.height_m < 1.9);
    // The canonical positions are exactly the source joints scaled to metres.
    const auto world = forward_kinematics_positions(clip.skeleton, clip.motion);
    const size_t nj = clip.skeleton.joints.size();
    for (int c = 0; c < kCanonicalJoints; ++c) {
        const int j = cm->mapping.source[static_cast<size_t>(c)];
        CHECK((p.at(5, c) - 0.01 * world[5 * nj + static_cast<size_t>(j)]).norm() < 1e-12);
    }
}

TEST_CASE("to_canonical of the cmu21 60 fps clip: 30 fps, half the frames", "[rig][real]") {
    if (!rigtest::have_shared_data()) { WARN("shared data absent: skipped"); return; }
    const Clip clip = rigtest::load(rigtest::shared_data() + "/foreign/cmu21-60fps/walk.bvh");
    REQUIRE(clip.motion.fps() == Approx(60.0).epsilon(1e-3));
    auto cm = to_canonical(clip);
    REQUIRE(cm.ok());
    CHECK(cm->fps == 30.0);
    CHECK(cm->source_fps == Approx(60.0).epsilon(1e-3));
    CHECK(std::abs(cm->num_frames - clip.motion.num_frames / 2) <= 1);
    CHECK(cm->mapping.complete());
    double max_head = -1e9, min_foot = 1e9;
    for (int f = 0; f < cm->num_frames; ++f) {
        max_head = std::max(max_head, cm->at(f, kHead).y() - std::min(cm->at(f, kFootL).y(), cm->at(f, kFootR).y()));
        min_foot = std::min({min_foot, cm->at(f, kFootL).y(), cm->at(f, kFootR).y()});
    }
    CHECK(max_head > 1.2);
    CHECK(max_head < 2.0);
}
