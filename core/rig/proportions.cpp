// Proportion normalisation; what and why in proportions.h.
#include "core/rig/proportions.h"

#include "core/motion/best_rotation.h"
#include "core/rig/canonical_motion.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>

namespace fs {

namespace {

const Eigen::Vector3d kUp = Eigen::Vector3d::UnitY();

// Orthonormal frame [across, up', across x up'] from an across and a rough up vector;
// false when they are (nearly) parallel or zero.
bool frame_of(const Eigen::Vector3d& across, const Eigen::Vector3d& up, Eigen::Matrix3d& f) {
    if (across.norm() < 1e-9) return false;
    const Eigen::Vector3d x = across.normalized();
    const Eigen::Vector3d u = up - up.dot(x) * x;
    if (u.norm() < 1e-9 * std::max(1.0, up.norm())) return false;
    const Eigen::Vector3d y = u.normalized();
    f.col(0) = x;
    f.col(1) = y;
    f.col(2) = x.cross(y);
    return true;
}

double median(std::vector<double> v) {
    if (v.empty()) return 0;
    std::nth_element(v.begin(), v.begin() + static_cast<long>(v.size() / 2), v.end());
    return v[v.size() / 2];
}

// A rigid body of the canonical rig: a parent joint with an "up" child and a left/right
// pair, each at a fixed offset in the parent's frame.
struct Body {
    int parent, up, left, right;
};
constexpr Body kPelvis{kHips, kSpine, kUpperLegL, kUpperLegR};
constexpr Body kThorax{kChest, kNeck, kShoulderL, kShoulderR};

// Pitch below the horizontal of a direction (radians, down > 0).
double pitch_of(const Eigen::Vector3d& d) { return std::asin(std::clamp(-d.normalized().dot(kUp), -1.0, 1.0)); }

// The foot direction d turned by delta towards the shin (Foot - LowerLeg) about the ankle's
// hinge axis shin x d: a planted foot pitches down by delta, a swinging one turns the same
// way relative to its own leg (turning in the world's vertical plane instead flips the
// toes sideways when a swinging foot points down). Unchanged when d is along the shin.
Eigen::Vector3d towards_shin(const Eigen::Vector3d& d, const Eigen::Vector3d& shin, double delta) {
    const Eigen::Vector3d axis = shin.cross(d);
    if (axis.norm() < 1e-9 * std::max(1.0, shin.norm() * d.norm())) return d;
    return Eigen::AngleAxisd(-delta, axis.normalized()) * d;
}

}  // namespace

bool frame_of_up(const Eigen::Vector3d& up, const Eigen::Vector3d& across, Eigen::Matrix3d& f) {
    if (up.norm() < 1e-9) return false;
    const Eigen::Vector3d y = up.normalized();
    const Eigen::Vector3d a = across - across.dot(y) * y;
    if (a.norm() < 1e-9 * std::max(1.0, across.norm())) return false;
    f.col(0) = a.normalized();
    f.col(1) = y;
    f.col(2) = f.col(0).cross(y);
    return true;
}

double leg_length(const std::array<double, kCanonicalJoints>& len) {
    return 0.5 * (len[kLowerLegL] + len[kFootL] + len[kLowerLegR] + len[kFootR]);
}

double leg_length(const Eigen::Vector3d* p) {
    std::array<double, kCanonicalJoints> len{};
    for (int j = 1; j < kCanonicalJoints; ++j) len[static_cast<size_t>(j)] = (p[j] - p[kCanonicalParents[static_cast<size_t>(j)]]).norm();
    return leg_length(len);
}

BodyProportions::BodyProportions() {
    for (int j = 0; j < kCanonicalJoints; ++j)
        offsets[static_cast<size_t>(j)] = Eigen::Vector3d(kCanonicalOffsets[j][0], kCanonicalOffsets[j][1], kCanonicalOffsets[j][2]);
}

double BodyProportions::leg_length() const {
    std::array<double, kCanonicalJoints> len{};
    for (int j = 0; j < kCanonicalJoints; ++j) len[static_cast<size_t>(j)] = bone_length(j);
    return fs::leg_length(len);
}

namespace {

// The source's orientation of the pelvis and thorax in frame p (rotation taking the
// canonical rest body onto it), the last good one when the source's is degenerate.
// The thorax keeps the neck's direction and takes only its twist from the across line: on a
// rig that puts its shoulders on the chest (CMU) that line runs between the upper arms,
// which the clavicles move, so letting it tilt the thorax moved the neck and head by 1.2 cm
// (a Bandai walk written on the CMU-21 rig and read back scored 1.61 nats/dim against its
// own -3.18; with the neck kept, -2.77). The pelvis keeps the hips' across line: kept the
// other way it scored CMU's clips no better (bench/results/pose-noise.md, stop 23).
struct GroupFrames {
    Eigen::Matrix3d pelvis_rest, thorax_rest;
    bool pelvis_ok = false, thorax_ok = false;
    Eigen::Matrix3d pelvis_prev = Eigen::Matrix3d::Identity(), thorax_prev = Eigen::Matrix3d::Identity();

    explicit GroupFrames(const BodyProportions& body) {
        const auto off = [&](int j) -> const Eigen::Vector3d& { return body.offsets[static_cast<size_t>(j)]; };
        pelvis_ok = frame_of(off(kUpperLegL) - off(kUpperLegR), off(kSpine), pelvis_rest);
        thorax_ok = frame_of_up(off(kNeck), off(kShoulderL) - off(kShoulderR), thorax_rest);
    }
    Eigen::Matrix3d pelvis(const Eigen::Vector3d* p) {
        Eigen::Matrix3d src;
        if (pelvis_ok && frame_of(p[kUpperLegL] - p[kUpperLegR], p[kSpine] - p[kHips], src)) pelvis_prev = src * pelvis_rest.transpose();
        return pelvis_prev;
    }
    Eigen::Matrix3d thorax(const Eigen::Vector3d* p) {
        // Shoulders the rig puts on the chest (CMU) give no across line: the upper arms do.
        Eigen::Vector3d across = p[kShoulderL] - p[kShoulderR];
        if ((p[kShoulderL] - p[kChest]).norm() < 0.01 || (p[kShoulderR] - p[kChest]).norm() < 0.01)
            across = p[kUpperArmL] - p[kUpperArmR];
        Eigen::Matrix3d src;
        if (thorax_ok && frame_of_up(p[kNeck] - p[kChest], across, src)) thorax_prev = src * thorax_rest.transpose();
        return thorax_prev;
    }
};

constexpr int kBodyChain[] = {kHead, kUpperArmL, kLowerArmL, kHandL, kUpperArmR, kLowerArmR, kHandR,
                              kLowerLegL, kFootL, kToesL, kLowerLegR, kFootR, kToesR};

// The rebuild on the canonical body without feet and floor (positions scaled by s).
std::vector<Eigen::Vector3d> rebuild(const CanonicalMotion& motion, const BodyProportions& body, double s) {
    const int n = motion.num_frames;
    const auto off = [&](int j) -> const Eigen::Vector3d& { return body.offsets[static_cast<size_t>(j)]; };
    const Eigen::Vector3d pelvis_mid = 0.5 * (off(kUpperLegL) + off(kUpperLegR));
    GroupFrames groups(body);
    std::vector<Eigen::Vector3d> out(motion.positions.size());
    for (int f = 0; f < n; ++f) {
        const Eigen::Vector3d* p = motion.positions.data() + static_cast<size_t>(f) * kCanonicalJoints;
        Eigen::Vector3d* q = out.data() + static_cast<size_t>(f) * kCanonicalJoints;
        // A bone keeps the source's direction; a zero-length source bone takes its parent's.
        const auto chain = [&](int j) {
            const int par = kCanonicalParents[static_cast<size_t>(j)];
            Eigen::Vector3d d = p[j] - p[par];
            if (d.norm() < 1e-9) d = q[par] - q[kCanonicalParents[static_cast<size_t>(par)]];
            if (d.norm() < 1e-9) d = kUp;
            q[j] = q[par] + body.bone_length(j) * d.normalized();
        };
        const Eigen::Matrix3d Rp = groups.pelvis(p);
        q[kHips] = s * 0.5 * (p[kUpperLegL] + p[kUpperLegR]) - Rp * pelvis_mid;
        for (int j : {kSpine, kUpperLegL, kUpperLegR}) q[j] = q[kHips] + Rp * off(j);
        chain(kChest);
        const Eigen::Matrix3d Rt = groups.thorax(p);
        for (int j : {kNeck, kShoulderL, kShoulderR}) q[j] = q[kChest] + Rt * off(j);
        for (int j : kBodyChain) chain(j);
    }
    return out;
}

// Each Foot -> Toes bone turned by delta towards its shin (the bone keeps `body`'s length).
void pitch_feet(std::vector<Eigen::Vector3d>& pos, int n, double delta, const BodyProportions& body) {
    for (int f = 0; f < n; ++f) {
        Eigen::Vector3d* q = pos.data() + static_cast<size_t>(f) * kCanonicalJoints;
        for (auto [foot, toes] : {std::pair{kFootL, kToesL}, std::pair{kFootR, kToesR}}) {
            const int knee = kCanonicalParents[static_cast<size_t>(foot)];
            const double len = body.bone_length(toes);
            q[toes] = q[foot] + len * towards_shin(q[toes] - q[foot], q[foot] - q[knee], delta).normalized();
        }
    }
}

void record(CanonicalMotion& motion, std::vector<Eigen::Vector3d> out, double s, double pitch, double floor) {
    motion.positions = std::move(out);
    motion.leg_scale = s;
    motion.floor_offset = floor;
    motion.foot_pitch = pitch;
    motion.proportions_applied = true;
}

bool complete(const CanonicalMotion& m) { return m.num_frames > 0 && m.positions.size() >= static_cast<size_t>(m.num_frames) * kCanonicalJoints; }

}  // namespace

ProportionReport normalise_proportions(CanonicalMotion& motion, const BodyProportions& body, bool has_stand_ins) {
    ProportionReport rep;
    motion.leg_scale = 1.0;
    motion.floor_offset = 0.0;
    motion.foot_pitch = 0.0;
    motion.proportions_applied = false;
    const int n = motion.num_frames;
    if (!complete(motion)) return rep;

    // Source bone lengths: median over frames (position channels may move joints).
    std::array<double, kCanonicalJoints> src_len{};
    for (int j = 1; j < kCanonicalJoints; ++j) {
        std::vector<double> len(static_cast<size_t>(n));
        for (int f = 0; f < n; ++f) len[static_cast<size_t>(f)] = (motion.at(f, j) - motion.at(f, kCanonicalParents[static_cast<size_t>(j)])).norm();
        src_len[static_cast<size_t>(j)] = median(std::move(len));
        rep.max_bone_error = std::max(rep.max_bone_error, std::abs(src_len[static_cast<size_t>(j)] - body.bone_length(j)));
    }
    bool same_body = !has_stand_ins;
    for (int j = 1; j < kCanonicalJoints && same_body; ++j) {
        const double canon = body.bone_length(j);
        same_body = std::abs(src_len[static_cast<size_t>(j)] - canon) <= std::max(kSameBodyTolerance, kSameBodyTolerance * canon);
    }
    if (same_body) return rep;

    const double src_leg = leg_length(src_len);
    const double s = src_leg > 1e-6 ? body.leg_length() / src_leg : 1.0;
    rep.applied = true;
    rep.leg_scale = s;
    std::vector<Eigen::Vector3d> out = rebuild(motion, body, s);

    // Feet: the planted pitch of Foot -> Toes, from the frames where each ankle is lowest
    // (its lowest quarter over the clip), made the canonical one.
    const double canon_pitch = std::asin(std::clamp((kCanonicalFloorAnkle - kCanonicalFloorToes) /
                                                        std::max(body.bone_length(kToesL), 1e-6), -1.0, 1.0));
    std::vector<double> pitches;
    for (auto [foot, toes] : {std::pair{kFootL, kToesL}, std::pair{kFootR, kToesR}}) {
        std::vector<std::pair<double, int>> by_height(static_cast<size_t>(n));
        for (int f = 0; f < n; ++f) by_height[static_cast<size_t>(f)] = {out[static_cast<size_t>(f) * kCanonicalJoints + foot].y(), f};
        std::sort(by_height.begin(), by_height.end());
        const size_t planted = std::max<size_t>(1, by_height.size() / 4);
        for (size_t i = 0; i < planted; ++i) {
            const size_t base = static_cast<size_t>(by_height[i].second) * kCanonicalJoints;
            pitches.push_back(pitch_of(out[base + toes] - out[base + foot]));
        }
    }
    rep.foot_pitch = canon_pitch - median(pitches);
    pitch_feet(out, n, rep.foot_pitch, body);
    // Then the floor: the lowest ankle and toes of the clip reach the canonical floor.
    double lowest_ankle = 1e300, lowest_toes = 1e300;
    for (int f = 0; f < n; ++f)
        for (auto [foot, toes] : {std::pair{kFootL, kToesL}, std::pair{kFootR, kToesR}}) {
            lowest_ankle = std::min(lowest_ankle, out[static_cast<size_t>(f) * kCanonicalJoints + foot].y());
            lowest_toes = std::min(lowest_toes, out[static_cast<size_t>(f) * kCanonicalJoints + toes].y());
        }
    rep.floor_offset = std::max(kCanonicalFloorAnkle - lowest_ankle, kCanonicalFloorToes - lowest_toes);
    for (auto& x : out) x.y() += rep.floor_offset;
    record(motion, std::move(out), rep.leg_scale, rep.foot_pitch, rep.floor_offset);
    return rep;
}

void apply_proportions(CanonicalMotion& motion, const BodyProportions& body, double leg_scale, double foot_pitch, double floor_offset) {
    if (!complete(motion)) return;
    std::vector<Eigen::Vector3d> out = rebuild(motion, body, leg_scale);
    pitch_feet(out, motion.num_frames, foot_pitch, body);
    for (auto& x : out) x.y() += floor_offset;
    record(motion, std::move(out), leg_scale, foot_pitch, floor_offset);
}

void denormalise_proportions(CanonicalMotion& generated, const CanonicalMotion& source_body, const BodyProportions& body) {
    if (!generated.proportions_applied || !complete(generated) || !complete(source_body)) return;
    const int n = generated.num_frames;
    const double s = generated.leg_scale > 0 ? generated.leg_scale : 1.0;
    const auto off = [&](int j) -> const Eigen::Vector3d& { return body.offsets[static_cast<size_t>(j)]; };
    GroupFrames groups(body);
    // The generated groups' rotations: the canonical group shape fitted to them (exactly
    // the normalisation's rotation where they are rigid, as a normalised clip's are), the
    // last good one when degenerate.
    Eigen::Matrix3d pelvis_gen = Eigen::Matrix3d::Identity(), thorax_gen = Eigen::Matrix3d::Identity();
    const auto fit = [&](const Eigen::Vector3d* g, int parent, std::initializer_list<int> members, Eigen::Matrix3d& prev) {
        Eigen::Vector3d v[3], u[3];
        int k = 0;
        for (int j : members) {
            v[k] = off(j);
            u[k] = g[j] - g[parent];
            ++k;
        }
        Eigen::Matrix3d R;
        if (best_rotation(v, u, k, R)) prev = R;
        return prev;
    };
    std::vector<Eigen::Vector3d> out(generated.positions.size());
    std::vector<Eigen::Vector3d> g(kCanonicalJoints);
    for (int f = 0; f < n; ++f) {
        const Eigen::Vector3d* gf = generated.positions.data() + static_cast<size_t>(f) * kCanonicalJoints;
        const int fs_ = std::min(f, source_body.num_frames - 1);
        const Eigen::Vector3d* p = source_body.positions.data() + static_cast<size_t>(fs_) * kCanonicalJoints;
        Eigen::Vector3d* q = out.data() + static_cast<size_t>(f) * kCanonicalJoints;
        // Floor down, feet pitched back: the canonical rebuild of the source, scaled.
        for (int j = 0; j < kCanonicalJoints; ++j) g[static_cast<size_t>(j)] = gf[j] - Eigen::Vector3d(0, generated.floor_offset, 0);
        for (auto [foot, toes] : {std::pair{kFootL, kToesL}, std::pair{kFootR, kToesR}}) {
            const int knee = kCanonicalParents[static_cast<size_t>(foot)];
            const double len = (g[static_cast<size_t>(toes)] - g[static_cast<size_t>(foot)]).norm();
            g[static_cast<size_t>(toes)] = g[static_cast<size_t>(foot)] +
                                           len * towards_shin(g[static_cast<size_t>(toes)] - g[static_cast<size_t>(foot)],
                                                              g[static_cast<size_t>(foot)] - g[static_cast<size_t>(knee)], -generated.foot_pitch)
                                                     .normalized();
        }
        // A bone takes the generated direction at the source's length this frame.
        const auto chain = [&](int j) {
            const int par = kCanonicalParents[static_cast<size_t>(j)];
            const Eigen::Vector3d d = g[static_cast<size_t>(j)] - g[static_cast<size_t>(par)];
            const double len = (p[j] - p[par]).norm();
            q[j] = q[par] + (d.norm() < 1e-12 ? (p[j] - p[par]) : Eigen::Vector3d(len * d.normalized()));
        };
        // The rigid groups: the source's own group, turned by what turns the canonical one
        // from the source's orientation to the generated one.
        const Eigen::Matrix3d Dp = fit(g.data(), kHips, {kSpine, kUpperLegL, kUpperLegR}, pelvis_gen) * groups.pelvis(p).transpose();
        const Eigen::Vector3d mid_src = 0.5 * (p[kUpperLegL] + p[kUpperLegR]);
        const Eigen::Vector3d mid = 0.5 * (g[kUpperLegL] + g[kUpperLegR]) / s;
        for (int j : {kHips, kSpine, kUpperLegL, kUpperLegR}) q[j] = mid + Dp * (p[j] - mid_src);
        chain(kChest);
        const Eigen::Matrix3d Dt = fit(g.data(), kChest, {kNeck, kShoulderL, kShoulderR}, thorax_gen) * groups.thorax(p).transpose();
        for (int j : {kNeck, kShoulderL, kShoulderR}) q[j] = q[kChest] + Dt * (p[j] - p[kChest]);
        for (int j : kBodyChain) chain(j);
    }
    generated.positions = std::move(out);
    generated.leg_scale = 1.0;
    generated.floor_offset = 0.0;
    generated.foot_pitch = 0.0;
    generated.proportions_applied = false;
}

}  // namespace fs
