#!/usr/bin/env bash
# The editor shows core's rig and unit names (JointMapping::rig, UnitsAxes::unit), the same
# the CLI prints: for every fixture rig (tests/data/rigs), the dumped UI state's rig and
# unit equal `flowstyle-cli info --json`'s. Usage: bash rig_units.sh BIN_DIR SHARED_DIR SRC_DIR
source "$(dirname "$0")/setup.bash"
RIGS=("$SRC_DIR"/tests/data/rigs/*.bvh)
[ ${#RIGS[@]} -ge 4 ] || { echo "expected the fixture rigs"; exit 1; }
for ((i = 0; i < ${#RIGS[@]}; i += 2)); do
  a=${RIGS[$i]} b=${RIGS[$(( (i + 1) % ${#RIGS[@]} ))]}
  "$BIN_DIR/flowstyle" --no-model --style "$a" --content "$b" --size 800x600 --frames 2 --screenshot "$TMP/s.png" \
    --dump-state "$TMP/state.json" 2> "$TMP/err.txt" || { echo "flowstyle exited with $?"; cat "$TMP/err.txt"; exit 1; }
  "$BIN_DIR/flowstyle-cli" info "$a" --json > "$TMP/a.json"
  "$BIN_DIR/flowstyle-cli" info "$b" --json > "$TMP/b.json"
  "$PY" - "$TMP/state.json" "$TMP/a.json" "$TMP/b.json" <<'PYEOF'
import json, sys
s = json.load(open(sys.argv[1])); a = json.load(open(sys.argv[2])); b = json.load(open(sys.argv[3]))
for slot, info in (("style", a), ("content", b)):
    g = s["slots"][slot]
    assert g["loaded"], g
    assert g["unit"] == info["unit"], (slot, g["path"], g["unit"], info["unit"])
    assert g["rig"] == info["rig"], (slot, g["path"], g["rig"], info["rig"])
    print(f'{g["path"].split("/")[-1]}: rig {g["rig"]}, unit {g["unit"]}')
PYEOF
done
echo "gui rig units: ok"
