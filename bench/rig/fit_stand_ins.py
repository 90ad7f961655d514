#!/usr/bin/env python3
# Fits the stand-in Spine that core/rig/canonical_motion.h defines on rigs with one spine
# bone (Kinect), on the Bandai data's own joints, and prints the constants with each rule's
# error on the held-out clips (issue 9). Also measures a rule for stand-in Shoulders that was
# tried and not kept (bench/results/rig-kinect-spine.md).
#   Spine: in the frame F (up = Hips -> Chest, across = the upper legs' line), the Spine
#     sits a fixed fraction up that line and bows away from the neck's lean:
#     Spine = Hips + |Chest - Hips| F (bow_across n.x, t, bow_fwd n.z), n = F^T (Neck - Chest)/|..|.
#   Shoulder (tried, not kept): rigid on the thorax, which is the frame T (up = Chest -> Neck, across = the
#     upper arms' line): Shoulder_L = Chest + T c, Shoulder_R its mirror, c in metres on the
#     Bandai body (scaled by the source's legs on other bodies).
# usage: fit_stand_ins.py FEATURES_DIR   (a `flowstyle-cli features` export of ../shared/data/bandai)
import json, sys
import numpy as np

HIPS, SPINE, CHEST, NECK = 0, 1, 2, 3
SH_L, UA_L, SH_R, UA_R, UL_L, UL_R = 5, 6, 9, 10, 13, 17

d = sys.argv[1]
P = np.load(d + "/poses.npy") * np.load(d + "/pose_std.npy") + np.load(d + "/pose_mean.npy")
P = P.reshape(len(P), 21, 3).astype(np.float64)
clips = json.load(open(d + "/labels.json"))["clips"]
rows = lambda split: np.concatenate([np.arange(c["start"], c["start"] + c["frames"]) for c in clips if (c["split"] == "train") == split])
train, test = rows(True), rows(False)

unit = lambda v: v / np.linalg.norm(v, axis=-1, keepdims=True)
def frame_of_up(up, across):   # columns [across', up, across' x up], as core/rig/proportions.h
    y = unit(up)
    a = unit(across - (across * y).sum(-1, keepdims=True) * y)
    return np.stack([a, y, np.cross(a, y)], -1)
local = lambda F, v: np.einsum("nji,nj->ni", F, v)
world = lambda F, v: np.einsum("nij,nj->ni", F, v)
def report(name, pred, joint):
    e = np.linalg.norm(pred - P[:, joint], axis=-1)[test] * 1000
    print("  %-44s mean %5.2f mm, p95 %5.2f, max %5.2f" % (name, e.mean(), np.percentile(e, 95), e.max()))

print("frames: %d train, %d held out" % (len(train), len(test)))
# Spine.
F = frame_of_up(P[:, CHEST] - P[:, HIPS], P[:, UL_L] - P[:, UL_R])
L = np.linalg.norm(P[:, CHEST] - P[:, HIPS], axis=-1)[:, None]
s = local(F, P[:, SPINE] - P[:, HIPS]) / L
n = local(F, unit(P[:, NECK] - P[:, CHEST]))
t = s[train, 1].mean()
bow_across = np.linalg.lstsq(n[train, :1], s[train, 0], rcond=None)[0][0]
bow_fwd = np.linalg.lstsq(n[train, 2:], s[train, 2], rcond=None)[0][0]
print("Spine: kStandInSpineT = %.4f, kStandInSpineBowAcross = %.4f, kStandInSpineBowForward = %.4f" % (t, bow_across, bow_fwd))
report("on the line Hips -> Chest (0.33 / 0.52)", P[:, HIPS] + 0.33 / 0.52 * (P[:, CHEST] - P[:, HIPS]), SPINE)
report("fixed in F", P[:, HIPS] + L * world(F, np.tile(s[train].mean(0), (len(P), 1))), SPINE)
report("bowing away from the neck (the rule)", P[:, HIPS] + L * world(F, np.stack([bow_across * n[:, 0], np.full(len(P), t), bow_fwd * n[:, 2]], 1)), SPINE)

# Shoulders.
T = frame_of_up(P[:, NECK] - P[:, CHEST], P[:, UA_L] - P[:, UA_R])
mirror = np.array([-1.0, 1.0, 1.0])
c = 0.5 * (local(T, P[:, SH_L] - P[:, CHEST])[train].mean(0) + mirror * local(T, P[:, SH_R] - P[:, CHEST])[train].mean(0))
print("Shoulder_L in the thorax frame: (%.4f, %.4f, %.4f) m" % tuple(c))
clav = np.array([0.963, -0.031, -0.268]); clav /= np.linalg.norm(clav)
report("Shoulder_L: in from the upper arm (the rule)", P[:, UA_L] - 0.0534809 * world(T, np.tile(clav, (len(P), 1))), SH_L)
report("Shoulder_L: rigid on the thorax (not kept)", P[:, CHEST] + world(T, np.tile(c, (len(P), 1))), SH_L)
report("Shoulder_R: rigid on the thorax (not kept)", P[:, CHEST] + world(T, np.tile(mirror * c, (len(P), 1))), SH_R)
