// Proportion normalisation (core/rig/proportions.h): a Bandai clip is unchanged bit for
// bit; a foreign rig comes out with the canonical bone lengths, its bone directions, the
// rigid pelvis and thorax of the canonical body, and a root path scaled by leg_scale.
#include "core/motion/forward_kinematics.h"
#include "core/rig/canonical_motion.h"
#include "core/rig/proportions.h"
#include "rig_test_util.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>

using namespace fs;

namespace {

double bone(const CanonicalMotion& m, int f, int j) { return (m.at(f, j) - m.at(f, kCanonicalParents[static_cast<size_t>(j)])).norm(); }

Eigen::Vector3d dir(const CanonicalMotion& m, int f, int j) {
    return (m.at(f, j) - m.at(f, kCanonicalParents[static_cast<size_t>(j)])).normalized();
}

}  // namespace

TEST_CASE("proportion normalisation leaves a Bandai clip unchanged", "[proportions]") {
    if (!rigtest::have_shared_data()) {
        WARN("shared data not found; skipping");
        return;
    }
    for (const std::string name : {"dataset-2/dataset-2_walk_normal_001.bvh", "dataset-1/dataset-1_kick_normal_001.bvh"}) {
        const std::string path = rigtest::shared_data() + "/bandai/" + name;
        if (!std::filesystem::exists(path)) continue;
        INFO(path);
        const Clip clip = rigtest::load(path);
        auto c = to_canonical(clip);
        auto raw = to_source_body(clip);
        REQUIRE(c.ok());
        REQUIRE(raw.ok());
        CHECK_FALSE(c->proportions_applied);
        CHECK(c->leg_scale == 1.0);
        CHECK(c->floor_offset == 0.0);
        CHECK(c->foot_pitch == 0.0);
        CHECK(c->positions == raw->positions);   // bit for bit
        // And they are the file's own joints: FK in cm / 100.
        WorldPose pose;
        for (int f : {0, c->num_frames / 2, c->num_frames - 1}) {
            forward_kinematics(clip.skeleton, clip.motion.frame(f), pose);
            for (int j = 0; j < kCanonicalJoints; ++j)
                CHECK((c->at(f, j) - 0.01 * pose.positions[static_cast<size_t>(c->mapping.source[static_cast<size_t>(j)])]).norm() < 1e-9);
        }
        // Its bones are the canonical body's.
        const BodyProportions body;
        for (int j = 1; j < kCanonicalJoints; ++j) CHECK(std::abs(bone(*c, 0, j) - body.bone_length(j)) < 1e-5);
    }
}

TEST_CASE("a foreign rig gets the canonical bone lengths and keeps its bone directions", "[proportions]") {
    const BodyProportions body;
    for (const char* name : {"cmu31_120fps.bvh", "mixamo_fingers.bvh", "hik_4spine_inches_24fps.bvh", "blender_zup_metres_60fps.bvh"}) {
        INFO(name);
        const Clip clip = rigtest::load(rigtest::fixture(name));
        auto c = to_canonical(clip);
        auto raw = to_source_body(clip);
        REQUIRE(c.ok());
        REQUIRE(raw.ok());
        REQUIRE(c->num_frames == raw->num_frames);
        CHECK(c->proportions_applied);
        // The fixtures' legs are 42 + 41 cm, the canonical 39.1 + 41.0.
        CHECK(c->leg_scale == Approx(body.leg_length() / 0.83).epsilon(1e-4));
        for (int f = 0; f < c->num_frames; f += 7) {
            for (int j = 1; j < kCanonicalJoints; ++j) CHECK(std::abs(bone(*c, f, j) - body.bone_length(j)) < 1e-9);
            // Chain bones point where the source's do; the toes keep their ankle's hinge
            // plane and turn towards the shin by foot_pitch (to the canonical planted foot).
            for (int j : {kChest, kHead, kLowerArmL, kHandL, kLowerArmR, kHandR, kLowerLegL, kFootL, kLowerLegR, kFootR})
                CHECK(dir(*c, f, j).dot(dir(*raw, f, j)) > 1 - 1e-12);
            for (int toes : {kToesL, kToesR}) {
                const int foot = kCanonicalParents[static_cast<size_t>(toes)];
                const double ankle_c = std::acos(std::clamp(dir(*c, f, toes).dot(dir(*c, f, foot)), -1.0, 1.0));
                const double ankle_r = std::acos(std::clamp(dir(*raw, f, toes).dot(dir(*raw, f, foot)), -1.0, 1.0));
                CHECK(ankle_r - ankle_c == Approx(c->foot_pitch).margin(1e-9));
                const Eigen::Vector3d hinge = dir(*raw, f, foot).cross(dir(*raw, f, toes)).normalized();
                CHECK(std::abs(dir(*c, f, toes).dot(hinge)) < 1e-9);
            }
            CHECK(c->foot_pitch > 0);   // the fixtures' feet are flatter than Bandai's (pitched 39.6 degrees down)
            // The pelvis and thorax are the canonical rigid bodies: their joints' distances
            // are the canonical body's whatever the source rig's hip and shoulder joints.
            const auto off = [&](int j) { return body.offsets[static_cast<size_t>(j)]; };
            CHECK((c->at(f, kUpperLegL) - c->at(f, kUpperLegR)).norm() == Approx((off(kUpperLegL) - off(kUpperLegR)).norm()));
            CHECK((c->at(f, kUpperLegL) - c->at(f, kSpine)).norm() == Approx((off(kUpperLegL) - off(kSpine)).norm()));
            CHECK((c->at(f, kShoulderL) - c->at(f, kShoulderR)).norm() == Approx((off(kShoulderL) - off(kShoulderR)).norm()));
            CHECK((c->at(f, kShoulderL) - c->at(f, kNeck)).norm() == Approx((off(kShoulderL) - off(kNeck)).norm()));
        }
    }
}

TEST_CASE("the root trajectory scales by leg_scale", "[proportions]") {
    const Clip clip = rigtest::load(rigtest::fixture("cmu31_120fps.bvh"));
    auto c = to_canonical(clip);
    auto raw = to_source_body(clip);
    REQUIRE(c.ok());
    REQUIRE(raw.ok());
    const double s = c->leg_scale;
    REQUIRE(std::abs(s - 1) > 0.01);
    // The anchor, the midpoint of the upper legs, is the source's scaled (heights raised
    // by floor_offset): the path, and with it the forward velocity, scale by leg_scale.
    const auto mid = [](const CanonicalMotion& m, int f) { return Eigen::Vector3d(0.5 * (m.at(f, kUpperLegL) + m.at(f, kUpperLegR))); };
    for (int f = 0; f < c->num_frames; ++f) {
        const Eigen::Vector3d want = s * mid(*raw, f) + Eigen::Vector3d(0, c->floor_offset, 0);
        CHECK((mid(*c, f) - want).norm() < 1e-9);
    }
    const int last = c->num_frames - 1;
    const double travelled_c = (mid(*c, last) - mid(*c, 0)).norm(), travelled_r = (mid(*raw, last) - mid(*raw, 0)).norm();
    CHECK(travelled_c == Approx(s * travelled_r).epsilon(1e-9));
    CHECK(travelled_r > 0.5);   // the fixture walks 1 m

    // The feet reach the canonical floor and never go below it.
    double ankle = 1e9, toes = 1e9;
    for (int f = 0; f < c->num_frames; ++f)
        for (auto [a, t] : {std::pair{kFootL, kToesL}, std::pair{kFootR, kToesR}})
            ankle = std::min(ankle, c->at(f, a).y()), toes = std::min(toes, c->at(f, t).y());
    CHECK(ankle >= kCanonicalFloorAnkle - 1e-12);
    CHECK(toes >= kCanonicalFloorToes - 1e-12);
    CHECK(std::min(ankle - kCanonicalFloorAnkle, toes - kCanonicalFloorToes) == Approx(0).margin(1e-12));
}

TEST_CASE("normalise_proportions on a body of other proportions brings it to that body", "[proportions]") {
    // The canonical body scaled by 1.1: a Bandai clip is now foreign to it and is rebuilt.
    if (!rigtest::have_shared_data()) {
        WARN("shared data not found; skipping");
        return;
    }
    const Clip clip = rigtest::load(rigtest::first_bandai());
    BodyProportions big;
    for (auto& o : big.offsets) o *= 1.1;
    auto c = to_canonical(clip, nullptr, &big);
    REQUIRE(c.ok());
    CHECK(c->proportions_applied);
    CHECK(c->leg_scale == Approx(1.1).epsilon(1e-6));
    for (int j = 1; j < kCanonicalJoints; ++j) CHECK(bone(*c, 0, j) == Approx(big.bone_length(j)).epsilon(1e-9));
}

TEST_CASE("a clip with stand-in joints is always normalised", "[proportions]") {
    // kinect_one_spine has no Spine, Chest or toes: stand-ins are placed, so it is never
    // taken as already canonical, even where its bone lengths would pass.
    const Clip clip = rigtest::load(rigtest::fixture("kinect_one_spine.bvh"));
    auto c = to_canonical(clip);
    REQUIRE(c.ok());
    CHECK(c->proportions_applied);
    const BodyProportions body;
    for (int j = 1; j < kCanonicalJoints; ++j) CHECK(std::abs(bone(*c, 3, j) - body.bone_length(j)) < 1e-9);
}

namespace {

// Normalised, then denormalised against the source body: the source body back.
double denormalise_error_m(const Clip& clip) {
    auto raw = to_source_body(clip);
    REQUIRE(raw.ok());
    CanonicalMotion c = *raw;
    const BodyProportions body;
    normalise_proportions(c, body, !c.mapping.synthesized.empty());
    REQUIRE(c.proportions_applied);
    denormalise_proportions(c, *raw, body);
    CHECK_FALSE(c.proportions_applied);
    CHECK(c.leg_scale == 1.0);
    double worst = 0;
    for (size_t i = 0; i < raw->positions.size(); ++i) worst = std::max(worst, (c.positions[i] - raw->positions[i]).norm());
    return worst;
}

}  // namespace

TEST_CASE("denormalising a normalised clip gives its source body back on every fixture rig", "[proportions]") {
    for (const char* f : rigtest::kFixtureRigs) {
        const double err = denormalise_error_m(rigtest::load(rigtest::fixture(f)));
        std::printf("denormalise round trip %-30s max %.3g m\n", f, err);
        INFO(f);
        CHECK(err < 1e-6);
    }
}

TEST_CASE("denormalising a normalised clip gives its source body back on the CMU-21 clips", "[proportions]") {
    const std::filesystem::path dir = std::filesystem::path(FLOWSTYLE_SHARED_DIR) / "data/foreign/cmu21-60fps";
    if (!std::filesystem::is_directory(dir)) {
        WARN("shared data not found at " << dir.string() << "; skipping");
        return;
    }
    int n = 0;
    for (const auto& e : std::filesystem::directory_iterator(dir)) {
        if (e.path().extension() != ".bvh") continue;
        const double err = denormalise_error_m(rigtest::load(e.path().string()));
        std::printf("denormalise round trip %-30s max %.3g m\n", e.path().filename().string().c_str(), err);
        INFO(e.path().string());
        CHECK(err < 1e-6);
        ++n;
    }
    CHECK(n > 0);
}

TEST_CASE("denormalising leaves a motion that was not normalised unchanged", "[proportions]") {
    auto raw = to_source_body(rigtest::load(rigtest::fixture("cmu31_120fps.bvh")));
    REQUIRE(raw.ok());
    CanonicalMotion c = *raw;
    denormalise_proportions(c, *raw, BodyProportions{});
    CHECK(c.positions == raw->positions);
}

TEST_CASE("apply_proportions with a clip's own parameters is its normalisation", "[proportions]") {
    auto raw = to_source_body(rigtest::load(rigtest::fixture("hik_4spine_inches_24fps.bvh")));
    REQUIRE(raw.ok());
    CanonicalMotion a = *raw, b = *raw;
    const BodyProportions body;
    normalise_proportions(a, body, !a.mapping.synthesized.empty());
    apply_proportions(b, body, a.leg_scale, a.foot_pitch, a.floor_offset);
    CHECK(b.proportions_applied);
    double worst = 0;
    for (size_t i = 0; i < a.positions.size(); ++i) worst = std::max(worst, (a.positions[i] - b.positions[i]).norm());
    CHECK(worst < 1e-12);
}
