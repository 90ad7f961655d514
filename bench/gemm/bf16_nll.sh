#!/usr/bin/env bash
# bf16 against fp32 training, wen2021, same steps, 3 seeds (issue 11). Each run: 2 threads,
# 80 steps, warm-up 40 (the default 1,000-step warm-up would leave 80 steps at lr ~1e-5),
# held-out NLL on the export's split at the end.
set -euo pipefail
cli=/work/main/build/bin/flowstyle-cli
for seed in 0 1 2; do
  for prec in fp32 bf16; do
    out=/work/runs/bf16/s$seed-$prec
    [[ -f $out.json ]] && continue
    $cli train --data /work/runs/bf16/features --config wen2021 --steps 80 --warmup 40 --seed $seed --threads 2 \
      --precision $prec --out $out.fsm --log $out.csv --eval-every 0 --json --quiet > $out.json 2> $out.err
  done
done
