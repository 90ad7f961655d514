#!/usr/bin/env bash
# GUI end to end with a model: the editor loads the model (assets/models/flowstyle.fsm, else
# a tiny one trained here with flowstyle-cli train), auto-synthesizes the style onto the
# content on its worker thread, draws the result in the Result viewport, exports it with
# --export; the dumped state says the result was synthesized, and the exported BVH is on
# the content's rig: its joints, frame count and Frame Time text. Usage: bash synthesis.sh BIN_DIR SHARED_DIR SRC_DIR
source "$(dirname "$0")/setup.bash"

MODEL=$SRC_DIR/assets/models/flowstyle.fsm
if [ ! -f "$MODEL" ]; then
  MODEL=$TMP/tiny.fsm
  if ! "$BIN_DIR/flowstyle-cli" train --data "$STYLE" "$CONTENT" "$OTHER" --out "$MODEL" --steps 10 --batch 32 \
       --test-fraction 0.34 --seed 1 >"$TMP/train.out" 2>"$TMP/train.err"; then
    cat "$TMP/train.err"; echo "synthesis: could not train a tiny model"; exit 1
  fi
fi
echo "synthesis: model $MODEL"

# --adapt-steps 20: the editor's option reaches the synthesis (library_folders.sh checks the
# default of 300), and the test takes 3 s instead of 30.
"$BIN_DIR/flowstyle" --model "$MODEL" --style "$STYLE" --content "$CONTENT" --size 1200x700 --frames 30 --adapt-steps 20 \
  --screenshot "$TMP/shot.png" --dump-state "$TMP/state.json" --export "$TMP/result.bvh" 2> "$TMP/stderr.txt" || {
  echo "flowstyle exited with $?"; cat "$TMP/stderr.txt"; exit 1; }
cat "$TMP/stderr.txt"
[ -s "$TMP/shot.png" ] || { echo "no screenshot written"; exit 1; }
[ -s "$TMP/result.bvh" ] || { echo "no exported result"; exit 1; }

# All three viewports (style, content, result) show a skeleton with both limb tints.
"$PY" "$SRC_DIR/tests/gui/png_check.py" "$TMP/shot.png" 1200 700 --skeleton-in 0.24 0.41 0.42 0.59 0.61 0.78

"$BIN_DIR/flowstyle-cli" info "$TMP/result.bvh" --json > "$TMP/info.json"
"$BIN_DIR/flowstyle-cli" info "$CONTENT" --json > "$TMP/info_c.json"
"$PY" - "$TMP/state.json" "$TMP/info.json" "$TMP/info_c.json" <<'PYEOF'
import json, sys
s = json.load(open(sys.argv[1])); i = json.load(open(sys.argv[2])); c = json.load(open(sys.argv[3]))
assert s["model"]["loaded"], s["model"]
r = s["result"]
assert r["synthesized"] and r["available"] and not r["busy"] and r["error"] == "", r
assert r["finite"] and r["extent_m"] > 0.5, r                    # a person-sized skeleton
assert r["frames"] == s["slots"]["content"]["display_frames"], (r, s["slots"]["content"])
assert r["style_latent_frames"] > 0 and r["completed"] == 1, r
assert r["adapt_steps"] == 20, r
assert r["export"]["ok"], r["export"]
assert s["error_modal"] == [], s["error_modal"]
# Exported on the content's own rig: its joints, channels and frame count.
assert i["frames"] == c["frames"] and i["joints"] == c["joints"] and i["channels"] == c["channels"], (i, c)
print("state ok:", r["name"], r["frames"], "frames,", round(r["seconds"] * 1000), "ms")
PYEOF
[ "$(grep -m1 'Frame Time' "$TMP/result.bvh" | tr -d '\r\t ')" = "$(grep -m1 'Frame Time' "$CONTENT" | tr -d '\r\t ')" ] \
  || { echo "the export's Frame Time is not the content's"; exit 1; }
echo "gui synthesis: ok"
