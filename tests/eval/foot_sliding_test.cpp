#include "core/eval/foot_sliding.h"
#include "core/motion/bvh.h"
#include "core/rig/canonical_motion.h"
#include "core/style/foot_lock.h"

#include "eval/eval_util.h"

#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>
#include <string>

TEST_CASE("toe sliding is the toes' speed while low and slow", "[eval][sliding]") {
    auto planted = fs::eval::toe_sliding(eval_test::statue(60, 0.0));
    REQUIRE(planted.ok());
    CHECK(planted->sliding == Approx(0.0).margin(1e-12));
    CHECK(planted->contact_fraction == Approx(1.0));
    // Skating at 0.5 m/s on the floor: all contact, sliding 0.5 m/s; on a raised floor the same.
    for (double floor : {0.0, 1.5}) {
        auto skate = fs::eval::toe_sliding(eval_test::statue(60, 0.5, floor));
        REQUIRE(skate.ok());
        CHECK(skate->sliding == Approx(0.5).epsilon(1e-9));
        CHECK(skate->contact_frames == 2 * 59);
    }
    // Faster than the speed threshold: swinging, not in contact.
    auto fast = fs::eval::toe_sliding(eval_test::statue(60, 2.0));
    REQUIRE(fast.ok());
    CHECK(fast->contact_frames == 0);
    CHECK(fast->sliding == 0.0);
    // Lifted half the time: only the low frames count.
    fs::CanonicalMotion m = eval_test::statue(60, 0.5);
    for (int t = 30; t < 60; ++t) m.positions[static_cast<size_t>(t) * fs::kCanonicalJoints + fs::kToesL].y() = 0.2;
    auto half = fs::eval::toe_sliding(m);
    REQUIRE(half.ok());
    CHECK(half->contact_frames == 59 + 29);
}

TEST_CASE("toe sliding refuses malformed motions", "[eval][sliding]") {
    CHECK_FALSE(fs::eval::toe_sliding(eval_test::statue(1, 0.0)).ok());
    fs::CanonicalMotion m = eval_test::statue(10, 0.0);
    m.positions.pop_back();
    CHECK_FALSE(fs::eval::toe_sliding(m).ok());
    m = eval_test::statue(10, 0.0);
    m.fps = 0;
    CHECK_FALSE(fs::eval::toe_sliding(m).ok());
}

TEST_CASE("the foot lock brings a skating walk's sliding figure to at most the content's own", "[eval][sliding]") {
    // The lock (core/style/foot_lock.h) plants what this figure counts as contacts
    // (core/rig/foot_contact.h): shins and feet of real walks wobbled by 3 cm at 2.5 Hz
    // (~0.5 m/s of skating) and sunk 2 cm, as a generated motion gets them wrong.
    for (const char* name : {"dataset-2_walk_normal_001.bvh", "dataset-2_walk_elderly_001.bvh", "dataset-2_walk_exhausted_001.bvh"}) {
        INFO(name);
        auto clip = fs::read_bvh(std::string(FLOWSTYLE_SOURCE_DIR) + "/assets/clips/" + name);
        REQUIRE(clip.ok());
        auto content = fs::to_canonical(*clip);
        REQUIRE(content.ok());
        fs::CanonicalMotion gen = *content;
        for (int f = 0; f < gen.num_frames; ++f) {
            const double t = f / gen.fps;
            const Eigen::Vector3d d(0.03 * std::sin(2 * M_PI * 2.5 * t), -0.02, 0.03 * std::cos(2 * M_PI * 2.5 * t));
            for (int j : {fs::kLowerLegL, fs::kFootL, fs::kToesL, fs::kLowerLegR, fs::kFootR, fs::kToesR})
                gen.positions[static_cast<size_t>(f) * fs::kCanonicalJoints + j] += d;
        }
        auto floor = fs::style::foot_floor(*content);
        REQUIRE(floor.ok());
        auto locked = fs::style::lock_feet(gen, *floor);
        REQUIRE(locked.ok());
        const auto before = fs::eval::toe_sliding(gen), after = fs::eval::toe_sliding(locked->motion),
                   own = fs::eval::toe_sliding(*content);
        REQUIRE((before.ok() && after.ok() && own.ok()));
        std::printf("foot lock %s: toe contact sliding %.3f m/s -> %.3f m/s (content's own %.3f)\n", name, before->sliding,
                    after->sliding, own->sliding);
        CHECK(after->sliding < 0.5 * before->sliding);
        CHECK(after->sliding <= own->sliding);
    }
}
