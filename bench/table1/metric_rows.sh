#!/usr/bin/env bash
# Table 1's rows through the style metric (stop 35, bench/results/table1.md): for each model
# of table1.sh's DIR (baseline, lstm, compact, compact-no-STYLE), `flowstyle-cli metric` fit
# on dataset 2's training split (without STYLE for the model trained without it: it is
# unseen by both), then the 83 held-out locomotion clips by `embed --metric` and by
# `embed --remove-root-motion` (the map without a metric), scored by style label with
# scikit-learn; for `compact` with and without STYLE also STYLE's own clips: their mean
# silhouette (samples), how many have a clip of their own style as nearest neighbour, and
# STYLE against the rest (two labels, as silhouette.sh --unseen).
#   bench/table1/metric_rows.sh --dir DIR --features FEATURES [--unseen feminine] [--seed S] [--cli PATH] > rows.jsonl
set -euo pipefail
here="$(cd "$(dirname "$0")/../.." && pwd)"
dir= feat= unseen=feminine seed=0 cli="$here/build/bin/flowstyle-cli"
while [ $# -gt 0 ]; do
  case "$1" in
    --dir) dir="$2"; shift 2 ;;
    --features) feat="$2"; shift 2 ;;
    --unseen) unseen="$2"; shift 2 ;;
    --seed) seed="$2"; shift 2 ;;
    --cli) cli="$2"; shift 2 ;;
    *) echo "unknown argument $1" >&2; exit 2 ;;
  esac
done
[ -n "$dir" ] && [ -n "$feat" ] || { echo "metric_rows.sh: --dir and --features are required" >&2; exit 2; }
t=$(mktemp -d); trap 'rm -rf "$t"' EXIT
d2="$here/../shared/data/bandai/dataset-2"
PYTHONPATH="$here/bench/style_space" /usr/bin/python3 -c "import window_codes; window_codes.print_held_out('$feat')" >"$t/held.txt"
held=$(cut -d' ' -f1 "$t/held.txt")
for m in baseline lstm compact "compact-no-$unseen"; do
  [ -f "$dir/$m.fsm" ] || { echo "metric_rows.sh: no $dir/$m.fsm" >&2; exit 1; }
  exclude=(); [ "$m" = "compact-no-$unseen" ] && exclude=(--exclude-style "$unseen")
  (cd "$here" && "$cli" metric --model "$dir/$m.fsm" --data "$d2" "${exclude[@]}" --seed "$seed" --out "$t/m.fsm" --json) >"$t/fit.json"
  (cd "$here" && "$cli" embed --model "$t/m.fsm" --metric $held --out "$t/metric.npy") >/dev/null
  (cd "$here" && "$cli" embed --model "$t/m.fsm" --remove-root-motion $held --out "$t/map.npy") >/dev/null
  /usr/bin/python3 -c "
import json, numpy as np
from sklearn.metrics import calinski_harabasz_score, silhouette_samples, silhouette_score
rows = [l.split() for l in open('$t/held.txt')]; s = np.array([r[1] for r in rows])
fit = json.load(open('$t/fit.json'))
out = dict(what='table1_metric', model='$m', seed=$seed, fit_clips=fit['clips'], groups=fit['groups'], untied_clips=fit['untied_clips'], clips=len(rows))
for name in ('metric', 'map'):
    Y = np.load('$t/' + name + '.npy').astype(np.float64)
    out[name] = dict(silhouette=round(float(silhouette_score(Y, s)), 3), chi=round(float(calinski_harabasz_score(Y, s)), 1))
    if '$m' in ('compact', 'compact-no-$unseen'):   # the style unseen, and the same style seen
        u = s == '$unseen'
        d = ((Y[:, None] - Y[None]) ** 2).sum(-1); np.fill_diagonal(d, np.inf)
        out[name]['$unseen'] = dict(clips=int(u.sum()), mean_silhouette=round(float(silhouette_samples(Y, s)[u].mean()), 3),
                                    nearest_is_own_style=int((s[d.argmin(1)] == s)[u].sum()),
                                    vs_rest_silhouette=round(float(silhouette_score(Y, u)), 3),
                                    vs_rest_chi=round(float(calinski_harabasz_score(Y, u)), 1))
print(json.dumps(out))
"
done
