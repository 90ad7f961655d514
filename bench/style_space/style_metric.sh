#!/usr/bin/env bash
# The style metric (core/style/style_metric.h) as the C++ fits it: `flowstyle-cli metric`
# over a library's training split, seeds 0..N-1, then the 83 held-out Bandai locomotion
# clips mapped by `embed --metric` and scored by style label with scikit-learn (labels
# only score). One JSON row per fit.
#   bench/style_space/style_metric.sh --features DIR [--model M.fsm] [--data PATH] [--seeds N] [--out ROWS.jsonl]
# (DIR from `flowstyle-cli features ../shared/data/bandai --out DIR`: its labels.json says
# which clips are held out; about a minute per fit on 2 cores.)
set -euo pipefail
ROOT="$(cd "$(dirname "$0")/../.." && pwd)"
CLI="$ROOT/build/bin/flowstyle-cli"
MODEL="$ROOT/assets/models/flowstyle.fsm"; DATA="$ROOT/../shared/data/bandai/dataset-2"; SEEDS=4; OUT=/dev/stdout; FEATURES=
while [ $# -gt 0 ]; do
  case "$1" in
    --features) FEATURES="$2"; shift 2 ;;
    --model) MODEL="$2"; shift 2 ;;
    --data) DATA="$2"; shift 2 ;;
    --seeds) SEEDS="$2"; shift 2 ;;
    --out) OUT="$2"; shift 2 ;;
    *) echo "style_metric.sh: unknown option $1" >&2; exit 2 ;;
  esac
done
[ -n "$FEATURES" ] || { echo "style_metric.sh: --features DIR is required" >&2; exit 2; }
T=$(mktemp -d); trap 'rm -rf "$T"' EXIT
PYTHONPATH="$ROOT/bench/style_space" /usr/bin/python3 -c "import window_codes; window_codes.print_held_out('$FEATURES')" >"$T/held.txt"
: >"$T/rows.jsonl"
for s in $(seq 0 $((SEEDS - 1))); do
  (cd "$ROOT" && "$CLI" metric --model "$MODEL" --data "$DATA" --out "$T/m.fsm" --seed "$s" --json) >"$T/fit.json"
  (cd "$ROOT" && "$CLI" embed --model "$T/m.fsm" --metric $(cut -d' ' -f1 "$T/held.txt") --out "$T/held.npy") >/dev/null
  /usr/bin/python3 -c "
import json, numpy as np
from sklearn.metrics import silhouette_score, calinski_harabasz_score
fit = json.load(open('$T/fit.json')); rows = [l.split() for l in open('$T/held.txt')]
Y = np.load('$T/held.npy'); s = np.array([r[1] for r in rows]); c = np.array([r[2] for r in rows])
print(json.dumps(dict(what='style_metric', data='$DATA'.split('/shared/')[-1], seed=$s, fit_clips=fit['clips'], groups=fit['groups'],
                      untied_clips=fit['untied_clips'], dims=fit['dims'], fit_seconds=round(fit['seconds'], 1), clips=len(rows),
                      silhouette=round(float(silhouette_score(Y, s)), 3), chi=round(float(calinski_harabasz_score(Y, s)), 1),
                      within={k: round(float(silhouette_score(Y[c == k], s[c == k])), 2) for k in sorted(set(c))})))
" >>"$T/rows.jsonl"
done
cat "$T/rows.jsonl" >"$OUT"
