#!/usr/bin/env bash
# Silhouette and Calinski-Harabasz of style codes by style label on the held-out Bandai
# locomotion clips, end to end through the command line and scored by scikit-learn:
#   1. `flowstyle-cli features` on the Bandai data gives the split (labels.json, the split
#      the shipped model was trained with) and the clips' pose features;
#   2. `flowstyle-cli embed` embeds the held-out dataset-2 walk / run / walk-turn-* clips;
#   3. sklearn scores the codes, and the baseline: raw posture statistics (per-clip mean and
#      std of the facing-frame pose features, metres, and in the export's standardized units).
#
#   bench/style_space/silhouette.sh [--model M.fsm] [--features DIR] [--cli PATH] [--unseen STYLE]
# Prints one JSON line per code ({"what": "style_silhouette", "code", "clips", "silhouette",
# "chi", "per_content": {content: silhouette}}). --unseen STYLE (the unseen-style test: a
# model trained without STYLE, `features --exclude-style`) adds per code
# {"what": "unseen_style", "style", "silhouette_vs_rest", "chi_vs_rest"} (two labels: STYLE
# and every other style) and "style_silhouette_samples": the mean silhouette of STYLE's clips
# under the all-styles labelling.
set -euo pipefail
here="$(cd "$(dirname "$0")/../.." && pwd)"
model="$here/assets/models/flowstyle.fsm" feats="" cli="" unseen=""
while [ $# -gt 0 ]; do
  case "$1" in
    --model) model="$2"; shift 2 ;;
    --features) feats="$2"; shift 2 ;;
    --cli) cli="$2"; shift 2 ;;
    --unseen) unseen="$2"; shift 2 ;;
    *) echo "unknown argument $1" >&2; exit 2 ;;
  esac
done
[ -n "$cli" ] || cli="$here/build/bin/flowstyle-cli"
[ -x "$cli" ] || { echo "flowstyle-cli not found; build it or pass --cli" >&2; exit 1; }
/usr/bin/python3 -c "import sklearn" 2>/dev/null || { echo "needs python3-sklearn" >&2; exit 1; }
out="$(mktemp -d)"
trap 'rm -rf "$out"' EXIT
if [ -z "$feats" ]; then
  feats="$out/features"
  "$cli" features "$here/../shared/data/bandai" --out "$feats" >&2
fi
/usr/bin/python3 - "$feats" "$out" <<'PY'
import json, sys
feats, out = sys.argv[1], sys.argv[2]
lab = json.load(open(f"{feats}/labels.json"))
loco = {"walk", "run", "walk-turn-left", "walk-turn-right"}
sel = [c for c in lab["clips"] if c["split"] == "test" and c["dataset"] == "dataset-2" and c["content"] in loco]
json.dump(sel, open(f"{out}/selected.json", "w"))
open(f"{out}/files.txt", "w").write("\n".join(c["path"] for c in sel) + "\n")
print(f"{len(sel)} held-out locomotion clips", file=sys.stderr)
PY
mapfile -t files <"$out/files.txt"
"$cli" embed --model "$model" "${files[@]}" --out "$out/codes.npy" >&2
"$cli" embed --model "$model" "${files[@]}" --out "$out/space.npy" --remove-root-motion --json >"$out/space.json"
/usr/bin/python3 - "$feats" "$out" "$model" "$unseen" <<'PY'
import json, sys
import numpy as np
from sklearn.metrics import silhouette_score, silhouette_samples, calinski_harabasz_score
feats, out, model, unseen = sys.argv[1:5]
lab = json.load(open(f"{feats}/labels.json"))
sel = json.load(open(f"{out}/selected.json"))
poses = np.load(f"{feats}/poses.npy").astype(np.float64)
mean, std = np.load(f"{feats}/pose_mean.npy"), np.load(f"{feats}/pose_std.npy")
index = {c["path"]: i for i, c in enumerate(lab["clips"])}
starts = [c["start"] for c in lab["clips"]] + [poses.shape[0]]
styles = np.array([c["style"] for c in sel]); contents = np.array([c["content"] for c in sel])
def stats(i, metres):
    x = poses[starts[i]:starts[i + 1]]
    if metres: x = x * std + mean
    return np.r_[x.mean(0), x.std(0)]
# The clips' root motion as embed reports it; the posture baselines get the same removal
# as the codes (core/style/style_space.h), so each code is compared with its like.
roots = np.array([[f["forward_mps"], f["turning_radps"]] for f in json.load(open(f"{out}/space.json"))["files"]])
def without_root_motion(c):
    x = roots - roots.mean(0); keep = x.std(0) > 1e-9; x = x[:, keep] / x.std(0)[keep]
    return c - x @ np.linalg.lstsq(x, c - c.mean(0), rcond=None)[0]
codes = {
    "style code (flowstyle-cli embed)": np.load(f"{out}/codes.npy").astype(np.float64),
    "posture mean+std, metres": np.array([stats(index[c["path"]], True) for c in sel]),
    "posture mean+std, standardized": np.array([stats(index[c["path"]], False) for c in sel]),
}
codes["style space (embed --remove-root-motion, the map's)"] = np.load(f"{out}/space.npy").astype(np.float64)
codes["posture mean+std, metres, root motion removed"] = without_root_motion(codes["posture mean+std, metres"])
codes["posture mean+std, standardized, root motion removed"] = without_root_motion(codes["posture mean+std, standardized"])
for name, c in codes.items():
    per = {}
    for ct in sorted(set(contents)):
        m = contents == ct
        if len(set(styles[m])) >= 2 and len(set(styles[m])) < m.sum(): per[ct] = round(float(silhouette_score(c[m], styles[m])), 4)
    print(json.dumps({"what": "style_silhouette", "code": name, "model": model, "clips": len(sel), "dim": c.shape[1],
                      "styles": len(set(styles)), "silhouette": round(float(silhouette_score(c, styles)), 4),
                      "chi": round(float(calinski_harabasz_score(c, styles)), 3), "per_content": per}), flush=True)
    if unseen:
        m = styles == unseen
        if not m.any(): sys.exit(f"--unseen {unseen}: no held-out clip of that style")
        two = np.where(m, unseen, "rest")
        print(json.dumps({"what": "unseen_style", "code": name, "model": model, "style": unseen, "clips": int(m.sum()),
                          "silhouette_vs_rest": round(float(silhouette_score(c, two)), 4),
                          "chi_vs_rest": round(float(calinski_harabasz_score(c, two)), 3),
                          "style_silhouette_samples": round(float(silhouette_samples(c, styles)[m].mean()), 4)}), flush=True)
PY
