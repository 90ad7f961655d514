// The malformed-input corpus (bvh_malformed_cases.h): every text is refused with exactly
// its expected message, from memory (source name NAME) and from a file (the path).
#include "motion/bvh_malformed_cases.h"
#include "core/common/atomic_file.h"
#include "core/motion/bvh.h"

#include <catch2/catch.hpp>

#include <unistd.h>

#include <filesystem>
#include <string>

TEST_CASE("malformed corpus: every file is refused with its exact expected error", "[motion][bvh][malformed]") {
    namespace stdfs = std::filesystem;
    const stdfs::path dir = stdfs::temp_directory_path() / ("fs_malformed_" + std::to_string(::getpid()));
    stdfs::create_directories(dir);
    int checked = 0;
    for (const malformed::Case& c : malformed::kCases) {
        const std::string name = c.name;
        INFO(name);
        auto clip = fs::parse_bvh(c.text, name);
        REQUIRE_FALSE(clip.ok());
        CHECK(clip.error().str() == c.expected);
        CHECK(clip.error().file == name);
        CHECK(clip.error().line > 0);
        CHECK(clip.error().column > 0);
        // read_bvh names the path it was given.
        const std::string path = (dir / name).string();
        REQUIRE(fs::write_file_atomic(path, c.text).ok());
        auto via_file = fs::read_bvh(path);
        REQUIRE_FALSE(via_file.ok());
        CHECK(via_file.error().file == path);
        CHECK(via_file.error().message == clip.error().message);
        ++checked;
    }
    stdfs::remove_all(dir);
    CHECK(checked >= 40);
}

TEST_CASE("malformed: every truncation of a valid file is a clean error or a clip", "[motion][bvh][malformed]") {
    auto text = fs::read_file(std::string(FLOWSTYLE_TEST_DATA) + "/bvh/channels_mix.bvh");
    REQUIRE(text.ok());
    const std::string& t = *text;
    for (size_t n = 0; n < t.size(); ++n) {
        auto clip = fs::parse_bvh(std::string_view(t).substr(0, n), "cut.bvh");
        if (clip.ok()) {
            // Only cuts inside the MOTION block after the first full frame may load.
            CHECK(clip->motion.num_frames >= 1);
            CHECK(clip->motion.values.size() == static_cast<size_t>(clip->motion.num_frames) * 13);
        } else {
            CHECK(clip.error().line > 0);
            CHECK_FALSE(clip.error().message.empty());
        }
    }
}

TEST_CASE("malformed: deep nesting is refused without recursion", "[motion][bvh][malformed]") {
    auto nested = [](int depth) {
        std::string s = "HIERARCHY\nROOT J0\n{\nOFFSET 0 0 0\nCHANNELS 0\n";
        for (int i = 1; i < depth; ++i) s += "JOINT J" + std::to_string(i) + "\n{\nOFFSET 0 1 0\n";
        for (int i = 1; i < depth; ++i) s += "}\n";
        return s + "}\nMOTION\nFrames: 1\nFrame Time: 0.1\n\n";
    };
    fs::BvhLimits limits;
    limits.max_depth = 1000;
    // 1000 joints nested: 999 open above the deepest, within the limit.
    auto ok = fs::parse_bvh(nested(1000), "deep.bvh", limits);
    REQUIRE(ok.ok());
    CHECK(ok->skeleton.joints.size() == 1000);
    CHECK(ok->skeleton.joints.back().parent == 998);
    auto bad = fs::parse_bvh(nested(1001), "deep.bvh", limits);
    REQUIRE_FALSE(bad.ok());
    CHECK(bad.error().str() == "deep.bvh:3003:1: joints nested deeper than 1000 levels (the reader's limit)");
    // Far beyond any stack: still a clean error.
    auto hostile = fs::parse_bvh(nested(200000), "deep.bvh");
    REQUIRE_FALSE(hostile.ok());
    CHECK(hostile.error().message.find("nested deeper") != std::string::npos);
}

TEST_CASE("malformed: joint, frame and value limits", "[motion][bvh][malformed]") {
    const std::string h =
        "HIERARCHY\nROOT A\n{\nOFFSET 0 0 0\nCHANNELS 6 Xposition Yposition Zposition Xrotation Yrotation Zrotation\n"
        "JOINT B\n{\nOFFSET 0 1 0\nCHANNELS 3 Xrotation Yrotation Zrotation\n}\n}\n";
    fs::BvhLimits limits;
    limits.max_joints = 1;
    auto j = fs::parse_bvh(h + "MOTION\nFrames: 0\nFrame Time: 0.1\n", "lim.bvh", limits);
    REQUIRE_FALSE(j.ok());
    CHECK(j.error().str() == "lim.bvh:6:1: more than 1 joints (the reader's limit)");

    limits = {};
    limits.max_values = 17;
    auto v = fs::parse_bvh(h + "MOTION\nFrames: 2\nFrame Time: 0.1\n", "lim.bvh", limits);
    REQUIRE_FALSE(v.ok());
    CHECK(v.error().str() == "lim.bvh:13:9: Frames: 2 x 9 channels = 18 values exceeds the limit of 17");

    // A huge declared count with little data: the reservation follows the bytes present,
    // so this loads 1 frame (with a warning) instead of allocating 9e7 doubles up front.
    auto big = fs::parse_bvh(h + "MOTION\nFrames: 10000000\nFrame Time: 0.1\n1 2 3 4 5 6 7 8 9\n", "big.bvh");
    REQUIRE(big.ok());
    CHECK(big->motion.num_frames == 1);
    CHECK(big->motion.values.capacity() < 1000);
    REQUIRE(big->warnings.size() == 1);
    CHECK(big->warnings[0] == "big.bvh: Frames: says 10000000 but the data ends after 1 full frames; read 1 frames");
}
