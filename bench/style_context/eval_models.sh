#!/usr/bin/env bash
# Issue 12's transfer figures for several models on the same held-out pairs: for each
# MODEL, `flowstyle-cli eval` with the best transfer settings of bench/results/style-start.md
# (start from S, temperature 0.7), 40 same-content + 40 cross-content dataset-2 pairs,
# --seed 1, at MAX_FRAMES frames (default 150; 300 = whole clips). One JSON per model in
# OUT (default bench/results), named eval-<tag>-f<frames>.json, and a summary row each.
#   bench/style_context/eval_models.sh [--frames N] [--out DIR] TAG=MODEL.fsm ...
set -euo pipefail
here="$(cd "$(dirname "$0")/../.." && pwd)"
frames=150 out="$here/bench/results"
while [ $# -gt 0 ]; do
  case "$1" in
    --frames) frames="$2"; shift 2 ;;
    --out) out="$2"; shift 2 ;;
    *) break ;;
  esac
done
[ $# -gt 0 ] || { echo "usage: $0 [--frames N] [--out DIR] TAG=MODEL.fsm ..." >&2; exit 2; }
cli="$here/build/bin/flowstyle-cli"
for arg in "$@"; do
  tag="${arg%%=*}" model="${arg#*=}"
  json="$out/eval-$tag-f$frames.json"
  "$cli" eval --model "$model" --data "$here/../shared/data/bandai/dataset-2" --max-pairs 40 --max-frames "$frames" \
    --seed 1 --threads 1 --json --style-start 1 --temperature 0.7 > "$json.tmp"
  mv "$json.tmp" "$json"
  /usr/bin/python3 - "$json" "$tag" <<'PY'
import json, sys
d = json.load(open(sys.argv[1]))
r = {(s["group"], s["method"]): s for s in d["summary"]}
for m in ("flow", "match_mean", "match_mean_spread"):
    a, b, al = r[("same", m)], r[("across", m)], r[("all", m)]
    print(f"| {sys.argv[2]} | {m} | {a['sra']:.2f} | {b['sra']:.2f} | {a['content_accuracy']:.2f} | {b['content_accuracy']:.2f} "
          f"| {al['sliding_ratio']:.2f} | {al['jitter_ratio']:.2f} | {al['nll_per_dim']:.2f} | {al['failed']} |")
print(f"held-out NLL {d['held_out_nll_per_dim']:.3f} nats/dim over {d['held_out_nll_frames']} frames", file=sys.stderr)
PY
done
