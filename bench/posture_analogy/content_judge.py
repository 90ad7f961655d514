#!/usr/bin/python3
"""Is eval's content figure across types held down by the transfer or by its judge? (stop 33)

Nearly every cross-type miss of the export has one content clip, dataset-2_walk_normal_002,
the only held-out straight walk of style normal. eval's content judge learns from the real
held-out locomotion clips without the pair's two: for this clip that leaves 6 straight
walks, none of them normal. Here the same statistics judge (scikit-learn logistic
regression, C = 1, on the standardized per-clip mean, spread and mean |change| of the 63
facing-frame coordinates over the first 150 frames, core/eval/judge.h) judges exports of
that clip given the style of runs and turns, learning from
  (a) the held-out clips without the pair's two (eval's judge),
  (b) the training split's real clips (154 straight walks; never an output, never a latent),
  (c) both.
Each style clip: one run and one turn of every other style, drawn with a fixed seed from
the held-out clips. Transfers: `flowstyle-cli transfer` with its defaults (the export).

    bench/posture_analogy/content_judge.py --features DIR [--cli PATH] [--model M.fsm] [--pairs-seed 7]
(DIR: `flowstyle-cli features ../shared/data/bandai --out DIR`; 12 transfers, about 4 minutes.)
"""
import argparse, json, os, random, subprocess, tempfile, warnings
import numpy as np
from sklearn.linear_model import LogisticRegression
from sklearn.pipeline import make_pipeline
from sklearn.preprocessing import StandardScaler

from clip_features import load, statistics

warnings.filterwarnings("ignore")
root = os.path.normpath(os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", ".."))
ap = argparse.ArgumentParser()
ap.add_argument("--features", required=True)
ap.add_argument("--cli", default=os.path.join(root, "build/bin/flowstyle-cli"))
ap.add_argument("--model", default=os.path.join(root, "assets/models/flowstyle.fsm"))
ap.add_argument("--content", default="dataset-2_walk_normal_002.bvh")
ap.add_argument("--pairs-seed", type=int, default=7)
a = ap.parse_args()
LOCO = {"walk", "run", "walk-turn-left", "walk-turn-right"}
MAX_FRAMES = 150   # eval's --max-frames in every published run


clips, poses, _ = load(a.features)
real = [i for i, c in enumerate(clips) if c["dataset"] == "dataset-2" and c["content"] in LOCO]
X = np.array([statistics(poses[i][:MAX_FRAMES]) for i in real])
y = np.array([clips[i]["content"] for i in real])
held = np.array([clips[i]["split"] == "test" for i in real])
names = np.array([os.path.basename(clips[i]["path"]) for i in real])
content = clips[real[list(names).index(a.content)]]["path"]

rng = random.Random(a.pairs_seed)
styles = []
for style in sorted({clips[i]["style"] for i in real} - {"normal"}):
    for kind in ("run", "walk-turn"):
        pool = [clips[i]["path"] for i in real if clips[i]["split"] == "test" and clips[i]["style"] == style
                and clips[i]["content"].startswith(kind)]
        if pool: styles.append(rng.choice(pool))

out = tempfile.mkdtemp()
for s in styles:
    subprocess.run([a.cli, "transfer", "--model", a.model, "--style", s, "--content", content,
                    "--out", os.path.join(out, os.path.basename(s))], check=True, cwd=root, stdout=subprocess.DEVNULL)
subprocess.run([a.cli, "features", out, "--out", out + "/features", "--test-fraction", "0"], check=True,
               stdout=subprocess.DEVNULL)
oclips, oposes, _ = load(out + "/features")
outputs = [(os.path.basename(c["path"]), statistics(p[:MAX_FRAMES])) for c, p in zip(oclips, oposes)]

for judge, mask in (("held-out clips, without the pair's two (eval's)", held),
                    ("training-split clips", ~held), ("both", np.ones_like(held))):
    verdicts = {}
    for style_name, s in outputs:
        m = mask & (names != a.content) & (names != style_name)
        j = make_pipeline(StandardScaler(), LogisticRegression(C=1.0, max_iter=5000)).fit(X[m], y[m])
        p = j.predict_proba(s[None])[0]
        verdicts[style_name] = {"judged": str(j.classes_[p.argmax()]), "p_walk": round(float(p[list(j.classes_).index("walk")]), 3)}
    m = mask & (names != a.content)
    j = make_pipeline(StandardScaler(), LogisticRegression(C=1.0, max_iter=5000)).fit(X[m], y[m])
    p_self = j.predict_proba(X[names == a.content])[0][list(j.classes_).index("walk")]
    print(json.dumps({"what": "content_judge", "judge": judge, "content": a.content, "judge_clips": int(m.sum()),
                      "judge_walks": int((y[m] == "walk").sum()), "content_itself_p_walk": round(float(p_self), 3),
                      "kept_walk": sum(v["judged"] == "walk" for v in verdicts.values()), "outputs": len(verdicts),
                      "verdicts": verdicts}), flush=True)
