// Forward kinematics against poses computed by hand.
//
// 90-degree rotations map axes to axes: Rx90 (x,y,z) -> (x,-z,y), Ry90 (x,y,z) -> (z,y,-x),
// Rz90 (x,y,z) -> (-y,x,z). With channels "A B C" the local rotation is RA * RB * RC
// (column vectors: RC acts first).
#include "core/motion/bvh.h"
#include "core/motion/forward_kinematics.h"

#include <catch2/catch.hpp>

#include <cmath>
#include <iterator>
#include <vector>

namespace {

void check_vec(const Eigen::Vector3d& got, const Eigen::Vector3d& want) {
    INFO("got " << got.transpose() << ", want " << want.transpose());
    CHECK((got - want).norm() < 1e-9);
}

fs::Clip parse(const std::string& text) {
    auto c = fs::parse_bvh(text, "fk.bvh");
    INFO((c.ok() ? std::string() : c.error().str()));
    REQUIRE(c.ok());
    return std::move(c).value();
}

}  // namespace

TEST_CASE("fk: 3-joint chain, 90-degree rotations, every rotation order", "[motion][fk]") {
    struct Case {
        const char* order;
        Eigen::Vector3d r_v;    // R_order(90,90,90) * (1,2,3)
        Eigen::Vector3d r_y;    // R_order(90,90,90) * (0,1,0)
    };
    const Case cases[] = {
        {"Zrotation Xrotation Yrotation", {-1, 3, 2}, {0, 0, 1}},
        {"Zrotation Yrotation Xrotation", {3, 2, -1}, {0, 1, 0}},
        {"Xrotation Yrotation Zrotation", {3, -2, 1}, {0, -1, 0}},
        {"Xrotation Zrotation Yrotation", {-2, 1, 3}, {-1, 0, 0}},
        {"Yrotation Xrotation Zrotation", {1, -3, 2}, {0, 0, 1}},
        {"Yrotation Zrotation Xrotation", {2, 1, -3}, {1, 0, 0}},
    };
    for (const Case& k : cases) {
        INFO(k.order);
        // Root at (10,20,30) rotated by R; J1 at offset (1,2,3) rotated by Rz90; its End
        // Site at (1,0,0): J1 + R * Rz90 * (1,0,0) = J1 + R * (0,1,0).
        std::string text = std::string("HIERARCHY\nROOT Root\n{\nOFFSET 0 0 0\nCHANNELS 6 Xposition Yposition Zposition ") + k.order +
                           "\nJOINT J1\n{\nOFFSET 1 2 3\nCHANNELS 3 Xrotation Yrotation Zrotation\nEnd Site\n{\nOFFSET 1 0 0\n}\n}\n}\n"
                           "MOTION\nFrames: 1\nFrame Time: 0.1\n10 20 30 90 90 90 0 0 90\n";
        fs::Clip c = parse(text);
        fs::WorldPose pose;
        fs::forward_kinematics(c.skeleton, c.motion.frame(0), pose);
        REQUIRE(pose.positions.size() == 3);
        REQUIRE(pose.rotations.size() == 3);
        const Eigen::Vector3d root(10, 20, 30);
        check_vec(pose.positions[0], root);
        check_vec(pose.positions[1], root + k.r_v);
        check_vec(pose.positions[2], root + k.r_v + k.r_y);
        check_vec(pose.rotations[0] * Eigen::Vector3d(1, 2, 3), k.r_v);
        // J1's world rotation is R * Rz90: it maps (1,0,0) to R * (0,1,0).
        check_vec(pose.rotations[1] * Eigen::Vector3d(1, 0, 0), k.r_y);
        check_vec(pose.rotations[2] * Eigen::Vector3d(1, 0, 0), k.r_y);   // End Site: no channels of its own
        // joint_local_rotation agrees with the world rotation of a root.
        check_vec(fs::joint_local_rotation(c.skeleton.joints[0], c.motion.frame(0)) * Eigen::Vector3d(1, 2, 3), k.r_v);
    }
}

TEST_CASE("fk: a position channel replaces the offset component, on any joint", "[motion][fk]") {
    fs::Clip c = parse(
        "HIERARCHY\nROOT Root\n{\nOFFSET 100 200 300\nCHANNELS 1 Yposition\n"
        "JOINT Slider\n{\nOFFSET 2 0 0\nCHANNELS 2 Yposition Zrotation\n"
        "End Site\n{\nOFFSET 1 0 0\n}\n}\n}\n"
        "MOTION\nFrames: 2\nFrame Time: 0.1\n5 7 90\n-5 0 0\n");
    fs::WorldPose pose;
    fs::forward_kinematics(c.skeleton, c.motion.frame(0), pose);
    // Root: offset (100,200,300) with Y replaced by 5.
    check_vec(pose.positions[0], {100, 5, 300});
    // Slider: offset (2,0,0) with Y replaced by 7.
    check_vec(pose.positions[1], {102, 12, 300});
    // End Site: Rz90 * (1,0,0) = (0,1,0).
    check_vec(pose.positions[2], {102, 13, 300});
    fs::forward_kinematics(c.skeleton, c.motion.frame(1), pose);
    check_vec(pose.positions[0], {100, -5, 300});
    check_vec(pose.positions[1], {102, -5, 300});
    check_vec(pose.positions[2], {103, -5, 300});
}

TEST_CASE("fk: the channels_mix file, frame 0 by hand and frame 1 against matrices", "[motion][fk]") {
    auto r = fs::read_bvh(std::string(FLOWSTYLE_TEST_DATA) + "/bvh/channels_mix.bvh");
    REQUIRE(r.ok());
    const fs::Clip& c = *r;
    fs::WorldPose pose;
    fs::forward_kinematics(c.skeleton, c.motion.frame(0), pose);
    check_vec(pose.positions[0], {0, 0, 0});
    check_vec(pose.positions[1], {0, 1, 0});
    check_vec(pose.positions[2], {2, 8, 0});         // Yposition 7 replaces offset y
    check_vec(pose.positions[3], {2, 8, 3});
    check_vec(pose.positions[4], {2.25, 8.125, 3.5}); // Tip: all three position channels
    check_vec(pose.positions[5], {2.25, 9.125, 3.5});

    // Frame 1: an independent evaluation with 4x4 matrices.
    auto rot = [](int axis, double deg) {
        Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
        const double a = deg * M_PI / 180.0, co = std::cos(a), s = std::sin(a);
        const int i = (axis + 1) % 3, j = (axis + 2) % 3;
        m(i, i) = co;
        m(i, j) = -s;
        m(j, i) = s;
        m(j, j) = co;
        return m;
    };
    auto trans = [](double x, double y, double z) {
        Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
        m(0, 3) = x;
        m(1, 3) = y;
        m(2, 3) = z;
        return m;
    };
    // Values: Root X10 Y20 Z30 | Slider Ypos -7, Y45 Z-45 X90 | Tip Z30 Y60 X90 Zpos 1.5 Xpos -2.5 Ypos 3.5
    Eigen::Matrix4d root = rot(0, 10) * rot(1, 20) * rot(2, 30);
    Eigen::Matrix4d fixed = root * trans(0, 1, 0);
    Eigen::Matrix4d slider = fixed * trans(2, -7, 0) * rot(1, 45) * rot(2, -45) * rot(0, 90);
    Eigen::Matrix4d nochan = slider * trans(0, 0, 3);
    Eigen::Matrix4d tip = nochan * trans(-2.5, 3.5, 1.5) * rot(2, 30) * rot(1, 60) * rot(0, 90);
    Eigen::Matrix4d end = tip * trans(0, 1, 0);
    fs::forward_kinematics(c.skeleton, c.motion.frame(1), pose);
    const Eigen::Matrix4d* want[] = {&root, &fixed, &slider, &nochan, &tip, &end};
    for (int i = 0; i < 6; ++i) {
        INFO("joint " << i);
        check_vec(pose.positions[static_cast<size_t>(i)], want[i]->block<3, 1>(0, 3));
        Eigen::Matrix3d got = pose.rotations[static_cast<size_t>(i)].toRotationMatrix();
        CHECK((got - want[i]->block<3, 3>(0, 0)).norm() < 1e-9);
    }

    // Every frame at once matches frame by frame, End Sites included.
    auto all = fs::forward_kinematics_positions(c.skeleton, c.motion);
    REQUIRE(all.size() == 2 * 6);
    for (int i = 0; i < 6; ++i) check_vec(all[6 + static_cast<size_t>(i)], pose.positions[static_cast<size_t>(i)]);
    check_vec(all[4], {2.25, 8.125, 3.5});
}

TEST_CASE("fk: several roots are independent", "[motion][fk]") {
    auto r = fs::read_bvh(std::string(FLOWSTYLE_TEST_DATA) + "/bvh/two_roots.bvh");
    REQUIRE(r.ok());
    fs::WorldPose pose;
    fs::forward_kinematics(r->skeleton, r->motion.frame(0), pose);
    check_vec(pose.positions[0], {1, 2, 3});
    check_vec(pose.positions[1], {1, 3, 3});
    check_vec(pose.positions[2], {5, 0, 0});
    check_vec(pose.rotations[2] * Eigen::Vector3d(0, 1, 0), {0, std::sqrt(0.5), std::sqrt(0.5)});
}

TEST_CASE("fk: the rest pose is the sum of the OFFSETs, whatever the frames hold", "[motion][fk]") {
    // Two roots, a branch and an End Site; frame 0 rotates and moves everything, which the
    // rest pose ignores.
    fs::Clip c = parse(
        "HIERARCHY\nROOT Root\n{\nOFFSET 1 2 3\nCHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\n"
        "JOINT A\n{\nOFFSET 0 10 0\nCHANNELS 3 Zrotation Xrotation Yrotation\nEnd Site\n{\nOFFSET 0 0 5\n}\n}\n"
        "JOINT B\n{\nOFFSET 4 0 0\nCHANNELS 3 Zrotation Xrotation Yrotation\nEnd Site\n{\nOFFSET 1 1 1\n}\n}\n}\n"
        "ROOT Other\n{\nOFFSET -7 0 0\nCHANNELS 3 Xposition Yposition Zposition\nEnd Site\n{\nOFFSET 0 -1 0\n}\n}\n"
        "MOTION\nFrames: 1\nFrame Time: 0.1\n50 60 70 30 40 50 10 20 30 40 50 60 9 9 9\n");
    const std::vector<Eigen::Vector3d> rest = fs::rest_positions(c.skeleton);
    REQUIRE(rest.size() == c.skeleton.joints.size());
    const Eigen::Vector3d want[] = {{1, 2, 3}, {1, 12, 3}, {1, 12, 8}, {5, 2, 3}, {6, 3, 4}, {-7, 0, 0}, {-7, -1, 0}};
    REQUIRE(rest.size() == std::size(want));
    for (size_t j = 0; j < rest.size(); ++j) {
        INFO(c.skeleton.joints[j].name);
        check_vec(rest[j], want[j]);
    }
}
