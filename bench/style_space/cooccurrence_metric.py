#!/usr/bin/python3
"""A label-free style metric from window co-occurrence (stop 35).

Stop 33 found that the style space's gap to the silhouette goal is a metric, not the codes:
LDA fitted with style labels puts the held-out clips at 0.73. A label-free metric needs to
know which (style, content) cells share a style. One clip keeps its style while its root
does several things (a turning walk walks straight, then turns), so its windows fall in
several window clusters, and clusters that the same clips visit are one style:

  1. the walk family: training clips slower than --run-speed (mean forward speed, a control,
     no label); their 2 s windows' codes, PCA (10, whitened), k-means into K clusters;
  2. the clusters' co-occurrence (clip x cluster histograms, rows summed to one, H^T H without
     its diagonal). A cluster whose clips visit no other cluster (under 10 % of its visits
     shared) ties nothing: a clip with half its windows or more in such clusters leaves the
     walk family for the run family (these are the slow runs: runs in name with the double
     support of a walk, which no turning clip visits);
  3. the number of styles G from the graph (the largest gap of the normalized Laplacian's
     eigenvalues, 2..14, over the clusters that tie), spectral clustering into G groups, a
     clip in the group of most of its windows, then five LDA-km rounds (LDA on the groups,
     k-means in its space) over the whole clips' codes (root motion removed as the map does,
     each speed family centred on its own mean; the clips of step 2 stay in the walk family's
     centring, they leave only its groups);
  4. the run family: k-means into G in the walk family's LDA space, each cluster matched to a
     walk group (Hungarian, distance of the means);
  5. LDA (6 directions) on every training clip by those groups, applied to the held-out clips.
The same pipeline runs on the clips' posture statistics (mean and spread of the 63
facing-frame coordinates, metres) as the baseline. Rows with LABELS say where the gap is;
labels otherwise only score.

    bench/style_space/cooccurrence_metric.py --features DIR [--model M.fsm] [--work DIR] [--run-speed 1.8]
(DIR from `flowstyle-cli features ../shared/data/bandai --out DIR`; --work as window_metric.py's
is reused; about 4 minutes.)
"""
import argparse, json, os, sys, tempfile, warnings

import numpy as np
from scipy.optimize import linear_sum_assignment
from sklearn.cluster import KMeans, SpectralClustering
from sklearn.decomposition import PCA
from sklearn.discriminant_analysis import LinearDiscriminantAnalysis
from sklearn.metrics import adjusted_rand_score, calinski_harabasz_score, silhouette_score

import window_codes
from window_codes import locomotion_clips, remove_root_motion, write_windows

here = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(here, "..", "posture_analogy"))
from clip_features import load   # noqa: E402  (the features folder's poses, one definition)

warnings.filterwarnings("ignore")
root = os.path.normpath(os.path.join(here, "..", ".."))
ap = argparse.ArgumentParser()
ap.add_argument("--features", required=True)
ap.add_argument("--model", default=os.path.join(root, "assets/models/flowstyle.fsm"))
ap.add_argument("--cli", default=os.path.join(root, "build/bin/flowstyle-cli"))
ap.add_argument("--work", default=tempfile.mkdtemp())
ap.add_argument("--run-speed", type=float, default=1.8)   # m/s
a = ap.parse_args()
WINDOW, HOP, DIMS, SHARED = 60, 30, 6, 0.1   # frames, frames, LDA directions, share of a cluster's visits

by_name = locomotion_clips(a.features)
write_windows(by_name, root, a.work, WINDOW, HOP)
Xw, _, nw = window_codes.embed(a.cli, a.model, a.work, "windows")
Xc, Rc, nc = window_codes.embed(a.cli, a.model, a.work, "whole")
nc = np.array(nc)
window_clip = np.array([n.split("__")[0] for n in nw])
train = np.array([by_name[n]["split"] == "train" for n in nc])
held = ~train
style = np.array([by_name[n]["style"] for n in nc])
content = np.array([by_name[n]["content"] for n in nc])
runs = Rc[:, 0] >= a.run_speed   # the run family by speed; step 2 adds the clips that tie nothing

clips, poses, _ = load(a.features)
pose_of = {os.path.basename(c["path"])[:-4]: x for c, x in zip(clips, poses)}


def posture(x):
    return np.r_[x.mean(0), x.std(0)]


Pw = np.array([posture(pose_of[n.split("__")[0]][int(n.split("__")[1]):int(n.split("__")[1]) + WINDOW]) for n in nw])
Pc = np.array([posture(pose_of[n]) for n in nc])


def whole(codes, family):
    """Step 3's whole-clip space: the map's root-motion removal fitted on the training clips,
    then each family centred on its training clips' mean."""
    X = remove_root_motion(codes, Rc, codes[train], Rc[train])
    for f in (False, True):
        X[family == f] -= X[train & (family == f)].mean(0)
    return X


def lda(x, y):
    return LinearDiscriminantAnalysis(solver="eigen", shrinkage="auto", n_components=min(DIMS, len(set(y)) - 1)).fit(x, y)


def scores(X, m):
    Y, s = m.transform(X[held]), style[held]
    return dict(silhouette=round(float(silhouette_score(Y, s)), 3), chi=round(float(calinski_harabasz_score(Y, s)), 1),
                within={c: round(float(silhouette_score(Y[content[held] == c], s[content[held] == c])), 2)
                        for c in ("run", "walk", "walk-turn-left", "walk-turn-right")})


def tie_runs(X, walk, walk_groups, seed):
    """Steps 4-5. walk: the training clips of the walk family, walk_groups their groups."""
    other = train & ~walk
    m = lda(X[walk], walk_groups)
    Yw, Yr = m.transform(X[walk]), m.transform(X[other])
    gw = np.unique(walk_groups)
    run_groups = KMeans(len(gw), n_init=8, random_state=seed).fit_predict(Yr)
    cost = np.array([[((Yr[run_groups == i].mean(0) - Yw[walk_groups == j].mean(0)) ** 2).sum() for j in gw]
                     for i in range(len(gw))])
    match = dict(zip(*linear_sum_assignment(cost)))
    y = np.empty(len(nc), dtype=object)
    y[walk] = walk_groups
    y[other] = [gw[match[i]] for i in run_groups]
    return lda(X[train], list(y[train]))


def label_free(codes, windows, K, seed, isolate=True):
    walk_clips = nc[train & ~runs]
    index = {n: i for i, n in enumerate(walk_clips)}
    sel = np.isin(window_clip, walk_clips)
    clip_w = np.array([index[n] for n in window_clip[sel]])
    cluster = KMeans(K, n_init=4, random_state=seed).fit_predict(PCA(10, whiten=True, random_state=seed).fit_transform(windows[sel]))
    H = np.zeros((len(walk_clips), K))
    np.add.at(H, (clip_w, cluster), 1)
    Hn = H / H.sum(1, keepdims=True)
    A = Hn.T @ Hn
    np.fill_diagonal(A, 0)
    ties = A.sum(1) / Hn.sum(0) >= (SHARED if isolate else 0)
    alone = Hn @ ~ties >= 0.5                       # clips tied to no other clip
    At = A[np.ix_(ties, ties)] + 1e-6
    d = At.sum(1)
    ev = np.sort(np.linalg.eigvalsh(np.eye(len(At)) - At / np.sqrt(d[:, None] * d[None])))[:15]
    G = int(np.argmax(np.diff(ev)[1:]) + 2)         # the largest gap after the first eigenvalue
    group_of_cluster = SpectralClustering(G, affinity="precomputed", random_state=seed).fit_predict(A + 1e-6)
    M = np.zeros((len(walk_clips), G))
    np.add.at(M, (clip_w, group_of_cluster[cluster]), 1)
    walk = np.isin(nc, walk_clips[~alone])
    X = whole(codes, runs)
    groups = M.argmax(1)[~alone]
    ari = [adjusted_rand_score(style[walk], groups)]
    for _ in range(5):   # LDA-km rounds from the co-occurrence groups
        groups = KMeans(G, n_init=8, random_state=seed).fit_predict(lda(X[walk], groups).transform(X[walk]))
    ari.append(adjusted_rand_score(style[walk], groups))
    return dict(K=K, seed=seed, groups=G, clips_tied_to_none=int(alone.sum()), runs_among_them=int((content[np.isin(nc, walk_clips[alone])] == "run").sum()),
                walk_family_groups_vs_style_ari=[round(x, 3) for x in ari], **scores(X, tie_runs(X, walk, groups, seed)))


def row(**kw):
    print(json.dumps({"what": "cooccurrence_metric", "clips": int(held.sum()), "run_speed": a.run_speed, **kw}), flush=True)


row(code="flow", metric="the map's style space (root motion removed)",
    silhouette=round(float(silhouette_score(remove_root_motion(Xc[held], Rc[held]), style[held])), 3))
for code, (C, W) in {"flow": (Xc, Xw), "posture": (Pc, Pw)}.items():
    X = whole(C, runs)
    row(code=code, metric="LABELS: LDA by style on the training clips (the ceiling)", **scores(X, lda(X[train], style[train])))
    row(code=code, metric="LABELS: LDA by (family, style), no tie between the families",
        **scores(X, lda(X[train], [f"{f}-{s}" for f, s in zip(runs[train], style[train])])))
    row(code=code, metric="LABELS in the walk family, runs tied label-free (steps 4-5)",
        **scores(X, tie_runs(X, train & ~runs, style[train & ~runs], 0)))
    for isolate in (False, True):
        for K in (28, 56):
            for seed in range(3):
                row(code=code, metric="label-free, steps 1-5" + ("" if isolate else ", no clip leaves the walk family in step 2"),
                    **label_free(C, W, K, seed, isolate))
