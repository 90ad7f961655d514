// Valid files as real exporters write them: tests/data/bvh/*.bvh, each pinned down value by value.
#include "core/motion/bvh.h"

#include <catch2/catch.hpp>

#include <charconv>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <random>

using fs::ChannelType;

namespace {

fs::Clip load(const std::string& name) {
    auto c = fs::read_bvh(std::string(FLOWSTYLE_TEST_DATA) + "/bvh/" + name);
    INFO(name << ": " << (c.ok() ? std::string() : c.error().str()));
    REQUIRE(c.ok());
    return std::move(c).value();
}

}  // namespace

TEST_CASE("read: BOM, CRLF and tabs", "[motion][bvh]") {
    fs::Clip c = load("bom_crlf_tabs.bvh");
    const auto& sk = c.skeleton;
    REQUIRE(sk.joints.size() == 3);
    CHECK(sk.joints[0].name == "Hips");   // no BOM, no '\r'
    CHECK(sk.joints[1].name == "Spine");
    CHECK(sk.joints[2].name == "Spine_End");
    CHECK(sk.joints[2].is_end_site);
    CHECK(sk.joints[2].parent == 1);
    CHECK(sk.joints[1].parent == 0);
    CHECK(sk.joints[0].parent == -1);
    CHECK(sk.num_channels == 9);
    CHECK(sk.joints[0].channels ==
          std::vector<ChannelType>{ChannelType::Xposition, ChannelType::Yposition, ChannelType::Zposition,
                                   ChannelType::Zrotation, ChannelType::Xrotation, ChannelType::Yrotation});
    CHECK(sk.joints[1].first_channel == 6);
    CHECK(sk.joints[1].offset == Eigen::Vector3d(0, 10, 0));
    CHECK(sk.joints[2].offset == Eigen::Vector3d(0, 5, 0));
    CHECK(c.motion.num_frames == 2);
    CHECK(c.motion.num_channels == 9);
    CHECK(c.motion.frame_time == 0.0333333);
    CHECK(c.motion.fps() == Approx(30.0).epsilon(1e-5));
    CHECK(c.motion.values == std::vector<double>{1, 2, 3, 0, 0, 0, 90, 0, 0, -1.5, 2.5, -3.5, 10, 20, 30, 0, 0, 0});
    CHECK(c.warnings.empty());
    CHECK(sk.find("Spine") == 1);
    CHECK(sk.find("spine") == -1);
    CHECK(sk.children(0) == std::vector<int>{1});
    CHECK(sk.children(1) == std::vector<int>{2});
    CHECK(sk.children(2).empty());
    CHECK(sk.num_joints_without_end_sites() == 2);
}

TEST_CASE("read: exponents, '+', names with spaces, no trailing newline", "[motion][bvh]") {
    fs::Clip c = load("exponents_no_newline.bvh");
    const auto& sk = c.skeleton;
    REQUIRE(sk.joints.size() == 3);
    CHECK(sk.joints[0].offset == Eigen::Vector3d(10, -0.25, 3));
    CHECK(sk.joints[1].name == "left arm");
    CHECK(sk.joints[1].offset == Eigen::Vector3d(10, 0, 0));
    CHECK(sk.joints[2].name == "left arm_End");
    CHECK(sk.joints[2].offset == Eigen::Vector3d(0, 0, 0.5));
    CHECK(c.motion.frame_time == 8.3333333e-3);
    REQUIRE(c.motion.num_frames == 3);
    CHECK(c.motion.values == std::vector<double>{1e-3, 2e2, -3.25e1, 4.5, 0.5, -0.0, 0.25, 0.0, 5, 6, 7, -8});
    CHECK(std::signbit(c.motion.values[5]));
}

TEST_CASE("read: 0-channel joints, 3-channel root, position channels on a non-root joint, any order", "[motion][bvh]") {
    fs::Clip c = load("channels_mix.bvh");
    const auto& sk = c.skeleton;
    REQUIRE(sk.joints.size() == 6);
    CHECK(sk.num_channels == 13);
    CHECK(sk.joints[0].channels == std::vector<ChannelType>{ChannelType::Xrotation, ChannelType::Yrotation, ChannelType::Zrotation});
    CHECK(sk.joints[1].channels.empty());
    CHECK(sk.joints[1].first_channel == 3);
    CHECK(sk.joints[2].channels == std::vector<ChannelType>{ChannelType::Yposition, ChannelType::Yrotation, ChannelType::Zrotation,
                                                            ChannelType::Xrotation});
    CHECK(sk.joints[2].first_channel == 3);
    CHECK(sk.joints[3].name == "NoChannelsLine");
    CHECK(sk.joints[3].channels.empty());
    CHECK_FALSE(sk.joints[3].is_end_site);
    CHECK(sk.joints[4].first_channel == 7);
    CHECK(sk.joints[4].channels.size() == 6);
    CHECK(sk.joints[5].name == "Tip_End");
    CHECK(sk.num_joints_without_end_sites() == 5);
    CHECK(c.motion.frame(1)[3] == -7);
    CHECK(c.motion.frame(1)[12] == 3.5);
}

TEST_CASE("read: several roots", "[motion][bvh]") {
    fs::Clip c = load("two_roots.bvh");
    REQUIRE(c.skeleton.joints.size() == 3);
    CHECK(c.skeleton.joints[0].parent == -1);
    CHECK(c.skeleton.joints[1].parent == 0);
    CHECK(c.skeleton.joints[2].name == "B");
    CHECK(c.skeleton.joints[2].parent == -1);
    CHECK(c.skeleton.joints[2].first_channel == 3);
    CHECK(c.motion.values == std::vector<double>{1, 2, 3, 45});
}

TEST_CASE("read: data that ends short loads the full frames with a warning", "[motion][bvh]") {
    fs::Clip c = load("short_data.bvh");
    CHECK(c.motion.num_frames == 3);
    CHECK(c.motion.values == std::vector<double>{0, 0, 0, 1, 1, 1, 2, 2, 2});
    REQUIRE(c.warnings.size() == 1);
    CHECK(c.warnings[0].find("Frames: says 5 but the data ends after 3 full frames and a partial frame of 2 of 3 values "
                             "(dropped); read 3 frames") != std::string::npos);
}

TEST_CASE("read: zero frames", "[motion][bvh]") {
    fs::Clip c = load("zero_frames.bvh");
    CHECK(c.motion.num_frames == 0);
    CHECK(c.motion.values.empty());
    CHECK(c.warnings.empty());
}

TEST_CASE("read: keywords and channel names are case-insensitive, braces need no spaces", "[motion][bvh]") {
    auto c = fs::parse_bvh("hierarchy\nroot R{\noffset 0 0 0\nchannels 1 xrotation\nend site{offset 1 0 0}}\nmotion\nframes: 1\nframe time: 0.5\n45\n",
                           "lower.bvh");
    REQUIRE(c.ok());
    CHECK(c->skeleton.joints.size() == 2);
    CHECK(c->skeleton.joints[0].name == "R");
    CHECK(c->skeleton.joints[0].channels == std::vector<ChannelType>{ChannelType::Xrotation});
    CHECK(c->motion.values == std::vector<double>{45});
}

TEST_CASE("read: a missing file names the path", "[motion][bvh]") {
    auto c = fs::read_bvh("/nonexistent/dir/walk.bvh");
    REQUIRE_FALSE(c.ok());
    CHECK(c.error().file == "/nonexistent/dir/walk.bvh");
    CHECK(c.error().message.find("cannot open") != std::string::npos);
}

TEST_CASE("read: channel_name and channel helpers", "[motion][skeleton]") {
    CHECK(std::string(fs::channel_name(ChannelType::Xposition)) == "Xposition");
    CHECK(std::string(fs::channel_name(ChannelType::Zrotation)) == "Zrotation");
    CHECK(fs::is_position(ChannelType::Zposition));
    CHECK_FALSE(fs::is_position(ChannelType::Xrotation));
    CHECK(fs::channel_axis(ChannelType::Yrotation) == 1);
}

TEST_CASE("read: real Bandai and CMU clips", "[motion][bvh][data]") {
    namespace stdfs = std::filesystem;
    const std::string data = std::string(FLOWSTYLE_SHARED_DIR) + "/data";
    const std::string bandai = data + "/bandai/dataset-2/dataset-2_walk_active_024.bvh";
    const std::string cmu = data + "/foreign/cmu21-60fps/walk.bvh";
    if (!stdfs::exists(bandai) || !stdfs::exists(cmu)) {
        WARN("skipped: " << data << " is absent");
        return;
    }
    auto b = fs::read_bvh(bandai);
    REQUIRE(b.ok());
    CHECK(b->skeleton.num_joints_without_end_sites() == 22);
    CHECK(b->skeleton.joints[0].name == "joint_Root");
    CHECK(b->skeleton.find("Hips") == 1);
    CHECK(b->skeleton.num_channels == 22 * 6);
    CHECK(b->motion.fps() == Approx(30.0).epsilon(1e-4));
    CHECK(b->motion.num_frames > 10);
    CHECK(b->warnings.empty());
    auto c = fs::read_bvh(cmu);
    REQUIRE(c.ok());
    CHECK(c->skeleton.num_joints_without_end_sites() == 21);
    CHECK(c->motion.fps() == Approx(60.0).epsilon(1e-4));
    CHECK(c->warnings.empty());
}

TEST_CASE("read: MOTION values are bit-identical to std::from_chars for every number form", "[motion][bvh]") {
    // The reader's fast decimal path must agree with from_chars to the last bit.
    std::mt19937_64 rng(12345);
    std::vector<std::string> tokens;
    const char* fixed[] = {"0", "-0", "0.0", "-0.000000", "1", "-1", ".5", "5.", "-.25", "123456789012345", "1234567890123456",
                           "0.123456789012345", "0.1234567890123456", "99999999999999999999", "1e5", "1E-5", "-2.5e+3",
                           "4.9406564584124654e-324", "1.7976931348623157e308", "000123.4500", "0.30000000000000004",
                           "+7.25", "-435.668000", "88.702500"};
    for (const char* f : fixed) tokens.push_back(f);
    for (int i = 0; i < 20000; ++i) {
        std::uniform_int_distribution<int> ndig(1, 17), pick(0, 9);
        std::string s = (rng() & 1) ? "-" : "";
        int a = ndig(rng) % 9, b = ndig(rng);
        for (int k = 0; k < a; ++k) s += static_cast<char>('0' + pick(rng));
        if (a == 0 || (rng() & 3)) {
            s += '.';
            for (int k = 0; k < b; ++k) s += static_cast<char>('0' + pick(rng));
        }
        if (s == "-" || s == "-." || s == ".") s += "1";
        tokens.push_back(s);
    }
    std::string text = "HIERARCHY\nROOT R\n{\nOFFSET 0 0 0\nCHANNELS 1 Xposition\n}\nMOTION\nFrames: " +
                       std::to_string(tokens.size()) + "\nFrame Time: 0.1\n";
    for (const auto& t : tokens) text += t + "\n";
    auto c = fs::parse_bvh(text, "numbers.bvh");
    INFO((c.ok() ? std::string() : c.error().str()));
    REQUIRE(c.ok());
    REQUIRE(c->motion.values.size() == tokens.size());
    for (size_t i = 0; i < tokens.size(); ++i) {
        const std::string& t = tokens[i];
        const char* b = t.data() + (t[0] == '+' ? 1 : 0);
        double want = 0;
        auto r = std::from_chars(b, t.data() + t.size(), want);
        REQUIRE(r.ec == std::errc());
        INFO(t);
        double got = c->motion.values[i];
        CHECK(std::memcmp(&got, &want, sizeof got) == 0);
    }
}

TEST_CASE("read: duplicate joint names load with a warning, End Site may say CHANNELS 0", "[motion][bvh]") {
    auto c = fs::parse_bvh(
        "HIERARCHY\nROOT A\n{\nOFFSET 0 0 0\nCHANNELS 0\nJOINT A\n{\nOFFSET 0 1 0\nEnd Site\n{\nOFFSET 0 1 0\nCHANNELS 0\n}\n}\n}\n"
        "MOTION\nFrames: 3\nFrame Time: 0.1\n\n\n\n",
        "dup.bvh");
    REQUIRE(c.ok());
    CHECK(c->skeleton.joints.size() == 3);
    CHECK(c->skeleton.joints[2].name == "A_End");
    CHECK(c->motion.num_frames == 3);
    CHECK(c->motion.num_channels == 0);
    REQUIRE(c->warnings.size() == 1);
    CHECK(c->warnings[0] == "dup.bvh: joint name 'A' appears more than once");
}

TEST_CASE("read: frames not one per line load with a warning when the total count is exact", "[motion][bvh]") {
    const std::string h = "HIERARCHY\nROOT R\n{\nOFFSET 0 0 0\nCHANNELS 3 Xposition Yposition Zposition\n}\nMOTION\nFrames: 2\n";
    auto joined = fs::parse_bvh(h + "Frame Time: 0.0333333 0 1 2\n3 4 5\n", "joined.bvh");
    REQUIRE(joined.ok());
    CHECK(joined->motion.num_frames == 2);
    CHECK(joined->motion.values == std::vector<double>{0, 1, 2, 3, 4, 5});
    REQUIRE(joined->warnings.size() == 1);
    CHECK(joined->warnings[0].find("joined.bvh: MOTION data is not one frame per line (joined.bvh:9:23: expected a line break "
                                   "after Frame Time:") == 0);
    auto wrapped = fs::parse_bvh(h + "Frame Time: 0.0333333\n0 1\n2\n3 4 5", "wrapped.bvh");
    REQUIRE(wrapped.ok());
    CHECK(wrapped->motion.values == std::vector<double>{0, 1, 2, 3, 4, 5});
    CHECK(wrapped->warnings.size() == 1);
    // Wrong totals keep the precise line error.
    auto bad = fs::parse_bvh(h + "Frame Time: 0.0333333\n0 1\n2 3 4 5 6\n", "bad.bvh");
    REQUIRE_FALSE(bad.ok());
    CHECK(bad.error().str() == "bad.bvh:10:4: expected 3 values in frame 1, found 2 on its line");
}
