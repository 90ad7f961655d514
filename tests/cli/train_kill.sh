#!/usr/bin/env bash
# Reliability of long training: a run killed with SIGKILL at a random moment and resumed
# from its last checkpoint (possibly more than once) ends with the same weights, bit for
# bit, as an uninterrupted run of the same steps, seed and thread count. Checkpoints are
# written atomically, so a kill mid-write leaves the previous one readable.
# Usage: train_kill.sh BIN_DIR SHARED_DIR SOURCE_DIR
source "$(dirname "$0")/cli_test.bash" "$@"
D2="$SHARED/data/bandai/dataset-2"
if [ ! -d "$D2" ]; then
  echo "train_kill: no $D2, skipped"
  exit 0
fi
weights() { /usr/bin/python3 "$SRC/tests/cli/fsm_weights.py" "$1"; }

CLIPS=""
for s in active elderly; do for i in 001 002; do CLIPS="$CLIPS $D2/dataset-2_walk_${s}_$i.bvh"; done; done
"$BIN" features $CLIPS --out "$T/feat" >/dev/null 2>"$T/feat.err" || { cat "$T/feat.err"; fail "features"; }
STEPS=40
COMMON="--data $T/feat --steps $STEPS --batch 32 --seed 11 --threads 1 --eval-every 0 --quiet --json"

# The uninterrupted reference.
"$BIN" train $COMMON --out "$T/ref.fsm" --checkpoint-every 0 >"$T/ref.json" 2>"$T/ref.err" \
  || { cat "$T/ref.err"; fail "reference run"; }
REF=$(weights "$T/ref.fsm") || fail "reading the reference model"

# Killed runs: a checkpoint about every step, SIGKILL after a random delay, then resume
# until the run completes (a kill before the first checkpoint starts again from scratch).
kills=0
for attempt in $(seq 1 12); do
  RESUME=""
  [ -s "$T/k.fsm.ckpt" ] && RESUME="--resume"
  "$BIN" train $COMMON --out "$T/k.fsm" --checkpoint-every 0.001 $RESUME >"$T/k.json" 2>"$T/k.err" &
  PID=$!
  if [ $kills -lt 2 ]; then
    sleep "$(/usr/bin/python3 -c 'import random; print(round(random.uniform(0.2, 1.2), 2))')"
    if kill -9 $PID 2>/dev/null; then
      wait $PID 2>/dev/null
      kills=$((kills + 1))
      continue
    fi
  fi
  wait $PID
  RC=$?
  [ $RC = 0 ] || { cat "$T/k.err"; fail "resumed run exited $RC"; }
  break
done
[ -s "$T/k.fsm" ] || fail "the killed-and-resumed run did not finish"
[ "$(/usr/bin/python3 -c "import json,sys; print(json.loads(open(sys.argv[1]).read().strip().splitlines()[-1])['steps'])" "$T/k.json")" = $STEPS ] \
  || fail "the resumed run did not end at step $STEPS"
GOT=$(weights "$T/k.fsm") || fail "reading the resumed model"
[ "$GOT" = "$REF" ] || fail "weights after $kills kill(s) and resume differ from the uninterrupted run"
echo "train_kill: ok ($kills kill(s) -9, weights identical to the uninterrupted run)"
