#!/usr/bin/env bash
# End to end: style transfer with a model file (assets/models/*.fsm, else a tiny one trained
# here on a few real clips), the output reads back with `info`, has the content's frame
# count and rate, --json reports the style encoding; zero-init and random-style run; bad
# inputs fail with an error naming the file and leave no output behind.
# Usage: style_cli.sh BIN_DIR SHARED_DIR SOURCE_DIR
source "$(dirname "$0")/cli_test.bash" "$@"

MODEL=""
for m in "$SRC/assets/models/flowstyle.fsm" "$SRC"/assets/models/*.fsm; do
  [ -f "$m" ] && { MODEL="$m"; break; }
done
if [ -z "$MODEL" ]; then
  # A tiny model: a few optimiser steps on the sample clips (plumbing, not quality).
  "$BIN" train --data "$STYLE" "$CONTENT" "$OTHER" --out "$T/tiny.fsm" --steps 10 --batch 32 --test-fraction 0.34 \
    --seed 1 >"$T/train.out" 2>"$T/train.err" || { cat "$T/train.err"; fail "could not train a tiny model"; }
  MODEL="$T/tiny.fsm"
fi
echo "style_cli: model $MODEL"

# 1. Transfer, JSON summary.
"$BIN" transfer --adapt-steps 20 --model "$MODEL" --style "$STYLE" --content "$CONTENT" --out "$T/out.bvh" --json >"$T/t1.json" 2>"$T/t1.err" \
  || { cat "$T/t1.err"; fail "transfer exited $?"; }
[ -s "$T/out.bvh" ] || fail "no output file"
"$BIN" info "$T/out.bvh" --json >"$T/info.json" || fail "info cannot read the output"
"$BIN" info "$CONTENT" --json >"$T/info_c.json" || fail "info on the content clip"
py "
import json
t = json.load(open('$T/t1.json')); i = json.load(open('$T/info.json')); c = json.load(open('$T/info_c.json'))
assert i['frames'] == c['frames'], (i['frames'], c['frames'])
assert abs(i['fps'] - c['fps']) < 1e-3, (i['fps'], c['fps'])
assert t['out_frames'] == c['frames'], t
assert t['style_latent_frames'] > 0 and t['style_nll_per_dim'] == t['style_nll_per_dim'], t
assert t['synthesized_frames'] == t['content_frames'], t
print('transfer ok:', t['out_frames'], 'frames,', round(t['synthesis_seconds'], 3), 's, style nll/dim', round(t['style_nll_per_dim'], 3))
" || fail "summary / info mismatch"
# The default output is on the content's own rig (Bandai: joint_Root kept).
py "
import json; i = json.load(open('$T/info.json')); c = json.load(open('$T/info_c.json'))
assert i['joints'] == c['joints'] and i['channels'] == c['channels'], (i['joints'], c['joints'])
" || fail "output is not on the content's rig"
grep -q "ROOT joint_Root" "$T/out.bvh" || fail "output lost the content's joint_Root"
# --canonical: the output maps completely back to the canonical skeleton.
"$BIN" transfer --adapt-steps 0 --model "$MODEL" --style "$STYLE" --content "$CONTENT" --out "$T/canon.bvh" --canonical >/dev/null || fail "--canonical"
"$BIN" info "$T/canon.bvh" --json >"$T/info_k.json" || fail "info cannot read the canonical output"
grep -q "Hips" "$T/canon.bvh" && grep -q "Toes_R" "$T/canon.bvh" || fail "canonical output lacks canonical joints"
py "
import json; i = json.load(open('$T/info_k.json')); c = json.load(open('$T/info_c.json'))
assert i['complete'] and i['missing'] == [] and i['joints'] == 21, i
assert i['up_axis'] == c['up_axis'] and abs(i['metres_per_unit'] - c['metres_per_unit']) < 1e-9, (i, c)
" || fail "canonical output does not map to the canonical skeleton in the content's units"

# 2. Plain text summary, zero init, random style; reproducible.
"$BIN" transfer --adapt-steps 0 --model "$MODEL" --style "$OTHER" --content "$CONTENT" --out "$T/z.bvh" --zero-init >"$T/t2.out" 2>&1 \
  || { cat "$T/t2.out"; fail "zero-init transfer"; }
grep -q "zero initialised" "$T/t2.out" || fail "text summary does not mention zero init"
grep -q "log p" "$T/t2.out" || fail "text summary lacks the style log p"
"$BIN" transfer --model "$MODEL" --random-style --seed 5 --content "$CONTENT" --out "$T/r1.bvh" >/dev/null || fail "random style"
"$BIN" transfer --model "$MODEL" --random-style --seed 5 --content "$CONTENT" --out "$T/r2.bvh" >/dev/null || fail "random style 2"
cmp -s "$T/r1.bvh" "$T/r2.bvh" || fail "random style with the same seed is not reproducible"
# The same inputs give the same bits wherever the buffers land: a longer output path shifts
# the heap (an unaligned synthesis buffer once changed Eigen's sums, up to 1e-2 by the end).
mkdir -p "$T/a/much/longer/folder/name/that/moves/every/allocation/after/it"
"$BIN" transfer --adapt-steps 20 --model "$MODEL" --style "$STYLE" --content "$CONTENT" --out "$T/a/much/longer/folder/name/that/moves/every/allocation/after/it/out.bvh" \
  >/dev/null || fail "transfer to a long path"
cmp -s "$T/out.bvh" "$T/a/much/longer/folder/name/that/moves/every/allocation/after/it/out.bvh" \
  || fail "the same transfer gave different motion with a different output path (buffer alignment)"
"$BIN" transfer --adapt-steps 0 --model "$MODEL" --style "$STYLE" --content "$CONTENT" --out "$T/k.bvh" --canonical --keep-30fps --json >"$T/k.json" || fail "--keep-30fps"

# --rig: the same transfer written on another character (Mixamo's 55 joints), C's frame count.
RIG="$SRC/tests/data/rigs/mixamo_fingers.bvh"
"$BIN" transfer --adapt-steps 0 --model "$MODEL" --style "$STYLE" --content "$CONTENT" --rig "$RIG" --out "$T/m.bvh" --json >"$T/m.json" \
  || fail "--rig"
"$BIN" info "$T/m.bvh" --json >"$T/m_info.json" || fail "info cannot read the --rig output"
py "
import json
t = json.load(open('$T/m.json')); i = json.load(open('$T/m_info.json')); c = json.load(open('$T/info_c.json'))
assert t['out_rig'] == 'mixamo' and i['rig'] == 'mixamo', (t['out_rig'], i['rig'])
assert i['joints'] == 55 and i['frames'] == c['frames'], (i['joints'], i['frames'], c['frames'])
" || fail "--rig output"
"$BIN" transfer --adapt-steps 0 --model "$MODEL" --style "$STYLE" --content "$CONTENT" --rig "$RIG" --canonical --out "$T/e5.bvh" 2>/dev/null
[ $? -eq 2 ] || fail "--rig with --canonical should be a usage error (2)"

# 3. Errors name the file; nothing is written.
"$BIN" transfer --model "$T/nope.fsm" --style "$STYLE" --content "$CONTENT" --out "$T/e1.bvh" 2>"$T/e1.err" && fail "missing model accepted"
grep -q "nope.fsm" "$T/e1.err" || fail "missing model error does not name the file: $(cat "$T/e1.err")"
printf 'HIERARCHY\nROOT Hips\n{\n  OFFSET 0 0 x\n' >"$T/bad.bvh"
"$BIN" transfer --model "$MODEL" --style "$T/bad.bvh" --content "$CONTENT" --out "$T/e2.bvh" 2>"$T/e2.err" && fail "bad style accepted"
grep -q "bad.bvh" "$T/e2.err" || fail "bad style error does not name the file: $(cat "$T/e2.err")"
"$BIN" transfer --adapt-steps 0 --model "$MODEL" --style "$STYLE" --content "$CONTENT" --out "$T/no/such/dir/x.bvh" 2>"$T/e3.err" && fail "unwritable output accepted"
grep -q "x.bvh" "$T/e3.err" || fail "output error does not name the file: $(cat "$T/e3.err")"
"$BIN" transfer --model "$MODEL" --content "$CONTENT" --out "$T/e4.bvh" 2>/dev/null; [ $? -eq 2 ] || fail "missing --style should be a usage error (2)"
"$BIN" transfer --adapt-steps 0 --model "$MODEL" --style "$STYLE" --content "$CONTENT" --rig "$T/bad.bvh" --out "$T/e6.bvh" 2>"$T/e6.err" && fail "bad rig accepted"
grep -q "bad.bvh" "$T/e6.err" || fail "bad rig error does not name the file: $(cat "$T/e6.err")"
[ ! -e "$T/e1.bvh" ] && [ ! -e "$T/e2.bvh" ] && [ ! -e "$T/e4.bvh" ] && [ ! -e "$T/e5.bvh" ] && [ ! -e "$T/e6.bvh" ] || fail "a failed transfer left an output file"

# 4. A content clip cut off mid-frame (a copy that stopped early) loads up to its last full
# frame, and transfer and embed say so on stderr: the output is shorter than the file's
# Frames: line, and the user hears why.
head -c 40000 "$CONTENT" >"$T/cut.bvh"
"$BIN" transfer --adapt-steps 0 --model "$MODEL" --style "$STYLE" --content "$T/cut.bvh" --out "$T/cut_out.bvh" >/dev/null 2>"$T/w1.err" \
  || { cat "$T/w1.err"; fail "transfer of a cut-off content clip exited $?"; }
grep -q "warning: $T/cut.bvh: Frames: says .* but the data ends after" "$T/w1.err" || fail "transfer did not warn of the cut-off file: $(cat "$T/w1.err")"
"$BIN" embed --model "$MODEL" "$T/cut.bvh" --out "$T/cut.npy" >/dev/null 2>"$T/w2.err" || { cat "$T/w2.err"; fail "embed of a cut-off clip exited $?"; }
grep -q "warning: $T/cut.bvh: Frames: says" "$T/w2.err" || fail "embed did not warn of the cut-off file: $(cat "$T/w2.err")"
"$BIN" transfer --adapt-steps 0 --model "$MODEL" --style "$STYLE" --content "$CONTENT" --out "$T/whole_out.bvh" >/dev/null 2>"$T/w3.err" || fail "transfer exited $?"
! grep -q "warning" "$T/w3.err" || fail "a whole file warned: $(cat "$T/w3.err")"
echo "style_cli: ok"
