#!/usr/bin/env bash
# Our flow benchmark and the PyTorch peer's bench.py in one run, then the ratios
# ours / best peer for train_step, encode and synthesize.
#
#   bench/flow_vs_peer.sh [--config compact|wen2021] [--quick] [--cli PATH] [--threads N]
#                         [--peer-json FILE]   (reuse a saved peer run instead of running it)
#
# Ours runs at --threads (default 2); the peer runs its usual 1- and 2-thread processes and
# reports best_<what> rows. When our run used AVX-512 (a FLOWSTYLE_NATIVE=ON build, or the
# row kernels' run-time choice on an AVX-512 CPU: "kernels":"avx512"), the peer runs with
# OPENBLAS_CORETYPE/OPENBLAS_L2_SIZE unset so OpenBLAS may use it too.
set -euo pipefail
here="$(cd "$(dirname "$0")/.." && pwd)"
config=compact quick="" threads=2 cli="" peer_json=""
while [ $# -gt 0 ]; do
  case "$1" in
    --config) config="$2"; shift 2 ;;
    --quick) quick="--quick"; shift ;;
    --threads) threads="$2"; shift 2 ;;
    --cli) cli="$2"; shift 2 ;;
    --peer-json) peer_json="$2"; shift 2 ;;
    *) echo "unknown argument $1" >&2; exit 2 ;;
  esac
done
if [ -z "$cli" ]; then
  for c in "$here"/build/bin/flowstyle-cli "$here"/build-*/bin/flowstyle-cli; do
    [ -x "$c" ] && { cli="$c"; break; }
  done
fi
[ -x "$cli" ] || { echo "flowstyle-cli not found; build it or pass --cli" >&2; exit 1; }
peer="$(cd "$here/../shared/bench/peer_torch" && pwd)"
out="$(mktemp -d)"
trap 'rm -rf "$out"' EXIT

echo "# ours: $cli bench flow --config $config --threads $threads $quick" >&2
"$cli" bench flow --config "$config" --threads "$threads" $quick --json | tee "$out/ours.jsonl"
if [ -n "$peer_json" ]; then
  cp "$peer_json" "$out/peer.jsonl"
else
  envs=()
  if grep -q -e '"isa":"avx512"' -e '"kernels":"avx512"' "$out/ours.jsonl"; then envs=(env -u OPENBLAS_CORETYPE -u OPENBLAS_L2_SIZE); fi
  echo "# peer: bench.py --config $config $quick" >&2
  (cd "$peer" && "${envs[@]}" /usr/bin/python3 bench.py --config "$config" $quick) | tee "$out/peer.jsonl"
fi
/usr/bin/python3 - "$out/ours.jsonl" "$out/peer.jsonl" <<'PY'
import json, sys
ours = {}
for line in open(sys.argv[1]):
    try: r = json.loads(line)
    except ValueError: continue
    ours[r["what"]] = r
peer = {}
for line in open(sys.argv[2]):
    try: r = json.loads(line)
    except ValueError: continue
    if r.get("what", "").startswith("best_"): peer[r["what"][5:]] = r
goal = {"train_step": 3, "encode": 3, "synthesize": 10}
for what in ("train_step", "encode", "synthesize"):
    o, p = ours.get(what), peer.get(what)
    if not o or not p or not p.get("median"):
        print(json.dumps({"what": "ratio_" + what, "error": "missing row"})); continue
    ratio = o["median"] / p["median"]
    print(json.dumps({"what": "ratio_" + what, "config": o["config"], "ours": o["median"], "peer_best": p["median"],
                      "peer_from": p.get("from_what"), "peer_threads": p.get("threads"), "ours_threads": o["threads"],
                      "isa": o.get("isa"), "kernels": o.get("kernels"), "ratio": round(ratio, 2), "goal": goal[what], "met": ratio >= goal[what]}))
PY
