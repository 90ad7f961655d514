// Retargeting a clip onto another rig: the target's hierarchy and frame time, the source's
// duration and path, and a read back (to_canonical) that gives the source's canonical
// joints again on every complete fixture rig and the CMU-21 rig.
#include "core/motion/bvh.h"
#include "core/motion/resample.h"
#include "core/rig/canonical_motion.h"
#include "core/rig/canonical_skeleton.h"
#include "core/style/retarget.h"
#include "core/style/rig_export.h"

#include "rig/rig_test_util.h"   // fixture and sample paths, loading, canonical motion, re-reading

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

namespace {

using fs::CanonicalMotion;
using fs::Clip;
using rigtest::canonical;
using rigtest::load;

// Largest distance (mm) of any canonical joint of b from a's, frame for frame (the same
// count: the duration survives the trip at another rate). The last frame is left out: at
// 24 fps it lies past the target's last frame, which holds the pose of 9.04 s for 9.07 s.
double max_mm(const CanonicalMotion& a, const CanonicalMotion& b) {
    REQUIRE(a.num_frames == b.num_frames);
    double worst = 0;
    for (size_t i = 0; i + fs::kCanonicalJoints < a.positions.size(); ++i)
        worst = std::max(worst, 1000 * (a.positions[i] - b.positions[i]).norm());
    return worst;
}

}  // namespace

TEST_CASE("retarget: a Bandai walk on every complete rig reads back as itself, frame for frame", "[style][retarget]") {
    const Clip walk = load(rigtest::sample_clip("dataset-2_walk_normal_001.bvh"));
    const CanonicalMotion want = canonical(walk);
    // The rigs that have every canonical joint (no stand-ins) and the CMU-21 one. The 24 fps
    // rig resamples the 30 fps motion twice (there and back), so it keeps less.
    const struct { std::string path; double mm; } rigs[] = {
        {rigtest::fixture("cmu31_120fps.bvh"), 1.0},         {rigtest::fixture("mixamo_fingers.bvh"), 1.0},
        {rigtest::fixture("blender_zup_metres_60fps.bvh"), 1.0}, {rigtest::fixture("ue4_mannequin_cm.bvh"), 1.0},
        {rigtest::fixture("max_biped_spaces_inches.bvh"), 1.0}, {rigtest::fixture("rokoko_4spine_60fps.bvh"), 1.0},
        {rigtest::sample_clip("cmu21_walk.bvh"), 6.0},             {rigtest::fixture("hik_4spine_inches_24fps.bvh"), 25.0}};
    for (const auto& rig : rigs) {
        const Clip target = load(rig.path);
        auto out = fs::style::retarget(walk, target);
        INFO(rig.path << ": " << (out ? std::string("ok") : out.error().str()));
        REQUIRE(out.ok());
        // The target's rig, joint for joint, and its frame time text; the source's duration.
        REQUIRE(out->skeleton.joints.size() == target.skeleton.joints.size());
        for (size_t j = 0; j < target.skeleton.joints.size(); ++j) {
            CHECK(out->skeleton.joints[j].name == target.skeleton.joints[j].name);
            CHECK(out->skeleton.joints[j].offset == target.skeleton.joints[j].offset);
            CHECK(out->skeleton.joints[j].channels == target.skeleton.joints[j].channels);
        }
        CHECK(out->motion.frame_time_text == target.motion.frame_time_text);
        CHECK(out->motion.num_frames == fs::resampled_frames(walk.motion.num_frames, walk.motion.fps(), target.motion.fps()));
        // Read back by a fresh parse, at 30 fps on the canonical body: the source again
        // (path included), to within what the rig's bones and rate allow.
        const CanonicalMotion back = canonical(rigtest::reread(*out));
        const double mm = max_mm(want, back);
        std::printf("retarget onto %-28s %5d frames: read back within %.2f mm of the source\n",
                    rig.path.substr(rig.path.find_last_of('/') + 1).c_str(), out->motion.num_frames, mm);
        CHECK(mm < rig.mm);
    }
}

TEST_CASE("retarget: onto its own rig a clip comes back unchanged", "[style][retarget]") {
    const Clip walk = load(rigtest::sample_clip("dataset-2_walk_elderly_001.bvh"));
    const Clip other = load(rigtest::sample_clip("dataset-2_run_normal_003.bvh"));
    auto out = fs::style::retarget(walk, other);
    REQUIRE(out.ok());
    CHECK(max_mm(canonical(walk), canonical(*out)) < 0.01);
}

TEST_CASE("retarget: a transfer onto another character keeps the joints its export on C's rig holds", "[style][retarget]") {
    // C at 120 and 24 fps, the character (Mixamo) resampled to C's rate, so the two files
    // can be compared frame for frame: the joints of the export onto the character are
    // those of the export onto C's rig (feet planted), not a second resampling of them
    // (through 30 fps that moved them by 6 mm on average, 23 mm at most).
    for (const char* c_name : {"cmu31_120fps.bvh", "hik_4spine_inches_24fps.bvh"}) {
        const Clip content = load(rigtest::fixture(c_name));
        Clip character = load(rigtest::fixture("mixamo_fingers.bvh"));
        character.motion = fs::resample(character.skeleton, character.motion, content.motion.fps());
        const CanonicalMotion gen = canonical(content);
        auto on_c = fs::style::export_transfer_on_rig(gen, content);
        auto onto = fs::style::export_transfer_onto(gen, content, character);
        REQUIRE(on_c.ok());
        INFO(c_name << ": " << (onto ? std::string("ok") : onto.error().str()));
        REQUIRE(onto.ok());
        CHECK(onto->skeleton.joints.size() == character.skeleton.joints.size());
        auto want = fs::style::rig_positions(on_c->clip, gen);
        auto got = fs::style::rig_positions(rigtest::reread(*onto), canonical(character));
        REQUIRE(want.ok());
        REQUIRE(got.ok());
        CHECK(got->num_frames == content.motion.num_frames);
        const double mm = max_mm(*want, *got);
        std::printf("transfer from %-28s onto Mixamo at its rate: %.3f mm from the export on C's rig\n", c_name, mm);
        CHECK(mm < 0.5);
    }
}

TEST_CASE("retarget: bad inputs are errors naming the file", "[style][retarget]") {
    const Clip walk = load(rigtest::sample_clip("dataset-2_walk_normal_001.bvh"));
    Clip empty = load(rigtest::fixture("mixamo_fingers.bvh"));
    empty.motion.num_frames = 0;
    empty.motion.values.clear();
    auto a = fs::style::retarget(walk, empty);
    REQUIRE_FALSE(a.ok());
    CHECK(a.error().file == empty.source);
    CHECK(a.error().message.find("no frames") != std::string::npos);
    // A rig without legs cannot carry a walk.
    auto armless = fs::parse_bvh("HIERARCHY\nROOT Hips\n{\n OFFSET 0 0 0\n CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\n"
                                 " End Site\n {\n  OFFSET 0 10 0\n }\n}\nMOTION\nFrames: 1\nFrame Time: 0.033333\n0 90 0 0 0 0\n",
                                 "stick.bvh");
    REQUIRE(armless.ok());
    auto b = fs::style::retarget(walk, *armless);
    REQUIRE_FALSE(b.ok());
    CHECK(b.error().file == "stick.bvh");
    auto c = fs::style::retarget(*armless, walk);
    REQUIRE_FALSE(c.ok());
    CHECK(c.error().file == "stick.bvh");
}
