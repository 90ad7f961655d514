#!/usr/bin/env bash
# GUI end to end, the Model tab: --train-folder trains a new model on three sample clips
# in the background (the screenshot waits for it), the state shows a held-out NLL curve
# and the outcome, the model file it wrote loads in flowstyle-cli (info --model gives an
# NLL), and its checkpoint is next to it. Usage: bash train_model.sh BIN_DIR SHARED_DIR SRC_DIR
source "$(dirname "$0")/setup.bash"
mkdir -p "$TMP/clips"
cp "$STYLE" "$CONTENT" "$OTHER" "$TMP/clips/"

"$BIN_DIR/flowstyle" --no-model --style "$STYLE" --content "$CONTENT" --size 1200x800 --frames 5 \
  --train-folder "$TMP/clips" --train-out "$TMP/new.fsm" --train-steps 6 \
  --screenshot "$TMP/shot.png" --dump-state "$TMP/state.json" 2> "$TMP/stderr.txt" || {
  echo "flowstyle exited with $?"; cat "$TMP/stderr.txt"; exit 1; }
cat "$TMP/stderr.txt"
grep -q "training: Trained 6 steps" "$TMP/stderr.txt" || { echo "no training outcome on stderr"; exit 1; }
"$PY" "$SRC_DIR/tests/gui/png_check.py" "$TMP/shot.png" 1200 800
[ -f "$TMP/new.fsm.ckpt" ] || { echo "no checkpoint next to the model"; exit 1; }
"$BIN_DIR/flowstyle-cli" info "$CONTENT" --model "$TMP/new.fsm" --json > "$TMP/info.json"
"$PY" - "$TMP/state.json" "$TMP/info.json" <<'PYEOF'
import json, sys
s, i = json.load(open(sys.argv[1])), json.load(open(sys.argv[2]))
t = s["training"]
assert not t["busy"] and t["ok"] and t["phase"] == "done", t
assert len(t["curve_nll"]) >= 1 and t["curve_steps"][-1] == 6, t
assert t["outcome"]["steps"] == 6 and not t["outcome"]["interrupted"], t["outcome"]
assert "3 clips" in t["data"], t["data"]
assert i["nll"]["nll_per_dim"] is not None, i["nll"]
print("state ok: trained 6 steps,", len(t["curve_nll"]), "held-out points, last", round(t["curve_nll"][-1], 3))
PYEOF
echo "gui train_model: ok"
