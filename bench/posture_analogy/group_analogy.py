#!/usr/bin/python3
"""The group analogy against the plain one, in closed form on C (stop 36).

The plain analogy (core/style/posture_prior.h) gives C the statistics E(C) + S - E(S): the
library prior at C's root motion plus S's difference from the prior at S's. The group
analogy takes the style's change between the style groups of the model's metric at C's
own root motion, and half of S's own difference from its group:
    C + E_gS(C) - E_gC(C) + r (S - E_gS(S))       (spreads alike, in logs; r = 0.5)
with E_g each group's posture prior (a base plus a ridge fit of the group's difference,
ridge 30; the base is the library prior of every training clip, as `flowstyle-cli metric`
takes the model's, or with --base pooled the fit over the metric's travelling clips). The groups are the C++ metric's (`embed --metric --json`'s
style_group for every dataset-2 clip), or with --oracle the style labels (a reference).
Every held-out pair (contents of style normal, styles of every other style; 286 same-type
and 680 cross-type pairs, clips cut to 150 frames) is judged with eval's judges (logistic
regression on the held-out clips' statistics, each pair without its two clips).

    flowstyle-cli features ../shared/data/bandai --out DIR
    flowstyle-cli embed --model M.fsm --metric --json --out /tmp/c.npy <every dataset-2 file> > GROUPS.json
    group_analogy.py --features DIR --groups GROUPS.json [--oracle] [--base prior|pooled] [--residual 0 0.5 1]
"""
import argparse, collections, json, os, warnings
import numpy as np
from sklearn.linear_model import LogisticRegression
from sklearn.preprocessing import StandardScaler

from clip_features import design, load, move, root_motion as rm, statistics

warnings.filterwarnings("ignore")
ap = argparse.ArgumentParser()
ap.add_argument("--features", required=True)
ap.add_argument("--groups", required=True)
ap.add_argument("--oracle", action="store_true")
ap.add_argument("--base", choices=["prior", "pooled"], default="prior")
ap.add_argument("--residual", type=float, nargs="+", default=[0.0, 0.5, 1.0])
a = ap.parse_args()
N, MF, RIDGE = 63, 150, 30.0
LOCO = {"walk", "run", "walk-turn-left", "walk-turn-right"}
clips, poses, controls = load(a.features)
group_of = {f["file"]: f["style_group"] for f in json.load(open(a.groups))["files"]}
path = [c["path"] for c in clips]
train = [i for i, c in enumerate(clips) if c["split"] == "train" and c["frames"] >= 2]
W = np.linalg.lstsq(np.array([design(rm(controls[i])) for i in train]), np.array([statistics(poses[i])[:2 * N] for i in train]), rcond=None)[0]
# The group priors: over the travelling training clips (the metric's library), pooled plus ridge.
trav = [i for i in train if clips[i]["dataset"] == "dataset-2" and rm(controls[i])[0] >= 0.25]
styles = sorted({clips[i]["style"] for i in trav})
label = (lambda i: styles.index(clips[i]["style"])) if a.oracle else (lambda i: group_of[path[i]])
X = np.array([design(rm(controls[i])) for i in trav]); Y = np.array([statistics(poses[i])[:2 * N] for i in trav])
pooled = W if a.base == "prior" else np.linalg.lstsq(X, Y, rcond=None)[0]
lab = np.array([label(i) for i in trav])
Wg = {g: pooled + np.linalg.solve(X[lab == g].T @ X[lab == g] + RIDGE * np.eye(5), X[lab == g].T @ (Y[lab == g] - X[lab == g] @ pooled))
      for g in sorted(set(lab))}


def plain(x, u, s, su):
    ex, es, ss = design(rm(u)) @ W, design(rm(su)) @ W, statistics(s)
    return move(x, ex[:N] + ss[:N] - es[:N], np.maximum(ex[N:], 1e-3) * ss[N:2 * N] / np.maximum(es[N:], 1e-3))


def grouped(x, u, s, su, gs, gc, r):
    sc, ss = statistics(x), statistics(s)
    egs, egc, es = design(rm(u)) @ Wg[gs], design(rm(u)) @ Wg[gc], design(rm(su)) @ Wg[gs]
    mu = sc[:N] + egs[:N] - egc[:N] + r * (ss[:N] - es[:N])
    sd = sc[N:2 * N] * np.maximum(egs[N:], 1e-3) / np.maximum(egc[N:], 1e-3) * (np.maximum(ss[N:2 * N], 1e-6) / np.maximum(es[N:], 1e-3)) ** r
    return move(x, mu, sd)


held = [i for i, c in enumerate(clips) if c["dataset"] == "dataset-2" and c["split"] == "test" and c["content"] in LOCO]
Xj = np.array([statistics(poses[i][:MF]) for i in held])
yc = np.array([clips[i]["content"] for i in held]); ys = np.array([clips[i]["style"] for i in held])


def judge(labels, without):
    m = ~np.isin(held, without)
    sc = StandardScaler().fit(Xj[m])
    j = LogisticRegression(C=1.0, max_iter=5000).fit(sc.transform(Xj[m]), labels[m])
    return lambda v: j.predict(sc.transform(v[None]))[0]


rows = collections.defaultdict(lambda: [0, 0, 0])
for c in [i for i in held if clips[i]["style"] == "normal"]:
    for s in [i for i in held if clips[i]["style"] != "normal"]:
        kind = "same" if clips[c]["content"] == clips[s]["content"] else "across"
        x, u, sx, su = poses[c][:MF], controls[c][:MF], poses[s][:MF], controls[s][:MF]
        jc, js = judge(yc, [c, s]), judge(ys, [c, s])
        out = {"the plain analogy": plain(x, u, sx, su)}
        gs, gc = label(s), label(c)
        for r in a.residual:
            out[f"the group analogy, S's own difference x {r:g}"] = grouped(x, u, sx, su, gs, gc, r)
        for k, v in out.items():
            st = statistics(v)
            row = rows[(k, kind)]
            row[0] += jc(st) == clips[c]["content"]; row[1] += js(st) == clips[s]["style"]; row[2] += 1
for (k, kind), (cc, ss_, n) in sorted(rows.items()):
    print(json.dumps({"what": "group_analogy_closed_form", "groups": "style labels (oracle)" if a.oracle else "the metric's", "base": a.base,
                      "method": k, "pairs": kind, "n": n, "content": round(cc / n, 3), "sra": round(ss_ / n, 3)}))
