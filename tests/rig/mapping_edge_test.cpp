// Mapping and to_canonical on degenerate input, and across the whole Bandai set.
#include "core/rig/canonical_motion.h"
#include "rig_test_util.h"

#include <cstdlib>
#include <filesystem>

using namespace fs;

TEST_CASE("Degenerate rigs: no joints, one joint, no frames", "[rig]") {
    Clip empty;
    empty.source = "empty.bvh";
    auto m = map_joints(empty.skeleton);
    REQUIRE(m.ok());
    CHECK(m->missing.size() == static_cast<size_t>(kCanonicalJoints));
    CHECK_FALSE(m->usable());
    CHECK(m->rig == "unknown");
    const UnitsAxes u = detect_units_axes(empty.skeleton, empty.motion, *m);
    CHECK(u.up == UpAxis::Y);
    CHECK(u.metres_per_unit > 0);
    auto c = to_canonical(empty);
    REQUIRE_FALSE(c.ok());
    CHECK(c.error().str().find("empty.bvh") != std::string::npos);

    Clip one;
    Joint j;
    j.name = "Hips";
    j.channels = {ChannelType::Xposition, ChannelType::Yposition, ChannelType::Zposition};
    one.skeleton.joints.push_back(j);
    one.skeleton.num_channels = 3;
    one.motion.num_channels = 3;
    one.motion.num_frames = 2;
    one.motion.values = {0, 1, 0, 0, 1, 1};
    auto m1 = map_joints(one.skeleton);
    REQUIRE(m1.ok());
    CHECK(rigtest::mapped(one.skeleton, *m1, kHips) == "Hips");
    CHECK_FALSE(m1->usable());
    REQUIRE_FALSE(to_canonical(one).ok());

    // A complete rig with no frames is refused with a clear message, not a crash.
    Clip noframes = rigtest::load(rigtest::fixture("mixamo_fingers.bvh"));
    noframes.motion.num_frames = 0;
    noframes.motion.values.clear();
    auto c2 = to_canonical(noframes);
    REQUIRE_FALSE(c2.ok());
    CHECK(c2.error().str().find("no frames") != std::string::npos);
}

TEST_CASE("Every Bandai clip maps completely, Y up, centimetres", "[rig][real]") {
    if (!rigtest::have_shared_data()) { WARN("shared data absent: skipped"); return; }
    // The sanitized CI build reads every 25th clip; the normal build reads them all.
    const int stride = std::getenv("FLOWSTYLE_SANITIZED") ? 25 : 1;
    int seen = 0, checked = 0;
    for (const auto& e : std::filesystem::recursive_directory_iterator(rigtest::shared_data() + "/bandai")) {
        if (e.path().extension() != ".bvh" || seen++ % stride != 0) continue;
        auto clip = read_bvh(e.path().string());
        INFO(e.path().string());
        REQUIRE(clip.ok());
        auto m = map_joints(clip->skeleton);
        REQUIRE(m.ok());
        CHECK(m->rig == "bandai");
        CHECK(m->complete());
        const UnitsAxes u = detect_units_axes(clip->skeleton, clip->motion, *m);
        CHECK(u.up == UpAxis::Y);
        CHECK(u.up_sign == 1);
        CHECK(u.metres_per_unit == 0.01);
        ++checked;
    }
    CHECK(checked > 0);
}
