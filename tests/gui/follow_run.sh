#!/usr/bin/env bash
# GUI end to end: the cameras keep a runner in view during playback. A normal run (about
# 4 m/s) is the content; after a seek and 30 frames of playback, and 30 more, the Content
# and Result skeletons must be in the middle of their viewports. The cameras used to ease
# towards the hips with a quarter-second lag, which at a run's speed left the character a
# metre behind the camera, at the narrow viewport's edge (only a foot in view).
# Usage: bash follow_run.sh BIN_DIR SHARED_DIR SRC_DIR
source "$(dirname "$0")/setup.bash"
RUN=$SRC_DIR/assets/clips/dataset-2_run_normal_003.bvh
[ -f "$RUN" ] || { echo "follow_run: missing $RUN"; exit 1; }
cat > "$TMP/script.txt" <<SCRIPT
adapt 0
style $STYLE
content $RUN
wait
frame 10
play 30
screenshot $TMP/a.png
play 30
screenshot $TMP/b.png
quit
SCRIPT
"$BIN_DIR/flowstyle" --script "$TMP/script.txt" --size 1600x900 --dump-state "$TMP/state.json" \
  > "$TMP/stdout.txt" 2> "$TMP/stderr.txt" || { echo "flowstyle exited with $?"; cat "$TMP/stdout.txt" "$TMP/stderr.txt"; exit 1; }
grep -q "play 30: ok" "$TMP/stdout.txt" || { echo "follow_run: playback did not run"; cat "$TMP/stdout.txt"; exit 1; }
for shot in a b; do
  "$PY" "$SRC_DIR/tests/gui/png_check.py" "$TMP/$shot.png" 1600 900 --centred-in 0.41 0.59 0.60 0.78 ||
    { echo "follow_run: screenshot $shot: a runner is not in the middle of its viewport"; exit 1; }
done
"$PY" - "$TMP/state.json" <<'PYEOF'
import json, sys
s = json.load(open(sys.argv[1]))
assert s["result"]["synthesized"], s["result"]
PYEOF
echo "follow_run: ok"
