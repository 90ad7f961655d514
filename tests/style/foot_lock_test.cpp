// Foot lock invariants: planted toes stay put (< 1 cm) while in contact, no foot goes
// below the content's floor, legs keep their bone lengths; the IK solve itself.
#include "core/flow/model_file.h"
#include "core/motion/bvh.h"
#include "core/rig/canonical_motion.h"
#include "core/rig/canonical_skeleton.h"
#include "core/style/foot_lock.h"
#include "core/style/rig_export.h"
#include "core/style/style_transfer.h"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

namespace {

using fs::CanonicalMotion;
using Eigen::Vector3d;

CanonicalMotion bandai_walk(const char* name = "dataset-2_walk_normal_001.bvh") {
    auto clip = fs::read_bvh(std::string(FLOWSTYLE_SOURCE_DIR) + "/assets/clips/" + name);
    REQUIRE(clip.ok());
    auto c = fs::to_canonical(*clip);
    REQUIRE(c.ok());
    return std::move(c).value();
}

Vector3d& at(CanonicalMotion& m, int f, int j) { return m.positions[static_cast<size_t>(f) * fs::kCanonicalJoints + j]; }

// What a generated motion does wrong: the shins and feet wobble horizontally (3 cm at
// 2.5 Hz: ~0.5 m/s of sliding) and sink 2 cm.
CanonicalMotion sliding(const CanonicalMotion& m) {
    CanonicalMotion out = m;
    for (int f = 0; f < m.num_frames; ++f) {
        const double t = f / m.fps;
        const Vector3d d(0.03 * std::sin(2 * M_PI * 2.5 * t), -0.02, 0.03 * std::cos(2 * M_PI * 2.5 * t));
        for (int j : {fs::kLowerLegL, fs::kFootL, fs::kToesL, fs::kLowerLegR, fs::kFootR, fs::kToesR}) at(out, f, j) += d;
    }
    return out;
}

constexpr int kToes[2] = {fs::kToesL, fs::kToesR};
constexpr int kFeet[2] = {fs::kFootL, fs::kFootR};

}  // namespace

TEST_CASE("foot lock: two-bone IK keeps the bone lengths, reaches the target and bends to the pole", "[style][foot_lock]") {
    const Vector3d H(0, 1, 0), K(0, 0.55, 0.05), A(0, 0.1, 0);
    Vector3d knee, ankle;
    const Vector3d T(0.1, 0.2, 0.15);
    fs::style::two_bone_ik(H, K, A, T, Vector3d::UnitZ(), knee, ankle);
    CHECK((knee - H).norm() == Approx((K - H).norm()).margin(1e-12));
    CHECK((ankle - knee).norm() == Approx((A - K).norm()).margin(1e-12));
    CHECK((ankle - T).norm() < 1e-9);
    CHECK(knee.z() > 0.05);   // bent forward, like the pose
    // Out of reach: straight towards it.
    fs::style::two_bone_ik(H, K, A, Vector3d(0, -2, 0), Vector3d::UnitZ(), knee, ankle);
    CHECK((ankle - H).norm() == Approx((K - H).norm() + (A - K).norm()).margin(1e-6));
    CHECK(ankle.y() < 0.2);
    // A straight leg bends towards the fallback pole.
    fs::style::two_bone_ik(H, Vector3d(0, 0.55, 0), Vector3d(0, 0.1, 0), Vector3d(0, 0.3, 0), Vector3d::UnitZ(), knee, ankle);
    CHECK(knee.z() > 0.1);
}

TEST_CASE("foot lock: planted toes move less than 1 cm and nothing goes below the floor", "[style][foot_lock]") {
    for (const char* name : {"dataset-2_walk_normal_001.bvh", "dataset-2_walk_elderly_001.bvh", "dataset-2_walk_exhausted_001.bvh"}) {
        INFO(name);
        const CanonicalMotion content = bandai_walk(name);
        const CanonicalMotion gen = sliding(content);
        auto floor = fs::style::foot_floor(content);
        REQUIRE(floor.ok());
        auto locked = fs::style::lock_feet(gen, *floor);
        REQUIRE(locked.ok());
        REQUIRE(locked->contacts.size() >= 4);   // a walk: both feet plant at least twice
        const CanonicalMotion& m = locked->motion;
        int contact_frames = 0, held_frames = 0;
        for (const auto& c : locked->contacts) {
            contact_frames += c.last - c.first + 1;
            for (int f = c.held_first; f <= c.held_last; ++f, ++held_frames) {
                INFO("side " << c.side << " held " << c.held_first << "-" << c.held_last << " at " << f);
                REQUIRE((m.at(f, kToes[c.side]) - c.planted).norm() < 0.01);
            }
        }
        CHECK(held_frames >= 0.8 * contact_frames);   // the leg reaches the point nearly always
        for (int f = 0; f < m.num_frames; ++f)
            for (int s = 0; s < 2; ++s) {
                REQUIRE(m.at(f, kToes[s]).y() >= floor->toe - 1e-9);
                REQUIRE(m.at(f, kFeet[s]).y() >= floor->foot - 1e-9);
                // IK keeps the thigh and shin as they were.
                const int up = s == 0 ? fs::kUpperLegL : fs::kUpperLegR, lo = s == 0 ? fs::kLowerLegL : fs::kLowerLegR;
                REQUIRE((m.at(f, lo) - m.at(f, up)).norm() == Approx((gen.at(f, lo) - gen.at(f, up)).norm()).margin(1e-9));
                REQUIRE((m.at(f, kFeet[s]) - m.at(f, lo)).norm() == Approx((gen.at(f, kFeet[s]) - gen.at(f, lo)).norm()).margin(1e-9));
            }
        // Everything above the legs is untouched.
        for (int f = 0; f < m.num_frames; ++f)
            for (int j = 0; j <= fs::kHandR; ++j) REQUIRE(m.at(f, j) == gen.at(f, j));
        std::printf("foot lock %s: %zu contacts\n", name, locked->contacts.size());
        // (What the lock does to the sliding figure: tests/eval/foot_sliding_test.cpp.)
    }
}

TEST_CASE("foot lock: contacts blend in and out", "[style][foot_lock]") {
    const CanonicalMotion content = bandai_walk();
    const CanonicalMotion gen = sliding(content);
    auto floor = fs::style::foot_floor(content);
    REQUIRE(floor.ok());
    auto locked = fs::style::lock_feet(gen, *floor);
    REQUIRE(locked.ok());
    // No jump larger than the input's own frame-to-frame motion plus the sliding it removes.
    double worst_in = 0, worst_out = 0;
    for (int f = 1; f < gen.num_frames; ++f)
        for (int s = 0; s < 2; ++s) {
            worst_in = std::max(worst_in, (gen.at(f, kToes[s]) - gen.at(f - 1, kToes[s])).norm());
            worst_out = std::max(worst_out, (locked->motion.at(f, kToes[s]) - locked->motion.at(f - 1, kToes[s])).norm());
        }
    CHECK(worst_out < 1.5 * worst_in);
}

TEST_CASE("foot lock: a foot below the floor is raised even out of contact", "[style][foot_lock]") {
    CanonicalMotion m = bandai_walk();
    auto floor = fs::style::foot_floor(m);
    REQUIRE(floor.ok());
    for (int f = 0; f < m.num_frames; ++f)
        for (int j : {fs::kFootL, fs::kToesL}) at(m, f, j).y() -= 0.1;
    fs::style::FootLockOptions o;
    o.contact.height = 0;   // no contacts at all: only the floor acts
    auto locked = fs::style::lock_feet(m, *floor, o);
    REQUIRE(locked.ok());
    for (int f = 0; f < m.num_frames; ++f) {
        CHECK(locked->motion.at(f, fs::kToesL).y() >= floor->toe - 1e-9);
        CHECK(locked->motion.at(f, fs::kFootL).y() >= floor->foot - 1e-9);
    }
}

TEST_CASE("raise_to_floor: feet below the floor come up, the rest is untouched, stand-in toes do not count", "[style][foot_lock]") {
    const CanonicalMotion walk = bandai_walk();
    auto floor = fs::style::foot_floor(walk);
    REQUIRE(floor.ok());
    CanonicalMotion m = walk;
    CHECK(fs::style::raise_to_floor(m, *floor) == 0);   // C on its own floor: nothing moves
    CHECK(m.positions == walk.positions);
    // The left leg 5 cm down in frames 10-19 (the hip-knee-ankle chain at its own lengths).
    for (int f = 10; f < 20; ++f)
        for (int j : {fs::kLowerLegL, fs::kFootL, fs::kToesL}) at(m, f, j).y() -= 0.05;
    const CanonicalMotion lowered = m;
    const int changed = fs::style::raise_to_floor(m, *floor);
    CHECK(changed > 0);
    CHECK(changed <= 10);
    for (int f = 0; f < m.num_frames; ++f) {
        INFO("frame " << f);
        CHECK(m.at(f, fs::kFootL).y() >= floor->foot - 1e-9);
        CHECK(m.at(f, fs::kToesL).y() >= floor->toe - 1e-9);
        const double thigh = (lowered.at(f, fs::kLowerLegL) - lowered.at(f, fs::kUpperLegL)).norm();
        const double shin = (lowered.at(f, fs::kFootL) - lowered.at(f, fs::kLowerLegL)).norm();
        CHECK((m.at(f, fs::kLowerLegL) - m.at(f, fs::kUpperLegL)).norm() == Approx(thigh).margin(1e-9));
        CHECK((m.at(f, fs::kFootL) - m.at(f, fs::kLowerLegL)).norm() == Approx(shin).margin(1e-9));
        for (int j : {fs::kHips, fs::kUpperLegL, fs::kFootR, fs::kToesR, fs::kHead}) CHECK(m.at(f, j) == lowered.at(f, j));
    }
    // A toe the rig does not have: only the ankle's floor holds.
    CanonicalMotion stand_in = walk;
    stand_in.mapping.source[fs::kToesL] = -1;
    for (int f = 0; f < stand_in.num_frames; ++f) at(stand_in, f, fs::kToesL).y() = floor->toe - 0.05;
    const CanonicalMotion before = stand_in;
    CHECK(fs::style::raise_to_floor(stand_in, *floor) == 0);
    CHECK(stand_in.positions == before.positions);
}

TEST_CASE("foot lock: bad inputs are errors", "[style][foot_lock]") {
    const CanonicalMotion m = bandai_walk();
    auto floor = fs::style::foot_floor(m);
    REQUIRE(floor.ok());
    CanonicalMotion empty = m;
    empty.num_frames = 0;
    CHECK_FALSE(fs::style::lock_feet(empty, *floor).ok());
    CHECK_FALSE(fs::style::foot_floor(empty).ok());
    CanonicalMotion nan = m;
    nan.positions[3].y() = std::nan("");
    CHECK_FALSE(fs::style::lock_feet(nan, *floor).ok());
    CanonicalMotion slow = m;
    slow.fps = 0;
    CHECK_FALSE(fs::style::lock_feet(slow, *floor).ok());
    fs::style::FootLockOptions o;
    o.contact.speed = 0;
    CHECK_FALSE(fs::style::lock_feet(m, *floor, o).ok());
    o = {};
    o.blend_seconds = -1;
    CHECK_FALSE(fs::style::lock_feet(m, *floor, o).ok());
    fs::style::FootFloor bad{std::nan(""), 0};
    CHECK_FALSE(fs::style::lock_feet(m, bad).ok());
}

// The measurement of issue 9 (hidden: `test_style "[measure]"`, about a minute): toe
// contact sliding of Bandai locomotion transfers with the shipped model, written on the
// content's rig without and with the foot lock, against the content clips themselves.
// Test set: {walk, run, walk-turn-left, walk-turn-right}_normal_{002, 003} as content,
// each restyled by the six other styles' _004 clip of the same action: 48 transfers.
TEST_CASE("foot lock: toe sliding of 48 Bandai locomotion transfers, shipped model", "[.][measure][style][foot_lock]") {
    const std::string dir = std::string(FLOWSTYLE_SHARED_DIR) + "/data/bandai/dataset-2";
    const std::string model_path = std::string(FLOWSTYLE_SOURCE_DIR) + "/assets/models/flowstyle.fsm";
    if (!std::filesystem::is_directory(dir) || !std::filesystem::exists(model_path)) {
        WARN("shared data or shipped model not found: skipped");
        return;
    }
    auto loaded = fs::flow::load_model(model_path);
    REQUIRE(loaded.ok());
    std::vector<double> out_raw, out_locked, own;   // pooled speeds (m/s), contact frames
    const auto pool = [](const fs::CanonicalMotion& m, const fs::style::FootFloor& fl, std::vector<double>& into) {
        for (int s = 0; s < 2; ++s)
            for (int f = 0; f + 1 < m.num_frames; ++f)
                if (m.at(f, kToes[s]).y() < fl.toe + fs::ContactThresholds{}.height) {
                    const Vector3d d = m.at(f + 1, kToes[s]) - m.at(f, kToes[s]);
                    into.push_back(std::hypot(d.x(), d.z()) * m.fps);
                }
    };
    const auto quantile = [](std::vector<double> v, double q) {
        const size_t k = std::min(v.size() - 1, static_cast<size_t>(q * static_cast<double>(v.size())));
        std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(k), v.end());
        return v[k];
    };
    const auto median = [&](const std::vector<double>& v) { return quantile(v, 0.5); };
    const auto line = [&](const char* what, const std::vector<double>& v) {
        double mean = 0;
        for (double x : v) mean += x;
        std::printf("  %-28s median %.3f  mean %.3f  p75 %.3f  p90 %.3f m/s over %zu contact frames\n", what, median(v),
                    mean / static_cast<double>(v.size()), quantile(v, 0.75), quantile(v, 0.9), v.size());
    };
    int transfers = 0;
    for (const char* action : {"walk", "run", "walk-turn-left", "walk-turn-right"})
        for (const char* take : {"002", "003"}) {
            const std::string cpath = dir + "/dataset-2_" + action + "_normal_" + take + ".bvh";
            auto c = fs::read_bvh(cpath);
            REQUIRE(c.ok());
            auto ccan = fs::to_canonical(*c);
            REQUIRE(ccan.ok());
            auto cpos = fs::style::rig_positions(*c, *ccan);
            REQUIRE(cpos.ok());
            auto floor = fs::style::foot_floor(*cpos);
            REQUIRE(floor.ok());
            pool(*cpos, *floor, own);
            for (const char* style : {"active", "elderly", "exhausted", "feminine", "masculine", "youthful"}) {
                auto s = fs::read_bvh(dir + "/dataset-2_" + action + "_" + style + "_004.bvh");
                REQUIRE(s.ok());
                auto scan = fs::to_canonical(*s);
                REQUIRE(scan.ok());
                auto r = fs::style::transfer_style(loaded->model, loaded->stats, *scan, *ccan);
                REQUIRE(r.ok());
                for (bool lock : {false, true}) {
                    fs::style::RigExportOptions o;
                    o.lock_feet = lock;
                    auto e = fs::style::export_transfer_on_rig(r->motion, *c, o);
                    REQUIRE(e.ok());
                    auto p = fs::style::rig_positions(e->clip, r->motion);
                    REQUIRE(p.ok());
                    pool(*p, *floor, lock ? out_locked : out_raw);
                    if (lock)
                        for (int f = 0; f < p->num_frames; ++f)
                            for (int side = 0; side < 2; ++side) {
                                REQUIRE(p->at(f, kToes[side]).y() >= floor->toe - 1e-6);
                                REQUIRE(p->at(f, kFeet[side]).y() >= floor->foot - 1e-6);
                            }
                }
                ++transfers;
            }
        }
    std::printf("toe contact sliding over %d Bandai locomotion transfers (toe within %.0f cm of the content's floor):\n", transfers,
                100 * fs::ContactThresholds{}.height);
    line("content clips", own);
    line("output, no foot lock", out_raw);
    line("output, foot lock", out_locked);
    CHECK(median(out_locked) <= median(own));
}
