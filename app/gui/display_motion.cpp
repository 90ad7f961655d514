#include "app/gui/display_motion.h"

#include "core/motion/forward_kinematics.h"
#include "core/rig/canonical_skeleton.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <limits>

namespace fs::gui {

namespace {

std::string lower(std::string_view s) {
    std::string out(s);
    for (char& c : out) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    return out;
}

bool has_side_token(const std::string& l, char side) {
    // "_l", ".l", "-l", " l" at the end or followed by a separator; "l_" / "l." at the start.
    const size_t n = l.size();
    for (size_t i = 0; i + 1 < n; ++i) {
        const char a = l[i], b = l[i + 1];
        const bool sep = a == '_' || a == '.' || a == '-' || a == ' ' || a == ':';
        if (sep && b == side && (i + 2 == n || !std::isalpha(static_cast<unsigned char>(l[i + 2])))) return true;
    }
    if (n >= 2 && l[0] == side && (l[1] == '_' || l[1] == '.' || l[1] == '-')) return true;
    return false;
}

void finish(DisplayMotion& d) {
    const size_t n = static_cast<size_t>(d.num_frames);
    d.root_path.resize(n);
    for (int f = 0; f < d.num_frames; ++f) d.root_path[static_cast<size_t>(f)] = d.root_position(f);
    // The centred average from prefix sums (double: long clips, far from the origin) of the
    // frames whose root is finite; a window with none keeps the frame's own root.
    std::vector<glm::dvec2> sum(n + 1, glm::dvec2(0.0));
    std::vector<int> count(n + 1, 0);
    for (size_t f = 0; f < n; ++f) {
        const glm::vec3& r = d.root_path[f];
        const bool ok = std::isfinite(r.x) && std::isfinite(r.z);
        sum[f + 1] = sum[f] + (ok ? glm::dvec2(r.x, r.z) : glm::dvec2(0.0));
        count[f + 1] = count[f] + (ok ? 1 : 0);
    }
    const int half = static_cast<int>(std::lround(DisplayMotion::kFollowHalfWindowS * std::clamp(d.fps, 1.0, 1000.0)));
    d.follow_path.resize(n);
    for (int f = 0; f < d.num_frames; ++f) {
        const int w = std::min({half, f, d.num_frames - 1 - f});
        const size_t a = static_cast<size_t>(f - w), b = static_cast<size_t>(f + w + 1);
        const glm::vec3& r = d.root_path[static_cast<size_t>(f)];
        const int k = count[b] - count[a];
        const glm::dvec2 mean = k > 0 ? (sum[b] - sum[a]) / double(k) : glm::dvec2(r.x, r.z);
        d.follow_path[static_cast<size_t>(f)] = glm::vec3(float(mean.x), r.y, float(mean.y));
    }
    glm::vec3 lo(std::numeric_limits<float>::max()), hi(-std::numeric_limits<float>::max());
    bool any = false;
    for (const glm::vec3& p : d.positions) {
        if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) continue;
        lo = glm::min(lo, p);
        hi = glm::max(hi, p);
        any = true;
    }
    d.bounds_min = any ? lo : glm::vec3(0.0f);
    d.bounds_max = any ? hi : glm::vec3(0.0f);
}

}  // namespace

Side joint_side(std::string_view name) {
    // Drop a namespace prefix ("mixamorig:LeftArm").
    if (const size_t colon = name.rfind(':'); colon != std::string_view::npos) name = name.substr(colon + 1);
    const std::string l = lower(name);
    if (l.find("left") != std::string::npos) return Side::Left;
    if (l.find("right") != std::string::npos) return Side::Right;
    if (has_side_token(l, 'l')) return Side::Left;
    if (has_side_token(l, 'r')) return Side::Right;
    // CMU style: "LHipJoint", "RThumb", "LeftUpLeg" handled above; a capital L/R followed
    // by another capital letter.
    if (name.size() >= 2 && std::isupper(static_cast<unsigned char>(name[1]))) {
        if (name[0] == 'L') return Side::Left;
        if (name[0] == 'R') return Side::Right;
    }
    return Side::Centre;
}

glm::vec3 DisplayMotion::facing(int f) const {
    if (num_frames <= 0) return {0, 0, 1};
    f = std::clamp(f, 0, num_frames - 1);
    if (left_hip >= 0 && right_hip >= 0) {
        const std::span<const glm::vec3> p = frame(f);
        const glm::vec3 left = p[static_cast<size_t>(left_hip)] - p[static_cast<size_t>(right_hip)];
        // Y up, right-handed: forward = left x up.
        const glm::vec3 fwd(-left.z, 0.0f, left.x);
        if (glm::length(fwd) > 1e-4f) return glm::normalize(fwd);
    }
    const glm::vec3 travel = root_position(num_frames - 1) - root_position(0);
    const glm::vec3 flat(travel.x, 0.0f, travel.z);
    if (glm::length(flat) > 0.2f) return glm::normalize(flat);
    return {0, 0, 1};
}

int DisplayMotion::frame_at(double time_s) const {
    if (num_frames <= 0) return 0;
    const double f = std::floor(time_s * fps + 1e-6);
    if (!(f >= 0.0)) return 0;
    return static_cast<int>(std::min<double>(f, num_frames - 1));
}

DisplayMotion display_from_canonical(const CanonicalMotion& motion) {
    DisplayMotion d;
    d.source = DisplayMotion::Source::Canonical;
    d.num_frames = motion.num_frames;
    d.num_joints = kCanonicalJoints;
    d.fps = motion.fps;
    d.root = kHips;
    d.positions.resize(motion.positions.size());
    for (size_t i = 0; i < motion.positions.size(); ++i) {
        const Eigen::Vector3d& p = motion.positions[i];
        d.positions[i] = glm::vec3(static_cast<float>(p.x()), static_cast<float>(p.y()), static_cast<float>(p.z()));
    }
    for (int j = 0; j < kCanonicalJoints; ++j) {
        d.parents.push_back(kCanonicalParents[static_cast<size_t>(j)]);
        d.names.emplace_back(kCanonicalJointNames[static_cast<size_t>(j)]);
        d.sides.push_back(joint_side(kCanonicalJointNames[static_cast<size_t>(j)]));
        d.radii.push_back(0.032f);
    }
    d.left_hip = kUpperLegL;
    d.right_hip = kUpperLegR;
    d.radii[kHead] = 0.085f;
    d.radii[kHips] = 0.045f;
    d.radii[kHandL] = d.radii[kHandR] = 0.036f;
    finish(d);
    return d;
}

DisplayMotion display_from_fk(const Clip& clip, const JointMapping& mapping, const UnitsAxes& units) {
    const Skeleton& sk = clip.skeleton;
    DisplayMotion d;
    d.source = DisplayMotion::Source::RawFk;
    d.num_frames = clip.motion.num_frames;
    d.num_joints = static_cast<int>(sk.joints.size());
    d.fps = clip.motion.fps();
    d.root = mapping.source[kHips] >= 0 ? mapping.source[kHips] : 0;
    d.left_hip = mapping.source[kUpperLegL];
    d.right_hip = mapping.source[kUpperLegR];

    const std::vector<Eigen::Vector3d> world = forward_kinematics_positions(sk, clip.motion);
    d.positions.resize(world.size());
    for (size_t i = 0; i < world.size(); ++i) {
        const Eigen::Vector3d p = units.to_metres_y_up(world[i]);
        d.positions[i] = glm::vec3(static_cast<float>(p.x()), static_cast<float>(p.y()), static_cast<float>(p.z()));
    }
    const int head = mapping.source[kHead];
    for (int j = 0; j < d.num_joints; ++j) {
        const Joint& joint = sk.joints[static_cast<size_t>(j)];
        int parent = joint.parent;
        // A file root that is not the hips (Bandai's joint_Root on the floor) is a
        // reference frame, not a bone: hide it and the stick up to the hips.
        if (parent >= 0 && sk.joints[static_cast<size_t>(parent)].parent < 0 && parent != d.root) parent = -1;
        const bool hidden_root = joint.parent < 0 && j != d.root;
        d.parents.push_back(parent);
        d.names.push_back(joint.name);
        d.sides.push_back(joint_side(joint.name));
        d.radii.push_back(joint.is_end_site || hidden_root ? 0.0f : (j == head ? 0.085f : 0.03f));
    }
    finish(d);
    return d;
}

}  // namespace fs::gui
