#!/usr/bin/env bash
# The transfer-quality experiment of issue 12 section 2 on the shipped model: one
# `flowstyle-cli eval` run per transfer variant, on the same held-out pairs (same --seed,
# --max-pairs, --max-frames), JSON into bench/results/eval-shipped-<variant>.json.
# usage: [TAG=-40] bench/eval_shipped.sh [BIN_DIR] [DATA] [MAX_PAIRS] [MAX_FRAMES] [VARIANT...]
# (TAG is appended to the file names: eval-shipped-<variant><TAG>.json)
set -euo pipefail
cd "$(dirname "$0")/.."
bin=${1:-build/bin}; data=${2:-../shared/data/bandai/dataset-2}; pairs=${3:-15}; frames=${4:-150}
shift $(( $# < 4 ? $# : 4 ))
declare -A args=(
  [plain]=""
  [zero-init]="--zero-init"
  [strength-0.5]="--strength 0.5"
  [strength-1.5]="--strength 1.5"
  [temperature-0.7]="--temperature 0.7"
  [statistics]="--latents statistics"
  [statistics-strength-1.5]="--latents statistics --strength 1.5"
  [sampled]="--latents sampled"
  [statistics-temperature-0.7]="--latents statistics --temperature 0.7"
  [style-start]="--style-start 1"
  [style-start-0.5-temperature-0.7]="--style-start 0.5 --temperature 0.7"
  [style-start-0.75-temperature-0.7]="--style-start 0.75 --temperature 0.7"
  [style-start-temperature-0.7]="--style-start 1 --temperature 0.7"
  [style-start-temperature-0.5]="--style-start 1 --temperature 0.5"
  [style-start-temperature-0.3]="--style-start 1 --temperature 0.3"
  [style-start-temperature-0]="--style-start 1 --temperature 0"
  [style-start-statistics]="--style-start 1 --latents statistics"
  [style-start-strength-1.5]="--style-start 1 --strength 1.5"
  [style-start-sampled-temperature-0.7]="--style-start 1 --latents sampled --temperature 0.7"
  [style-start-temperature-0.7-foot-lock]="--style-start 1 --temperature 0.7 --foot-lock"
)
variants=("$@")
[ ${#variants[@]} -eq 0 ] && variants=(plain zero-init strength-0.5 strength-1.5 temperature-0.7 statistics statistics-strength-1.5 sampled)
mkdir -p bench/results
for v in "${variants[@]}"; do
  out=bench/results/eval-shipped-$v${TAG:-}.json
  echo "== $v: ${args[$v]}" >&2
  # shellcheck disable=SC2086
  "$bin/flowstyle-cli" eval --data "$data" --max-pairs "$pairs" --max-frames "$frames" --seed 1 --threads 1 --json ${args[$v]} > "$out.tmp"
  mv "$out.tmp" "$out"
done
/usr/bin/python3 bench/eval_table.py bench/results "${TAG:-}" > "bench/results/eval-shipped${TAG:-}.md"
true
