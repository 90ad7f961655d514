#!/usr/bin/env bash
# bf16 against fp32 training, wen2021, the same steps, 3 seeds (issue 11; bench/results/gemm.md).
#   bench/gemm/bf16_nll.sh FEATURES_DIR OUT_DIR
# FEATURES_DIR: a `flowstyle-cli features` export (the held-out figure uses its split). Each
# run: 2 threads, 80 steps, warm-up 40 (the default 1,000-step warm-up would leave 80 steps
# at a learning rate near 1e-5), the held-out NLL at the end, one JSON line per run in
# OUT_DIR/s<seed>-<precision>.json. Runs already there are kept.
set -euo pipefail
here=$(cd "$(dirname "$0")/../.." && pwd)
feats=${1:?features dir}; out=${2:?out dir}
cli=${CLI:-$here/build/bin/flowstyle-cli}
mkdir -p "$out"
for seed in 0 1 2; do
  for prec in fp32 bf16; do
    run=$out/s$seed-$prec
    [[ -s $run.json ]] && continue
    "$cli" train --data "$feats" --config wen2021 --steps 80 --warmup 40 --seed $seed --threads 2 \
      --precision $prec --out "$run.fsm" --log "$run.csv" --eval-every 0 --json --quiet > "$run.json" 2> "$run.err"
    rm -f "$run.fsm" "$run.fsm.ckpt"   # 340 MB and 1 GB each; the figures are in the JSON
  done
done
