"""What the posture-analogy scripts read and do, defined once: a features folder as
`flowstyle-cli features` writes it, the judges' per-clip statistics, the posture prior's
regressors, and the analogy's move of a clip's coordinates to a mean and spread."""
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


TOES, FEET = (16, 20), (15, 19)   # core/rig/canonical_skeleton.h: Toes_L/R, Foot_L/R


def root_motion(u):
    """core/style/style_space.h: mean forward speed and turning, frames 1.."""
    return np.array([u[1:, 0].mean(), u[1:, 2].mean()])


def design(r):
    """core/style/posture_prior.h: the prior's regressors [1, f, t, f^2, |t|]."""
    f, t = r
    return np.array([1, f, t, f * f, abs(t)])


def floor(x, pair):
    """core/rig/foot_contact.h's toe_floor: both sides' 5th percentile of a joint pair's height."""
    return np.percentile(np.r_[x[:, 3 * pair[0] + 1], x[:, 3 * pair[1] + 1]], 5)


def move(x, mu, sd):
    """core/style/posture_prior.cpp's move: x's coordinates to mean mu and spread sd (63
    each), except the toes' and ankles' heights, which scale about x's floor."""
    m0, s0 = x.mean(0), x.std(0)
    for pair in (TOES, FEET):
        fl = floor(x, pair)
        for j in pair:
            k = 3 * j + 1
            mu[k] = fl + sd[k] / max(s0[k], 1e-6) * (m0[k] - fl)
    return (x - m0) / np.maximum(s0, 1e-6) * sd + mu
