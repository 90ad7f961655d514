#!/usr/bin/env bash
# Issue 12's transfer figures with style adaptation (core/style/style_adaptation.h): one
# `flowstyle-cli eval` per row, the 40 same-content + 40 cross-content held-out dataset-2
# pairs of bench/results/style-start.md, 150 frames, one thread. Every row gets the eval
# options after TAG=; the JSON lands in OUT (default bench/results) as eval-adapt-<tag>.json.
#   bench/style_adaptation/eval.sh [--seed N] [--model M.fsm] [--out DIR] TAG="OPTIONS" ...
# The rows of bench/results/style-adaptation.md:
#   bench/style_adaptation/eval.sh cs="--temperature 0.7 --adapt-steps 300" \
#       cs-fl="--temperature 0.7 --adapt-steps 300 --foot-lock" \
#       base-cs="--temperature 0.7" base-ss="--temperature 0.7 --style-start 1"
set -euo pipefail
here="$(cd "$(dirname "$0")/../.." && pwd)"
seed=1 out="$here/bench/results" model="$here/assets/models/flowstyle.fsm"
while [ $# -gt 0 ]; do
  case "$1" in
    --seed) seed="$2"; shift 2 ;;
    --model) model="$2"; shift 2 ;;
    --out) out="$2"; shift 2 ;;
    *) break ;;
  esac
done
[ $# -gt 0 ] || { sed -n 2,11p "$0" >&2; exit 2; }
cli="$here/build/bin/flowstyle-cli"
for arg in "$@"; do
  tag="${arg%%=*}" opts="${arg#*=}"
  json="$out/eval-adapt-$tag-seed$seed.json"
  # shellcheck disable=SC2086 # the options are words
  "$cli" eval --model "$model" --data "$here/../shared/data/bandai/dataset-2" --max-pairs 40 --max-frames 150 \
    --seed "$seed" --threads 1 --json $opts > "$json.tmp"
  mv "$json.tmp" "$json"
  /usr/bin/python3 "$here/bench/style_adaptation/model_card.py" --row "$tag" "$json"
done
