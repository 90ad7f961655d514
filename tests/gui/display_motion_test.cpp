// The motion the viewports draw (app/gui/display_motion.h): the follow path a following
// camera looks at. It must not lag a runner (easing towards the root left a 4 m/s run a
// metre behind the camera, out of a narrow viewport), must not sway with the hips, and
// must keep one bad frame from spreading.
#include "app/gui/display_motion.h"

#include "core/rig/canonical_skeleton.h"

#include <catch2/catch.hpp>

#include <cmath>
#include <limits>

namespace {

// Every joint at the root's position, the root at root(f) (metres, Y up).
template <class Root>
fs::gui::DisplayMotion motion_of(int frames, Root root) {
    fs::CanonicalMotion m;
    m.num_frames = frames;
    m.fps = 30.0;
    m.positions.resize(static_cast<size_t>(frames) * fs::kCanonicalJoints);
    for (int f = 0; f < frames; ++f)
        for (int j = 0; j < fs::kCanonicalJoints; ++j) m.positions[static_cast<size_t>(f) * fs::kCanonicalJoints + j] = root(f);
    return fs::gui::display_from_canonical(m);
}

}  // namespace

TEST_CASE("the follow path is on a runner, not behind it", "[gui][display]") {
    // 4.5 m/s along z: a centred average of a straight line is the line itself.
    const auto d = motion_of(90, [](int f) { return Eigen::Vector3d(0.3, 0.95, 4.5 * f / 30.0); });
    REQUIRE(d.follow_path.size() == 90);
    for (int f = 0; f < 90; ++f) {
        INFO("frame " << f);
        const glm::vec3 p = d.follow_point(f), r = d.root_position(f);
        CHECK(std::abs(p.x - r.x) < 1e-4f);
        CHECK(std::abs(p.z - r.z) < 1e-4f);
        CHECK(p.y == r.y);   // the height is the root's (the camera keeps its own)
    }
}

TEST_CASE("the follow path does not sway with the hips", "[gui][display]") {
    // A walk's side-to-side sway: 5 cm at 1 Hz (a step each way per second) on a 1.4 m/s walk.
    const double kPi = 3.14159265358979;
    const auto d = motion_of(240, [&](int f) {
        const double t = f / 30.0;
        return Eigen::Vector3d(0.05 * std::sin(2 * kPi * t), 0.95, 1.4 * t);
    });
    float sway = 0;
    for (int f = 30; f < 210; ++f) sway = std::max(sway, std::abs(d.follow_point(f).x));   // away from the ends
    CHECK(sway < 0.005f);   // a one-second window over a one-second period: next to nothing left
    // At the ends the window shrinks to stay centred: frame 0 is the root itself.
    CHECK(d.follow_point(0).x == d.root_position(0).x);
    CHECK(d.follow_point(239).z == d.root_position(239).z);
}

TEST_CASE("a frame with a non-finite root does not spread over the follow path", "[gui][display]") {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    fs::CanonicalMotion m;
    m.num_frames = 60;
    m.positions.resize(60 * fs::kCanonicalJoints);
    for (int f = 0; f < 60; ++f)
        for (int j = 0; j < fs::kCanonicalJoints; ++j)
            m.positions[static_cast<size_t>(f) * fs::kCanonicalJoints + j] =
                f == 30 ? Eigen::Vector3d(nan, 0.9, nan) : Eigen::Vector3d(1.0, 0.9, 0.02 * f);
    const fs::gui::DisplayMotion d = fs::gui::display_from_canonical(m);
    for (int f = 0; f < 60; ++f) {
        INFO("frame " << f);
        const glm::vec3 p = d.follow_point(f);
        CHECK(std::isfinite(p.x));
        CHECK(std::isfinite(p.z));
        CHECK(std::abs(p.x - 1.0f) < 1e-5f);
    }
    // Out of range (no path, as for a motion that never went through display_from_*): the root.
    fs::gui::DisplayMotion bare;
    bare.num_frames = 1;
    bare.num_joints = 1;
    bare.positions = {glm::vec3(2, 1, 3)};
    CHECK(bare.follow_point(0) == glm::vec3(2, 1, 3));
}
