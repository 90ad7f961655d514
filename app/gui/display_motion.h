// DisplayMotion: what a viewport draws for one clip, every frame precomputed on the
// loader thread so the UI thread only indexes into it.
//
// Positions are world positions in metres, Y up (the internal frame of core/rig), row-major
// (num_frames x num_joints). Two sources:
//   Canonical: to_canonical's 21 joints at 30 fps, the same skeleton for every rig, so
//              style and content clips read side by side.
//   RawFk:     the file's own joints (End Sites included) at the file's frame rate, FK
//              scaled by the detected UnitsAxes; the fallback when the rig does not map.
// Per joint: parent (-1 = no bone), body side for tinting, sphere radius (0 = no sphere).
#pragma once

#include "core/motion/motion.h"
#include "core/rig/canonical_motion.h"

#include <glm/glm.hpp>

#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace fs::gui {

enum class Side : uint8_t { Centre, Left, Right };

// From the joint name: "LeftArm", "Hand_L", "l_hip", "LHipJoint", "mixamorig:LeftHand", ...
Side joint_side(std::string_view name);

struct DisplayMotion {
    enum class Source { Canonical, RawFk };
    Source source = Source::Canonical;
    int num_frames = 0;
    int num_joints = 0;
    double fps = 30.0;
    int root = 0;                          // the hips: what the camera follows
    int left_hip = -1, right_hip = -1;     // for the facing direction; -1 if unknown
    std::vector<glm::vec3> positions;      // num_frames x num_joints, metres, Y up
    std::vector<int> parents;              // num_joints
    std::vector<std::string> names;        // num_joints
    std::vector<Side> sides;               // num_joints
    std::vector<float> radii;              // num_joints, metres
    glm::vec3 bounds_min{0.0f}, bounds_max{0.0f};   // over all frames

    double duration_s() const { return num_frames > 1 ? (num_frames - 1) / fps : 0.0; }
    std::span<const glm::vec3> frame(int f) const {
        return {positions.data() + static_cast<size_t>(f) * num_joints, static_cast<size_t>(num_joints)};
    }
    glm::vec3 root_position(int f) const { return positions[static_cast<size_t>(f) * num_joints + root]; }
    // Root positions of every frame (the trajectory drawn on the floor).
    std::vector<glm::vec3> root_path;
    // What a following camera looks at, per frame: the root's x and z averaged over a
    // window centred on the frame (kFollowHalfWindowS each side, shrunk near the clip's ends
    // so that it stays centred), y the root's. Centred, it does not lag a runner, as easing
    // towards the root did (a run at 4 m/s left the character a metre behind, out of a
    // narrow viewport), and it does not sway with the hips. Metres, Y up.
    std::vector<glm::vec3> follow_path;
    static constexpr double kFollowHalfWindowS = 0.5;
    glm::vec3 follow_point(int f) const {
        return static_cast<size_t>(f) < follow_path.size() ? follow_path[static_cast<size_t>(f)] : root_position(f);
    }
    // Horizontal unit vector the character faces at frame f (from the hip line, else the
    // direction of travel, else +Z).
    glm::vec3 facing(int f) const;
    // Frame shown at a shared timeline time: the clip holds its last frame once it ends.
    int frame_at(double time_s) const;
};

DisplayMotion display_from_canonical(const CanonicalMotion& motion);
DisplayMotion display_from_fk(const Clip& clip, const JointMapping& mapping, const UnitsAxes& units);

}  // namespace fs::gui
