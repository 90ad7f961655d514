#include "core/style/rig_export.h"

#include "core/motion/best_rotation.h"
#include "core/motion/bvh.h"
#include "core/motion/forward_kinematics.h"
#include "core/motion/resample.h"
#include "core/rig/canonical_skeleton.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <array>
#include <cmath>

namespace fs::style {
namespace {

using Eigen::Matrix3d;
using Eigen::Quaterniond;
using Eigen::Vector3d;

constexpr double kEps = 1e-9;

// A joint's rotation channels: axes in channel order and their columns; `full` when they
// are three distinct axes (any rotation can be written back).
struct RotationChannels {
    int axis[3] = {0, 0, 0};
    int column[3] = {0, 0, 0};
    bool full = false;
};

RotationChannels rotation_channels(const Joint& jt) {
    RotationChannels r;
    int n = 0;
    bool distinct = true;
    for (size_t c = 0; c < jt.channels.size(); ++c) {
        if (is_position(jt.channels[c])) continue;
        if (n == 3) { distinct = false; break; }
        for (int k = 0; k < n; ++k) distinct = distinct && r.axis[k] != channel_axis(jt.channels[c]);
        r.axis[n] = channel_axis(jt.channels[c]);
        r.column[n] = jt.first_channel + static_cast<int>(c);
        ++n;
    }
    r.full = n == 3 && distinct;
    return r;
}

// The joint's translation from its parent: OFFSET with position channels replacing components.
Vector3d local_translation(const Joint& jt, const double* row) {
    Vector3d t = jt.offset;
    for (size_t c = 0; c < jt.channels.size(); ++c)
        if (is_position(jt.channels[c])) t[channel_axis(jt.channels[c])] = row[jt.first_channel + static_cast<int>(c)];
    return t;
}

// Nearest mapped descendants of j: the first mapped joint on every downward path.
void nearest_mapped(const Skeleton& sk, const std::vector<int>& canon_of, int j, std::vector<int>& out) {
    std::vector<int> stack = sk.children(j);
    while (!stack.empty()) {
        const int c = stack.back();
        stack.pop_back();
        if (canon_of[static_cast<size_t>(c)] >= 0) {
            out.push_back(c);
            continue;
        }
        for (int g : sk.children(c)) stack.push_back(g);
    }
}

Error content_error(const Clip& content, const std::string& what) { return file_error(content.source, what); }

// The 21 canonical joints of a motion on skeleton `sk`, on that rig's own body at the
// motion's own rate (stand-ins placed as to_source_body does), carrying like's mapping,
// units and source frame rate; no proportion parameters (leg_scale 1, not applied). The
// mapping must belong to sk and the motion match it (callers check).
CanonicalMotion on_own_body(const Skeleton& sk, const Motion& mo, const CanonicalMotion& like) {
    CanonicalMotion m;
    m.num_frames = mo.num_frames;
    m.fps = mo.fps();
    m.positions = source_joint_positions(sk, mo, like.mapping, like.units);
    m.mapping = like.mapping;
    m.units = like.units;
    m.source_fps = like.source_fps;
    return m;
}

}  // namespace

CanonicalMotion resample_positions(const CanonicalMotion& motion, int frames, double fps) {
    CanonicalMotion out;
    out.num_frames = std::max(frames, 0);
    out.fps = fps;
    carry_rig_of(out, motion);
    out.positions.assign(static_cast<size_t>(out.num_frames) * kCanonicalJoints, Vector3d::Zero());
    if (motion.num_frames <= 0 || !(fps > 0) || !(motion.fps > 0)) return out;
    const double ratio = nominal_fps(motion.fps) / nominal_fps(fps);   // generated frames per output frame
    const int last = motion.num_frames - 1;
    for (int k = 0; k < out.num_frames; ++k) {
        const double x = std::min(k * ratio, static_cast<double>(last));
        const int f0 = std::clamp(static_cast<int>(std::floor(x)), 0, last);
        const int f1 = std::min(f0 + 1, last);
        const double t = x - f0;
        for (int j = 0; j < kCanonicalJoints; ++j)
            out.positions[static_cast<size_t>(k) * kCanonicalJoints + j] = (1 - t) * motion.at(f0, j) + t * motion.at(f1, j);
    }
    return out;
}

Result<Clip> export_on_rig(const CanonicalMotion& generated, const Clip& content, RootPath root) {
    const Skeleton& sk = content.skeleton;
    const Motion& cm = content.motion;
    const int nj = static_cast<int>(sk.joints.size());
    if (cm.num_frames <= 0) return content_error(content, "the content clip has no frames to export onto");
    if (cm.num_channels != sk.num_channels || cm.values.size() != static_cast<size_t>(cm.num_frames) * sk.num_channels)
        return content_error(content, "the content clip's motion data does not match its skeleton's channel count");
    if (!(cm.frame_time > 0) || !std::isfinite(cm.frame_time)) return content_error(content, "the content clip has no valid frame time");
    const int n = generated.num_frames;
    if (n <= 0 || generated.positions.size() < static_cast<size_t>(n) * kCanonicalJoints)
        return content_error(content, "the motion to export has no complete frames");
    if (!(generated.fps > 0) || !std::isfinite(generated.fps)) return content_error(content, "the motion to export has no valid frame rate");
    if (!(generated.leg_scale > 0) || !std::isfinite(generated.leg_scale))
        return content_error(content, "the motion to export has an invalid leg scale");
    if (!std::isfinite(generated.floor_offset) || !std::isfinite(generated.foot_pitch))
        return content_error(content, "the motion to export has an invalid floor offset or foot pitch");
    for (const Vector3d& p : generated.positions)
        if (!p.allFinite()) return content_error(content, "the motion to export holds non-finite positions");
    const UnitsAxes& units = generated.units;
    if (!(units.metres_per_unit > 0) || !std::isfinite(units.metres_per_unit) || !units.to_internal.allFinite() ||
        !(units.to_internal * units.to_internal.transpose()).isIdentity(1e-6))
        return content_error(content, "the motion to export carries invalid units or axes");

    // The mapping must be one of this skeleton's: every source joint exists and is a joint.
    std::vector<int> canon_of(static_cast<size_t>(nj), -1);
    for (int c = 0; c < kCanonicalJoints; ++c) {
        const int s = generated.mapping.source[static_cast<size_t>(c)];
        if (s < 0) continue;
        if (s >= nj || sk.joints[static_cast<size_t>(s)].is_end_site)
            return content_error(content, "the motion to export was mapped on another rig (its " + std::string(kCanonicalJointNames[c]) +
                                              " is not a joint of this skeleton)");
        canon_of[static_cast<size_t>(s)] = c;
    }
    const int hips = generated.mapping.source[kHips];
    if (hips < 0) return content_error(content, "the motion to export has no Hips joint on this rig");

    // Which joints turn, and towards which mapped descendants.
    std::vector<RotationChannels> rot(static_cast<size_t>(nj));
    std::vector<std::vector<int>> targets(static_cast<size_t>(nj));
    for (int j = 0; j < nj; ++j) {
        rot[static_cast<size_t>(j)] = rotation_channels(sk.joints[static_cast<size_t>(j)]);
        if (canon_of[static_cast<size_t>(j)] >= 0 && rot[static_cast<size_t>(j)].full)
            nearest_mapped(sk, canon_of, j, targets[static_cast<size_t>(j)]);
    }
    // A toeless foot turns its stand-in toe (a fixed offset in its frame, file units) onto
    // the generated toe, so a read-back places the toe where it was generated.
    std::vector<Vector3d> toe_of(static_cast<size_t>(nj), Vector3d::Zero());
    {
        const std::array<Vector3d, 2> off = stand_in_toe_offsets(sk, generated.mapping, units);
        for (auto [foot, s] : {std::pair{kFootL, 0}, std::pair{kFootR, 1}}) {
            const int j = generated.mapping.source[static_cast<size_t>(foot)];
            if (j >= 0 && rot[static_cast<size_t>(j)].full) toe_of[static_cast<size_t>(j)] = off[static_cast<size_t>(s)] / units.metres_per_unit;
        }
    }

    // At C's frame times, then back on C's own body (the inverse of to_canonical's
    // proportion normalisation, against C's own joints at that frame: frame for frame, so
    // nothing of C is resampled and C's frames that fall between generated ones invert exactly too).
    CanonicalMotion g = resample_positions(generated, cm.num_frames, cm.fps());
    if (g.proportions_applied) denormalise_proportions(g, on_own_body(sk, cm, generated), BodyProportions{});
    const Matrix3d At = units.to_internal.transpose();   // internal -> file axes (directions)
    // The joint whose position channels move the hips: the hips, else their nearest
    // ancestor with position channels; none (-1): the hips stay where C has them.
    int mover = hips;
    while (mover >= 0 && std::none_of(sk.joints[static_cast<size_t>(mover)].channels.begin(),
                                      sk.joints[static_cast<size_t>(mover)].channels.end(), is_position))
        mover = sk.joints[static_cast<size_t>(mover)].parent;

    Clip out;
    out.skeleton = sk;
    out.source = content.source;
    Motion& m = out.motion;
    m = cm;   // C's frame time, its text, frame count, and every channel not rewritten below

    WorldPose c_pose;
    std::vector<Quaterniond> W(static_cast<size_t>(nj));
    std::vector<Vector3d> P(static_cast<size_t>(nj));
    std::vector<Vector3d> v, u;
    for (int f = 0; f < cm.num_frames; ++f) {
        const double* crow = cm.frame(f);
        double* row = m.frame(f);
        forward_kinematics(sk, crow, c_pose);
        const auto gen = [&](int c) { return g.at(f, c); };
        // Where the hips go (metres, Y up, C's proportions): the motion's own hips, or C's
        // trajectory at the motion's height.
        const Vector3d c_hips = c_pose.positions[static_cast<size_t>(hips)];
        const Vector3d g_hips = gen(kHips) / g.leg_scale;
        Vector3d h = g_hips;
        if (root == RootPath::kContent) {
            h = units.to_metres_y_up(c_hips);
            h.y() = g_hips.y();
        }
        const Vector3d hips_move = units.from_metres_y_up(h) - c_hips;
        for (int j = 0; j < nj; ++j) {
            const Joint& jt = sk.joints[static_cast<size_t>(j)];
            const int p = jt.parent;
            const Quaterniond Wp = p < 0 ? Quaterniond::Identity() : W[static_cast<size_t>(p)];
            const Vector3d Pp = p < 0 ? Vector3d::Zero() : P[static_cast<size_t>(p)];
            Vector3d t = local_translation(jt, crow);
            if (j == mover) {
                // Shift the joint whose channels carry the hips (the hips, or the rig's
                // root above them: UE4's root, 3ds Max's Bip01) by the hips' move. The
                // joints in between are unmapped and keep C's rotations.
                const Vector3d local = t + Wp.conjugate() * hips_move;
                for (size_t c = 0; c < jt.channels.size(); ++c)
                    if (is_position(jt.channels[c])) {
                        const int axis = channel_axis(jt.channels[c]);
                        row[jt.first_channel + static_cast<int>(c)] = local[axis];
                        t[axis] = local[axis];
                    }
            }
            P[static_cast<size_t>(j)] = Pp + Wp * t;
            const Quaterniond base = (Wp * joint_local_rotation(jt, crow)).normalized();   // C's local on the new parent
            Quaterniond world = base;
            const std::vector<int>& tg = targets[static_cast<size_t>(j)];
            const Vector3d& toe = toe_of[static_cast<size_t>(j)];
            if (!tg.empty() || toe.norm() > kEps) {
                // Bones in j's own frame (C's pose this frame) and their generated directions.
                const Quaterniond Wc_inv = c_pose.rotations[static_cast<size_t>(j)].conjugate();
                const Vector3d gj = gen(canon_of[static_cast<size_t>(j)]);
                v.clear();
                u.clear();
                for (int d : tg) {
                    const Vector3d vd = Wc_inv * (c_pose.positions[static_cast<size_t>(d)] - c_pose.positions[static_cast<size_t>(j)]);
                    const Vector3d dir = At * (gen(canon_of[static_cast<size_t>(d)]) - gj);
                    if (vd.norm() > kEps && dir.norm() > kEps) {
                        v.push_back(vd);
                        u.push_back(dir.normalized() * vd.norm());
                    }
                }
                if (toe.norm() > kEps) {
                    const int foot = canon_of[static_cast<size_t>(j)];
                    const Vector3d dir = At * (gen(foot == kFootL ? kToesL : kToesR) - gj);
                    if (dir.norm() > kEps) {
                        v.push_back(toe);
                        u.push_back(dir.normalized() * toe.norm());
                    }
                }
                Matrix3d R;
                if (v.size() >= 2 && best_rotation(v.data(), u.data(), static_cast<int>(v.size()), R)) {
                    world = Quaterniond(R).normalized();
                } else if (!v.empty()) {
                    // One bone (or collinear ones): swing the longest onto its target.
                    size_t best = 0;
                    for (size_t i = 1; i < v.size(); ++i)
                        if (v[i].norm() > v[best].norm()) best = i;
                    world = (Quaterniond::FromTwoVectors(base * v[best], u[best]) * base).normalized();
                }
                const RotationChannels& rc = rot[static_cast<size_t>(j)];
                const Quaterniond local = (Wp.conjugate() * world).normalized();
                const double ref[3] = {crow[rc.column[0]], crow[rc.column[1]], crow[rc.column[2]]};
                const Vector3d e = euler_degrees_near(local, rc.axis, ref);
                for (int k = 0; k < 3; ++k) row[rc.column[k]] = e[k];
            }
            W[static_cast<size_t>(j)] = world;
        }
    }
    return out;
}

Result<RigExport> export_transfer_on_rig(const CanonicalMotion& generated, const Clip& content, const RigExportOptions& options) {
    auto first = export_on_rig(generated, content);
    if (!first) return first.error();
    RigExport out;
    if (!options.lock_feet) {
        out.clip = std::move(first).value();
        return out;
    }
    auto on_bones = rig_positions(*first, generated);
    if (!on_bones) return on_bones.error();
    auto content_positions = rig_positions(content, generated);
    if (!content_positions) return content_positions.error();
    auto floor = foot_floor(*content_positions);
    if (!floor) return file_error(content.source, floor.error().message);
    auto locked = lock_feet(*on_bones, *floor, options.foot);
    if (!locked) return file_error(content.source, locked.error().message);
    auto clip = export_on_rig(locked->motion, content);
    if (!clip) return clip.error();
    // The floor once more, on C's own body: the lock held it on the model's body, and C's
    // other bone proportions move a foot by up to a few centimetres on the way back (a
    // CMU-21 walk's toes went 2.5 cm below C's lowest). Legs below C's floor are raised on
    // C's bones and exported again; everything else comes back as it is.
    CanonicalMotion out_body = on_own_body(clip->skeleton, clip->motion, generated);
    auto c_floor = foot_floor(on_own_body(content.skeleton, content.motion, generated));
    if (!c_floor) return file_error(content.source, c_floor.error().message);
    if (raise_to_floor(out_body, *c_floor) > 0) {
        clip = export_on_rig(out_body, content);
        if (!clip) return clip.error();
    }
    out.clip = std::move(clip).value();
    out.contacts = std::move(locked->contacts);
    out.floor = *floor;
    return out;
}

Status write_rig_bvh(const std::string& path, const CanonicalMotion& generated, const Clip& content, const RigExportOptions& options) {
    auto clip = export_transfer_on_rig(generated, content, options);
    if (!clip) return clip.error();
    if (Status st = write_bvh(path, clip->clip.skeleton, clip->clip.motion); !st) return in_file(st.error(), path);
    return ok_status();
}

Result<CanonicalMotion> rig_positions(const Clip& clip, const CanonicalMotion& like) {
    const Skeleton& sk = clip.skeleton;
    const Motion& mo = clip.motion;
    if (mo.num_frames <= 0 || mo.num_channels != sk.num_channels ||
        mo.values.size() != static_cast<size_t>(mo.num_frames) * sk.num_channels || !(mo.frame_time > 0))
        return content_error(clip, "the clip has no frames matching its skeleton");
    for (int c = 0; c < kCanonicalJoints; ++c) {
        const int s = like.mapping.source[static_cast<size_t>(c)];
        if (s >= static_cast<int>(sk.joints.size())) return content_error(clip, "the mapping does not belong to this skeleton");
    }
    // C's joints (stand-ins placed as to_source_body does), then onto the model's body as
    // C was: with C's own normalisation parameters, or scaled by leg_scale.
    CanonicalMotion out = on_own_body(sk, mo, like);
    if (like.proportions_applied) {
        apply_proportions(out, BodyProportions{}, like.leg_scale, like.foot_pitch, like.floor_offset);
    } else {
        for (Vector3d& p : out.positions) p *= like.leg_scale;
        out.leg_scale = like.leg_scale;
        out.floor_offset = like.floor_offset;
        out.foot_pitch = like.foot_pitch;
    }
    return out;
}

}  // namespace fs::style
