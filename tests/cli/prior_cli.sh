#!/usr/bin/env bash
# End to end: the posture prior and the transfer's posture analogy. `prior` stores a
# library's prior in a copy of a model file with the weights unchanged; `train` stores one
# when its library is large enough; transfer applies the analogy when the model has a prior
# (--analogy auto), not with --analogy off, refuses --analogy on without one, and at
# --strength 0 the analogy changes nothing. Bad inputs fail naming the file and write nothing.
# Usage: prior_cli.sh BIN_DIR SHARED_DIR SOURCE_DIR
source "$(dirname "$0")/cli_test.bash" "$@"

MODEL="$SRC/assets/models/flowstyle.fsm"
[ -f "$MODEL" ] || fail "no shipped model at $MODEL"
W="$SRC/tests/cli/fsm_weights.py"
CLIPS="$SRC/assets/clips"

# 1. prior: a copy with the bundled clips' prior, the same weights.
"$BIN" prior --model "$MODEL" --data "$CLIPS" --test-fraction 0 --out "$T/p.fsm" --json >"$T/p.json" 2>"$T/p.err" \
  || { cat "$T/p.err"; fail "prior exited non-zero"; }
py "
import json; j = json.load(open('$T/p.json'))
assert j['out'] == '$T/p.fsm' and j['clips'] >= 10, j
" || fail "prior report: $(cat "$T/p.json")"
[ "$(/usr/bin/python3 "$W" "$MODEL")" = "$(/usr/bin/python3 "$W" "$T/p.fsm")" ] || fail "prior changed the weights"

# 2. A model trained on three clips has no prior (too few clips): train says so.
"$BIN" train --data "$STYLE" "$CONTENT" "$OTHER" --out "$T/tiny.fsm" --steps 3 --batch 16 --test-fraction 0.34 \
  --seed 1 >"$T/train.out" 2>"$T/train.err" || { cat "$T/train.err"; fail "could not train a tiny model"; }
grep -q "no posture prior" "$T/train.err" || fail "train did not say it stored no prior: $(cat "$T/train.err")"

# 3. transfer: auto applies it with a prior, off does not, and the outputs differ.
t() { "$BIN" transfer --adapt-steps 0 --style "$STYLE" --content "$CONTENT" --json "$@"; }
t --model "$T/p.fsm" --out "$T/auto.bvh" >"$T/auto.json" || fail "transfer with the prior"
t --model "$T/p.fsm" --out "$T/off.bvh" --analogy off >"$T/off.json" || fail "transfer --analogy off"
t --model "$T/tiny.fsm" --out "$T/none.bvh" >"$T/none.json" || fail "transfer with a model without a prior"
py "
import json
assert json.load(open('$T/auto.json'))['posture_analogy'] is True
assert json.load(open('$T/off.json'))['posture_analogy'] is False
assert json.load(open('$T/none.json'))['posture_analogy'] is False
" || fail "posture_analogy in the reports"
"$BIN" fk "$T/auto.bvh" --out "$T/auto.npy" >/dev/null && "$BIN" fk "$T/off.bvh" --out "$T/off.npy" >/dev/null || fail "fk"
py "
import numpy as np
a, b = np.load('$T/auto.npy'), np.load('$T/off.npy')
assert a.shape == b.shape, (a.shape, b.shape)
d = np.abs(a - b).max()
assert d > 1.0, 'the analogy moved nothing: %g (file units)' % d
" || fail "the analogy left the transfer unchanged"

# 4. At strength 0 the analogy is the identity (to the features' round trip).
t --model "$T/p.fsm" --out "$T/s0on.bvh" --strength 0 --analogy on >/dev/null || fail "strength 0, analogy on"
t --model "$T/p.fsm" --out "$T/s0off.bvh" --strength 0 --analogy off >/dev/null || fail "strength 0, analogy off"
"$BIN" fk "$T/s0on.bvh" --out "$T/s0on.npy" >/dev/null && "$BIN" fk "$T/s0off.bvh" --out "$T/s0off.npy" >/dev/null || fail "fk s0"
py "
import numpy as np
d = np.abs(np.load('$T/s0on.npy') - np.load('$T/s0off.npy')).max()
assert d < 0.5, 'strength 0 with the analogy moved joints by %g cm' % d
" || fail "strength 0"

# 5. Errors, nothing written: --analogy on without a prior; prior on too few clips; a bad model file.
t --model "$T/tiny.fsm" --out "$T/e1.bvh" --analogy on >/dev/null 2>"$T/e1.err" && fail "--analogy on without a prior accepted"
grep -q "tiny.fsm" "$T/e1.err" && grep -q "posture prior" "$T/e1.err" || fail "no-prior error: $(cat "$T/e1.err")"
"$BIN" prior --model "$MODEL" --data "$STYLE" "$CONTENT" --test-fraction 0 --out "$T/e2.fsm" 2>"$T/e2.err" && fail "a prior of two clips accepted"
grep -q "at least" "$T/e2.err" || fail "few-clips error: $(cat "$T/e2.err")"
head -c 100 "$MODEL" >"$T/cut.fsm"
"$BIN" prior --model "$T/cut.fsm" --data "$CLIPS" --out "$T/e3.fsm" 2>"$T/e3.err" && fail "a truncated model accepted"
grep -q "cut.fsm" "$T/e3.err" || fail "truncated-model error: $(cat "$T/e3.err")"
"$BIN" transfer --model "$T/p.fsm" --style "$STYLE" --content "$CONTENT" --out "$T/e4.bvh" --analogy maybe 2>/dev/null
[ $? -eq 2 ] || fail "--analogy maybe should be a usage error (2)"
for f in e1.bvh e2.fsm e3.fsm e4.bvh; do [ ! -e "$T/$f" ] || fail "a failed command left $f"; done
echo "prior_cli: ok"
