// to_canonical: mapping -> units/axes -> resample the Motion to 30 fps -> FK -> the 21
// canonical joints in metres, Y up; missing optional joints are synthesized.
#include "core/rig/canonical_motion.h"

#include "core/motion/forward_kinematics.h"
#include "core/motion/resample.h"

#include <array>
#include <cmath>
#include <tuple>

namespace fs {

namespace {

// Where each spine-chain joint sits along Hips -> Head in the Bandai rig (bone-length
// fraction); a missing one is placed between its nearest present neighbours by these.
constexpr int kChain[] = {kHips, kSpine, kChest, kNeck, kHead};
constexpr double kChainT[] = {0.0, 0.33, 0.52, 0.86, 1.0};
// A missing Shoulder sits where the Bandai clavicle would put it: behind-inwards of its
// upper arm by the clavicle's mean direction in the thorax frame (x across to the
// character's left, y along Chest -> Neck, z forward; the mean over 5,234 frames of 60
// dataset-2 clips, mirrored for the right side), at the canonical clavicle's length
// scaled by the source's legs. On the line Chest -> UpperArm instead (0.72 of the way,
// Bandai's ratio) the read-back thorax tilted and the rebuilt upper arms rose by 4 cm.
const Eigen::Vector3d kClavicleDirL(0.963, -0.031, -0.268);
constexpr double kShoulderT = 0.72;        // the fallback: Shoulder along Chest -> UpperArm
constexpr double kToeLengthPerLeg = 0.147; // toe joint ahead of the ankle / (hip-to-ankle length)
constexpr double kToeDropPerLeg = 0.06;    // and below it

}  // namespace

std::array<Eigen::Vector3d, 2> stand_in_toe_offsets(const Skeleton& sk, const JointMapping& m, const UnitsAxes& units) {
    std::array<Eigen::Vector3d, 2> out = {Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
    const auto src = [&](int c) { return m.source[static_cast<size_t>(c)]; };
    if (src(kToesL) >= 0 && src(kToesR) >= 0) return out;
    const std::vector<Eigen::Vector3d> rest = rest_positions(sk);   // metres, Y up below
    const auto at = [&](int c) { return units.to_metres_y_up(rest[static_cast<size_t>(src(c))]); };
    for (const int c : {kUpperLegL, kUpperLegR, kLowerLegL, kLowerLegR, kFootL, kFootR})
        if (src(c) < 0) return out;   // callers need a usable mapping (the legs are required)
    const Eigen::Vector3d across = at(kUpperLegL) - at(kUpperLegR);
    Eigen::Vector3d fwd(-across.z(), 0, across.x());   // across x up
    fwd = fwd.norm() > 1e-9 ? fwd.normalized() : Eigen::Vector3d::UnitZ();
    const int toes[2] = {kToesL, kToesR}, feet[2] = {kFootL, kFootR}, uppers[2] = {kUpperLegL, kUpperLegR},
              lowers[2] = {kLowerLegL, kLowerLegR};
    for (int s = 0; s < 2; ++s) {
        if (src(toes[s]) >= 0) continue;
        const double leg = (at(uppers[s]) - at(lowers[s])).norm() + (at(lowers[s]) - at(feet[s])).norm();
        // At rest every joint's world rotation is the identity: the foot's frame is the file's axes.
        out[static_cast<size_t>(s)] = units.to_internal.transpose() * (leg * (kToeLengthPerLeg * fwd - kToeDropPerLeg * Eigen::Vector3d::UnitY()));
    }
    return out;
}

std::vector<Eigen::Vector3d> source_joint_positions(const Skeleton& sk, const Motion& mo, const JointMapping& m, const UnitsAxes& units) {
    std::vector<Eigen::Vector3d> out(static_cast<size_t>(std::max(mo.num_frames, 0)) * kCanonicalJoints, Eigen::Vector3d::Zero());
    const auto src = [&](int c) { return m.source[static_cast<size_t>(c)]; };
    const Eigen::Matrix3d R = units.to_internal;

    // Toes missing: an offset in the foot's own frame, carried by the foot's rotation.
    const std::array<Eigen::Vector3d, 2> toe_local = stand_in_toe_offsets(sk, m, units);
    const BodyProportions canonical;
    WorldPose pose;
    for (int f = 0; f < mo.num_frames; ++f) {
        forward_kinematics(sk, mo.frame(f), pose);
        Eigen::Vector3d* row = out.data() + static_cast<size_t>(f) * kCanonicalJoints;
        for (int c = 0; c < kCanonicalJoints; ++c)
            if (src(c) >= 0) row[c] = units.to_metres_y_up(pose.positions[static_cast<size_t>(src(c))]);

        for (size_t i = 1; i + 1 < std::size(kChain); ++i) {
            if (src(kChain[i]) >= 0) continue;
            Eigen::Matrix3d pelvis;
            if (kChain[i] == kSpine && src(kChest) >= 0 && src(kNeck) >= 0 && (row[kNeck] - row[kChest]).norm() > 1e-9 &&
                frame_of_up(row[kChest] - row[kHips], row[kUpperLegL] - row[kUpperLegR], pelvis)) {
                const Eigen::Vector3d n = pelvis.transpose() * (row[kNeck] - row[kChest]).normalized();
                row[kSpine] = row[kHips] + (row[kChest] - row[kHips]).norm() *
                                               (pelvis * Eigen::Vector3d(kStandInSpineBowAcross * n.x(), kStandInSpineT, kStandInSpineBowForward * n.z()));
                continue;
            }
            size_t lo = i - 1, hi = i + 1;
            while (lo > 0 && src(kChain[lo]) < 0) --lo;
            while (hi + 1 < std::size(kChain) && src(kChain[hi]) < 0) ++hi;
            const double t = (kChainT[i] - kChainT[lo]) / (kChainT[hi] - kChainT[lo]);
            row[kChain[i]] = row[kChain[lo]] + t * (row[kChain[hi]] - row[kChain[lo]]);
        }
        if (src(kShoulderL) < 0 || src(kShoulderR) < 0) {
            // The thorax frame as the proportion rebuild takes it: Chest -> Neck up, across the upper arms.
            Eigen::Matrix3d thorax;
            const bool frame_ok = frame_of_up(row[kNeck] - row[kChest], row[kUpperArmL] - row[kUpperArmR], thorax);
            const double clavicle = canonical.bone_length(kUpperArmL) * leg_length(row) / canonical.leg_length();
            for (auto [sh, ua, side] : {std::tuple{kShoulderL, kUpperArmL, 1.0}, std::tuple{kShoulderR, kUpperArmR, -1.0}}) {
                if (src(sh) >= 0) continue;
                const Eigen::Vector3d d = thorax * Eigen::Vector3d(side * kClavicleDirL.x(), kClavicleDirL.y(), kClavicleDirL.z());
                row[sh] = frame_ok ? Eigen::Vector3d(row[ua] - clavicle * d.normalized())
                                   : Eigen::Vector3d(row[kChest] + kShoulderT * (row[ua] - row[kChest]));
            }
        }

        const int toes[2] = {kToesL, kToesR}, feet[2] = {kFootL, kFootR};
        for (int s = 0; s < 2; ++s) {
            if (src(toes[s]) >= 0) continue;
            const Eigen::Matrix3d foot_rot = R * pose.rotations[static_cast<size_t>(src(feet[s]))].toRotationMatrix();
            row[toes[s]] = row[feet[s]] + foot_rot * toe_local[static_cast<size_t>(s)];
        }
    }
    return out;
}

Result<CanonicalMotion> to_source_body(const Clip& clip, const MappingOverride* override_map) {
    const Skeleton& sk = clip.skeleton;
    auto mapped = map_joints(sk, override_map);
    if (!mapped) return in_file(mapped.error(), clip.source);
    CanonicalMotion out;
    out.mapping = std::move(mapped.value());
    const JointMapping& m = out.mapping;
    if (!m.usable()) {
        std::string names;
        for (const auto& n : m.required_missing) names += (names.empty() ? "" : ", ") + n;
        return file_error(clip.source, "cannot read this rig (" + m.rig + ") as the canonical skeleton: no joint found for " + names +
                                           " (name them in a mapping file: {\"" + m.required_missing.front() + "\": \"<source joint>\"})");
    }
    if (clip.motion.num_frames <= 0) return file_error(clip.source, "the clip has no frames");
    if (clip.motion.num_channels != sk.num_channels ||
        clip.motion.values.size() != static_cast<size_t>(clip.motion.num_frames) * static_cast<size_t>(sk.num_channels))
        return file_error(clip.source, "motion data does not match the skeleton's channel count");

    out.units = detect_units_axes(sk, clip.motion, m);
    out.source_fps = clip.motion.fps();
    const bool same_rate = std::abs(clip.motion.fps() - kCanonicalFps) < 1e-4 * kCanonicalFps;   // "0.0333333" is 30 fps
    const Motion resampled = same_rate ? Motion{} : resample(sk, clip.motion, kCanonicalFps);
    const Motion& mo = same_rate ? clip.motion : resampled;

    out.num_frames = mo.num_frames;
    out.fps = kCanonicalFps;
    out.positions = source_joint_positions(sk, mo, m, out.units);
    return out;
}

Result<CanonicalMotion> to_canonical(const Clip& clip, const MappingOverride* override_map, const BodyProportions* body) {
    auto out = to_source_body(clip, override_map);
    if (!out) return out;
    normalise_proportions(*out, body ? *body : BodyProportions{}, !out->mapping.synthesized.empty());
    return out;
}

void carry_rig_of(CanonicalMotion& m, const CanonicalMotion& like) {
    m.mapping = like.mapping;
    m.units = like.units;
    m.source_fps = like.source_fps;
    m.leg_scale = like.leg_scale;
    m.floor_offset = like.floor_offset;
    m.foot_pitch = like.foot_pitch;
    m.proportions_applied = like.proportions_applied;
}

CanonicalMotion mirror_left_right(const CanonicalMotion& m) {
    // The _L and _R joints sit at the same offsets in kCanonicalJoint (5..8 / 9..12 arms,
    // 13..16 / 17..20 legs).
    static_assert(kShoulderR - kShoulderL == 4 && kUpperLegR - kUpperLegL == 4 && kToesR == kCanonicalJoints - 1);
    auto twin = [](int j) {
        if (j >= kShoulderL && j < kShoulderR) return j + 4;
        if (j >= kShoulderR && j < kUpperLegL) return j - 4;
        if (j >= kUpperLegL && j < kUpperLegR) return j + 4;
        if (j >= kUpperLegR) return j - 4;
        return j;
    };
    CanonicalMotion out = m;
    for (int f = 0; f < m.num_frames; ++f)
        for (int j = 0; j < kCanonicalJoints; ++j) {
            Eigen::Vector3d p = m.at(f, twin(j));
            p.x() = -p.x();
            out.positions[static_cast<size_t>(f) * kCanonicalJoints + j] = p;
        }
    return out;
}

}  // namespace fs
