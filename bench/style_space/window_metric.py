#!/usr/bin/python3
"""A label-free style metric from within-clip variation (stop 34).

One clip holds one style while its root does several things: a turning walk walks
straight, then turns; a run speeds up. So the spread of one clip's window codes about the
clip's own code is style-free variation, a good part of it what the root motion does.
This script learns, without labels, a discriminant with the clips as the classes (whiten
by the within-clip scatter of 2 s windows, keep the top k directions of the between-clip
scatter) on dataset 2's training locomotion clips, applies it to the held-out clips' whole
codes, takes the map's root-motion removal (core/style/style_space.h) over them, and
scores the silhouette by style label. Labels only score.

    bench/style_space/window_metric.py --features DIR [--model M.fsm] [--cli PATH] [--work DIR]
(DIR from `flowstyle-cli features ../shared/data/bandai --out DIR`; about 3 minutes.)
"""
import argparse, json, os, subprocess, tempfile, warnings
import numpy as np
from sklearn.metrics import silhouette_score

warnings.filterwarnings("ignore")
root = os.path.normpath(os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", ".."))
ap = argparse.ArgumentParser()
ap.add_argument("--features", required=True)
ap.add_argument("--model", default=os.path.join(root, "assets/models/flowstyle.fsm"))
ap.add_argument("--cli", default=os.path.join(root, "build/bin/flowstyle-cli"))
ap.add_argument("--work", default=tempfile.mkdtemp())
ap.add_argument("--window", type=int, default=60)   # frames at 30 fps
ap.add_argument("--hop", type=int, default=30)
a = ap.parse_args()
LOCO = {"walk", "run", "walk-turn-left", "walk-turn-right"}
clips = [c for c in json.load(open(os.path.join(a.features, "labels.json")))["clips"]
         if c["dataset"] == "dataset-2" and c["content"] in LOCO]
by_name = {os.path.basename(c["path"])[:-4]: c for c in clips}

# Windows of every clip, and the whole clips, as BVH files in two folders.
for sub in ("windows", "whole"):
    os.makedirs(os.path.join(a.work, sub), exist_ok=True)
for c in clips:
    path = os.path.normpath(os.path.join(root, c["path"]))
    name = os.path.basename(path)[:-4]
    lines = open(path).read().split("\n")
    i = next(k for k, l in enumerate(lines) if l.startswith("Frames:"))
    body = [l for l in lines[i + 2:] if l.strip()]
    whole = os.path.join(a.work, "whole", name + ".bvh")
    if not os.path.exists(whole):
        os.symlink(path, whole)
    for s in range(0, max(1, len(body) - a.window + 1), a.hop):
        f = os.path.join(a.work, "windows", f"{name}__{s:05d}.bvh")
        if not os.path.exists(f):
            w = body[s:s + a.window]
            open(f, "w").write("\n".join(lines[:i] + ["Frames:\t%d" % len(w), lines[i + 1]] + w) + "\n")


def embed(sub):   # one call per folder (its *.bvh files, sorted)
    out = os.path.join(a.work, sub + ".npy")
    info = json.loads(subprocess.run([a.cli, "embed", os.path.join(a.work, sub), "--model", a.model, "--out", out, "--json"],
                                     check=True, capture_output=True, text=True).stdout)["files"]
    return (np.load(out).astype(np.float64), np.array([[f["forward_mps"], f["turning_radps"]] for f in info]),
            [os.path.basename(f["file"])[:-4] for f in info])


Xw, _, nw = embed("windows")
Xc, Rc, nc = embed("whole")
clip_of_window = np.array([n.split("__")[0] for n in nw])
train_w = np.array([by_name[c]["split"] == "train" for c in clip_of_window])
held = np.array([by_name[n]["split"] == "test" for n in nc])
style = np.array([by_name[n]["style"] for n in nc])


def remove_root_motion(X, R):   # core/style/style_space.cpp: least squares on centred, unit-spread [forward, turning]
    A = np.c_[np.ones(len(R)), (R - R.mean(0)) / R.std(0)]
    B = np.linalg.lstsq(A, X, rcond=None)[0]
    return X - A @ B + B[0]


rows = [{"metric": "the map's style space (root motion removed)", "silhouette": silhouette_score(remove_root_motion(Xc[held], Rc[held]), style[held])}]
Z, g = Xw[train_w], clip_of_window[train_w]
names = sorted(set(g))
means = np.array([Z[g == c].mean(0) for c in names])
D = Z - means[np.searchsorted(names, g)]
Sw, Sb = D.T @ D / len(D), np.cov(means.T)
for lam in (1e-2, 1e-1):
    w, V = np.linalg.eigh(Sw + lam * np.trace(Sw) / len(Sw) * np.eye(len(Sw)))
    Wh = V / np.sqrt(w)
    w2, V2 = np.linalg.eigh(Wh.T @ Sb @ Wh)
    for k in (6, 10, 20, 40):
        Y = Xc[held] @ (Wh @ V2[:, ::-1][:, :k])
        rows.append({"metric": f"clips as classes, within-clip scatter of {a.window}-frame windows (ridge {lam}), {k} dims, then root motion removed",
                     "silhouette": silhouette_score(remove_root_motion(Y, Rc[held]), style[held])})
for r in rows:
    print(json.dumps({"what": "window_metric", "clips": int(held.sum()), "windows": int(train_w.sum()), **r,
                      "silhouette": round(float(r["silhouette"]), 3)}))
