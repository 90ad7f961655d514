#!/usr/bin/env bash
# GUI end to end: a malformed BVH, a missing file and a truncated model must not crash the editor. It exits
# 0 after the screenshot, prints the error with file:line:col on stderr, shows it (the
# dumped UI state has it in the slot and in the error modal) and still loads the good clip.
# Usage: bash bad_clip.sh BIN_DIR SHARED_DIR SRC_DIR
source "$(dirname "$0")/setup.bash"
GOOD=$CONTENT

# Line 4, after OFFSET: a word where a number must be.
printf 'HIERARCHY\nROOT Hips\n{\n\tOFFSET 0.0 abc 0.0\n\tCHANNELS 3 Xposition Yposition Zposition\n}\nMOTION\nFrames: 1\nFrame Time: 0.033333\n0 0 0\n' > "$TMP/broken.bvh"

"$BIN_DIR/flowstyle" --style "$TMP/broken.bvh" --content "$GOOD" --size 1024x640 --frames 5 \
  --screenshot "$TMP/shot.png" --dump-state "$TMP/state.json" 2> "$TMP/stderr.txt" || {
  echo "flowstyle exited with $? on a malformed clip"; cat "$TMP/stderr.txt"; exit 1; }
cat "$TMP/stderr.txt"
grep -Eq "broken\.bvh:4:[0-9]+: " "$TMP/stderr.txt" || { echo "stderr lacks broken.bvh:4:COL: error"; exit 1; }
"$PY" "$SRC_DIR/tests/gui/png_check.py" "$TMP/shot.png" 1024 640

"$PY" - "$TMP/state.json" <<'PYEOF'
import json, sys
s = json.load(open(sys.argv[1]))
style, content = s["slots"]["style"], s["slots"]["content"]
assert not style["loaded"] and "broken.bvh:4:" in style["error"], style
assert s["error_modal"] and "broken.bvh:4:" in s["error_modal"][0], s["error_modal"]
assert content["loaded"] and content["error"] == "", content
print("state ok: style error:", style["error"])
PYEOF

# A file that does not exist, and one that is binary junk: both errors, exit 0.
head -c 4096 /dev/urandom > "$TMP/junk.bvh"
"$BIN_DIR/flowstyle" --style "$TMP/nope.bvh" --content "$TMP/junk.bvh" --size 800x600 --frames 3 \
  --screenshot "$TMP/shot2.png" --dump-state "$TMP/state2.json" 2> "$TMP/stderr2.txt" || {
  echo "flowstyle exited with $? on missing/junk clips"; cat "$TMP/stderr2.txt"; exit 1; }
cat "$TMP/stderr2.txt"
"$PY" - "$TMP/state2.json" <<'PYEOF'
import json, sys
s = json.load(open(sys.argv[1]))
for key, name in (("style", "nope.bvh"), ("content", "junk.bvh")):
    slot = s["slots"][key]
    assert not slot["loaded"] and name in slot["error"], (key, slot)
assert len(s["error_modal"]) == 2, s["error_modal"]
print("state ok: missing and junk files reported")
PYEOF
# A truncated model file: its reader's error (naming the file) in the modal, and the
# clips still load.
head -c 3000 "$SRC_DIR/assets/models/flowstyle.fsm" > "$TMP/broken.fsm" 2>/dev/null || printf 'FSMODEL' > "$TMP/broken.fsm"
"$BIN_DIR/flowstyle" --model "$TMP/broken.fsm" --style "$STYLE" --content "$GOOD" --size 800x600 --frames 3 \
  --screenshot "$TMP/shot3.png" --dump-state "$TMP/state3.json" 2> "$TMP/stderr3.txt" || {
  echo "flowstyle exited with $? on a broken model"; cat "$TMP/stderr3.txt"; exit 1; }
"$PY" - "$TMP/state3.json" <<'PYEOF'
import json, sys
s = json.load(open(sys.argv[1]))
assert not s["model"]["loaded"] and "broken.fsm" in s["model"]["error"], s["model"]
assert any("broken.fsm" in e for e in s["error_modal"]), s["error_modal"]
assert s["slots"]["style"]["loaded"] and s["slots"]["content"]["loaded"], s["slots"]
print("state ok: broken model reported:", s["model"]["error"])
PYEOF
echo "gui bad clip: ok"
