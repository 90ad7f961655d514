#!/usr/bin/env bash
# The row kernels' run-time dispatch (core/flow/isa.h) on the default build: the same
# binary with FLOWSTYLE_ISA=avx2 (the AVX2 path, what the default build ran before the
# dispatch) and with its own choice, interleaved with the PyTorch peer, for several rounds.
#
#   bench/isa_dispatch.sh [--config compact|wen2021] [--rounds N] [--quick] [--only train|inference]
#                         [--cli PATH] [--base-cli PATH] [--out FILE.jsonl] [--peer none|haswell|avx512|both]
#
# Each output line is {"side": ..., "round": N, "idle_before": ..., "load1": ...,
# "others_during": ..., "peak_before": ..., "peak_after": ..., "l3_before": ..., "l3_after": ...,
# "row": <the bench's JSON row>}: others_during is the share of the two cores that other
# processes took while the run went (0 = a quiet machine); peak_* are the two-thread FMA
# peak (bench/peak/fma_peak.cpp, GFLOP/s, 0.6 s) and l3_* the two-thread read bandwidth of
# an 8 MiB array, which stays in the L3 (bench/peak/read_bandwidth.cpp 8, GB/s, 0.1 s), just
# before and after it. This host's speed drifts by up to 1.5x within minutes with nothing
# else running and no steal time in /proc/stat; the probes say which part of it drifts, and
# the table also puts every run at the same FMA ceiling.
# Sides: base (--base-cli: a build from before the dispatch, e.g. main's), ours-avx2,
# ours-dispatch, peer-haswell (OPENBLAS_CORETYPE=Haswell as this
# machine's environment sets it: OpenBLAS's AVX2 kernels), peer-avx512 (OpenBLAS free to
# pick its AVX-512 kernels, as bench/flow_vs_peer.sh runs it against AVX-512 builds).
# The order within a round rotates, so a drift of the host counts against every side.
set -euo pipefail
here="$(cd "$(dirname "$0")/.." && pwd)"
config=compact rounds=3 quick="" only="" cli="$here/build/bin/flowstyle-cli" base_cli="" out="" peer=both
while [ $# -gt 0 ]; do
  case "$1" in
    --config) config="$2"; shift 2 ;;
    --rounds) rounds="$2"; shift 2 ;;
    --quick) quick="--quick"; shift ;;
    --only) only="$2"; shift 2 ;;
    --cli) cli="$2"; shift 2 ;;
    --base-cli) base_cli="$2"; shift 2 ;;
    --out) out="$2"; shift 2 ;;
    --peer) peer="$2"; shift 2 ;;
    *) echo "unknown argument $1" >&2; exit 2 ;;
  esac
done
[ -x "$cli" ] || { echo "flowstyle-cli not found at $cli; pass --cli" >&2; exit 1; }
peer_dir="$(cd "$here/../shared/bench/peer_torch" && pwd)"
out=${out:-/dev/stdout}
sides=(ours-avx2 ours-dispatch)
[ -z "$base_cli" ] || sides=(base "${sides[@]}")
case "$peer" in
  none) ;;
  haswell) sides+=(peer-haswell) ;;
  avx512) sides+=(peer-avx512) ;;
  both) sides+=(peer-haswell peer-avx512) ;;
  *) echo "--peer: none, haswell, avx512 or both" >&2; exit 2 ;;
esac
run_side() {
  local side=$1
  case "$side" in
    base) env -u FLOWSTYLE_ISA "$base_cli" bench flow --config "$config" --threads 2 $quick ${only:+--only "$only"} --json ;;
    ours-avx2) FLOWSTYLE_ISA=avx2 "$cli" bench flow --config "$config" --threads 2 $quick ${only:+--only "$only"} --json ;;
    ours-dispatch) env -u FLOWSTYLE_ISA "$cli" bench flow --config "$config" --threads 2 $quick ${only:+--only "$only"} --json ;;
    peer-haswell) (cd "$peer_dir" && OPENBLAS_CORETYPE=Haswell /usr/bin/python3 bench.py --config "$config" $quick ${only:+--only "$only"}) ;;
    peer-avx512) (cd "$peer_dir" && env -u OPENBLAS_CORETYPE -u OPENBLAS_L2_SIZE /usr/bin/python3 bench.py --config "$config" $quick ${only:+--only "$only"}) ;;
  esac
}
# Before each run: wait (up to 10 minutes) until the cores were at least 90 % idle over 3 s,
# so another job's build does not land inside one side's numbers; the idle share found is
# recorded with the row.
idle_share() {   # fraction of CPU time idle over 3 s, from /proc/stat
  local a b
  a=($(head -1 /proc/stat)); sleep 3; b=($(head -1 /proc/stat))
  local tot=0 j
  for j in 1 2 3 4 5 6 7 8; do tot=$((tot + b[j] - a[j])); done
  awk -v idle=$((b[4] + b[5] - a[4] - a[5])) -v tot="$tot" 'BEGIN { printf "%.2f", tot ? idle / tot : 0 }'
}
wait_quiet() {
  local t0=$SECONDS
  while :; do
    idle=$(idle_share)
    awk -v i="$idle" 'BEGIN { exit !(i >= 0.9) }' && return
    [ $((SECONDS - t0)) -lt 600 ] || { echo "# still busy after 10 min (idle $idle); running anyway" >&2; return; }
  done
}
. "$here/bench/others_share.sh"
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
g++ -O2 -march=native -pthread "$here/bench/peak/fma_peak.cpp" -o "$tmp/fma_peak" 2>/dev/null || echo "# no g++: no peak probe" >&2
g++ -O3 -march=native -pthread "$here/bench/peak/read_bandwidth.cpp" -o "$tmp/read_bw" 2>/dev/null || echo "# no g++: no L3 probe" >&2
probe() {   # probe BINARY ARGS KEY: this moment's two-thread figure, or null
  local bin=$1 args=$2 key=$3 v=""
  [ -x "$bin" ] && v=$("$bin" $args | sed -n "s/.*\"threads\":2,\"$key\":\([0-9.]*\).*/\1/p")
  echo "${v:-null}"
}
peak() { probe "$tmp/fma_peak" 2 gflop_per_s; }   # GFLOP/s
l3() { probe "$tmp/read_bw" 8 gb_per_s; }          # GB/s
n=${#sides[@]}
for ((r = 1; r <= rounds; ++r)); do
  for ((i = 0; i < n; ++i)); do
    side=${sides[$(((i + r - 1) % n))]}
    wait_quiet
    load=$(cut -d' ' -f1 /proc/loadavg)
    echo "# round $r $side (idle $idle, load $load)" >&2
    peak_before=$(peak) l3_before=$(l3)
    others_share_run "$tmp" "$tmp/rows" run_side "$side"
    peak_after=$(peak) l3_after=$(l3)
    echo "#   others' share of the cores during it: $others; FMA peak $peak_before -> $peak_after GFLOP/s; L3 read $l3_before -> $l3_after GB/s" >&2
    while IFS= read -r line; do
      case "$line" in
        \{*) printf '{"side":"%s","round":%d,"idle_before":%s,"load1":%s,"others_during":%s,"peak_before":%s,"peak_after":%s,"l3_before":%s,"l3_after":%s,"row":%s}\n' \
                "$side" "$r" "$idle" "$load" "$others" "$peak_before" "$peak_after" "$l3_before" "$l3_after" "$line" ;;
      esac
    done < "$tmp/rows" >> "$out"
  done
done
