// Export on the content's own rig: the file is C's skeleton with C's frame count and
// Frame Time text; a fresh read + FK reproduces the generated motion's mapped joints.
// Round trips (generated = C's own canonical motion) on every fixture rig, the shipped
// Bandai clips and the shared CMU-21 clips.
#include "core/common/rng.h"
#include "core/flow/model_file.h"
#include "core/motion/bvh.h"
#include "core/motion/forward_kinematics.h"
#include "core/motion/resample.h"
#include "core/rig/canonical_motion.h"
#include "core/rig/canonical_skeleton.h"
#include "core/style/rig_export.h"
#include "core/style/style_transfer.h"

#include "rig/rig_test_util.h"   // fixture and sample paths, loading, canonical motion, re-reading

#include <catch2/catch.hpp>

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

namespace {

using rigtest::canonical;
using rigtest::load;
using rigtest::reread;
using fs::CanonicalMotion;
using fs::Clip;
using Eigen::Vector3d;

std::string cmu21_dir() { return std::string(FLOWSTYLE_SHARED_DIR) + "/data/foreign/cmu21-60fps"; }

// A transfer of `style` onto C by the loaded model, as the CLI runs it.
fs::style::StyleResult transfer_onto(const fs::flow::LoadedModel& m, const CanonicalMotion& style, const CanonicalMotion& c) {
    auto r = fs::style::transfer_style(m.model, m.stats, style, c);
    INFO(c.mapping.rig << ": " << (r ? std::string("ok") : r.error().str()));
    REQUIRE(r.ok());
    return std::move(r).value();
}

struct Reproduction {
    double max_mm = 0;         // mapped joints, every frame, vs the generated motion at C's frame times
    double max_mm_on_generated_frames = 0;   // only C frames that fall on a generated (30 fps) frame
    // Mapped bones (nearest mapped canonical ancestor -> joint) vs the generated bone
    // directions: bones of single-bone joints (the limbs, neck), which turn exactly, and
    // bones of the hips and chest, which turn as one rigid piece (the best fit of 3).
    double max_direction_deg = 0;
    double max_branch_deg = 0;
    int worst_branch = -1;          // canonical joint at the end of the worst hips / chest bone
};

// C's frame k falls on a generated frame (not past the last: the export holds the last
// generated pose there while C's own trajectory goes on).
bool on_generated_frame(int k, double fps_c, int generated_frames) {
    const double x = k * 30.0 / fs::nominal_fps(fps_c);
    return std::abs(x - std::round(x)) < 1e-9 && x < generated_frames - 0.5;
}

Reproduction measure(const Clip& file, const CanonicalMotion& generated) {
    auto back = fs::style::rig_positions(file, generated);
    REQUIRE(back.ok());
    const CanonicalMotion want = fs::style::resample_positions(generated, file.motion.num_frames, file.motion.fps());
    Reproduction r;
    const auto& src = generated.mapping.source;
    for (int f = 0; f < file.motion.num_frames; ++f) {
        const bool exact_frame = on_generated_frame(f, file.motion.fps(), generated.num_frames);
        for (int c = 0; c < fs::kCanonicalJoints; ++c) {
            if (src[static_cast<size_t>(c)] < 0) continue;
            const double mm = 1000 * (back->at(f, c) - want.at(f, c)).norm() / generated.leg_scale;
            r.max_mm = std::max(r.max_mm, mm);
            if (exact_frame) r.max_mm_on_generated_frames = std::max(r.max_mm_on_generated_frames, mm);
            int p = fs::kCanonicalParents[static_cast<size_t>(c)];
            while (p >= 0 && src[static_cast<size_t>(p)] < 0) p = fs::kCanonicalParents[static_cast<size_t>(p)];
            if (p < 0) continue;
            const Vector3d a = back->at(f, c) - back->at(f, p), b = want.at(f, c) - want.at(f, p);
            if (a.norm() < 1e-6 || b.norm() < 1e-6) continue;
            const double deg = std::acos(std::clamp(a.normalized().dot(b.normalized()), -1.0, 1.0)) * 180 / 3.14159265358979;
            if (p == fs::kHips || p == fs::kChest) {   // a joint with several bones: the best rigid fit
                if (deg > r.max_branch_deg) r.worst_branch = c;
                r.max_branch_deg = std::max(r.max_branch_deg, deg);
            } else {
                r.max_direction_deg = std::max(r.max_direction_deg, deg);
            }
        }
    }
    return r;
}

void check_same_rig(const Clip& out, const Clip& content) {
    REQUIRE(out.skeleton.joints.size() == content.skeleton.joints.size());
    for (size_t i = 0; i < out.skeleton.joints.size(); ++i) {
        const fs::Joint& a = out.skeleton.joints[i];
        const fs::Joint& b = content.skeleton.joints[i];
        INFO("joint " << b.name);
        CHECK(a.name == b.name);
        CHECK(a.parent == b.parent);
        CHECK(a.offset == b.offset);
        CHECK(a.channels == b.channels);
        CHECK(a.is_end_site == b.is_end_site);
    }
    CHECK(out.motion.num_frames == content.motion.num_frames);
    CHECK(out.motion.frame_time == content.motion.frame_time);
    CHECK(out.motion.frame_time_text == content.motion.frame_time_text);
}

// Every channel of the joints the mapping does not use is C's own, frame for frame, but
// the position channels of a root that carries hips without their own (UE4, 3ds Max).
void check_unmapped_kept(const Clip& out, const Clip& content, const CanonicalMotion& generated) {
    std::vector<bool> mapped(content.skeleton.joints.size(), false);
    for (int s : generated.mapping.source)
        if (s >= 0) mapped[static_cast<size_t>(s)] = true;
    const auto positions = [&](int j) {
        const auto& ch = content.skeleton.joints[static_cast<size_t>(j)].channels;
        return std::any_of(ch.begin(), ch.end(), fs::is_position);
    };
    int mover = generated.mapping.source[fs::kHips];
    while (mover >= 0 && !positions(mover)) mover = content.skeleton.joints[static_cast<size_t>(mover)].parent;
    int kept = 0;
    for (size_t j = 0; j < content.skeleton.joints.size(); ++j) {
        const fs::Joint& jt = content.skeleton.joints[j];
        if (mapped[j]) continue;
        for (int f = 0; f < content.motion.num_frames; ++f)
            for (size_t c = 0; c < jt.channels.size(); ++c) {
                if (static_cast<int>(j) == mover && fs::is_position(jt.channels[c])) continue;
                const size_t col = static_cast<size_t>(jt.first_channel) + c;
                if (out.motion.frame(f)[col] != content.motion.frame(f)[col]) {
                    FAIL_CHECK(jt.name << " channel " << c << " frame " << f << " changed");
                    return;
                }
                ++kept;
            }
    }
    (void)kept;
}

void round_trip(const std::string& path, const char* label) {
    const Clip content = load(path);
    const CanonicalMotion gen = canonical(content);
    auto out = fs::style::export_on_rig(gen, content);
    INFO(path << ": " << (out ? std::string("ok") : out.error().str()));
    REQUIRE(out.ok());
    const Clip file = reread(*out);
    check_same_rig(file, content);
    check_unmapped_kept(file, content, gen);
    const Reproduction r = measure(file, gen);
    // Against C's own motion at every one of its frames: what the 30 fps synthesis rate
    // costs in between (median over frames of the worst mapped joint).
    auto mine = fs::style::rig_positions(file, gen);
    auto own = fs::style::rig_positions(content, gen);
    REQUIRE(mine.ok());
    REQUIRE(own.ok());
    std::vector<double> worst(static_cast<size_t>(content.motion.num_frames), 0.0);
    for (int f = 0; f < content.motion.num_frames; ++f)
        for (int c = 0; c < fs::kCanonicalJoints; ++c)
            if (gen.mapping.source[static_cast<size_t>(c)] >= 0)
                worst[static_cast<size_t>(f)] = std::max(worst[static_cast<size_t>(f)], 1000 * (mine->at(f, c) - own->at(f, c)).norm());
    std::nth_element(worst.begin(), worst.begin() + static_cast<std::ptrdiff_t>(worst.size() / 2), worst.end());
    std::printf("rig export round trip %-28s %4d frames at %6.4g fps: max %.4f mm on generated frames, %.3f mm all frames, "
                "bone directions %.4f deg (hips/chest %.4f); vs C's own motion: median frame %.2f mm\n",
                label, content.motion.num_frames, content.motion.fps(), r.max_mm_on_generated_frames, r.max_mm, r.max_direction_deg,
                r.max_branch_deg, worst[worst.size() / 2]);
    CHECK(r.max_mm_on_generated_frames < 1.0);
    // Between generated frames the targets are interpolated positions (shorter bones);
    // directions still follow them.
    CHECK(r.max_direction_deg < 0.5);
    CHECK(r.max_branch_deg < 0.5);
}

}  // namespace

TEST_CASE("rig export: round trips reproduce the content on every fixture rig", "[style][rig_export]") {
    for (const char* f : rigtest::kFixtureRigs)
        round_trip(rigtest::fixture(f), f);
}

TEST_CASE("rig export: round trips on the Bandai clips keep joint_Root", "[style][rig_export]") {
    for (const char* f : {"dataset-2_walk_elderly_001.bvh", "dataset-2_walk_normal_001.bvh"}) round_trip(rigtest::sample_clip(f), f);
    const Clip content = load(rigtest::sample_clip("dataset-2_walk_normal_001.bvh"));
    const int root = content.skeleton.find("joint_Root");
    REQUIRE(root >= 0);
    auto out = fs::style::export_on_rig(canonical(content), content);
    REQUIRE(out.ok());
    const fs::Joint& jt = out->skeleton.joints[static_cast<size_t>(root)];
    CHECK(jt.parent == -1);
    for (int f = 0; f < content.motion.num_frames; ++f)
        for (size_t c = 0; c < jt.channels.size(); ++c)
            REQUIRE(out->motion.frame(f)[jt.first_channel + c] == content.motion.frame(f)[jt.first_channel + c]);
}

TEST_CASE("rig export: round trips on the shared CMU-21 clips", "[style][rig_export]") {
    if (!std::filesystem::is_directory(cmu21_dir())) {
        WARN("shared data not found at " << cmu21_dir() << ": skipped");
        return;
    }
    std::vector<std::string> files;
    for (const auto& e : std::filesystem::directory_iterator(cmu21_dir()))
        if (e.path().extension() == ".bvh") files.push_back(e.path().string());
    std::sort(files.begin(), files.end());
    REQUIRE(!files.empty());
    for (const auto& f : files) round_trip(f, std::filesystem::path(f).filename().string().c_str());
}

TEST_CASE("rig export: the Frame Time text and frame count are C's at 24, 60 and 120 fps", "[style][rig_export]") {
    for (const char* f : {"cmu31_120fps.bvh", "hik_4spine_inches_24fps.bvh", "blender_zup_metres_60fps.bvh"}) {
        const Clip content = load(rigtest::fixture(f));
        const CanonicalMotion gen = canonical(content);
        auto out = fs::style::export_on_rig(gen, content);
        REQUIRE(out.ok());
        const std::string text = fs::format_bvh(out->skeleton, out->motion);
        INFO(f);
        CHECK(text.find("Frames: " + std::to_string(content.motion.num_frames) + "\n") != std::string::npos);
        CHECK(text.find("Frame Time: " + content.motion.frame_time_text + "\n") != std::string::npos);
        CHECK(gen.num_frames != content.motion.num_frames);   // synthesis ran at another rate
    }
}

TEST_CASE("rig export: bone lengths that differ from C's keep the generated directions", "[style][rig_export]") {
    // The generated motion on a rig with 20% longer bones about the hips: every bone's
    // direction must come back, the positions cannot.
    const Clip content = load(rigtest::fixture("mixamo_fingers.bvh"));
    CanonicalMotion gen = canonical(content);
    for (int f = 0; f < gen.num_frames; ++f) {
        const Vector3d hips = gen.at(f, fs::kHips);
        for (int j = 1; j < fs::kCanonicalJoints; ++j) {
            Vector3d& p = gen.positions[static_cast<size_t>(f) * fs::kCanonicalJoints + j];
            p = hips + 1.2 * (p - hips);
        }
    }
    auto out = fs::style::export_on_rig(gen, content);
    REQUIRE(out.ok());
    const Reproduction r = measure(reread(*out), gen);
    std::printf("rig export, bones 20%% longer than C's: max bone direction error %.4f deg (hips/chest %.4f), position error %.1f mm\n",
                r.max_direction_deg, r.max_branch_deg, r.max_mm);
    CHECK(r.max_direction_deg < 0.5);
    CHECK(r.max_branch_deg < 0.5);
    CHECK(r.max_mm > 10);   // it is C's skeleton, not the generated one
}

TEST_CASE("rig export: the height comes back in C's proportions through leg_scale and floor_offset", "[style][rig_export]") {
    const Clip content = load(rigtest::fixture("cmu31_120fps.bvh"));
    const CanonicalMotion gen = canonical(content);
    REQUIRE(gen.proportions_applied);
    REQUIRE(gen.floor_offset != 0.0);
    // The same motion on a body 1.7 times larger: positions scaled about the raised floor.
    CanonicalMotion scaled = gen;
    scaled.leg_scale = 1.7 * gen.leg_scale;
    for (Vector3d& p : scaled.positions) {
        p.y() -= gen.floor_offset;
        p *= 1.7;
        p.y() += gen.floor_offset;
    }
    auto a = fs::style::export_on_rig(gen, content);
    auto b = fs::style::export_on_rig(scaled, content);
    REQUIRE(a.ok());
    REQUIRE(b.ok());
    REQUIRE(a->motion.values.size() == b->motion.values.size());
    double worst = 0;
    for (size_t i = 0; i < a->motion.values.size(); ++i) worst = std::max(worst, std::abs(a->motion.values[i] - b->motion.values[i]));
    CHECK(worst < 1e-6);
}

TEST_CASE("rig export: a root translation with the generated height and C's trajectory", "[style][rig_export]") {
    const Clip content = load(rigtest::sample_clip("dataset-2_walk_normal_001.bvh"));
    CanonicalMotion gen = canonical(content);
    for (int f = 0; f < gen.num_frames; ++f)
        for (int j = 0; j < fs::kCanonicalJoints; ++j) {
            Vector3d& p = gen.positions[static_cast<size_t>(f) * fs::kCanonicalJoints + j];
            p += Vector3d(0.3, -0.1, 0.2);   // moved aside and crouched 10 cm
        }
    auto out = fs::style::export_on_rig(gen, content);
    REQUIRE(out.ok());
    auto back = fs::style::rig_positions(*out, gen);
    auto orig = fs::style::rig_positions(content, gen);
    REQUIRE(back.ok());
    REQUIRE(orig.ok());
    for (int f = 0; f < content.motion.num_frames; ++f) {
        const Vector3d d = back->at(f, fs::kHips) - orig->at(f, fs::kHips);
        REQUIRE(std::abs(d.x()) < 1e-6);
        REQUIRE(std::abs(d.z()) < 1e-6);
        REQUIRE(std::abs(d.y() + 0.1) < 1e-6);
    }
}

TEST_CASE("rig export: the hips move on rigs whose hips only rotate, by their root's channels", "[style][rig_export]") {
    // UE4's pelvis and 3ds Max's Bip01 Pelvis have no position channels: their root above
    // carries the translation. A generated motion 10 cm lower must come back 10 cm lower.
    for (const char* f : {"ue4_mannequin_cm.bvh", "max_biped_spaces_inches.bvh"}) {
        const Clip content = load(rigtest::fixture(f));
        CanonicalMotion gen = canonical(content);
        for (Vector3d& p : gen.positions) p.y() -= 0.1;
        auto out = fs::style::export_on_rig(gen, content);
        REQUIRE(out.ok());
        const Reproduction r = measure(reread(*out), gen);
        INFO(f << ": max " << r.max_mm_on_generated_frames << " mm");
        CHECK(r.max_mm_on_generated_frames < 1.0);
    }
}

TEST_CASE("rig export: bad inputs are errors naming C's file", "[style][rig_export]") {
    const Clip content = load(rigtest::fixture("cmu31_120fps.bvh"));
    const CanonicalMotion gen = canonical(content);
    const auto fails = [&](const CanonicalMotion& g, const Clip& c, const char* needle) {
        auto out = fs::style::export_on_rig(g, c);
        REQUIRE_FALSE(out.ok());
        INFO(out.error().str());
        CHECK(out.error().file == c.source);
        CHECK(out.error().message.find(needle) != std::string::npos);
    };
    Clip empty = content;
    empty.motion.num_frames = 0;
    empty.motion.values.clear();
    fails(gen, empty, "no frames");
    Clip mismatched = content;
    mismatched.motion.values.pop_back();
    fails(gen, mismatched, "channel count");
    CanonicalMotion g = gen;
    g.positions[5].x() = std::nan("");
    fails(g, content, "non-finite");
    g = gen;
    g.num_frames = 0;
    fails(g, content, "no complete frames");
    g = gen;
    g.leg_scale = 0;
    fails(g, content, "leg scale");
    // A motion mapped on another rig (Mixamo's indices do not fit CMU-31's End Sites/joints).
    const Clip kinect = load(rigtest::fixture("kinect_one_spine.bvh"));
    fails(gen, kinect, "another rig");

    // The writer writes nothing on error.
    const std::string path = (std::filesystem::temp_directory_path() / "fs_rig_export_bad.bvh").string();
    std::filesystem::remove(path);
    auto st = fs::style::write_rig_bvh(path, gen, empty);
    CHECK_FALSE(st.ok());
    CHECK_FALSE(std::filesystem::exists(path));
}

TEST_CASE("rig export: the transfer export plants the feet on C's bones", "[style][rig_export]") {
    const Clip content = load(rigtest::sample_clip("dataset-2_walk_normal_001.bvh"));
    const CanonicalMotion gen = canonical(content);
    auto locked = fs::style::export_transfer_on_rig(gen, content);
    REQUIRE(locked.ok());
    check_same_rig(reread(locked->clip), content);
    CHECK(!locked->contacts.empty());
    auto pos = fs::style::rig_positions(reread(locked->clip), gen);
    REQUIRE(pos.ok());
    int held = 0;
    for (const auto& c : locked->contacts) {
        const int toe = c.side == 0 ? fs::kToesL : fs::kToesR;
        for (int f = c.held_first; f <= c.held_last; ++f, ++held) {
            INFO("contact side " << c.side << " held " << c.held_first << "-" << c.held_last << " frame " << f);
            REQUIRE((pos->at(f, toe) - c.planted).norm() < 0.01);
        }
    }
    CHECK(held > 0);
}

// The floor on C's own body: the lock plants the feet on the model's body, and C's other
// bone proportions move them on the way back; the export raises what ends below C's floor.
TEST_CASE("rig export: the transfer export keeps the feet above C's floor on C's own body", "[style][rig_export]") {
    auto loaded = fs::flow::load_model(std::string(FLOWSTYLE_SOURCE_DIR) + "/assets/models/flowstyle.fsm");
    REQUIRE(loaded.ok());
    const CanonicalMotion style = canonical(load(rigtest::sample_clip("dataset-2_walk_elderly_001.bvh")));
    std::vector<std::string> rigs = {rigtest::fixture("cmu31_120fps.bvh"), rigtest::fixture("mixamo_fingers.bvh"),
                                     rigtest::fixture("hik_4spine_inches_24fps.bvh"), rigtest::fixture("kinect_one_spine.bvh"),
                                     rigtest::fixture("daz_genesis8_twist.bvh")};
    if (std::filesystem::is_directory(cmu21_dir())) rigs.push_back(cmu21_dir() + "/walk.bvh");
    for (const auto& path : rigs) {
        INFO(path);
        const Clip content = load(path);
        const CanonicalMotion ccan = canonical(content);
        const fs::style::StyleResult r = transfer_onto(*loaded, style, ccan);
        auto locked = fs::style::export_transfer_on_rig(r.motion, content);
        REQUIRE(locked.ok());
        const Clip back = reread(locked->clip);
        check_same_rig(back, content);
        // Lowest ankle and toe of a clip on C's rig, metres in C's internal frame.
        const auto lowest = [&](const Clip& c, double& ankle, double& toes) {
            const auto pos = fs::source_joint_positions(c.skeleton, c.motion, ccan.mapping, ccan.units);
            ankle = toes = 1e9;
            for (int f = 0; f < c.motion.num_frames; ++f) {
                const Vector3d* q = pos.data() + static_cast<size_t>(f) * fs::kCanonicalJoints;
                ankle = std::min({ankle, q[fs::kFootL].y(), q[fs::kFootR].y()});
                toes = std::min({toes, q[fs::kToesL].y(), q[fs::kToesR].y()});
            }
        };
        double ankle_c = 0, toes_c = 0, ankle_o = 0, toes_o = 0;
        lowest(content, ankle_c, toes_c);
        lowest(back, ankle_o, toes_o);
        std::printf("transfer export onto %-28s lowest ankle %+.4f m (C %+.4f), toes %+.4f m (C %+.4f)\n",
                    std::filesystem::path(path).filename().string().c_str(), ankle_o, ankle_c, toes_o, toes_c);
        CHECK(ankle_o > ankle_c - 0.001);   // the file's own rounding (6 decimals) aside
        if (ccan.mapping.source[fs::kToesL] >= 0 && ccan.mapping.source[fs::kToesR] >= 0) CHECK(toes_o > toes_c - 0.001);   // stand-in toes are not on C's rig
    }
}

// The reproduction error of real transfers (hidden: `test_style "[measure]"`): the shipped
// model restyles each rig's clip with a Bandai style clip; the file, read back, against the
// generated motion. Positions differ by the bone lengths (the model's are not C's), so the
// bone directions are the measure; the round trips above pin positions.
TEST_CASE("rig export: reproduction of real transfers on every rig, shipped model", "[.][measure][style][rig_export]") {
    const std::string model_path = std::string(FLOWSTYLE_SOURCE_DIR) + "/assets/models/flowstyle.fsm";
    auto loaded = fs::flow::load_model(model_path);
    REQUIRE(loaded.ok());
    const CanonicalMotion style = canonical(load(rigtest::sample_clip("dataset-2_walk_elderly_001.bvh")));
    std::vector<std::string> files = {rigtest::sample_clip("dataset-2_walk_normal_001.bvh"), rigtest::fixture("cmu31_120fps.bvh"),
                                      rigtest::fixture("mixamo_fingers.bvh"), rigtest::fixture("hik_4spine_inches_24fps.bvh"),
                                      rigtest::fixture("blender_zup_metres_60fps.bvh"), rigtest::fixture("kinect_one_spine.bvh")};
    if (std::filesystem::is_directory(cmu21_dir()))
        for (const auto& e : std::filesystem::directory_iterator(cmu21_dir()))
            if (e.path().extension() == ".bvh") files.push_back(e.path().string());
    for (const auto& path : files) {
        const Clip content = load(path);
        const CanonicalMotion ccan = canonical(content);
        const fs::style::StyleResult r = transfer_onto(*loaded, style, ccan);
        auto out = fs::style::export_on_rig(r.motion, content);
        REQUIRE(out.ok());
        const Reproduction rep = measure(reread(*out), r.motion);
        std::printf("rig export of a transfer onto %-30s bone directions: limbs max %.4f deg, hips/chest bones max %.2f deg (%s); "
                    "positions max %.1f mm (bone lengths differ)\n",
                    std::filesystem::path(path).filename().string().c_str(), rep.max_direction_deg, rep.max_branch_deg,
                    rep.worst_branch >= 0 ? fs::kCanonicalJointNames[static_cast<size_t>(rep.worst_branch)] : "-", rep.max_mm);
        CHECK(rep.max_direction_deg < 1.0);
    }
}

// A Bandai walk written on the rig of the clip at `path` and read back through to_canonical.
// C is made long enough for the whole walk by repeating its last frame (only its rig and
// frame rate matter: every mapped joint is overwritten). The walk goes to the export as a
// transfer onto C does: on the model's body, carrying C's rig conventions (carry_rig_of, as
// features_to_motion does).
CanonicalMotion walk_through_rig(const CanonicalMotion& walk, const std::string& path) {
    Clip content = load(path);
    const double fps_c = fs::nominal_fps(content.motion.fps());
    const int want = static_cast<int>(std::floor((walk.num_frames - 1) * fps_c / 30.0)) + 1;
    fs::Motion& m = content.motion;
    while (m.num_frames < want) {
        const std::vector<double> last(m.frame(m.num_frames - 1), m.frame(m.num_frames - 1) + m.num_channels);
        m.values.insert(m.values.end(), last.begin(), last.end());
        ++m.num_frames;
    }
    CanonicalMotion gen = walk;
    fs::carry_rig_of(gen, canonical(content));
    auto out = fs::style::export_on_rig(gen, content);
    REQUIRE(out.ok());
    return canonical(reread(*out));
}

// Mean over frames of joint j's distance from where it was, both taken relative to the hips
// (metres): the rig trip's change to the pose, not to the path.
double mean_pose_change(const CanonicalMotion& back, const CanonicalMotion& walk, int j) {
    const int n = std::min(back.num_frames, walk.num_frames);
    double sum = 0;
    for (int f = 0; f < n; ++f) sum += ((back.at(f, j) - back.at(f, fs::kHips)) - (walk.at(f, j) - walk.at(f, fs::kHips))).norm();
    return sum / std::max(n, 1);
}

TEST_CASE("rig export: a walk written on a rig with its shoulders on the chest (CMU-21) reads back with its neck and head",
          "[style][rig_export]") {
    // That rig's across line runs between the upper arms, which the clavicles move: read as
    // the thorax's whole orientation it moved the neck and head by 12.6 mm and the arms by
    // 11 mm (stop 23); the thorax now keeps the neck's direction and takes only its twist.
    const CanonicalMotion walk = canonical(load(rigtest::sample_clip("dataset-2_walk_normal_001.bvh")));
    const CanonicalMotion back = walk_through_rig(walk, rigtest::sample_clip("cmu21_walk.bvh"));
    REQUIRE(back.mapping.rig == "cmu21");
    for (int j : {fs::kSpine, fs::kChest, fs::kNeck, fs::kHead}) CHECK(mean_pose_change(back, walk, j) < 0.0005);
    for (int j : {fs::kShoulderL, fs::kUpperArmR, fs::kHandL, fs::kHandR}) CHECK(mean_pose_change(back, walk, j) < 0.004);
    for (int j : {fs::kFootL, fs::kToesR}) CHECK(mean_pose_change(back, walk, j) < 0.0005);
}

TEST_CASE("rig export: a walk written on toeless rigs reads back with its toes where they were", "[style][rig_export]") {
    // A toeless foot carries its stand-in toe at an offset fixed by the rig's rest pose; the
    // export turns the foot to put it on the walk's toe. When the offset was set at each
    // clip's frame 0 instead, the read-back toes were 29-35 mm off and the hips 2 cm low.
    const CanonicalMotion walk = canonical(load(rigtest::sample_clip("dataset-2_walk_normal_001.bvh")));
    for (const char* rig : {"poser_classic_zxy.bvh", "kinect_one_spine.bvh"}) {
        INFO(rig);
        const CanonicalMotion back = walk_through_rig(walk, rigtest::fixture(rig));
        REQUIRE(back.mapping.synthesized.size() >= 2);   // Toes_L, Toes_R at least
        for (int j : {fs::kFootL, fs::kFootR, fs::kToesL, fs::kToesR}) CHECK(mean_pose_change(back, walk, j) < 0.001);
        double dy = 0;
        for (int f = 0; f < std::min(back.num_frames, walk.num_frames); ++f) dy += back.at(f, fs::kHips).y() - walk.at(f, fs::kHips).y();
        CHECK(std::abs(dy / std::min(back.num_frames, walk.num_frames)) < 0.002);
    }
}

// Issue 9's question "is the rig path or the motion out of distribution?" (hidden:
// `test_style "[measure]"`): a Bandai walk, written on each foreign rig by export_on_rig and
// read back through to_canonical, scored by the shipped model against the same walk scored
// directly. A rig path that keeps the model's view of the motion scores alike.
TEST_CASE("rig export: a Bandai walk on foreign rigs scores like itself", "[.][measure][style][rig_export]") {
    const std::string model_path = std::string(FLOWSTYLE_SOURCE_DIR) + "/assets/models/flowstyle.fsm";
    auto loaded = fs::flow::load_model(model_path);
    REQUIRE(loaded.ok());
    const CanonicalMotion walk = canonical(load(rigtest::sample_clip("dataset-2_walk_normal_001.bvh")));
    std::vector<std::string> rigs;
    for (const char* f : rigtest::kFixtureRigs) rigs.push_back(rigtest::fixture(f));
    if (std::filesystem::is_directory(cmu21_dir())) rigs.push_back(cmu21_dir() + "/walk.bvh");
    // How much millimetres cost: the same walk with Gaussian noise of sigma mm on every
    // joint's position, scored directly.
    for (double mm : {0.25, 0.5, 1.0, 2.0, 5.0}) {
        CanonicalMotion noisy = walk;
        fs::Rng rng(11);
        for (auto& p : noisy.positions)
            for (int k = 0; k < 3; ++k) p[k] += 0.001 * mm * rng.normal();
        auto nll = fs::style::motion_nll_per_dim(loaded->model, loaded->stats, noisy);
        REQUIRE(nll.ok());
        std::printf("Bandai walk with %.2f mm position noise: NLL %.3f nats/dim\n", mm, *nll);
    }
    for (const auto& path : rigs) {
        const CanonicalMotion back = walk_through_rig(walk, path);
        auto own = fs::style::motion_nll_per_dim(loaded->model, loaded->stats, walk);
        auto there = fs::style::motion_nll_per_dim(loaded->model, loaded->stats, back);
        // The export keeps C's ground path (section 2), so the walk comes back on C's path and
        // with C's controls. Moved back onto the walk's own path, frame by frame, only the
        // rig trip is left.
        CanonicalMotion back_on_path = back;
        const int n = std::min(back.num_frames, walk.num_frames);
        for (int f = 0; f < n; ++f) {
            Eigen::Vector3d d = walk.at(f, fs::kHips) - back.at(f, fs::kHips);
            d.y() = 0;
            for (int j = 0; j < fs::kCanonicalJoints; ++j) back_on_path.positions[static_cast<size_t>(f) * fs::kCanonicalJoints + j] += d;
        }
        auto trip = fs::style::motion_nll_per_dim(loaded->model, loaded->stats, back_on_path);
        REQUIRE((own.ok() && there.ok() && trip.ok()));
        std::printf("Bandai walk on %-28s NLL %.3f nats/dim on C's path, %.3f on its own (itself %.3f), %d frames at 30 fps, leg scale %.3f, floor %+.3f m, foot pitch %.1f deg\n",
                    std::filesystem::path(path).filename().string().c_str(), *there, *trip, *own, back.num_frames, back.leg_scale,
                    back.floor_offset, back.foot_pitch * 180.0 / M_PI);
        CHECK(std::isfinite(*there));
        // Where the motion changed on the way: mean distance per joint (root-relative, mm:
        // the model notices a quarter of a millimetre, above).
        std::string per_joint;
        for (int j = 0; j < fs::kCanonicalJoints; ++j) {
            char buf[64];
            std::snprintf(buf, sizeof buf, " %s %.2f", fs::kCanonicalJointNames[static_cast<size_t>(j)], 1000 * mean_pose_change(back, walk, j));
            per_joint += buf;
        }
        double dy = 0, ground = 0;
        for (int f = 0; f < n; ++f) {
            const Eigen::Vector3d d = back.at(f, fs::kHips) - walk.at(f, fs::kHips);
            dy += d.y();
            ground += std::hypot(d.x(), d.z());
        }
        std::printf("    hips height %+.2f mm, ground path %.1f cm from the walk's; root-relative mm:%s\n", 1000 * dy / n, 100 * ground / n,
                    per_joint.c_str());
    }
}
// A transfer onto a foreign rig is on the model's body; the export must take it back onto
// C's (the transfer's motion carries C's proportion parameters for that): C's floor, C's
// hip height, not the model's raised floor.
TEST_CASE("rig export: a transfer onto a foreign rig comes back on C's body", "[style][rig_export]") {
    auto loaded = fs::flow::load_model(std::string(FLOWSTYLE_SOURCE_DIR) + "/assets/models/flowstyle.fsm");
    REQUIRE(loaded.ok());
    const CanonicalMotion style = canonical(load(rigtest::sample_clip("dataset-2_walk_elderly_001.bvh")));
    for (const char* rig : {"cmu31_120fps.bvh", "mixamo_fingers.bvh", "hik_4spine_inches_24fps.bvh"}) {
        INFO(rig);
        const Clip content = load(rigtest::fixture(rig));
        const CanonicalMotion ccan = canonical(content);
        REQUIRE(ccan.proportions_applied);
        const fs::style::StyleResult r = transfer_onto(*loaded, style, ccan);
        CHECK(r.motion.proportions_applied);
        CHECK(r.motion.leg_scale == ccan.leg_scale);
        CHECK(r.motion.floor_offset == ccan.floor_offset);
        CHECK(r.motion.foot_pitch == ccan.foot_pitch);
        auto out = fs::style::export_on_rig(r.motion, content);
        REQUIRE(out.ok());
        const Clip back = reread(*out);
        // Lowest toes and mean hip height of a clip on C's rig, metres in C's internal frame.
        const auto body = [&](const Clip& c, double& toes, double& hips) {
            const auto pos = fs::source_joint_positions(c.skeleton, c.motion, ccan.mapping, ccan.units);
            toes = 1e9;
            hips = 0;
            const int n = c.motion.num_frames;
            for (int f = 0; f < n; ++f) {
                const Vector3d* q = pos.data() + static_cast<size_t>(f) * fs::kCanonicalJoints;
                toes = std::min({toes, q[fs::kToesL].y(), q[fs::kToesR].y()});
                hips += q[fs::kHips].y() / n;
            }
        };
        double toes_c = 0, hips_c = 0, toes_o = 0, hips_o = 0;
        body(content, toes_c, hips_c);
        body(back, toes_o, hips_o);
        std::printf("transfer onto %-28s lowest toes %+.3f m (C %+.3f), mean hips %.3f m (C %.3f)\n", rig, toes_o, toes_c, hips_o, hips_c);
        CHECK(std::abs(toes_o - toes_c) < 0.03);
        CHECK(std::abs(hips_o - hips_c) < 0.08 * hips_c);
    }
}
