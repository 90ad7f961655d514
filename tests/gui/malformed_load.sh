#!/usr/bin/env bash
# Every file of the malformed BVH corpus (tests/motion/bvh_malformed_cases.h, written out by
# write_malformed_corpus) through the scripted `load`: each is reported with the reader's
# file:line error, shown in the error modal, and the app carries on: a good clip loads and
# synthesizes after them and the app exits 0. Usage: bash malformed_load.sh BIN_DIR SHARED_DIR SRC_DIR
source "$(dirname "$0")/setup.bash"
"$BIN_DIR/write_malformed_corpus" "$TMP/corpus" > "$TMP/files.txt"
n=$(wc -l < "$TMP/files.txt")
[ "$n" -ge 40 ] || { echo "corpus has only $n files"; exit 1; }
# (adapt 20: the synthesis after the bad files is what counts here, not its adaptation.)
{ echo "adapt 20"; while read -r f; do echo "load $f"; done < "$TMP/files.txt"
  echo "style $STYLE"; echo "content $CONTENT"; echo "wait"; echo "quit"; } > "$TMP/script.txt"
"$BIN_DIR/flowstyle" --script "$TMP/script.txt" --size 1024x640 --dump-state "$TMP/state.json" > "$TMP/out.txt" 2> "$TMP/err.txt" \
  || { echo "flowstyle exited with $?"; tail -20 "$TMP/err.txt"; exit 1; }
refused=$(grep -c ": ok: refused: " "$TMP/out.txt")
[ "$refused" -eq "$n" ] || { echo "$refused of $n malformed files reported as refused"; grep -v refused "$TMP/out.txt" | head; exit 1; }
# Each report names its own file and a line.
while read -r f; do
  grep -q "load $f: ok: refused: $f:[0-9]" "$TMP/out.txt" || { echo "no file:line error for $f"; grep -F "$f" "$TMP/out.txt"; exit 1; }
done < "$TMP/files.txt"
grep -q "wait: ok: result" "$TMP/out.txt" || { echo "no result after the bad files"; tail -5 "$TMP/out.txt"; exit 1; }
"$PY" - "$TMP/state.json" "$n" <<'PYEOF'
import json, sys
s = json.load(open(sys.argv[1])); n = int(sys.argv[2])
assert len(s["error_modal"]) >= n, len(s["error_modal"])
assert s["slots"]["content"]["loaded"] and s["result"]["synthesized"], s["result"]
print("state ok:", n, "malformed files refused, result", s["result"]["frames"], "frames")
PYEOF
echo "gui malformed load: ok"
