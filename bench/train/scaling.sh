#!/usr/bin/env bash
# Data-parallel scaling on this machine (issue 11): the same global batches trained as
# 1 rank x 1 thread, 1 rank x 2 threads and 2 ranks x 1 thread (mpirun), interleaved
# ROUNDS times. Prints one JSON line per run (train --json: frames_per_s, train_s,
# allreduce_s) and a summary: frames/s, seconds per step and the all-reduce's share.
#   bench/train/scaling.sh [CONFIG] [STEPS] [ROUNDS] [BIN_DIR]   default compact 20 2 build/bin
set -euo pipefail
here="$(cd "$(dirname "$0")/../.." && pwd)"
config=${1:-compact}
steps=${2:-20}
rounds=${3:-2}
bin=${4:-$here/build/bin}
d2="$here/../shared/data/bandai/dataset-2"
[ -d "$d2" ] || { echo "scaling: no $d2" >&2; exit 1; }
command -v mpirun >/dev/null || { echo "scaling: no mpirun (apt-get install openmpi-bin)" >&2; exit 1; }
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_btl=self,vader
clips=""
for s in active elderly normal exhausted; do for i in 001 002 003; do clips="$clips $d2/dataset-2_walk_${s}_$i.bvh"; done; done
"$bin/flowstyle-cli" features $clips --out "$tmp/feat" >/dev/null
# --grad-shards 2 on every run: the same gradient (and summation order) whatever the split.
common="--data $tmp/feat --config $config --steps $steps --seed 1 --grad-shards 2 --eval-every 0 --checkpoint-every 0 --quiet --json"
echo "# $(nproc) cores, load $(cut -d' ' -f1-3 /proc/loadavg), $(date -u +%FT%TZ), $config, $steps steps" >&2
for r in $(seq 1 "$rounds"); do
  for layout in 1x1 1x2 2x1; do
    ranks=${layout%x*} threads=${layout#*x}
    if [ "$ranks" = 1 ]; then
      "$bin/flowstyle-cli" train $common --threads "$threads" --out "$tmp/m.fsm" >"$tmp/out.json"
    else
      mpirun --oversubscribe -np "$ranks" "$bin/flowstyle-cli" train $common --threads "$threads" --out "$tmp/m.fsm" >"$tmp/out.json"
    fi
    python3 -c 'import json,sys; j=json.loads(open(sys.argv[1]).read().strip().splitlines()[-1]); j["layout"]=sys.argv[2]; j["round"]=int(sys.argv[3]); print(json.dumps(j))' \
      "$tmp/out.json" "$layout" "$r"
  done
done | tee "$tmp/rows.jsonl"
python3 - "$tmp/rows.jsonl" >&2 <<'PY'
import json, statistics, sys
rows = [json.loads(l) for l in open(sys.argv[1])]
print("| layout (ranks x threads) | frames/s (median) | s/step | all-reduce s/step | all-reduce share |")
print("|---|---|---|---|---|")
base = None
for layout in ["1x1", "1x2", "2x1"]:
    rs = [r for r in rows if r["layout"] == layout]
    fps = statistics.median(r["frames_per_s"] for r in rs)
    sps = statistics.median(r["train_s"] / r["steps"] for r in rs)
    ar = statistics.median(r.get("allreduce_s", 0) / r["steps"] for r in rs)
    base = base or fps
    print(f"| {layout} | {fps:.0f} ({fps / base:.2f}x) | {sps:.3f} | {ar:.4f} | {100 * ar / sps:.1f}% |")
PY
