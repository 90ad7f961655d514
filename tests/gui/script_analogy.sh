#!/usr/bin/env bash
# GUI end to end, scripted: the Posture analogy checkbox. With the shipped model (it has a
# posture prior) a transfer applies the analogy; `analogy 0` turns it off for the next
# synthesis and the result moves; `analogy 1` brings it back and the result is the first
# one again. The shipped model's metric has style groups, so the analogy is the group
# analogy (state dump group_analogy). Usage: bash script_analogy.sh BIN_DIR SHARED_DIR SRC_DIR
source "$(dirname "$0")/setup.bash"
MODEL=$SRC_DIR/assets/models/flowstyle.fsm
[ -f "$MODEL" ] || { echo "script_analogy: no shipped model at $MODEL"; exit 1; }
RUN=$SRC_DIR/assets/clips/dataset-2_run_normal_003.bvh

run() {   # run NAME ANALOGY...: a script that sets the checkbox and synthesizes, then dumps
  local name=$1; shift
  { echo "adapt 0"; echo "style $STYLE"; echo "content $RUN"
    for a in "$@"; do echo "analogy $a"; echo "wait"; done
    echo "export $TMP/$name.bvh"; echo "quit"; } > "$TMP/$name.txt"
  "$BIN_DIR/flowstyle" --model "$MODEL" --script "$TMP/$name.txt" --size 1000x600 --dump-state "$TMP/$name.json" \
    > "$TMP/$name.out" 2>&1 || { cat "$TMP/$name.out"; echo "script_analogy: $name failed"; exit 1; }
}
run on 1
run off 0
run back 0 1
"$BIN_DIR/flowstyle-cli" fk "$TMP/on.bvh" --out "$TMP/on.npy" >/dev/null
"$BIN_DIR/flowstyle-cli" fk "$TMP/off.bvh" --out "$TMP/off.npy" >/dev/null
"$BIN_DIR/flowstyle-cli" fk "$TMP/back.bvh" --out "$TMP/back.npy" >/dev/null
/usr/bin/python3 - "$TMP" <<'PYEOF'
import json, sys, numpy as np
t = sys.argv[1]
s = {k: json.load(open(f"{t}/{k}.json")) for k in ("on", "off", "back")}
for k, want in (("on", True), ("off", False), ("back", True)):
    r = s[k]["result"]
    assert r["synthesized"] and r["error"] == "", (k, r)
    assert r["posture_analogy"] is want and r["posture_analogy_option"] is want, (k, r)
    assert r["group_analogy"] is want, (k, r)
on, off, back = (np.load(f"{t}/{k}.npy") for k in ("on", "off", "back"))
assert on.shape == off.shape == back.shape, (on.shape, off.shape, back.shape)
assert np.abs(on - off).max() > 1.0, "the analogy moved nothing (file units)"
assert np.abs(on - back).max() < 1e-3, np.abs(on - back).max()
print("script_analogy: ok, the analogy moves joints by up to %.1f cm" % np.abs(on - off).max())
PYEOF
