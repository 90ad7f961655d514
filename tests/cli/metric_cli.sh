#!/usr/bin/env bash
# End to end: the style metric. `metric` fits one over a small library of real Bandai
# locomotion clips (5 styles: walks, turning walks, runs) and writes the model with it;
# `embed --metric` maps clips with it: (N, dims) float32, one clip's row the same alone or
# among others, the model's weights untouched (plain codes identical), each clip's style
# group in --json; transfer's analogy is the group analogy with it; eval reports it.
# --exclude-style leaves a style out of the fit. Bad inputs fail, naming the problem, and
# write nothing: a library that does not travel, an unknown style to exclude, a model
# without a metric, --metric with --remove-root-motion.
# Usage: metric_cli.sh BIN_DIR SHARED_DIR SOURCE_DIR
source "$(dirname "$0")/cli_test.bash" "$@"

MODEL="$SRC/assets/models/flowstyle.fsm"
B="$SHARED/data/bandai/dataset-2"
[ -d "$B" ] || { echo "metric_cli: notice: $B not found, skipped"; exit 0; }
mkdir -p "$T/lib" "$T/still"
for s in active elderly exhausted feminine normal; do
  for c in walk walk-turn-left walk-turn-right run; do
    for i in 001 002 003; do cp "$B/dataset-2_${c}_${s}_$i.bvh" "$T/lib/"; done
  done
  for i in 001 002 003 004 005 006; do cp "$B/dataset-2_wave-both-hands_${s}_$i.bvh" "$T/still/"; done
done

# 1. Fit: the library's travelling training clips, their groups; the output is a model.
"$BIN" metric --model "$MODEL" --data "$T/lib" --out "$T/m.fsm" --json >"$T/metric.json" 2>"$T/metric.err" \
  || { cat "$T/metric.err"; fail "metric exited non-zero"; }
py "
import json
j = json.load(open('$T/metric.json'))
assert 20 <= j['clips'] <= 60 and j['clips'] == j['library_clips'], j
assert 2 <= j['groups'] <= 14 and 1 <= j['dims'] <= 6, j
print('metric ok:', j['clips'], 'clips,', j['groups'], 'groups,', j['dims'], 'dims')
" || fail "metric output"

# 1b. --exclude-style leaves a style's clips out of the fit (the unseen-style test); a style
# no file carries is refused.
"$BIN" metric --model "$MODEL" --data "$T/lib" --exclude-style normal --out "$T/m2.fsm" --json >"$T/m2.json" 2>"$T/m2.err" \
  || { cat "$T/m2.err"; fail "metric --exclude-style"; }
py "
import json
a = json.load(open('$T/metric.json')); b = json.load(open('$T/m2.json'))
assert 0 < a['clips'] - b['clips'] <= 12, (a['clips'], b['clips'])
" || fail "metric --exclude-style did not leave the style out"
"$BIN" metric --model "$MODEL" --data "$T/lib" --exclude-style nosuchstyle --out "$T/m3.fsm" 2>/dev/null && fail "an unknown style was accepted"
[ -e "$T/m3.fsm" ] && fail "a refused fit wrote a model"

# 2. embed --metric: (N, dims) float32; a clip alone gives its row among the others; the
# plain codes of the new model are the shipped model's (weights copied unchanged).
CLIPS=("$B/dataset-2_walk_masculine_001.bvh" "$B/dataset-2_run_masculine_002.bvh" "$B/dataset-2_walk-turn-left_youthful_001.bvh"
       "$B/dataset-2_walk_normal_002.bvh")
"$BIN" embed --model "$T/m.fsm" --metric "${CLIPS[@]}" --out "$T/mapped.npy" --json >"$T/mapped.json" || fail "embed --metric"
"$BIN" embed --model "$T/m.fsm" --metric "${CLIPS[2]}" --out "$T/one.npy" >/dev/null || fail "embed --metric, one clip"
"$BIN" embed --model "$T/m.fsm" "${CLIPS[@]}" --out "$T/plain_new.npy" >/dev/null || fail "embed with the new model"
"$BIN" embed --model "$MODEL" "${CLIPS[@]}" --out "$T/plain_old.npy" >/dev/null || fail "embed with the shipped model"
py "
import json, numpy as np
m = np.load('$T/mapped.npy'); one = np.load('$T/one.npy'); j = json.load(open('$T/mapped.json'))
d = json.load(open('$T/metric.json'))['dims']
assert m.dtype == np.float32 and m.shape == (4, d), (m.dtype, m.shape)
assert np.isfinite(m).all() and j['metric'] is True and j['dim'] == d, j
assert np.allclose(one[0], m[2], rtol=1e-6, atol=1e-6), (one, m[2])
assert (np.load('$T/plain_new.npy') == np.load('$T/plain_old.npy')).all(), 'the weights changed'
print('embed --metric ok:', m.shape)
" || fail "embed --metric output"

# 2b. The fit's style groups: embed --metric --json gives each clip its group; transfer's
# analogy is the group analogy with such a model (--analogy-groups off: the plain one, another
# motion), and the plain one with a model whose metric has none.
py "
import json
j = json.load(open('$T/mapped.json'))
g = [f['style_group'] for f in j['files']]
assert all(isinstance(x, int) and 0 <= x < json.load(open('$T/metric.json'))['groups'] for x in g), g
print('embed style groups ok:', g)
" || fail "embed --metric --json style groups"
for mode in auto off; do
  "$BIN" transfer --model "$T/m.fsm" --style "${CLIPS[1]}" --content "${CLIPS[3]}" --out "$T/t-$mode.bvh" --adapt-steps 0 \
    --analogy-groups "$mode" --canonical --json >"$T/t-$mode.json" 2>"$T/t-$mode.err" || { cat "$T/t-$mode.err"; fail "transfer --analogy-groups $mode"; }
done
py "
import json
a = json.load(open('$T/t-auto.json')); b = json.load(open('$T/t-off.json'))
assert a['posture_analogy'] and a['group_analogy'] is True, a
assert b['posture_analogy'] and b['group_analogy'] is False, b
" || fail "transfer's group analogy flags"
cmp -s "$T/t-auto.bvh" "$T/t-off.bvh" && fail "the group analogy gave the plain analogy's output"
"$BIN" transfer --model "$T/m.fsm" --style "${CLIPS[1]}" --content "${CLIPS[3]}" --out "$T/t-bad.bvh" --analogy-groups sometimes 2>/dev/null
[ $? -eq 2 ] || fail "--analogy-groups sometimes is not a usage error"

# 3. eval reports the style space through the metric beside the map's.
# (Half the library held out, so that each style has several held-out clips to score.)
"$BIN" eval --model "$T/m.fsm" --data "$T/lib" --test-fraction 0.5 --max-pairs 1 --max-frames 90 --json >"$T/eval.json" 2>"$T/eval.err" \
  || { cat "$T/eval.err"; fail "eval with the metric"; }
py "
import json
s = json.load(open('$T/eval.json'))['style_space']
m = s['metric']
assert -1 <= m['silhouette'] <= 1 and m['chi'] > 0 and m['dims'] == json.load(open('$T/metric.json'))['dims'], s
print('eval ok: map', round(s['silhouette'], 3), 'metric', round(m['silhouette'], 3))
" || fail "eval style space"

# 4. Bad inputs, nothing written.
"$BIN" metric --model "$MODEL" --data "$T/still" --out "$T/still.fsm" 2>"$T/still.err" && fail "a library of waves was accepted"
grep -q "travel" "$T/still.err" || { cat "$T/still.err"; fail "the error does not say the clips do not travel"; }
[ -e "$T/still.fsm" ] && fail "a refused fit wrote a model"
# A model without a metric: three steps of training (train stores none).
"$BIN" train --data "$STYLE" "$CONTENT" "$OTHER" --out "$T/tiny.fsm" --steps 3 --batch 16 --test-fraction 0.34 --threads 1 --quiet \
  >/dev/null 2>&1 || fail "train a tiny model"
"$BIN" embed --model "$T/tiny.fsm" --metric "${CLIPS[0]}" --out "$T/none.npy" 2>"$T/none.err" && fail "--metric without a metric was accepted"
grep -q "no style metric" "$T/none.err" || { cat "$T/none.err"; fail "the error does not name the missing metric"; }
[ -e "$T/none.npy" ] && fail "a refused embed wrote codes"
"$BIN" transfer --model "$T/tiny.fsm" --style "${CLIPS[1]}" --content "${CLIPS[3]}" --out "$T/t-tiny.bvh" --adapt-steps 0 \
  --canonical --json >"$T/t-tiny.json" 2>/dev/null || fail "transfer with a model without a metric"
py "
import json
assert json.load(open('$T/t-tiny.json'))['group_analogy'] is False
" || fail "a model without a metric gave the group analogy"
"$BIN" embed --model "$T/m.fsm" --metric --remove-root-motion "${CLIPS[@]}" --out "$T/both.npy" 2>/dev/null
[ $? -eq 2 ] || fail "--metric with --remove-root-motion is not a usage error"
[ -e "$T/both.npy" ] && fail "a usage error wrote codes"
echo "metric_cli: ok"
