// Up axis from where the head is relative to the feet over a spread of frames; scale from
// bone lengths (pose independent), snapped to the unit that makes a plausible person.
#include "core/rig/units_axes.h"

#include "core/motion/forward_kinematics.h"

#include <algorithm>
#include <cmath>

namespace fs {

namespace {

constexpr double kPi = 3.14159265358979323846;
// Foot-to-head bone path over standing height (Bandai: 134 cm of bones, ~164 cm tall).
constexpr double kPathToHeight = 1.0 / 0.82;
// Snapping aims at the middle of plausible heights (children to tall adults), so a
// 1 m child in cm is not read as inches.
constexpr double kTypicalHeightM = 1.5;

struct Unit { const char* name; double metres; };
// "cmu": the CMU mocap BVH conversions, whose unit is 1/0.45 inch.
constexpr Unit kUnits[] = {{"mm", 0.001}, {"cm", 0.01}, {"inch", 0.0254}, {"cmu", 0.0254 / 0.45}, {"m", 1.0}};

Eigen::Matrix3d rotation_to_y_up(UpAxis up, int sign) {
    const Eigen::Vector3d X = Eigen::Vector3d::UnitX(), Z = Eigen::Vector3d::UnitZ();
    switch (up) {
        case UpAxis::Y: return sign > 0 ? Eigen::Matrix3d::Identity() : Eigen::AngleAxisd(kPi, X).toRotationMatrix();
        case UpAxis::Z: return Eigen::AngleAxisd(sign > 0 ? -kPi / 2 : kPi / 2, X).toRotationMatrix();
        case UpAxis::X: return Eigen::AngleAxisd(sign > 0 ? kPi / 2 : -kPi / 2, Z).toRotationMatrix();
    }
    return Eigen::Matrix3d::Identity();
}

// Joints from a to b through their lowest common ancestor.
std::vector<std::pair<int, int>> bone_path(const Skeleton& sk, int a, int b) {
    auto ancestors = [&](int j) {
        std::vector<int> v;
        for (int x = j; x >= 0; x = sk.joints[static_cast<size_t>(x)].parent) v.push_back(x);
        return v;
    };
    const std::vector<int> pa = ancestors(a), pb = ancestors(b);
    int lca = -1;
    for (int x : pa)
        if (std::find(pb.begin(), pb.end(), x) != pb.end()) { lca = x; break; }
    std::vector<std::pair<int, int>> bones;   // (child, parent)
    if (lca < 0) return bones;
    for (int x : pa) { if (x == lca) break; bones.push_back({x, sk.joints[static_cast<size_t>(x)].parent}); }
    for (int x : pb) { if (x == lca) break; bones.push_back({x, sk.joints[static_cast<size_t>(x)].parent}); }
    return bones;
}

}  // namespace

UnitsAxes make_units_axes(UpAxis up, int up_sign, double metres_per_unit) {
    UnitsAxes u;
    u.up = up;
    u.up_sign = up_sign >= 0 ? 1 : -1;
    u.metres_per_unit = metres_per_unit;
    u.to_internal = rotation_to_y_up(up, u.up_sign);
    u.unit = "custom";
    for (const auto& k : kUnits)
        if (std::abs(metres_per_unit - k.metres) < 1e-12 * k.metres) u.unit = k.name;
    return u;
}

std::string up_axis_name(const UnitsAxes& u) {
    const char* axis = u.up == UpAxis::Y ? "Y" : u.up == UpAxis::Z ? "Z" : "X";
    std::string name = u.up_sign < 0 ? "-" : "";
    name += axis;   // appended, not operator+: GCC 12 raises a false -Wrestrict on the latter
    return name;
}

UnitsAxes detect_units_axes(const Skeleton& sk, const Motion& motion, const JointMapping& m) {
    const auto src = [&](int c) { return m.source[static_cast<size_t>(c)]; };

    // Sample frames across the clip (the rest pose when there are none; Bandai's rest pose
    // is not standing, so frames come first).
    std::vector<std::vector<Eigen::Vector3d>> poses;
    {
        WorldPose pose;
        const int n = motion.num_frames;
        const int samples = std::min(n, 16);
        for (int s = 0; s < samples; ++s) {
            const int f = samples == 1 ? 0 : static_cast<int>(static_cast<long long>(s) * (n - 1) / (samples - 1));
            forward_kinematics(sk, motion.frame(f), pose);
            poses.push_back(pose.positions);
        }
        if (poses.empty()) poses.push_back(rest_positions(sk));
    }

    // Up: average unit direction feet -> head (or hips -> top of the spine).
    int top = -1;
    for (int c : {kHead, kNeck, kChest, kSpine})
        if (top < 0 && src(c) >= 0) top = src(c);
    std::vector<int> feet;
    for (int c : {kFootL, kFootR, kToesL, kToesR})
        if (src(c) >= 0) feet.push_back(src(c));
    if (feet.empty())
        for (int c : {kLowerLegL, kLowerLegR, kHips})
            if (src(c) >= 0) { feet.push_back(src(c)); break; }
    Eigen::Vector3d dir = Eigen::Vector3d::Zero();
    if (top >= 0 && !feet.empty()) {
        for (const auto& p : poses) {
            Eigen::Vector3d low = Eigen::Vector3d::Zero();
            for (int f : feet) low += p[static_cast<size_t>(f)];
            low /= static_cast<double>(feet.size());
            const Eigen::Vector3d d = p[static_cast<size_t>(top)] - low;
            if (d.norm() > 0) dir += d.normalized();
        }
    }
    UpAxis up = UpAxis::Y;
    int sign = 1;
    if (dir.norm() > 0) {
        int axis = 0;
        dir.cwiseAbs().maxCoeff(&axis);
        up = axis == 0 ? UpAxis::X : axis == 1 ? UpAxis::Y : UpAxis::Z;
        sign = dir[axis] >= 0 ? 1 : -1;
    }

    // Height in file units: the foot-to-head bone path, bone lengths from the sampled poses
    // (position channels may replace offsets), median over samples.
    double height_units = 0;
    const int head = top, foot = src(kFootL) >= 0 ? src(kFootL) : src(kFootR);
    if (head >= 0 && foot >= 0) {
        double path = 0;
        for (const auto& [c, p] : bone_path(sk, foot, head)) {
            std::vector<double> len;
            for (const auto& pose : poses) len.push_back((pose[static_cast<size_t>(c)] - pose[static_cast<size_t>(p)]).norm());
            std::nth_element(len.begin(), len.begin() + static_cast<long>(len.size() / 2), len.end());
            path += len[len.size() / 2];
        }
        height_units = path * kPathToHeight;
    }
    if (!(height_units > 0)) {   // no head or feet: the extent along up of the whole figure
        const int axis = up == UpAxis::X ? 0 : up == UpAxis::Y ? 1 : 2;
        for (const auto& p : poses) {
            double lo = 1e300, hi = -1e300;
            for (const auto& x : p) { lo = std::min(lo, x[axis]); hi = std::max(hi, x[axis]); }
            height_units = std::max(height_units, (hi - lo) / 0.9);
        }
    }

    UnitsAxes u = make_units_axes(up, sign, 0.01);
    if (height_units > 0 && std::isfinite(height_units)) {
        const Unit* best = nullptr;
        for (const auto& k : kUnits)
            if (!best || std::abs(std::log(height_units * k.metres / kTypicalHeightM)) <
                             std::abs(std::log(height_units * best->metres / kTypicalHeightM)))
                best = &k;
        const double h = height_units * best->metres;
        if (h >= 0.8 && h <= 2.6) {
            u.metres_per_unit = best->metres;
            u.unit = best->name;
        } else {   // an unusual unit: fit a 1.7 m person
            u.metres_per_unit = 1.7 / height_units;
            u.unit = "custom";
        }
        u.height_m = height_units * u.metres_per_unit;
    }
    return u;
}

}  // namespace fs
