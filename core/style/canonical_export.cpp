#include "core/style/canonical_export.h"

#include "core/motion/bvh.h"
#include "core/motion/resample.h"
#include "core/rig/canonical_skeleton.h"

#include <Eigen/Geometry>

#include <array>
#include <cmath>

namespace fs::style {
namespace {

using Eigen::Matrix3d;
using Eigen::Quaterniond;
using Eigen::Vector3d;

constexpr double kEps = 1e-9;

// Frame of a joint with two reference vectors: columns (X = `across` made orthogonal to
// `up`, Y = `up`, Z = X x Y); identity when degenerate.
Matrix3d two_vector_frame(const Vector3d& up, const Vector3d& across) {
    const double n = up.norm();
    if (!(n > kEps)) return Matrix3d::Identity();
    const Vector3d y = up / n;
    Vector3d x = across - across.dot(y) * y;
    if (!(x.norm() > kEps)) {
        // Hip/shoulder line along the spine: any perpendicular will do.
        x = std::abs(y.x()) < 0.9 ? Vector3d::UnitX() - y.x() * y : Vector3d::UnitZ() - y.z() * y;
    }
    x.normalize();
    Matrix3d b;
    b.col(0) = x;
    b.col(1) = y;
    b.col(2) = x.cross(y);
    return b;
}

struct TwoVectorJoint {
    int joint, primary, left, right;   // frame: up = primary - joint, across = left - right
};
constexpr std::array<TwoVectorJoint, 2> kTwoVector = {{{kHips, kSpine, kUpperLegL, kUpperLegR},
                                                       {kChest, kNeck, kShoulderL, kShoulderR}}};

int two_vector_index(int joint) {
    for (size_t i = 0; i < kTwoVector.size(); ++i)
        if (kTwoVector[i].joint == joint) return static_cast<int>(i);
    return -1;
}

// Rest direction of the bone parent(j) -> j for joints not under a two-vector joint.
Vector3d rest_direction(int j) {
    switch (j) {
    case kChest: case kHead: return Vector3d::UnitY();
    case kUpperArmL: case kLowerArmL: case kHandL: return Vector3d::UnitX();
    case kUpperArmR: case kLowerArmR: case kHandR: return -Vector3d::UnitX();
    case kLowerLegL: case kFootL: case kLowerLegR: case kFootR: return -Vector3d::UnitY();
    case kToesL: case kToesR: return Vector3d::UnitZ();
    default: return Vector3d::UnitY();
    }
}

// The single child of a non-two-vector joint among the 21, or -1 for a leaf.
int only_child(int j) {
    for (int c = 0; c < kCanonicalJoints; ++c)
        if (kCanonicalParents[c] == j) return c;
    return -1;
}

// Rest offsets (metres, internal frame) of the 21 joints from a reference motion.
Result<std::array<Vector3d, kCanonicalJoints>> rest_offsets(const CanonicalMotion& ref) {
    const int n = ref.num_frames;
    if (n <= 0 || ref.positions.size() < static_cast<size_t>(n) * kCanonicalJoints)
        return make_error("the reference motion has no complete frames");
    std::array<Vector3d, kCanonicalJoints> off;
    off.fill(Vector3d::Zero());
    std::array<double, kCanonicalJoints> length{};
    int used = 0;
    for (int f = 0; f < n; ++f) {
        bool finite = true;
        for (int j = 0; j < kCanonicalJoints; ++j) finite = finite && ref.at(f, j).allFinite();
        if (!finite) continue;
        ++used;
        for (int j = 1; j < kCanonicalJoints; ++j) length[j] += (ref.at(f, j) - ref.at(f, kCanonicalParents[j])).norm();
        for (const TwoVectorJoint& t : kTwoVector) {
            const Vector3d o = ref.at(f, t.joint);
            const Matrix3d b = two_vector_frame(ref.at(f, t.primary) - o, ref.at(f, t.left) - ref.at(f, t.right));
            for (int c = 0; c < kCanonicalJoints; ++c)
                if (kCanonicalParents[c] == t.joint) off[c] += b.transpose() * (ref.at(f, c) - o);
        }
    }
    if (used == 0) return make_error("the reference motion has no finite frames");
    for (int j = 1; j < kCanonicalJoints; ++j) {
        if (two_vector_index(kCanonicalParents[j]) >= 0)
            off[j] /= used;
        else
            off[j] = rest_direction(j) * (length[j] / used);
    }
    return off;
}

struct EndSite {
    int parent;
    Vector3d offset;   // metres, internal frame
};
const std::array<EndSite, 5> kEndSites = {{{kHead, Vector3d(0, 0.12, 0)},
                                           {kHandL, Vector3d(0.08, 0, 0)},
                                           {kHandR, Vector3d(-0.08, 0, 0)},
                                           {kToesL, Vector3d(0, 0, 0.05)},
                                           {kToesR, Vector3d(0, 0, 0.05)}}};

Skeleton make_skeleton(const std::array<Vector3d, kCanonicalJoints>& off, const UnitsAxes& units) {
    Skeleton s;
    int column = 0;
    const Matrix3d back = units.to_internal.transpose();
    for (int j = 0; j < kCanonicalJoints; ++j) {
        Joint jt;
        jt.name = kCanonicalJointNames[j];
        jt.parent = kCanonicalParents[j];
        jt.offset = j == kHips ? Vector3d::Zero() : Vector3d(back * off[j] / units.metres_per_unit);
        if (j == kHips) jt.channels = {ChannelType::Xposition, ChannelType::Yposition, ChannelType::Zposition};
        jt.channels.insert(jt.channels.end(), {ChannelType::Zrotation, ChannelType::Xrotation, ChannelType::Yrotation});
        jt.first_channel = column;
        column += static_cast<int>(jt.channels.size());
        s.joints.push_back(std::move(jt));
    }
    for (const EndSite& e : kEndSites) {
        Joint jt;
        jt.name = std::string(kCanonicalJointNames[e.parent]) + "_End";
        jt.parent = e.parent;
        jt.offset = back * e.offset / units.metres_per_unit;
        jt.first_channel = column;
        jt.is_end_site = true;
        s.joints.push_back(std::move(jt));
    }
    s.num_channels = column;
    return s;
}

Status check_units(const UnitsAxes& u) {
    if (!(u.metres_per_unit > 0) || !std::isfinite(u.metres_per_unit)) return make_error("export units: metres per unit must be > 0");
    if (!u.to_internal.allFinite() || !(u.to_internal * u.to_internal.transpose()).isIdentity(1e-6))
        return make_error("export units: the axis transform is not a rotation");
    return ok_status();
}

}  // namespace

Result<Skeleton> canonical_export_skeleton(const CanonicalMotion& reference, const UnitsAxes& units) {
    if (Status st = check_units(units); !st) return st.error();
    auto off = rest_offsets(reference);
    if (!off) return off.error();
    return make_skeleton(*off, units);
}

Result<Clip> export_canonical(const CanonicalMotion& motion, const CanonicalMotion& reference, const ExportOptions& options) {
    const UnitsAxes& units = options.units;
    if (Status st = check_units(units); !st) return st.error();
    const int n = motion.num_frames;
    if (n <= 0 || motion.positions.size() < static_cast<size_t>(n) * kCanonicalJoints)
        return make_error("the motion to export has no complete frames");
    if (!(motion.fps > 0) || !std::isfinite(motion.fps)) return make_error("the motion to export has no valid frame rate");
    for (const Vector3d& p : motion.positions)
        if (!p.allFinite()) return make_error("the motion to export holds non-finite positions");
    auto off = rest_offsets(reference);
    if (!off) return off.error();

    Clip clip;
    clip.skeleton = make_skeleton(*off, units);
    const Skeleton& sk = clip.skeleton;
    Motion& m = clip.motion;
    m.frame_time = 1.0 / motion.fps;
    m.num_frames = n;
    m.num_channels = sk.num_channels;
    m.values.assign(static_cast<size_t>(n) * m.num_channels, 0.0);

    // Rest bases of the two-vector joints, from the rest offsets.
    std::array<Matrix3d, kTwoVector.size()> rest_basis;
    for (size_t i = 0; i < kTwoVector.size(); ++i) {
        const TwoVectorJoint& t = kTwoVector[i];
        rest_basis[i] = two_vector_frame((*off)[t.primary], (*off)[t.left] - (*off)[t.right]);
    }
    const Matrix3d A = units.to_internal, At = A.transpose();
    const int zxy[3] = {2, 0, 1};
    std::array<Quaterniond, kCanonicalJoints> world;
    for (int f = 0; f < n; ++f) {
        for (int j = 0; j < kCanonicalJoints; ++j) {
            const int p = kCanonicalParents[j];
            const Quaterniond parent = p < 0 ? Quaterniond::Identity() : world[p];
            if (const int tv = two_vector_index(j); tv >= 0) {
                const TwoVectorJoint& t = kTwoVector[static_cast<size_t>(tv)];
                const Matrix3d b = two_vector_frame(motion.at(f, t.primary) - motion.at(f, j),
                                                    motion.at(f, t.left) - motion.at(f, t.right));
                world[j] = Quaterniond(Matrix3d(b * rest_basis[static_cast<size_t>(tv)].transpose())).normalized();
            } else if (const int c = only_child(j); c >= 0) {
                const Vector3d from = parent * (*off)[c];
                const Vector3d to = motion.at(f, c) - motion.at(f, j);
                world[j] = (from.norm() > kEps && to.norm() > kEps)
                               ? (Quaterniond::FromTwoVectors(from, to) * parent).normalized()
                               : parent;
            } else {
                world[j] = parent;   // leaf: no child direction to follow
            }
            // Local rotation in the file's axes: conjugate by the axis change.
            const Matrix3d local = At * (parent.conjugate() * world[j]).toRotationMatrix() * A;
            const Vector3d e = quaternion_to_euler_degrees(Quaterniond(local).normalized(), zxy);
            double* row = m.frame(f) + sk.joints[static_cast<size_t>(j)].first_channel;
            if (j == kHips) {
                const Vector3d pos = units.from_metres_y_up(motion.at(f, kHips));
                row[0] = pos.x();
                row[1] = pos.y();
                row[2] = pos.z();
                row += 3;
            }
            for (int k = 0; k < 3; ++k) {
                double v = e[k];
                // Keep each angle within 180 degrees of the previous frame's (no flips in curves).
                if (f > 0) {
                    const double prev = *(row + k - m.num_channels);
                    v += 360.0 * std::round((prev - v) / 360.0);
                }
                row[k] = v;
            }
        }
    }
    if (options.target_fps > 0 && std::abs(options.target_fps - motion.fps) > 1e-6 * options.target_fps)
        clip.motion = resample(clip.skeleton, clip.motion, options.target_fps);
    return clip;
}

Status write_canonical_bvh(const std::string& path, const CanonicalMotion& motion, const CanonicalMotion& reference,
                           const ExportOptions& options) {
    auto clip = export_canonical(motion, reference, options);
    if (!clip) return file_error(path, clip.error().message);
    return write_bvh(path, clip->skeleton, clip->motion);
}

ExportOptions export_options_for(const CanonicalMotion& content, bool restore_fps) {
    ExportOptions o;
    o.units = content.units;
    o.target_fps = restore_fps ? nominal_fps(content.source_fps) : 0.0;
    return o;
}

}  // namespace fs::style
