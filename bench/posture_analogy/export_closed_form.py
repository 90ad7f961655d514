#!/usr/bin/python3
"""Where does the export lose the gait across content types? (stop 34)

The export is the flow's transfer, then the posture analogy, which moves each facing-frame
coordinate's mean and spread to its target. Both statistics of the judges' three (mean,
spread, mean |change|) are then the analogy's; only the third, and the feet, keep
something of the flow. So the export's judged content follows in closed form from the
flow's output alone, and variants of the analogy can be judged on the same outputs
without running the flow again.

For eval's cross-type pairs (the 40 per seed of the given reports), this script
  1. cuts each pair's two clips to eval's 150 frames and runs `flowstyle-cli transfer`
     with the analogy off (the flow's output) and, for the first --check pairs, on (the
     export; canonical skeleton, 30 fps, no foot lock);
  2. checks its judge against eval's: the C++ exports judged here against the report's
     verdicts;
  3. applies the analogy to the flow's outputs in closed form (prior [1, f, t, f^2, |t|]
     fit here on the training split, as `flowstyle-cli prior` does) and to C itself, and
     variants of it, and judges them: eval's judges (logistic regression on standardized
     statistics, each pair without its two clips), learning from the held-out clips or,
     with --judge-clips all, from the training split's labeled locomotion clips as well.

    export_closed_form.py --features DIR --reports PREFIX [--seeds 1 2 3 4] [--work DIR]
        [--check 60] [--judge-clips held-out|all]
(DIR: `flowstyle-cli features ../shared/data/bandai --out DIR`; PREFIX: eval's JSON
reports PREFIX{seed}.json, e.g. bench/results/eval-stop33-heldout-judges-seed; the
transfers take about 20 minutes on 2 cores and are kept in --work for the next run.)
"""
import argparse, json, os, subprocess, tempfile, warnings
from concurrent.futures import ThreadPoolExecutor
import numpy as np
from sklearn.linear_model import LogisticRegression
from sklearn.preprocessing import StandardScaler

from clip_features import design, load, move, root_motion, statistics

warnings.filterwarnings("ignore")
root = os.path.normpath(os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", ".."))
ap = argparse.ArgumentParser()
ap.add_argument("--features", required=True)
ap.add_argument("--reports", required=True)
ap.add_argument("--seeds", type=int, nargs="+", default=[1, 2, 3, 4])
ap.add_argument("--work", default=os.path.join(tempfile.gettempdir(), "export-closed-form"))
ap.add_argument("--check", type=int, default=60)
ap.add_argument("--judge-clips", choices=["held-out", "all"], default="held-out")
ap.add_argument("--cli", default=os.path.join(root, "build/bin/flowstyle-cli"))
a = ap.parse_args()
N, MAX_FRAMES = 63, 150
LOCO = {"walk", "run", "walk-turn-left", "walk-turn-right"}

# 1. Transfers.
def cut(path):
    dst = f"{a.work}/clips/{os.path.basename(path)}"
    if not os.path.exists(dst):
        lines = open(path).read().split("\n")
        i = next(k for k, l in enumerate(lines) if l.startswith("Frames:"))
        body = [l for l in lines[i + 2:] if l.strip()][:MAX_FRAMES]
        open(dst, "w").write("\n".join(lines[:i] + ["Frames:\t%d" % len(body), lines[i + 1]] + body) + "\n")
    return dst


for sub in ("clips", "off", "on"):
    os.makedirs(f"{a.work}/{sub}", exist_ok=True)
pairs = []
for seed in a.seeds:
    for p in json.load(open(f"{a.reports}{seed}.json"))["pairs"]:
        if p["same_content"]:
            continue
        c, s = cut(os.path.normpath(p["content_clip"])), cut(os.path.normpath(p["style_clip"]))
        pairs.append(dict(seed=seed, content=c, style=s, export=p["methods"]["flow_analogy"]["content_judged"],
                          out=f"s{seed}__{os.path.basename(c)[:-4]}__{os.path.basename(s)[:-4]}.bvh"))
jobs = [(p, "off") for p in pairs] + [(p, "on") for p in pairs[:a.check]]


def transfer(job):
    p, mode = job
    out = f"{a.work}/{mode}/{p['out']}"
    if not os.path.exists(out):
        subprocess.run([a.cli, "transfer", "--style", p["style"], "--content", p["content"], "--out", out, "--analogy", mode,
                        "--canonical", "--keep-30fps", "--threads", "1", "--seed", str(p["seed"])],
                       check=True, stdout=subprocess.DEVNULL, cwd=root)


with ThreadPoolExecutor(2) as pool:
    list(pool.map(transfer, jobs))


def features_of(sub):
    out = f"{a.work}/{sub}_features"
    subprocess.run([a.cli, "features", f"{a.work}/{sub}", "--out", out, "--test-fraction", "0"], check=True,
                   stdout=subprocess.DEVNULL)
    clips, x, u = load(out)
    return {os.path.basename(c["path"]): (xi, ui) for c, xi, ui in zip(clips, x, u)}


flow_out, cut_clips = features_of("off"), features_of("clips")
exports = features_of("on") if a.check else {}   # --check 0: no C++ exports to check against

# 2. The prior and the judges.
clips, poses, controls = load(a.features)
train = [i for i, c in enumerate(clips) if c["split"] == "train" and c["frames"] >= 2]
W = np.linalg.lstsq(np.array([design(root_motion(controls[i])) for i in train]),
                    np.array([statistics(poses[i])[:2 * N] for i in train]), rcond=None)[0]
real = [i for i, c in enumerate(clips) if c["dataset"] == "dataset-2" and c["content"] in LOCO
        and (c["split"] == "test" or a.judge_clips == "all")]
names = np.array([os.path.basename(clips[i]["path"]) for i in real])
X = np.array([statistics(poses[i][:MAX_FRAMES]) for i in real])
content_of = {os.path.basename(c["path"]): c["content"] for c in clips}
style_of = {os.path.basename(c["path"]): c["style"] for c in clips}


def judge(labels, without):
    m = ~np.isin(names, without)
    sc = StandardScaler().fit(X[m])
    j = LogisticRegression(C=1.0, max_iter=5000).fit(sc.transform(X[m]), labels[m])
    return lambda s: j.predict(sc.transform(s[None]))[0]


y_content = np.array([content_of[n] for n in names])
y_style = np.array([style_of[n] for n in names])


# 3. The analogy in closed form (core/style/posture_prior.cpp) and its variants.
def analogy(x, u, s, su, spread="ratio"):
    ex, es, ss = design(root_motion(u)) @ W, design(root_motion(su)) @ W, statistics(s)
    mu = ex[:N] + ss[:N] - es[:N]
    ratio = np.maximum(ex[N:], 1e-3) * ss[N:2 * N] / np.maximum(es[N:], 1e-3)
    added = np.maximum(ex[N:] + ss[N:2 * N] - es[N:], 1e-3)
    sd = {"ratio": ratio, "difference": added, "difference where C's spread is larger": np.where(ex[N:] > es[N:], added, ratio),
          "geometric mean of the two": np.sqrt(ratio * added)}[spread]
    return move(x, mu, sd)


rows, agree = {}, [0, 0]
for p in pairs:
    cn, sn = os.path.basename(p["content"]), os.path.basename(p["style"])
    F, Fu = flow_out[p["out"]]
    C, Cu = cut_clips[cn]
    S, Su = cut_clips[sn]
    jc, js = judge(y_content, [cn, sn]), judge(y_style, [cn, sn])
    variants = {"the flow alone": statistics(F)}
    for spread in ("ratio", "difference", "difference where C's spread is larger", "geometric mean of the two"):
        e, c = analogy(F, Fu, S, Su, spread), analogy(C, Cu, S, Su, spread)
        variants[f"export, spread by the {spread}"] = statistics(e)
        variants[f"analogy on C, spread by the {spread}"] = statistics(c)
        if spread == "ratio":
            v = statistics(e)
            v[2 * N:] = statistics(c)[2 * N:]
            variants["export with the analogy on C's mean |change|"] = v
    if p["out"] in exports:
        variants["export (C++), for the check"] = statistics(exports[p["out"]][0])
        agree[0] += jc(variants["export (C++), for the check"]) == p["export"]
        agree[1] += 1
    for k, v in variants.items():
        r = rows.setdefault(k, [0, 0, 0])
        r[0] += jc(v) == content_of[cn]
        r[1] += js(v) == style_of[sn]
        r[2] += 1
print(json.dumps({"what": "judge_check", "judge_clips": a.judge_clips, "export_verdicts_as_eval": agree[0], "pairs": agree[1]}))
for k, (c, s, n) in rows.items():
    print(json.dumps({"what": "closed_form", "judge_clips": a.judge_clips, "method": k, "pairs": n,
                      "content_across": round(c / n, 3), "sra_across": round(s / n, 3)}))
