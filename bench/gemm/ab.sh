#!/usr/bin/env bash
# The blocked GEMM's benchmark rounds (bench/results/gemm.md): this build against a base
# build of the commit before it, fp32 against bf16, and the peer, in turns on one machine.
#   bench/gemm/ab.sh BASE_CLI NEW_CLI OUT.jsonl [ROUNDS]
# Each line of OUT.jsonl is one bench row with "side" and "round" added.
set -euo pipefail
here=$(cd "$(dirname "$0")/../.." && pwd)
base=${1:?base flowstyle-cli}; new=${2:?new flowstyle-cli}; out=${3:?out.jsonl}; rounds=${4:-2}
peer=$(cd "$here/../shared/bench/peer_torch" && pwd)
tag() { /usr/bin/python3 -c "
import json, sys
for line in sys.stdin:
    try: r = json.loads(line)
    except ValueError: continue
    r['side'], r['round'] = sys.argv[1], int(sys.argv[2]); print(json.dumps(r))" "$1" "$2" >>"$out"; }
for r in $(seq 1 "$rounds"); do
  "$base" bench flow --config wen2021 --json | tag base-wen2021 "$r"
  "$new" bench flow --config wen2021 --json | tag new-wen2021 "$r"
  "$new" bench flow --config wen2021 --precision bf16 --json | tag new-wen2021-bf16 "$r"
  (cd "$peer" && env -u OPENBLAS_CORETYPE -u OPENBLAS_L2_SIZE /usr/bin/python3 bench.py --config wen2021) | tag peer-wen2021-avx512 "$r"
  "$base" bench flow --config compact --json | tag base-compact "$r"
  "$new" bench flow --config compact --json | tag new-compact "$r"
done
