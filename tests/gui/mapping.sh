#!/usr/bin/env bash
# GUI end to end, a rig the editor cannot read by itself: a clip whose joints are named
# node00..node20 is shown with its own joints (raw FK) and its joint mapping says what is
# missing; the same clip with --mapping (a JSON mapping file, as flowstyle-cli takes) is
# read as canonical, synthesized and exported on its own rig (node names, frame count);
# a corrupt mapping file is reported (file named, in the error modal) and the app carries on.
# Usage: bash mapping.sh BIN_DIR SHARED_DIR SRC_DIR
source "$(dirname "$0")/setup.bash"
MODEL=$SRC_DIR/assets/models/flowstyle.fsm
[ -f "$MODEL" ] || { echo "mapping: no shipped model at $MODEL"; exit 1; }

# The Blender fixture with every joint renamed, and the mapping back (from `info --json`).
"$BIN_DIR/flowstyle-cli" info "$SRC_DIR/tests/data/rigs/blender_zup_metres_60fps.bvh" --json > "$TMP/orig.json"
"$PY" - "$SRC_DIR/tests/data/rigs/blender_zup_metres_60fps.bvh" "$TMP/orig.json" "$TMP/weird.bvh" "$TMP/map.json" <<'PYEOF'
import json, re, sys
src = open(sys.argv[1]).read()
names = re.findall(r'(?:ROOT|JOINT)\s+(\S+)', src)
ren = {n: f"node{i:02d}" for i, n in enumerate(names)}
open(sys.argv[3], "w").write(re.sub(r'((?:ROOT|JOINT)\s+)(\S+)', lambda m: m.group(1) + ren[m.group(2)], src))
mapping = json.load(open(sys.argv[2]))["mapping"]
json.dump({"mapping": {c: (ren[s] if s else None) for c, s in mapping.items()}}, open(sys.argv[4], "w"), indent=1)
PYEOF
printf '{"Hips": "node00",\n  "Spine": oops\n}\n' > "$TMP/broken.json"

run() {   # run NAME ARGS...: the editor with the shipped model, state into $TMP/NAME.json
  local name=$1; shift
  "$BIN_DIR/flowstyle" --model "$MODEL" --style "$STYLE" --content "$TMP/weird.bvh" --size 1200x700 --frames 5 --adapt-steps 20 \
    --screenshot "$TMP/$name.png" --dump-state "$TMP/$name.json" "$@" 2> "$TMP/$name.err" || {
    echo "flowstyle ($name) exited with $?"; cat "$TMP/$name.err"; exit 1; }
}
run plain
run mapped --mapping "$TMP/map.json" --export "$TMP/out.bvh"
run broken --mapping "$TMP/broken.json"
grep -q "broken.json" "$TMP/broken.err" || { cat "$TMP/broken.err"; echo "stderr does not name broken.json"; exit 1; }
"$PY" "$SRC_DIR/tests/gui/png_check.py" "$TMP/mapped.png" 1200 700 --skeleton-in 0.26 0.42 0.44 0.60 0.62 0.78

"$BIN_DIR/flowstyle-cli" info "$TMP/out.bvh" --json > "$TMP/out_info.json"
"$BIN_DIR/flowstyle-cli" info "$TMP/weird.bvh" --json > "$TMP/weird_info.json"
"$PY" - "$TMP" <<'PYEOF'
import json, sys
t = sys.argv[1]
plain, mapped, broken = (json.load(open(f"{t}/{n}.json")) for n in ("plain", "mapped", "broken"))
c = plain["slots"]["content"]
assert c["loaded"] and c["display"] == "raw_fk" and not c["mapping_complete"] and c["rig"] == "unknown", c
assert not plain["result"]["synthesized"], plain["result"]
c = mapped["slots"]["content"]
assert c["loaded"] and c["display"] == "canonical" and c["mapping_complete"], c
assert c["mapping_file"].endswith("map.json"), c
r = mapped["result"]
assert r["synthesized"] and r["export"]["ok"], r
out, weird = json.load(open(f"{t}/out_info.json")), json.load(open(f"{t}/weird_info.json"))
assert [j["name"] for j in out["joint_list"]] == [j["name"] for j in weird["joint_list"]], "export not on the clip's rig"
assert out["frames"] == weird["frames"], (out["frames"], weird["frames"])
c = broken["slots"]["content"]
assert not c["loaded"] and "broken.json" in c["error"], c
assert any("broken.json" in e for e in broken["error_modal"]), broken["error_modal"]
print("state ok: unknown rig shown raw, mapped rig synthesized and exported on node00..; corrupt mapping reported")
PYEOF
echo "gui mapping: ok"
