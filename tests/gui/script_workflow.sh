#!/usr/bin/env bash
# GUI end to end, scripted (flowstyle --script): the style workflow through the same code
# paths as the mouse. Loads a clip into the library, transfers, scrubs the style map,
# moves a latent slider, changes the strength and undoes it, exports (on the content's
# rig, and with `rig` onto a UE4 character), takes a screenshot.
# Checks: one "ok" line per command; the undo restored the strength; the exported BVH
# reloads on the content's rig (joints, channels, frames, Frame Time); the screenshot is
# not blank, shows three skeletons, each in its viewport's middle (the camera follows the
# seek to frame 30), and a style map with points of several label colours (and the
# control: a run without a model has no map points). A second start takes every
# code from the on-disk cache. --stats prints its JSON line.
# Usage: bash script_workflow.sh BIN_DIR SHARED_DIR SRC_DIR
source "$(dirname "$0")/setup.bash"
MODEL=$SRC_DIR/assets/models/flowstyle.fsm
[ -f "$MODEL" ] || { echo "script_workflow: no shipped model at $MODEL"; exit 1; }
RUN=$SRC_DIR/assets/clips/dataset-2_run_youthful_038.bvh

cat > "$TMP/script.txt" <<SCRIPT
# the workflow of issue 10 (with a short adaptation: the map's blend adapts each clip)
adapt 20
load $RUN
style $STYLE
content $CONTENT
wait
map 0.5 0.5
wait
slider 1 1.5
wait
strength 0.4
wait
undo
wait
blend $OTHER 0.3
wait
frame 30
export $TMP/result.bvh
rig $SRC_DIR/tests/data/rigs/ue4_mannequin_cm.bvh
export $TMP/result_ue4.bvh
screenshot $TMP/shot.png
quit
SCRIPT

"$BIN_DIR/flowstyle" --script "$TMP/script.txt" --size 1600x900 --stats --dump-state "$TMP/state.json" \
  > "$TMP/stdout.txt" 2> "$TMP/stderr.txt" || { echo "flowstyle exited with $?"; cat "$TMP/stdout.txt" "$TMP/stderr.txt"; exit 1; }
cat "$TMP/stdout.txt"
[ "$(grep -c ': ok' "$TMP/stdout.txt")" -eq 21 ] || { echo "expected 21 ok lines"; cat "$TMP/stderr.txt"; exit 1; }
grep -q "^$TMP/script.txt:7: map 0.5 0.5: ok: blends " "$TMP/stdout.txt" || { echo "map line does not name its blend"; exit 1; }
tail -1 "$TMP/stdout.txt" > "$TMP/stats.json"

"$PY" "$SRC_DIR/tests/gui/png_check.py" "$TMP/shot.png" 1600 900 --centred-in 0.22 0.40 0.41 0.59 0.60 0.78 \
  --map-in 0.80 0.99 0.05 0.40

"$BIN_DIR/flowstyle-cli" info "$TMP/result.bvh" --json > "$TMP/info.json"
"$BIN_DIR/flowstyle-cli" info "$CONTENT" --json > "$TMP/info_c.json"
"$BIN_DIR/flowstyle-cli" info "$TMP/result_ue4.bvh" --json > "$TMP/info_ue4.json"
"$BIN_DIR/flowstyle-cli" info "$SRC_DIR/tests/data/rigs/ue4_mannequin_cm.bvh" --json > "$TMP/info_rig.json"
"$PY" - "$TMP/state.json" "$TMP/info.json" "$TMP/info_c.json" "$TMP/stats.json" "$TMP/info_ue4.json" "$TMP/info_rig.json" <<'PYEOF'
import json, sys
s = json.load(open(sys.argv[1])); i = json.load(open(sys.argv[2])); c = json.load(open(sys.argv[3]))
st = json.load(open(sys.argv[4]))
u, rig = json.load(open(sys.argv[5])), json.load(open(sys.argv[6]))   # the export onto the UE4 character (script: rig)
assert [j["name"] for j in u["joint_list"]] == [j["name"] for j in rig["joint_list"]], "not on the UE4 rig"
assert u["frames"] == c["frames"] and u["unit"] == rig["unit"], (u["frames"], c["frames"], u["unit"])
assert "on the rig of ue4_mannequin_cm.bvh" in s["result"]["export"]["status"], s["result"]["export"]
ch = s["choices"]
assert ch["map_active"] and abs(ch["map_x"] - 0.5) < 1e-6, ch
assert abs(ch["sliders"][0] - 1.5) < 1e-6 and ch["strength"] == 1.0, ch      # strength 0.4 undone
assert ch["blend"].endswith("dataset-2_walk_exhausted_001.bvh") and abs(ch["blend_weight"] - 0.3) < 1e-6, ch
r = s["result"]
assert r["synthesized"] and not r["busy"] and r["error"] == "" and r["finite"], r
assert r["styles_blended"] >= 2 and r["strength"] == 1.0, r
assert r["adapt_steps"] == 20 and ch["adapt_steps"] == 20, (r, ch)
assert r["posture_analogy"] is True, r                                     # the shipped model has a posture prior
assert s["history"]["can_undo"] and s["history"]["can_redo"] is False, s["history"]
lib = s["library"]
assert lib["map_points"] >= 11 and lib["pca_k"] >= 3, lib
assert lib["map_root_motion_removed"] is True, lib                         # the map is the style space's
runs = [e["root"]["forward_mps"] for e in lib["clips"] if "_run_" in e["path"]]
walks = [e["root"]["forward_mps"] for e in lib["clips"] if "_walk_" in e["path"]]
assert runs and walks and min(runs) > max(walks), (runs, walks)
assert any(e["path"].endswith("dataset-2_run_youthful_038.bvh") and e["state"] == "embedded" for e in lib["clips"])
assert i["frames"] == c["frames"] and i["joints"] == c["joints"] and i["channels"] == c["channels"], (i, c)
assert s["slots"]["content"]["unit"] == c["unit"], (s["slots"]["content"]["unit"], c["unit"])   # core's unit names, as the CLI
for k in ["frame_ms_mean", "frame_ms_p95", "edit_to_first_frame_ms", "edit_to_complete_ms", "startup_ms", "result_frames"]:
    assert k in st, (k, st)
assert st["result_frames"] == c["frames"] * 30 // 30 or st["result_frames"] > 0, st
print("state ok:", r["name"], "; stats:", st)
PYEOF
[ "$(grep -m1 'Frame Time' "$TMP/result.bvh" | tr -d '\r\t ')" = "$(grep -m1 'Frame Time' "$CONTENT" | tr -d '\r\t ')" ] \
  || { echo "the export's Frame Time is not the content's"; exit 1; }

# Second start: every code from the cache (nothing embedded again).
printf 'load %s\nwait\nquit\n' "$RUN" > "$TMP/again.txt"
"$BIN_DIR/flowstyle" --script "$TMP/again.txt" --size 1024x640 --dump-state "$TMP/state2.json" > "$TMP/stdout2.txt" 2>"$TMP/stderr2.txt" \
  || { echo "second start exited with $?"; cat "$TMP/stderr2.txt"; exit 1; }
grep -q "code from the cache" "$TMP/stdout2.txt" || { echo "second start embedded again"; cat "$TMP/stdout2.txt"; exit 1; }
"$PY" - "$TMP/state2.json" "$TMP/state.json" <<'PYEOF'
import json, sys
lib = json.load(open(sys.argv[1]))["library"]
embedded = [e for e in lib["clips"] if e["state"] == "embedded"]
assert embedded and all(e["from_cache"] for e in embedded), lib
first = {e["path"]: e["root"] for e in json.load(open(sys.argv[2]))["library"]["clips"]}
assert all(e["root"] == first[e["path"]] for e in embedded), "the cache lost the clips' root motion"
assert lib["map_root_motion_removed"] is True, lib
print("cache ok:", len(embedded), "codes from", lib["cache"])
PYEOF

# Control: without a model there are no codes, so no map points.
printf 'wait\nscreenshot %s\nquit\n' "$TMP/nomodel.png" > "$TMP/nomodel.txt"
"$BIN_DIR/flowstyle" --no-model --script "$TMP/nomodel.txt" --size 1600x900 > /dev/null 2>&1 || { echo "no-model run failed"; exit 1; }
if "$PY" "$SRC_DIR/tests/gui/png_check.py" "$TMP/nomodel.png" 1600 900 --map-in 0.80 0.99 0.05 0.40 > /dev/null; then
  echo "the map check passes on a map without points"; exit 1
fi
echo "gui script workflow: ok"
