#!/usr/bin/env bash
# GUI end to end: open two real clips, render 30 frames, save the window, check the PNG
# (size, not blank, both skeletons drawn with left/right tints) and the dumped UI state.
# Usage: bash screenshot.sh BIN_DIR SHARED_DIR SRC_DIR
source "$(dirname "$0")/setup.bash"

# --no-model: this test pins the editor without synthesis (tests/gui/synthesis.sh has it).
"$BIN_DIR/flowstyle" --no-model --style "$STYLE" --content "$CONTENT" --size 1200x700 --frames 30 \
  --screenshot "$TMP/shot.png" --dump-state "$TMP/state.json" 2> "$TMP/stderr.txt" || {
  echo "flowstyle exited with $?"; cat "$TMP/stderr.txt"; exit 1; }
cat "$TMP/stderr.txt"
[ -s "$TMP/shot.png" ] || { echo "no screenshot written"; exit 1; }

# Layout: clips panel is the left 24% (>= 300 px), then three equal viewports; the style
# and content viewports are the first two; the result viewport (no model yet) is the control.
"$PY" "$SRC_DIR/tests/gui/png_check.py" "$TMP/shot.png" 1200 700 --skeleton-in 0.24 0.41 0.42 0.59 --empty-in 0.61 0.78

"$PY" - "$TMP/state.json" <<'PYEOF'
import json, sys
s = json.load(open(sys.argv[1]))
assert s["window"] == {"width": 1200, "height": 700}, s["window"]
for key in ("style", "content"):
    slot = s["slots"][key]
    assert slot["loaded"], (key, slot)
    assert slot["error"] == "", (key, slot["error"])
    assert slot["frames"] > 0 and slot["display_frames"] > 0, slot
    assert slot["display"] in ("canonical", "raw_fk"), slot
assert s["error_modal"] == [], s["error_modal"]
# 30 frames rendered after loading at a fixed 1/30 s step: the shared 30 fps playhead is
# exactly one second in.
assert s["timeline"]["duration_s"] > 0 and s["timeline"]["frame"] == 30, s["timeline"]
assert s["timeline"]["fps"] == 30 and s["timeline"]["playing"], s["timeline"]
assert s["result"]["available"] is False and s["model"]["loaded"] is False, s["result"]
print("state ok:", {k: (v["name"], v["display"], v["display_frames"]) for k, v in s["slots"].items()})
PYEOF
echo "gui screenshot: ok"
