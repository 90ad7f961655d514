#!/usr/bin/env bash
# End-to-end: flowstyle-cli info --json reports how a clip was brought to the model's body
# (proportions) and its NLL under the shipped model, and names the file when it cannot
# (a rig missing required joints, a clip too short to encode at 30 fps).
# Usage: info_nll_cli.sh BIN_DIR SHARED_DIR SOURCE_DIR
set -u
BIN="$1/flowstyle-cli"; SHARED="$2"; SRC="$3"
RIGS="$SRC/tests/data/rigs"
MODEL="$SRC/assets/models/flowstyle.fsm"
TMP=$(mktemp -d); trap 'rm -rf "$TMP"' EXIT
fails=0
fail() { echo "FAIL: $*"; fails=$((fails + 1)); }
# value KEY: the value of the first "KEY": line of $TMP/info.json (nested keys too)
value() { grep -m1 "^ *\"$1\": " "$TMP/info.json" | sed -e "s/^ *\"$1\": //" -e 's/,$//'; }
info() {   # info FILE [args] -> $TMP/info.json
  "$BIN" info "$@" --json > "$TMP/info.json" 2> "$TMP/info.err" || fail "info $1 exited $?: $(cat "$TMP/info.err")"
}
# is_number V [MIN MAX]
in_range() { awk -v v="$1" -v lo="$2" -v hi="$3" 'BEGIN { exit !(v + 0 == v && v >= lo && v <= hi) }'; }

[ -f "$MODEL" ] || { echo "FAIL: no shipped model at $MODEL"; exit 1; }

# A foreign rig (CMU 31 joints, 120 fps, 'cmu' units): brought to the body, scored.
info "$RIGS/cmu31_120fps.bvh"
[ "$(value applied)" = true ] || fail "cmu31: proportions not applied: $(value applied)"
in_range "$(value leg_scale)" 0.9 1.0 || fail "cmu31: leg_scale $(value leg_scale) (fixture legs 83 cm, canonical 80 cm)"
in_range "$(value floor_offset_m)" -0.2 0.2 || fail "cmu31: floor_offset_m $(value floor_offset_m)"
value foot_pitch_deg | grep -qE '^-?[0-9]' || fail "cmu31: foot_pitch_deg missing"
[ "$(value frames_30fps)" = 30 ] || fail "cmu31: frames_30fps $(value frames_30fps), expected 30 (121 frames at 120 fps)"
grep -q "\"model\": \"$MODEL\"" "$TMP/info.json" || fail "cmu31: not scored under the shipped model by default"
in_range "$(value nll_per_dim)" -10 10 || fail "cmu31: nll_per_dim $(value nll_per_dim) (thousands before proportion normalisation)"
in_range "$(value model_heldout_nll_per_dim)" -10 0 || fail "cmu31: model_heldout_nll_per_dim $(value model_heldout_nll_per_dim)"
value in_distribution | grep -qE '^(true|false)$' || fail "cmu31: in_distribution missing"
[ "$(value error)" = null ] || fail "cmu31: error $(value error)"
# Text output says the same.
"$BIN" info "$RIGS/cmu31_120fps.bvh" > "$TMP/info.txt" || fail "info text exited $?"
grep -q '^body: *brought to the model.s body: leg scale 0\.9' "$TMP/info.txt" || fail "text: body line: $(grep '^body' "$TMP/info.txt")"
grep -q '^nll: *-\?[0-9.]* nats/dim' "$TMP/info.txt" || fail "text: nll line: $(grep '^nll' "$TMP/info.txt")"

# --model picks another model; a missing one is reported, not fatal.
info "$RIGS/mixamo_fingers.bvh" --model "$TMP/absent.fsm"
[ "$(value nll_per_dim)" = null ] || fail "absent model: nll_per_dim $(value nll_per_dim)"
value error | grep -q "absent.fsm" || fail "absent model: error does not name it: $(value error)"
[ "$(value applied)" = true ] || fail "absent model: the proportions are still reported"

# Too short to encode at 30 fps: 8 frames; the error names the file and the reason.
awk '/^Frames:/ { print "Frames: 8"; next } { print } /^Frame Time/ { exit }' "$RIGS/mixamo_fingers.bvh" > "$TMP/short.bvh"
sed -n '/^Frame Time/,$p' "$RIGS/mixamo_fingers.bvh" | sed -n 2,9p >> "$TMP/short.bvh"
info "$TMP/short.bvh"
[ "$(value nll_per_dim)" = null ] || fail "short: nll_per_dim $(value nll_per_dim)"
value error | grep -q "short.bvh: the clip is too short to encode: 8 frames at 30 fps" || fail "short: error $(value error)"
# A 120 fps clip of 24 frames is 6 frames at 30 fps: also too short, and says so.
awk '/^Frames:/ { print "Frames: 24"; next } { print } /^Frame Time/ { exit }' "$RIGS/cmu31_120fps.bvh" > "$TMP/short120.bvh"
sed -n '/^Frame Time/,$p' "$RIGS/cmu31_120fps.bvh" | sed -n 2,25p >> "$TMP/short120.bvh"
info "$TMP/short120.bvh"
value error | grep -q "short120.bvh: the clip is too short to encode: 6 frames at 30 fps, resampled from 120 fps" || fail "short120: error $(value error)"

# A rig missing required joints (legs only): still described, the error names the file
# and the joints.
cat > "$TMP/legs.bvh" <<'BVH'
HIERARCHY
ROOT Hips
{
	OFFSET 0 0 0
	CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation
	JOINT LeftUpLeg
	{
		OFFSET 9 -6 0
		CHANNELS 3 Zrotation Xrotation Yrotation
		JOINT LeftLeg
		{
			OFFSET 0 -42 0
			CHANNELS 3 Zrotation Xrotation Yrotation
			End Site
			{
				OFFSET 0 -41 0
			}
		}
	}
	JOINT RightUpLeg
	{
		OFFSET -9 -6 0
		CHANNELS 3 Zrotation Xrotation Yrotation
		JOINT RightLeg
		{
			OFFSET 0 -42 0
			CHANNELS 3 Zrotation Xrotation Yrotation
			End Site
			{
				OFFSET 0 -41 0
			}
		}
	}
}
MOTION
Frames: 2
Frame Time: 0.0333333
0 90 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0
0 90 1 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0
BVH
info "$TMP/legs.bvh"
[ "$(value usable)" = false ] || fail "legs: usable $(value usable)"
[ "$(value proportions)" = null ] || fail "legs: proportions $(value proportions)"
value error | grep -q "legs.bvh: cannot read this rig.*no joint found for Head, UpperArm_L" || fail "legs: error $(value error)"
# transfer refuses both, naming the file, and writes nothing.
for bad in legs short; do
  if "$BIN" transfer --model "$MODEL" --style "$TMP/$bad.bvh" --content "$RIGS/mixamo_fingers.bvh" --out "$TMP/out_$bad.bvh" 2> "$TMP/err"; then
    fail "transfer accepted $bad.bvh"
  fi
  grep -q "$bad.bvh" "$TMP/err" || fail "transfer $bad: error does not name the file: $(cat "$TMP/err")"
  [ ! -e "$TMP/out_$bad.bvh" ] || fail "transfer $bad: wrote an output"
done

# A Bandai clip is on the model's body: unchanged, in distribution.
if [ -d "$SHARED/data/bandai" ]; then
  B=$(ls "$SHARED"/data/bandai/dataset-2/dataset-2_walk_normal_*.bvh 2>/dev/null | head -1)
  if [ -n "$B" ]; then
    info "$B"
    [ "$(value applied)" = false ] || fail "bandai: proportions applied"
    [ "$(value leg_scale)" = 1.0 ] || fail "bandai: leg_scale $(value leg_scale)"
    [ "$(value in_distribution)" = true ] || fail "bandai: not in distribution (nll $(value nll_per_dim))"
  fi
else
  echo "notice: $SHARED/data absent, Bandai checks skipped"
fi

if [ "$fails" -ne 0 ]; then echo "info_nll_cli: $fails failure(s)"; exit 1; fi
echo "info_nll_cli: ok"
