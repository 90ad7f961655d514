#include "style_util.h"

#include "core/motion/forward_kinematics.h"
#include "core/style/canonical_export.h"

#include <filesystem>

#include <unistd.h>

using namespace style_test;

namespace {

// Read the file text back, FK it, and compare every canonical joint (by name) with the
// input positions; returns the max error in millimetres.
double roundtrip_error_mm(const fs::CanonicalMotion& m, const fs::Clip& exported, const fs::UnitsAxes& units) {
    const std::string text = fs::format_bvh(exported.skeleton, exported.motion);
    auto back = fs::parse_bvh(text, "export.bvh");
    REQUIRE(back.ok());
    REQUIRE(back->motion.num_frames == m.num_frames);
    const auto world = fs::forward_kinematics_positions(back->skeleton, back->motion);
    const int nj = static_cast<int>(back->skeleton.joints.size());
    double err = 0;
    for (int j = 0; j < fs::kCanonicalJoints; ++j) {
        const int k = back->skeleton.find(fs::kCanonicalJointNames[j]);
        REQUIRE(k >= 0);
        for (int f = 0; f < m.num_frames; ++f) {
            const Eigen::Vector3d p = units.to_metres_y_up(world[static_cast<size_t>(f) * nj + k]);
            err = std::max(err, (p - m.at(f, j)).norm());
        }
    }
    return err * 1000.0;
}

}  // namespace

TEST_CASE("export of a real clip's canonical motion FKs back to its positions", "[export]") {
    const fs::CanonicalMotion m = load_canonical("dataset-2_walk_normal_001.bvh");
    const fs::style::ExportOptions opt = fs::style::export_options_for(m, false);
    auto clip = fs::style::export_canonical(m, m, opt);
    REQUIRE(clip.ok());
    CHECK(clip->skeleton.num_channels == 6 + 20 * 3);
    CHECK(clip->motion.fps() == Approx(30.0));
    const double err = roundtrip_error_mm(m, *clip, opt.units);
    INFO("max FK error " << err << " mm");
    CHECK(err < 1.0);
    // Rest pose is T-pose-ish: arms out sideways, legs down (file is Y up here).
    const auto& sk = clip->skeleton;
    CHECK(sk.joints[static_cast<size_t>(sk.find("LowerArm_L"))].offset.x() > 0);
    CHECK(sk.joints[static_cast<size_t>(sk.find("LowerArm_R"))].offset.x() < 0);
    CHECK(sk.joints[static_cast<size_t>(sk.find("LowerLeg_L"))].offset.y() < 0);
}

TEST_CASE("export restores another rig's units and up axis", "[export]") {
    const fs::CanonicalMotion m = load_canonical("dataset-2_walk_elderly_001.bvh");
    fs::style::ExportOptions opt;
    opt.units = fs::make_units_axes(fs::UpAxis::Z, +1, 0.0254);   // Z up, inches
    auto clip = fs::style::export_canonical(m, m, opt);
    REQUIRE(clip.ok());
    const double err = roundtrip_error_mm(m, *clip, opt.units);
    INFO("max FK error " << err << " mm");
    CHECK(err < 1.0);
    // Z up: the spine's rest offset points along +Z in the file, in inches.
    const auto& chest = clip->skeleton.joints[static_cast<size_t>(clip->skeleton.find("Chest"))];
    CHECK(chest.offset.z() > 2.0);
    CHECK(std::abs(chest.offset.y()) < 1e-9);
}

TEST_CASE("export of motion with other bone lengths keeps directions and writes a readable file", "[export]") {
    Fixture fx = make_fixture();
    const fs::CanonicalMotion style = load_canonical("dataset-2_walk_exhausted_001.bvh");
    auto r = fs::style::transfer_style(fx.model, fx.stats, style, fx.clip);
    REQUIRE(r.ok());
    const std::string dir = (std::filesystem::temp_directory_path() / ("fs_style_export_" + std::to_string(::getpid()))).string();
    std::filesystem::create_directories(dir);
    const std::string path = dir + "/out.bvh";
    fs::style::ExportOptions opt = fs::style::export_options_for(fx.clip, true);
    opt.target_fps = 60.0;
    REQUIRE(fs::style::write_canonical_bvh(path, r->motion, fx.clip, opt).ok());
    auto back = fs::read_bvh(path);
    REQUIRE(back.ok());
    CHECK(back->motion.fps() == Approx(60.0).epsilon(1e-3));
    CHECK(std::abs(back->motion.num_frames - (2 * fx.clip.num_frames - 1)) <= 1);
    auto canon = fs::to_canonical(*back);
    REQUIRE(canon.ok());
    CHECK(canon->mapping.complete());
    // Back at 30 fps the hips track the synthesized motion's hips (lengths do not matter
    // for the root).
    REQUIRE(canon->num_frames >= r->motion.num_frames - 1);
    double err = 0;
    for (int f = 0; f + 1 < r->motion.num_frames; ++f)
        err = std::max(err, (canon->at(f, fs::kHips) - r->motion.at(f, fs::kHips)).norm());
    CHECK(err < 2e-3);
    std::filesystem::remove_all(dir);

    CHECK_FALSE(fs::style::write_canonical_bvh(dir + "/no/such/dir/x.bvh", r->motion, fx.clip, opt).ok());
    fs::CanonicalMotion empty;
    CHECK_FALSE(fs::style::export_canonical(empty, fx.clip, opt).ok());
}
