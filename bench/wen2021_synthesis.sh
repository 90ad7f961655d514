#!/usr/bin/env bash
# wen2021 batch-1 synthesis: the generic path (Eigen products), the fast fp32 path and bf16
# (core/flow/wen2021_synthesis.h), each on 1 and 2 threads, the PyTorch peer, and this
# machine's DRAM read bandwidth (bench/peak/read_bandwidth.cpp), interleaved for several
# rounds; the order within a round rotates, so a drift of the host counts against every side.
#
#   bench/wen2021_synthesis.sh [--rounds N] [--cli PATH] [--out FILE.jsonl] [--no-peer] [--peer-quick]
#   then: bench/wen2021_synthesis_table.py FILE.jsonl
#
# Each output line is {"side": ..., "round": N, "load1": ..., "others_during": ..., "row":
# <the bench's JSON row>}; others_during is the share of the two cores other processes
# took during the run (0 = a quiet machine; this host runs other jobs, so it is recorded,
# not waited out).
set -euo pipefail
here="$(cd "$(dirname "$0")/.." && pwd)"
rounds=3 cli="$here/build/bin/flowstyle-cli" out="" peer=1 peer_quick=""
while [ $# -gt 0 ]; do
  case "$1" in
    --rounds) rounds="$2"; shift 2 ;;
    --cli) cli="$2"; shift 2 ;;
    --out) out="$2"; shift 2 ;;
    --no-peer) peer=0; shift ;;
    --peer-quick) peer_quick="--quick"; shift ;;
    *) echo "unknown argument $1" >&2; exit 2 ;;
  esac
done
[ -x "$cli" ] || { echo "flowstyle-cli not found at $cli; pass --cli" >&2; exit 1; }
peer_dir="$(cd "$here/../shared/bench/peer_torch" && pwd)"
out=${out:-/dev/stdout}
. "$here/bench/others_share.sh"
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
g++ -O3 -march=native -pthread "$here/bench/peak/read_bandwidth.cpp" -o "$tmp/read_bw"
sides=(read-bw generic-1 fast-fp32-1 bf16-1 generic-2 fast-fp32-2 bf16-2)
[ "$peer" = 0 ] || sides+=(peer)
run_side() {
  local side=$1 t
  case "$side" in
    read-bw) "$tmp/read_bw" ;;
    peer) (cd "$peer_dir" && env -u OPENBLAS_CORETYPE -u OPENBLAS_L2_SIZE /usr/bin/python3 bench.py --config wen2021 --only inference $peer_quick) ;;
    *)
      t=${side##*-}
      case "$side" in
        generic-*) set -- --synthesis generic ;;
        fast-fp32-*) set -- --precision fp32 ;;
        bf16-*) set -- --precision bf16 ;;
      esac
      env -u FLOWSTYLE_ISA "$cli" bench flow --config wen2021 --only synthesize --threads "$t" --json "$@" ;;
  esac
}
n=${#sides[@]}
for ((r = 1; r <= rounds; ++r)); do
  for ((i = 0; i < n; ++i)); do
    side=${sides[$(((i + r - 1) % n))]}
    load=$(cut -d' ' -f1 /proc/loadavg)
    echo "# round $r $side (load $load)" >&2
    others_share_run "$tmp" "$tmp/rows" run_side "$side"
    echo "#   others' share of the cores during it: $others" >&2
    while IFS= read -r line; do
      case "$line" in
        \{*) printf '{"side":"%s","round":%d,"load1":%s,"others_during":%s,"row":%s}\n' \
                "$side" "$r" "$load" "$others" "$line" ;;
      esac
    done < "$tmp/rows" >> "$out"
  done
done
