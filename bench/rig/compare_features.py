#!/usr/bin/env python3
# Channel-by-channel comparison of two `flowstyle-cli features` exports (issue 9: "find every
# cause by comparing a foreign clip's features with a Bandai clip of the same action"):
# per facing-frame coordinate, (mean of the foreign clip - mean of the reference clips) in
# units of the reference export's per-channel std, and the ratio of their spreads.
# usage: compare_features.py REF_DIR REF_CONTENT REF_STYLE FOREIGN_DIR FOREIGN_FILE_SUFFIX
#   e.g. compare_features.py /tmp/feat-bandai walk normal /tmp/feat-cmu walk.bvh
import json, sys
import numpy as np

NAMES = ["Hips", "Spine", "Chest", "Neck", "Head", "Shoulder_L", "UpperArm_L", "LowerArm_L", "Hand_L",
         "Shoulder_R", "UpperArm_R", "LowerArm_R", "Hand_R", "UpperLeg_L", "LowerLeg_L", "Foot_L", "Toes_L",
         "UpperLeg_R", "LowerLeg_R", "Foot_R", "Toes_R"]

def load(d):
    std = np.load(d + "/pose_std.npy")
    poses = np.load(d + "/poses.npy") * std + np.load(d + "/pose_mean.npy")   # the export is standardized
    return poses, json.load(open(d + "/labels.json"))["clips"], std

def rows(poses, clips, pred):
    return np.concatenate([poses[c["start"]:c["start"] + c["frames"]] for c in clips if pred(c)])

ref_dir, ref_content, ref_style, foreign_dir, suffix = sys.argv[1:6]
rp, rc, std = load(ref_dir)
fp, fc, _ = load(foreign_dir)
ref = rows(rp, rc, lambda c: c["content"] == ref_content and c["style"] == ref_style)
foreign = rows(fp, fc, lambda c: c["path"].endswith(suffix))
d = (foreign.mean(0) - ref.mean(0)) / std
r = foreign.std(0) / np.maximum(ref.std(0), 1e-9)
print("reference: %d frames of %s/%s; foreign: %d frames of *%s" % (len(ref), ref_content, ref_style, len(foreign), suffix))
print("%-11s %-26s %-20s %-26s" % ("joint", "mean diff / std (x y z)", "spread ratio", "mean ref -> foreign (m)"))
for j, n in enumerate(NAMES):
    s = slice(3 * j, 3 * j + 3)
    print("%-11s %-26s %-20s %s" % (n, " ".join("%+6.2f" % v for v in d[s]), " ".join("%5.2f" % v for v in r[s]),
          "  ".join("%+.3f>%+.3f" % (a, b) for a, b in zip(ref.mean(0)[s], foreign.mean(0)[s]))))
worst = np.argsort(-np.abs(d))[:6]
print("largest:", ", ".join("%s.%s %+.2f" % (NAMES[i // 3], "xyz"[i % 3], d[i]) for i in worst))
