#!/usr/bin/env bash
# End to end: a model with another context (train --context 20) trains, records its context
# in the model file, transfers; a style clip of context + 1 frames encodes and one of
# context frames is refused with an error naming the file; --resume refuses another
# --context; a context out of range is a usage error.
# Usage: context_cli.sh BIN_DIR SHARED_DIR SOURCE_DIR
source "$(dirname "$0")/cli_test.bash" "$@"

COMMON="--batch 16 --test-fraction 0.34 --seed 2 --quiet"

# 1. Train 3 steps at context 20 (the tiny dataset: three clips).
"$BIN" train --data "$STYLE" "$CONTENT" "$OTHER" --out "$T/c20.fsm" --context 20 --steps 3 $COMMON --json \
  >"$T/train.json" 2>"$T/train.err" || { cat "$T/train.err"; fail "train --context 20"; }
[ -s "$T/c20.fsm" ] || fail "no model file"
py "
import json; d = json.loads(open('$T/train.json').read().strip().splitlines()[-1]); assert d['steps'] == 3, d
" || fail "train report"
# The configuration JSON follows the magic and the version (core/flow/model_file.h).
py "
import json, struct
b = open('$T/c20.fsm', 'rb').read(); n = struct.unpack('<I', b[12:16])[0]; c = json.loads(b[16:16 + n])
assert c['context'] == 20 and c['train_frames'] == 21, c
" || fail "the model file does not state context 20"

# 2. Transfer with it: the output has the content's frames.
# (20 adaptation steps: this checks the context, not the adaptation, which eval_cli.sh does.)
"$BIN" transfer --adapt-steps 20 --model "$T/c20.fsm" --style "$STYLE" --content "$CONTENT" --out "$T/out.bvh" --json >"$T/t.json" 2>"$T/t.err" \
  || { cat "$T/t.err"; fail "transfer with the context-20 model"; }
"$BIN" info "$T/out.bvh" --json >"$T/out_info.json" || fail "info cannot read the output"
"$BIN" info "$CONTENT" --json >"$T/c_info.json" || fail "info on the content"
py "
import json
t = json.load(open('$T/t.json')); o = json.load(open('$T/out_info.json')); c = json.load(open('$T/c_info.json'))
assert o['frames'] == c['frames'], (o['frames'], c['frames'])
assert t['synthesized_frames'] == t['content_frames'] == c['frames'], t
assert t['style_latent_frames'] == 414 - 20, t   # the style clip's 414 frames less the context
" || fail "transfer summary"

# 3. A style clip of exactly 21 frames (30 fps) encodes; one of 20 is refused, naming the file.
cut_clip() {   # cut_clip SRC DST FRAMES: the first FRAMES frames of a BVH
  py "
import sys
lines = open('$1').read().splitlines()
m = lines.index('MOTION')
out = lines[:m + 1] + ['Frames:\t$3'] + lines[m + 2:m + 3] + lines[m + 3:m + 3 + $3]
open('$2', 'w').write('\n'.join(out) + '\n')
"
}
cut_clip "$STYLE" "$T/style21.bvh" 21
cut_clip "$STYLE" "$T/style20.bvh" 20
"$BIN" transfer --adapt-steps 20 --model "$T/c20.fsm" --style "$T/style21.bvh" --content "$CONTENT" --out "$T/o21.bvh" >/dev/null 2>"$T/o21.err" \
  || { cat "$T/o21.err"; fail "a 21-frame style clip should encode at context 20"; }
"$BIN" transfer --adapt-steps 20 --model "$T/c20.fsm" --style "$T/style20.bvh" --content "$CONTENT" --out "$T/o20.bvh" >/dev/null 2>"$T/o20.err"
RC=$?
[ $RC = 1 ] || { cat "$T/o20.err"; fail "a 20-frame style clip: exit $RC, expected 1"; }
grep -q "style20.bvh" "$T/o20.err" || { cat "$T/o20.err"; fail "the short-clip error does not name the file"; }
grep -q "20" "$T/o20.err" || fail "the short-clip error does not state the context"
[ ! -e "$T/o20.bvh" ] || fail "a refused transfer left an output"
# info's NLL under the model: the 21-frame clip encodes, the 20-frame one gets the reason, naming the file.
"$BIN" info "$T/style21.bvh" --model "$T/c20.fsm" --json >"$T/i21.json" || fail "info --model on the 21-frame clip"
"$BIN" info "$T/style20.bvh" --model "$T/c20.fsm" --json >"$T/i20.json" || fail "info --model on the 20-frame clip"
py "
import json
a = json.load(open('$T/i21.json'))['nll']; b = json.load(open('$T/i20.json'))['nll']
assert a['error'] is None and a['frames'] == 1, a
assert b['error'] and 'style20.bvh' in b['error'] and 'context of 20' in b['error'], b
" || { cat "$T/i20.json"; fail "info --model: the short clip's reason"; }

# 4. --resume keeps the checkpoint's context: the same --context continues, another is refused.
"$BIN" train --data "$STYLE" "$CONTENT" "$OTHER" --out "$T/c20.fsm" --context 20 --steps 4 $COMMON --resume --json \
  >"$T/resume.json" 2>"$T/resume.err" || { cat "$T/resume.err"; fail "resume with the same --context"; }
"$BIN" train --data "$STYLE" "$CONTENT" "$OTHER" --out "$T/c20.fsm" --context 12 --steps 5 $COMMON --resume \
  >/dev/null 2>"$T/resume12.err"
RC=$?
[ $RC = 2 ] || { cat "$T/resume12.err"; fail "resume with another --context: exit $RC, expected 2"; }
grep -q "context" "$T/resume12.err" || { cat "$T/resume12.err"; fail "resume with another --context: message"; }

# 5. Out of range: a usage error.
"$BIN" train --data "$STYLE" --out "$T/x.fsm" --context 0 --steps 1 $COMMON >/dev/null 2>&1
[ $? = 2 ] || fail "--context 0 should exit 2"
"$BIN" train --data "$STYLE" --out "$T/x.fsm" --context 121 --steps 1 $COMMON >/dev/null 2>&1
[ $? = 2 ] || fail "--context 121 should exit 2"

echo "context_cli: ok"
