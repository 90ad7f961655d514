#!/usr/bin/env bash
# The paper's Table 1 on the Bandai data (bench/results/table1.md): the `baseline`, `lstm`
# and `compact` configurations trained for the same time on the same features, one at a
# time, one thread each, then scored by style label on the held-out locomotion clips
# (bench/style_space/silhouette.sh); and the unseen-style test: `compact` trained on features
# without one style, its codes scored with that style against the rest.
#
#   bench/table1/table1.sh [--minutes M] [--unseen STYLE] [--out DIR] [--cli PATH] [--score-only]
# Defaults: 12 minutes, unseen style feminine (no counterpart among dataset-1's styles),
# DIR ./table1-runs. Trains in the foreground (about 4 x M minutes): run it under nohup.
# Writes DIR/<config>.fsm, .json (the trainer's final line, held-out NLL), .log, .csv, and
# DIR/scores.jsonl (silhouette.sh's rows, one "model" per run).
set -euo pipefail
here="$(cd "$(dirname "$0")/../.." && pwd)"
minutes=12 unseen=feminine out=./table1-runs cli="$here/build/bin/flowstyle-cli" score_only=0
while [ $# -gt 0 ]; do
  case "$1" in
    --minutes) minutes="$2"; shift 2 ;;
    --unseen) unseen="$2"; shift 2 ;;
    --out) out="$2"; shift 2 ;;
    --cli) cli="$2"; shift 2 ;;
    --score-only) score_only=1; shift ;;
    *) echo "unknown argument $1" >&2; exit 2 ;;
  esac
done
mkdir -p "$out"
data="$here/../shared/data/bandai"
feat="$out/features" feat_wo="$out/features-no-$unseen"
[ -f "$feat/labels.json" ] || "$cli" features "$data" --out "$feat" > "$out/features.log"
if [ "$score_only" = 0 ]; then
  for cfg in baseline compact lstm; do
    "$cli" train --data "$feat" --out "$out/$cfg.fsm" --config "$cfg" --minutes "$minutes" --threads 1 --seed 0 \
      --log "$out/$cfg.csv" --json > "$out/$cfg.json" 2> "$out/$cfg.log"
  done
  [ -f "$feat_wo/labels.json" ] || "$cli" features "$data" --out "$feat_wo" --exclude-style "$unseen" > "$out/features-no-$unseen.log"
  "$cli" train --data "$feat_wo" --out "$out/compact-no-$unseen.fsm" --config compact --minutes "$minutes" --threads 1 \
    --seed 0 --log "$out/compact-no-$unseen.csv" --json > "$out/compact-no-$unseen.json" 2> "$out/compact-no-$unseen.log"
fi
# Scores: every model on the same held-out clips of the full features' split (the split
# hashes file names, so the runs without a style hold out the same clips of the others).
: > "$out/scores.jsonl"
for m in baseline lstm compact compact-no-$unseen; do
  "$here/bench/style_space/silhouette.sh" --model "$out/$m.fsm" --features "$feat" --cli "$cli" --unseen "$unseen" \
    >> "$out/scores.jsonl"
done
echo "wrote $out/scores.jsonl" >&2
