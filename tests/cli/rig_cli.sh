#!/usr/bin/env bash
# End-to-end: flowstyle-cli info / convert on the rig fixtures and (when present) the
# shared data. Usage: rig_cli.sh BIN_DIR SHARED_DIR SOURCE_DIR
set -u
BIN="$1/flowstyle-cli"; SHARED="$2"; SRC="$3"
RIGS="$SRC/tests/data/rigs"
TMP=$(mktemp -d); trap 'rm -rf "$TMP"' EXIT
fails=0
fail() { echo "FAIL: $*"; fails=$((fails + 1)); }
# expect_json FILE KEY VALUE: the pretty JSON has the line "KEY": VALUE
expect_json() { grep -q "^  \"$2\": $3,\?\$" "$1" || fail "$1: expected \"$2\": $3, got: $(grep "^  \"$2\"" "$1")"; }

info() {   # info FIXTURE -> $TMP/info.json
  "$BIN" info "$1" --json > "$TMP/info.json" 2> "$TMP/info.err" || fail "info $1 exited $?: $(cat "$TMP/info.err")"
}

info "$RIGS/mixamo_fingers.bvh"
expect_json "$TMP/info.json" frames 40
expect_json "$TMP/info.json" rig '"mixamo"'
expect_json "$TMP/info.json" up_axis '"Y"'
expect_json "$TMP/info.json" metres_per_unit 0.01
expect_json "$TMP/info.json" fps 30.0
expect_json "$TMP/info.json" complete true
grep -q '"Hips": "mixamorig:Hips"' "$TMP/info.json" || fail "mixamo: Hips mapping"
grep -q '"mixamorig:HeadTop_End"' "$TMP/info.json" || fail "mixamo: HeadTop_End not listed as unmapped"

info "$RIGS/blender_zup_metres_60fps.bvh"
expect_json "$TMP/info.json" frames 60
expect_json "$TMP/info.json" up_axis '"Z"'
expect_json "$TMP/info.json" metres_per_unit 1.0
expect_json "$TMP/info.json" fps 60.0

info "$RIGS/cmu31_120fps.bvh"
expect_json "$TMP/info.json" rig '"cmu31"'
expect_json "$TMP/info.json" fps 120.0
expect_json "$TMP/info.json" frames 121

info "$RIGS/hik_4spine_inches_24fps.bvh"
expect_json "$TMP/info.json" rig '"hik"'
expect_json "$TMP/info.json" unit '"inch"'
grep -q '"Chest": "Spine3"' "$TMP/info.json" || fail "hik: Chest should be Spine3"

info "$RIGS/kinect_one_spine.bvh"
expect_json "$TMP/info.json" complete false
expect_json "$TMP/info.json" usable true
grep -q '"Spine": null' "$TMP/info.json" || fail "kinect: Spine should be missing (null)"

# Text output names the rig and the up axis.
"$BIN" info "$RIGS/cmu31_120fps.bvh" > "$TMP/info.txt" || fail "info text exited $?"
grep -q '^rig: *cmu31' "$TMP/info.txt" || fail "text info: rig line"
grep -q '^up axis: *Y' "$TMP/info.txt" || fail "text info: up axis line"

# A mapping file overrides; a bad one is refused naming the joint.
echo '{"Chest": "Spine2", "Toes_L": null}' > "$TMP/map.json"
"$BIN" info "$RIGS/hik_4spine_inches_24fps.bvh" --json --mapping "$TMP/map.json" > "$TMP/info.json" || fail "info --mapping exited $?"
grep -q '"Chest": "Spine2"' "$TMP/info.json" || fail "--mapping: Chest not overridden"
grep -q '"Toes_L": null' "$TMP/info.json" || fail "--mapping: Toes_L not cleared"
echo '{"Chest": "NoSuchJoint"}' > "$TMP/bad_map.json"
if "$BIN" info "$RIGS/hik_4spine_inches_24fps.bvh" --mapping "$TMP/bad_map.json" > /dev/null 2> "$TMP/err"; then fail "bad mapping accepted"; fi
grep -q NoSuchJoint "$TMP/err" || fail "bad mapping error does not name the joint: $(cat "$TMP/err")"

# Malformed input: non-zero exit, file:line:col on stderr.
printf 'HIERARCHY\nROOT Hips\n{\n\tOFFSET 0 0 abc\n}\n' > "$TMP/bad.bvh"
if "$BIN" info "$TMP/bad.bvh" > /dev/null 2> "$TMP/err"; then fail "malformed file accepted"; fi
grep -q "bad.bvh:4:[0-9]*:" "$TMP/err" || fail "malformed: no file:line:col in '$(cat "$TMP/err")'"
if "$BIN" info "$TMP/absent.bvh" > /dev/null 2>&1; then fail "absent file accepted"; fi

# convert: resample 60 -> 30 (half the frames), keep everything else; no --fps copies.
"$BIN" convert "$RIGS/blender_zup_metres_60fps.bvh" --out "$TMP/z30.bvh" --fps 30 > /dev/null || fail "convert --fps 30 exited $?"
info "$TMP/z30.bvh"
expect_json "$TMP/info.json" frames 30
expect_json "$TMP/info.json" fps 30.0
expect_json "$TMP/info.json" up_axis '"Z"'
"$BIN" convert "$TMP/z30.bvh" --out "$TMP/z60.bvh" --fps 60 > /dev/null || fail "convert --fps 60 exited $?"
info "$TMP/z60.bvh"
expect_json "$TMP/info.json" frames 60
"$BIN" convert "$RIGS/mixamo_fingers.bvh" --out "$TMP/copy.bvh" > /dev/null || fail "convert (copy) exited $?"
info "$TMP/copy.bvh"
expect_json "$TMP/info.json" frames 40
expect_json "$TMP/info.json" joints 55
if "$BIN" convert "$RIGS/mixamo_fingers.bvh" --out "$TMP/x.bvh" --fps abc > /dev/null 2>&1; then fail "convert --fps abc accepted"; fi
if "$BIN" convert "$RIGS/mixamo_fingers.bvh" --out "$TMP/x.bvh" --fps 0 > /dev/null 2>&1; then fail "convert --fps 0 accepted"; fi
[ -e "$TMP/x.bvh" ] && fail "a refused convert wrote its output"
if "$BIN" convert "$TMP/bad.bvh" --out "$TMP/y.bvh" > /dev/null 2>&1; then fail "convert of a malformed file succeeded"; fi

# convert --rig: a Bandai walk (273 frames at 30 fps) on Mixamo's and UE4's rigs, read back
# as those rigs, scored by the shipped model like the walk itself (issue 9: the rig is not
# what the model sees).
WALK="$SRC/assets/clips/dataset-2_walk_normal_001.bvh"
nll_of() { "$BIN" info "$1" --json | sed -n 's/^ *"nll_per_dim": \([-0-9.e+]*\),\?$/\1/p' | head -1; }
"$BIN" convert "$WALK" --rig "$RIGS/mixamo_fingers.bvh" --out "$TMP/walk_mixamo.bvh" > /dev/null || fail "convert --rig exited $?"
info "$TMP/walk_mixamo.bvh"
expect_json "$TMP/info.json" rig '"mixamo"'
expect_json "$TMP/info.json" joints 55
expect_json "$TMP/info.json" frames 273
"$BIN" convert "$WALK" --rig "$RIGS/ue4_mannequin_cm.bvh" --fps 60 --out "$TMP/walk_ue4.bvh" > /dev/null || fail "convert --rig --fps exited $?"
info "$TMP/walk_ue4.bvh"
expect_json "$TMP/info.json" frames 546
expect_json "$TMP/info.json" fps 60.0
grep -q '"Hips": "pelvis"' "$TMP/info.json" || fail "ue4 retarget: not on UE4's rig"
a=$(nll_of "$WALK"); b=$(nll_of "$TMP/walk_mixamo.bvh"); c=$(nll_of "$TMP/walk_ue4.bvh")
awk -v a="$a" -v b="$b" -v c="$c" 'BEGIN { d1 = b - a; d2 = c - a; if (d1 < 0) d1 = -d1; if (d2 < 0) d2 = -d2; exit !(a != "" && d1 < 0.05 && d2 < 0.05) }' ||
  fail "retargeted walks scored unlike the walk: $a (itself), $b (Mixamo), $c (UE4)"
if "$BIN" convert "$WALK" --rig "$TMP/bad.bvh" --out "$TMP/r.bvh" > /dev/null 2> "$TMP/err"; then fail "convert --rig of a malformed rig succeeded"; fi
grep -q "bad.bvh:4:" "$TMP/err" || fail "convert --rig: the error does not name the rig file: $(cat "$TMP/err")"
[ -e "$TMP/r.bvh" ] && fail "a refused convert --rig wrote its output"
ls "$TMP" | grep -q '\.tmp\.' && fail "temporary files left behind"

# Real data, when present.
if [ -d "$SHARED/data/bandai" ]; then
  B=$(find "$SHARED/data/bandai" -name '*.bvh' | sort | head -1)
  info "$B"
  expect_json "$TMP/info.json" rig '"bandai"'
  expect_json "$TMP/info.json" metres_per_unit 0.01
  expect_json "$TMP/info.json" up_axis '"Y"'
  expect_json "$TMP/info.json" complete true
  grep -q '"joint_Root"' "$TMP/info.json" || fail "bandai: joint_Root not listed as unmapped"
  W="$SHARED/data/foreign/cmu21-60fps/walk.bvh"
  "$BIN" convert "$W" --out "$TMP/w30.bvh" --fps 30 > /dev/null || fail "convert cmu21 exited $?"
  info "$TMP/w30.bvh"
  expect_json "$TMP/info.json" frames 81
  expect_json "$TMP/info.json" rig '"cmu21"'
else
  echo "notice: $SHARED/data absent, real-data checks skipped"
fi

if [ "$fails" -ne 0 ]; then echo "rig_cli: $fails failure(s)"; exit 1; fi
echo "rig_cli: ok"
