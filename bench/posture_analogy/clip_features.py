"""What the posture-analogy scripts read, defined once: a features folder as
`flowstyle-cli features` writes it, and the judges' per-clip statistics."""
import json

import numpy as np


def load(d):
    """(clips of labels.json, each clip's poses, each clip's controls): unstandardized,
    frames x 63 (metres, facing frame) and frames x 3 (m/s, m/s, rad/s)."""
    clips = json.load(open(f"{d}/labels.json"))["clips"]
    x = np.load(f"{d}/poses.npy").astype(np.float64) * np.load(f"{d}/pose_std.npy") + np.load(f"{d}/pose_mean.npy")
    u = np.load(f"{d}/controls.npy").astype(np.float64) * np.load(f"{d}/control_std.npy") + np.load(f"{d}/control_mean.npy")
    return clips, [x[c["start"]:c["start"] + c["frames"]] for c in clips], [u[c["start"]:c["start"] + c["frames"]] for c in clips]


def statistics(x):
    """core/features/clip_statistics.h: per-coordinate mean, spread, mean |frame-to-frame change|."""
    return np.r_[x.mean(0), x.std(0), np.abs(np.diff(x, axis=0)).mean(0)]
