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
import argparse, json, os, tempfile, warnings
import numpy as np
from sklearn.metrics import silhouette_score

import window_codes
from window_codes import locomotion_clips, remove_root_motion, write_windows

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
by_name = locomotion_clips(a.features)
write_windows(by_name, root, a.work, a.window, a.hop)
Xw, _, nw = window_codes.embed(a.cli, a.model, a.work, "windows")
Xc, Rc, nc = window_codes.embed(a.cli, a.model, a.work, "whole")
clip_of_window = np.array([n.split("__")[0] for n in nw])
train_w = np.array([by_name[c]["split"] == "train" for c in clip_of_window])
held = np.array([by_name[n]["split"] == "test" for n in nc])
style = np.array([by_name[n]["style"] for n in nc])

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
