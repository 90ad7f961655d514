#!/usr/bin/env bash
# Held-out NLL under the same wall-clock budget: flowstyle vs the PyTorch peer.
#
#   bench/quality_vs_peer.sh CONFIG MINUTES [DATA...]
#
# Exports features once (flowstyle-cli features), then trains the peer (train.py --minutes)
# and flowstyle (flowstyle-cli train --minutes) on the same export side by side, with the
# same thread count and seed (SEED, default 0), and prints one JSON line with both held-out
# figures. Held-out figure for both: mean -log p / 63 over every held-out frame with 10
# earlier frames, on the export's split.npy, in standardized units.
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
config=${1:?config}; minutes=${2:?minutes}; shift 2
data=("$@"); ((${#data[@]})) || data=("$here/../shared/data/bandai")
peer=${PEER_DIR:-$here/../shared/bench/peer_torch}
bin=${BIN_DIR:-$here/build/bin}
out=${OUT_DIR:-$here/bench/out/quality-$config}
threads=${THREADS:-1}
seed=${SEED:-0}
mkdir -p "$out"
out=$(cd "$out" && pwd)   # the peer runs from its own folder: absolute paths only
# DATA may be a features directory already (poses.npy inside) or BVH folders/files.
if [[ ${#data[@]} -eq 1 && -f ${data[0]}/poses.npy ]]; then
  feats=$(cd "${data[0]}" && pwd)
else
  feats=$out/features
  [[ -f $feats/poses.npy ]] || "$bin/flowstyle-cli" features "${data[@]}" --out "$feats" >&2
fi

# Both sides train at the same time, THREADS threads each (default 1: one core each on a
# 2-core machine), so they share whatever else the machine is doing.
echo "# peer and flowstyle: --config $config --minutes $minutes --threads $threads, side by side" >&2
(cd "$peer" && /usr/bin/python3 train.py --data "$feats" --config "$config" --minutes "$minutes" \
   --seed "$seed" --threads "$threads" --out "$out/peer.pt") > "$out/peer.jsonl" 2> "$out/peer.err" &
peer_pid=$!
# The peer trains wen2021 windows at positions 0..21 only; ours by default at every position
# (FlowConfig::positions). Like for like here: the reference's positions.
ours_config=$config
if [[ $config == wen2021 ]]; then
  ours_config=$out/wen2021-reference.json
  echo '{"name": "wen2021", "conditioner": "wen2021", "positions": 0}' > "$ours_config"
fi
"$bin/flowstyle-cli" train --data "$feats" --config "$ours_config" --minutes "$minutes" --seed "$seed" \
   --threads "$threads" --out "$out/flowstyle.fsm" --log "$out/flowstyle.csv" > "$out/flowstyle.out" 2>&1
wait "$peer_pid"
peer_nll=$(grep '"final"' "$out/peer.jsonl" | sed -E 's/.*"test_nll_per_dim": ([-0-9.e+]+).*/\1/')
ours=$("$bin/flowstyle-cli" nll --model "$out/flowstyle.fsm" --data "$feats" --json)
echo "$ours" > "$out/flowstyle-nll.json"
our_nll=$(sed -E 's/.*"nll_per_dim": ?([-0-9.e+]+).*/\1/' <<<"$ours")

printf '{"what":"quality","config":"%s","minutes":%s,"threads":%s,"seed":%s,"peer_test_nll_per_dim":%s,"flowstyle_test_nll_per_dim":%s}\n' \
  "$config" "$minutes" "$threads" "$seed" "$peer_nll" "$our_nll"
