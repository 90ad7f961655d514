#!/usr/bin/env bash
# End to end: `transfer` onto each fixture rig (tests/data/rigs) and a Bandai clip writes
# the content's own rig: reloaded, the output has the content's joints in order, its frame
# count and its exact "Frame Time:" text; `--canonical` still writes the 21-joint skeleton.
# Then Blender (Debian's package, headless) imports every output with its own BVH importer:
# the bone names, frame count and frame rate are ours, and one joint's world position at
# one frame matches our FK; so does a walk retargeted onto the UE4 rig (convert --rig).
# Without Blender (not installable here) that part is skipped with a notice. Usage: blender_import.sh BIN_DIR SHARED_DIR SOURCE_DIR
source "$(dirname "$0")/cli_test.bash" "$@"

MODEL="$SRC/assets/models/flowstyle.fsm"
[ -f "$MODEL" ] || fail "no shipped model at $MODEL"
RIGS="$SRC/tests/data/rigs"
CONTENTS=("$SRC/assets/clips/dataset-2_walk_normal_001.bvh" "$RIGS"/*.bvh)   # every fixture rig

BLENDER=$(command -v blender || true)
[ -n "$BLENDER" ] || echo "blender_import: NOTICE: blender is not installed (scripts/deps --test installs it): the Blender import checks are skipped"

# Joint names (End Sites excluded), frame count and Frame Time text of a BVH file.
header() {
  /usr/bin/python3 - "$1" <<'EOF'
import json, re, sys
text = open(sys.argv[1]).read()
names = re.findall(r'^\s*(?:ROOT|JOINT)\s+(.+?)\s*$', text, re.M)
frames = int(re.search(r'^\s*Frames:\s*(\d+)', text, re.M).group(1))
ft = re.search(r'^\s*Frame Time:\s*(\S+)', text, re.M).group(1)
print(json.dumps({"names": names, "frames": frames, "frame_time": ft}))
EOF
}

# Blender imports OUT (headers of the reference in CJSON: its joint names, frame count and
# Frame Time): bone names, frame count and rate are ours, one joint's world position at
# the middle frame matches our FK. Usage: in_blender OUT CJSON TAG (TAG names temporaries).
in_blender() {
  local OUT=$1 CJSON=$2 i=$3 name
  name=$(basename "$OUT" .bvh)
  if [ -n "$BLENDER" ]; then
    "$BIN" fk "$OUT" --out "$T/$i.fk.npy" >/dev/null || fail "fk on the output of $name"
    frames=$(/usr/bin/python3 -c "import json; print(json.load(open('$CJSON'))['frames'])")
    F=$((frames / 2))
    timeout 600 "$BLENDER" -b --factory-startup --python "$SRC/tests/cli/blender_bvh_import.py" -- "$OUT" "$T/$i.blender.json" "$F" \
      >"$T/$i.blender.log" 2>&1 || { tail -20 "$T/$i.blender.log"; fail "blender could not import the output on $name"; }
    /usr/bin/python3 - "$CJSON" "$T/$i.blender.json" "$T/$i.fk.npy" "$F" <<'EOF' || { tail -20 "$T/$i.blender.log"; fail "blender's import of $name differs from ours"; }
import json, sys
import numpy as np
c, b = json.load(open(sys.argv[1])), json.load(open(sys.argv[2]))
fk, F = np.load(sys.argv[3]), int(sys.argv[4])
ft = float(c["frame_time"])
# Blender's importer joins the words of a joint name with underscores ("Bip01 L Thigh" ->
# "Bip01_L_Thigh", io_anim_bvh.import_bvh); the file itself keeps C's names (checked above).
blender_name = {n: "_".join(n.split()) for n in c["names"]}
assert b["bones"] == [blender_name[n] for n in c["names"]], (b["bones"][:5], c["names"][:5])
assert b["frames"] == c["frames"], (b["frames"], c["frames"])
assert abs(b["fps"] - 1 / ft) < 1e-3 * (1 / ft), (b["fps"], 1 / ft)
# One joint deep in a chain (the left foot, else the joint furthest from the root).
names = c["names"]
pick = next((n for n in names if "foot" in n.lower() and ("left" in n.lower() or n.lower().endswith(("l", ".l", "_l")))), names[-1])
j = names.index(pick)
ours, theirs = fk[F, j], np.array(b["heads"][blender_name[pick]])
scale = max(1e-9, float(np.abs(fk[F]).max()))
err = float(np.linalg.norm(ours - theirs))
assert err < 1e-4 * scale, (pick, ours.tolist(), theirs.tolist(), err)
print("blender_import: blender:", len(b["bones"]), "bones,", b["frames"], "frames at", round(b["fps"], 3), "fps;", pick,
      "at frame", F, "within", "%.2g" % err, "file units of ours")
EOF
  fi
}

i=0
for C in "${CONTENTS[@]}"; do
  i=$((i + 1))
  name=$(basename "$C" .bvh)
  OUT="$T/$i-$name.bvh"
  # A short adaptation: the export path is the default's, at a tenth of its fine-tuning.
  "$BIN" transfer --adapt-steps 30 --model "$MODEL" --style "$STYLE" --content "$C" --out "$OUT" --json >"$T/$i.json" 2>"$T/$i.err" \
    || { cat "$T/$i.err"; fail "transfer onto $name exited $?"; }
  header "$C" >"$T/$i.c.json" && header "$OUT" >"$T/$i.o.json" || fail "cannot read the headers of $name"
  "$BIN" info "$OUT" --json >"$T/$i.info.json" 2>"$T/$i.info.err" || { cat "$T/$i.info.err"; fail "info cannot reload the output on $name"; }
  /usr/bin/python3 - "$T/$i.c.json" "$T/$i.o.json" "$T/$i.info.json" "$T/$i.json" <<'EOF' || fail "output on $name is not the content's rig"
import json, sys
c, o, info, t = (json.load(open(p)) for p in sys.argv[1:5])
assert o["names"] == c["names"], (o["names"][:5], c["names"][:5])
assert o["frames"] == c["frames"], (o["frames"], c["frames"])
assert o["frame_time"] == c["frame_time"], (o["frame_time"], c["frame_time"])
assert info["frames"] == c["frames"], info["frames"]
assert t["out_frames"] == c["frames"] and t["out_rig"] != "canonical", t
EOF
  echo "blender_import: $name: $(wc -l <"$OUT") lines, rig and timing kept"

  in_blender "$OUT" "$T/$i.c.json" "$i"
done

# convert --rig: a Bandai walk retargeted onto the UE4 character imports with UE4's bones.
"$BIN" convert "$SRC/assets/clips/dataset-2_walk_normal_001.bvh" --rig "$RIGS/ue4_mannequin_cm.bvh" --out "$T/walk_ue4.bvh" >/dev/null \
  || fail "convert --rig onto UE4"
header "$RIGS/ue4_mannequin_cm.bvh" >"$T/ue4.rig.json" && header "$T/walk_ue4.bvh" >"$T/ue4.c.json" || fail "headers of the retarget"
/usr/bin/python3 -c "import json, sys; a, b = (json.load(open(p)) for p in sys.argv[1:3]); assert a['names'] == b['names']" \
  "$T/ue4.rig.json" "$T/ue4.c.json" || fail "the retarget is not on UE4's rig"
in_blender "$T/walk_ue4.bvh" "$T/ue4.c.json" retarget

# --canonical keeps the 21-joint canonical skeleton; --keep-30fps needs it.
"$BIN" transfer --adapt-steps 0 --model "$MODEL" --style "$STYLE" --content "$RIGS/mixamo_fingers.bvh" --out "$T/canon.bvh" --canonical \
  >/dev/null 2>"$T/canon.err" || { cat "$T/canon.err"; fail "--canonical transfer"; }
grep -q "JOINT Toes_R" "$T/canon.bvh" && ! grep -q "mixamorig" "$T/canon.bvh" || fail "--canonical did not write the canonical skeleton"
"$BIN" transfer --adapt-steps 0 --model "$MODEL" --style "$STYLE" --content "$RIGS/mixamo_fingers.bvh" --out "$T/k.bvh" --keep-30fps 2>/dev/null
[ $? -eq 2 ] || fail "--keep-30fps without --canonical should be a usage error (2)"

# A rig missing required joints: an error naming the file, nothing written.
/usr/bin/python3 - "$T/noarms.bvh" <<'EOF'
import sys
# Legs, spine and head, no arms at all: 40 frames at 30 fps, centimetres.
joints = [("Hips", None, (0, 95, 0)), ("LeftUpLeg", "Hips", (9, -5, 0)), ("LeftLeg", "LeftUpLeg", (0, -42, 0)),
          ("LeftFoot", "LeftLeg", (0, -42, 0)), ("RightUpLeg", "Hips", (-9, -5, 0)), ("RightLeg", "RightUpLeg", (0, -42, 0)),
          ("RightFoot", "RightLeg", (0, -42, 0)), ("Spine", "Hips", (0, 12, 0)), ("Neck", "Spine", (0, 40, 0)),
          ("Head", "Neck", (0, 12, 0))]
def write(name, depth):
    j = next(j for j in joints if j[0] == name)
    pad = "  " * depth
    out = pad + ("ROOT " if j[1] is None else "JOINT ") + name + "\n" + pad + "{\n"
    out += pad + "  OFFSET %g %g %g\n" % j[2]
    out += pad + ("  CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\n" if j[1] is None
                  else "  CHANNELS 3 Zrotation Xrotation Yrotation\n")
    kids = [k[0] for k in joints if k[1] == name]
    for k in kids: out += write(k, depth + 1)
    if not kids: out += pad + "  End Site\n" + pad + "  {\n" + pad + "    OFFSET 0 5 0\n" + pad + "  }\n"
    return out + pad + "}\n"
n = 3 + 3 * (len(joints) - 1)
rows = ["%g 95 0 " % (f * 4.0) + " ".join(["0"] * (n - 3)) for f in range(40)]
open(sys.argv[1], "w").write("HIERARCHY\n" + write("Hips", 0) + "MOTION\nFrames: 40\nFrame Time: 0.0333333\n" + "\n".join(rows) + "\n")
EOF
"$BIN" transfer --adapt-steps 0 --model "$MODEL" --style "$STYLE" --content "$T/noarms.bvh" --out "$T/e1.bvh" 2>"$T/e1.err" && fail "a rig without a left arm was accepted"
grep -q "noarms.bvh" "$T/e1.err" || fail "the rig error does not name the file: $(cat "$T/e1.err")"
# A clip too short to encode at 30 fps.
/usr/bin/python3 - "$RIGS/mixamo_fingers.bvh" "$T/short.bvh" <<'EOF'
import re, sys
head, motion = open(sys.argv[1]).read().split("MOTION", 1)
lines = motion.strip().splitlines()
open(sys.argv[2], "w").write(head + "MOTION\nFrames: 5\n" + lines[1] + "\n" + "\n".join(lines[2:7]) + "\n")
EOF
"$BIN" transfer --adapt-steps 0 --model "$MODEL" --style "$STYLE" --content "$T/short.bvh" --out "$T/e2.bvh" 2>"$T/e2.err" && fail "a 5-frame clip was accepted"
grep -q "short.bvh" "$T/e2.err" || fail "the short-clip error does not name the file: $(cat "$T/e2.err")"
[ ! -e "$T/e1.bvh" ] && [ ! -e "$T/e2.bvh" ] && [ ! -e "$T/k.bvh" ] || fail "a failed transfer left an output file"
echo "blender_import: ok"
