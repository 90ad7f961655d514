#!/usr/bin/env bash
# GUI end to end, persistence: a first run writes $XDG_CONFIG_HOME/flowstyle/settings.json
# (recent clips and model, window size); a second run without --size opens the window at
# the saved size and lists the recent files; a corrupt settings file is reported (file
# and line, in the error modal), ignored, kept aside as settings.json.corrupt and
# replaced by a valid one. Usage: bash settings.sh BIN_DIR SHARED_DIR SRC_DIR
source "$(dirname "$0")/setup.bash"
CFG=$XDG_CONFIG_HOME/flowstyle/settings.json

"$BIN_DIR/flowstyle" --no-model --style "$STYLE" --content "$CONTENT" --size 1000x640 --frames 3 \
  --screenshot "$TMP/one.png" 2> "$TMP/one.err" || { echo "first run exited with $?"; cat "$TMP/one.err"; exit 1; }
[ -s "$CFG" ] || { cat "$TMP/one.err"; echo "no settings written to $CFG"; exit 1; }
ls "$(dirname "$CFG")" | grep -q tmp && { echo "a temporary file was left next to the settings"; exit 1; }

"$BIN_DIR/flowstyle" --no-model --frames 3 --screenshot "$TMP/two.png" --dump-state "$TMP/two.json" 2> "$TMP/two.err" || {
  echo "second run exited with $?"; cat "$TMP/two.err"; exit 1; }
"$PY" "$SRC_DIR/tests/gui/png_check.py" "$TMP/two.png" 1000 640

printf '{\n  "recent_clips": ["a.bvh",\n  oops\n}\n' > "$CFG"
"$BIN_DIR/flowstyle" --no-model --content "$CONTENT" --size 800x600 --frames 3 --screenshot "$TMP/three.png" \
  --dump-state "$TMP/three.json" 2> "$TMP/three.err" || { echo "run on a corrupt settings file exited with $?"; cat "$TMP/three.err"; exit 1; }
cat "$TMP/three.err"
grep -q "settings ignored: .*settings.json:3:" "$TMP/three.err" || { echo "stderr lacks settings.json:3: error"; exit 1; }
[ -f "$CFG.corrupt" ] || { echo "the corrupt file was not kept aside"; exit 1; }

"$PY" - "$CFG" "$TMP/two.json" "$TMP/three.json" "$STYLE" "$CONTENT" <<'PYEOF'
import json, os, sys
cfg, two, three = json.load(open(sys.argv[1])), json.load(open(sys.argv[2])), json.load(open(sys.argv[3]))
style, content = os.path.realpath(sys.argv[4]), os.path.realpath(sys.argv[5])
assert two["window"] == {"width": 1000, "height": 640}, two["window"]         # the saved size
recent = [os.path.realpath(p) for p in two["settings"]["recent_clips"]]
assert style in recent and content in recent, recent
assert any("settings.json:3:" in e for e in three["error_modal"]), three["error_modal"]
assert three["settings"]["recent_clips"] == [sys.argv[5]] or os.path.realpath(three["settings"]["recent_clips"][0]) == content, three["settings"]
assert cfg["window"] == {"width": 800, "height": 600}, cfg                  # rewritten, valid
print("settings ok:", len(recent), "recent clips; corrupt file reported and replaced")
PYEOF
echo "gui settings: ok"
