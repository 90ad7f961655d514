// libFuzzer target for the BVH reader (and, on what it accepts, the writer and FK).
//
// Properties checked on every input: parse_bvh never crashes, hangs or leaks (ASan/UBSan
// catch the rest); a refused input has a message and a line; an accepted clip is
// consistent (parents first, channel layout, values = frames x channels) and survives
// format_bvh -> parse_bvh exactly. Small limits keep each run fast.
#include "core/motion/bvh.h"
#include "core/motion/forward_kinematics.h"

#include <cstdint>
#include <cstdlib>
#include <cstdio>

namespace {

void check(bool ok, const char* what) {
    if (!ok) {
        std::fprintf(stderr, "bvh_fuzz: property violated: %s\n", what);
        std::abort();
    }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    fs::BvhLimits limits;
    limits.max_joints = 500;
    limits.max_depth = 200;
    limits.max_frames = 100000;
    limits.max_values = 1000000;
    std::string_view text(reinterpret_cast<const char*>(data), size);
    auto clip = fs::parse_bvh(text, "fuzz.bvh", limits);
    if (!clip.ok()) {
        check(!clip.error().message.empty(), "an error has a message");
        check(clip.error().line >= 1 && clip.error().column >= 1, "an error has a line and column");
        return 0;
    }
    const fs::Skeleton& sk = clip->skeleton;
    const fs::Motion& m = clip->motion;
    check(!sk.joints.empty(), "an accepted file has joints");
    int channels = 0;
    for (size_t i = 0; i < sk.joints.size(); ++i) {
        const fs::Joint& j = sk.joints[i];
        check(j.parent < static_cast<int>(i), "parents come first");
        check(j.first_channel == channels, "channels are laid out in file order");
        check(j.channels.size() <= 6, "at most 6 channels");
        check(!j.is_end_site || j.channels.empty(), "End Sites have no channels");
        channels += static_cast<int>(j.channels.size());
    }
    check(channels == sk.num_channels && m.num_channels == channels, "channel counts agree");
    check(m.values.size() == static_cast<size_t>(m.num_frames) * static_cast<size_t>(channels), "values = frames x channels");
    check(m.frame_time > 0, "frame time is positive");

    auto again = fs::parse_bvh(fs::format_bvh(sk, m), "again.bvh", limits);
    check(again.ok(), "written text reads back");
    check(again->skeleton.joints.size() == sk.joints.size(), "round trip keeps the joints");
    for (size_t i = 0; i < sk.joints.size(); ++i) {
        const auto& a = sk.joints[i];
        const auto& b = again->skeleton.joints[i];
        check(a.name == b.name && a.parent == b.parent && a.channels == b.channels && a.offset == b.offset &&
                  a.is_end_site == b.is_end_site,
              "round trip keeps each joint");
    }
    check(again->motion.values == m.values && again->motion.frame_time == m.frame_time, "round trip keeps the values");

    if (m.num_frames > 0) {
        fs::WorldPose pose;
        fs::forward_kinematics(sk, m.frame(0), pose);
        check(pose.positions.size() == sk.joints.size(), "FK gives every joint");
    }
    return 0;
}
