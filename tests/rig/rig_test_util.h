// Shared helpers of the rig tests (and the style tests' rig exports): fixture and sample
// clip paths, loading, canonical motion, mapping lookups.
#pragma once

#include "core/motion/bvh.h"
#include "core/rig/canonical_motion.h"
#include "core/rig/joint_mapping.h"

#include <catch2/catch.hpp>

#include <filesystem>
#include <string>

namespace rigtest {

inline std::string fixture(const std::string& name) { return std::string(FLOWSTYLE_TEST_DATA) + "/rigs/" + name; }
inline std::string sample_clip(const std::string& name) { return std::string(FLOWSTYLE_SOURCE_DIR) + "/assets/clips/" + name; }   // the bundled clips
inline std::string shared_data() { return std::string(FLOWSTYLE_SHARED_DIR) + "/data"; }
inline bool have_shared_data() { return std::filesystem::is_directory(shared_data() + "/bandai"); }

inline fs::Clip load(const std::string& path) {
    auto clip = fs::read_bvh(path);
    INFO(path << ": " << (clip ? std::string("ok") : clip.error().str()));
    REQUIRE(clip.ok());
    return std::move(clip).value();
}

inline fs::CanonicalMotion canonical(const fs::Clip& clip) {
    auto c = fs::to_canonical(clip);
    INFO(clip.source << ": " << (c ? std::string("ok") : c.error().str()));
    REQUIRE(c.ok());
    return std::move(c).value();
}

// Written and read back, as a user's tool would see the file.
inline fs::Clip reread(const fs::Clip& clip) {
    auto c = fs::parse_bvh(fs::format_bvh(clip.skeleton, clip.motion), "written.bvh");
    REQUIRE(c.ok());
    return std::move(c).value();
}

// Every rig fixture of tests/data/rigs (make_fixtures.py writes them).
inline constexpr const char* kFixtureRigs[] = {
    "cmu31_120fps.bvh",     "mixamo_fingers.bvh",       "hik_4spine_inches_24fps.bvh", "blender_zup_metres_60fps.bvh",
    "kinect_one_spine.bvh", "ue4_mannequin_cm.bvh",     "max_biped_spaces_inches.bvh", "rokoko_4spine_60fps.bvh",
    "daz_genesis8_twist.bvh", "poser_classic_zxy.bvh",  "ue5_manny_ik_bones.bvh",      "character_creator_neck_twist.bvh",
    "xsens_mvn_vertebrae_60fps.bvh", "rigify_def_24fps.bvh"};

// Source joint name mapped to a canonical joint, "" when missing.
inline std::string mapped(const fs::Skeleton& sk, const fs::JointMapping& m, int canonical) {
    const int j = m.source[static_cast<size_t>(canonical)];
    return j < 0 ? std::string() : sk.joints[static_cast<size_t>(j)].name;
}

inline std::string first_bandai() {
    std::string best;
    for (const auto& e : std::filesystem::recursive_directory_iterator(shared_data() + "/bandai"))
        if (e.path().extension() == ".bvh" && (best.empty() || e.path().string() < best)) best = e.path().string();
    return best;
}

}  // namespace rigtest
