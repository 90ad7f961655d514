#!/usr/bin/env bash
# GUI end to end, scripted: a folder added to the library is kept in the settings
# (library_folders) and joins the library again at the next start without being asked;
# "Start from style" (script `start W`) reaches the transfer and is undone like the other
# choices; the default temperature is 0.7, the default adaptation 300 steps. Usage: bash library_folders.sh BIN_DIR SHARED_DIR SRC_DIR
source "$(dirname "$0")/setup.bash"
MODEL=$SRC_DIR/assets/models/flowstyle.fsm
[ -f "$MODEL" ] || { echo "library_folders: no shipped model at $MODEL"; exit 1; }
mkdir -p "$TMP/lib"
cp "$OTHER" "$TMP/lib/added_clip.bvh"

printf 'load %s\nstyle %s\ncontent %s\nstart 0.5\nwait\nquit\n' "$TMP/lib" "$STYLE" "$CONTENT" > "$TMP/one.txt"
"$BIN_DIR/flowstyle" --model "$MODEL" --script "$TMP/one.txt" --size 1200x700 --dump-state "$TMP/one.json" \
  > "$TMP/one.out" 2> "$TMP/one.err" || { echo "first start exited with $?"; cat "$TMP/one.out" "$TMP/one.err"; exit 1; }
# Second start, same settings: the folder is not loaded by the script. (adapt 20: the
# default was checked above; a second 300-step fine-tune would only cost time.)
printf 'adapt 20\nwait\nstart 0.25\nwait\nundo\nwait\nquit\n' > "$TMP/two.txt"
"$BIN_DIR/flowstyle" --model "$MODEL" --script "$TMP/two.txt" --size 1200x700 --dump-state "$TMP/two.json" \
  > "$TMP/two.out" 2> "$TMP/two.err" || { echo "second start exited with $?"; cat "$TMP/two.out" "$TMP/two.err"; exit 1; }
"$PY" - "$TMP/one.json" "$TMP/two.json" "$TMP/lib" <<'PYEOF'
import json, os, sys
one, two, folder = json.load(open(sys.argv[1])), json.load(open(sys.argv[2])), os.path.realpath(sys.argv[3])
real = lambda ps: [os.path.realpath(p) for p in ps]
assert folder in real(one["settings"]["library_folders"]), one["settings"]
assert one["choices"]["style_start"] == 0.5 and abs(one["choices"]["temperature"] - 0.7) < 1e-6, one["choices"]
assert one["result"]["synthesized"] and one["result"]["style_start"] == 0.5, one["result"]
clips = [e for e in two["library"]["clips"] if os.path.realpath(e["path"]).startswith(folder + os.sep)]
assert len(clips) == 1 and clips[0]["state"] == "embedded", two["library"]["clips"]
assert folder in real(two["settings"]["library_folders"]), two["settings"]
assert two["choices"]["style_start"] == 0.0 and two["history"]["can_redo"], (two["choices"], two["history"])   # start 0.25 undone
assert two["result"]["style_start"] == 0.0, two["result"]
# Adaptation is on by default and reaches the transfer (core/style/style_adaptation.h).
assert one["choices"]["adapt_steps"] == 300 and one["result"]["adapt_steps"] == 300, (one["choices"], one["result"])
print("state ok: folder kept,", clips[0]["path"], "back in the library; start 0.5 used, 0.25 undone")
PYEOF
echo "gui library folders: ok"
