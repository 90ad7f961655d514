#!/usr/bin/env bash
# GUI end to end, the Compare view: with --compare the Result viewport draws the content
# ghosted over the result (translucent mint, in the Result band only) and foot-contact
# markers (yellow/lime) at the result's toes, from the contacts the export plants (the
# dumped state counts them). Usage: bash compare.sh BIN_DIR SHARED_DIR SRC_DIR
# At 1200x700 the viewports span 25%-78% of the width (left panel 300 px, right column
# 260 px: editor.cpp's draw_ui), a third each.
source "$(dirname "$0")/setup.bash"
MODEL=$SRC_DIR/assets/models/flowstyle.fsm
[ -f "$MODEL" ] || { echo "compare: no shipped model at $MODEL"; exit 1; }

"$BIN_DIR/flowstyle" --model "$MODEL" --style "$STYLE" --content "$CONTENT" --size 1200x700 --frames 40 --compare --adapt-steps 20 \
  --screenshot "$TMP/shot.png" --dump-state "$TMP/state.json" 2> "$TMP/stderr.txt" || {
  echo "flowstyle exited with $?"; cat "$TMP/stderr.txt"; exit 1; }
"$PY" "$SRC_DIR/tests/gui/png_check.py" "$TMP/shot.png" 1200 700 --skeleton-in 0.26 0.42 0.44 0.60 0.62 0.78 \
  --ghost-in 0.62 0.78 --marker-in 0.62 0.78
# The controls: no ghost and no marker in the Style and Content viewports.
if "$PY" "$SRC_DIR/tests/gui/png_check.py" "$TMP/shot.png" 1200 700 --ghost-in 0.26 0.60 > /dev/null 2>&1; then
  echo "a ghost was found outside the Result viewport"; exit 1; fi
if "$PY" "$SRC_DIR/tests/gui/png_check.py" "$TMP/shot.png" 1200 700 --marker-in 0.26 0.60 > /dev/null 2>&1; then
  echo "contact markers were found outside the Result viewport"; exit 1; fi
"$PY" - "$TMP/state.json" <<'PYEOF'
import json, sys
s = json.load(open(sys.argv[1]))
assert s["compare"] == {"ghost_content": True, "contacts": True}, s["compare"]
assert s["result"]["synthesized"] and s["result"]["contacts"] > 0 and s["result"]["contacts_error"] == "", s["result"]
print("state ok:", s["result"]["contacts"], "contacts on the result")
PYEOF
echo "gui compare: ok"
