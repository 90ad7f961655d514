#!/usr/bin/env bash
# End to end: the style space. embed (default = shipped model, from any working folder),
# tsne and pca on real clips: shapes, dtypes, row order, determinism; bad inputs (a clip
# too short to encode, a model file of another version, codes files of the wrong shape or
# dtype, bad options) fail with an error naming the file and write nothing.
# Usage: space_cli.sh BIN_DIR SHARED_DIR SOURCE_DIR
source "$(dirname "$0")/cli_test.bash" "$@"

MODEL="$SRC/assets/models/flowstyle.fsm"
[ -f "$MODEL" ] || fail "no shipped model at $MODEL"
CLIPS=("$SRC"/assets/clips/*.bvh)
B="$SHARED/data/bandai/dataset-2"
if [ -d "$B" ]; then
  for f in walk_active_001 run_feminine_002; do
    [ -f "$B/dataset-2_$f.bvh" ] && CLIPS+=("$B/dataset-2_$f.bvh")
  done
else
  echo "space_cli: notice: $B not found, embedding the sample clips only"
fi
N=${#CLIPS[@]}

# 1. embed with the shipped model from another working folder: (N, 126) float32.
(cd "$T" && "$BIN" embed "${CLIPS[@]}" --out "$T/codes.npy" --json >"$T/embed.json" 2>"$T/embed.err") \
  || { cat "$T/embed.err"; fail "embed exited non-zero"; }
py "
import json, numpy as np
c = np.load('$T/codes.npy'); j = json.load(open('$T/embed.json'))
assert c.dtype == np.float32 and c.shape == ($N, 126), (c.dtype, c.shape)
assert np.isfinite(c).all()
assert (c[:, 63:] >= 0).all(), 'spread half must be >= 0'
assert j['rows'] == $N and [f['row'] for f in j['files']] == list(range($N)), j
assert j['model'].endswith('assets/models/flowstyle.fsm'), j['model']
print('embed ok:', c.shape)
" || fail "embed output"
# Rows follow the argument order: the last two files swapped give those rows swapped, same
# bytes per row.
"$BIN" embed --model "$MODEL" "${CLIPS[$((N - 1))]}" "${CLIPS[$((N - 2))]}" --out "$T/rev.npy" >/dev/null || fail "embed reversed"
py "
import numpy as np
a = np.load('$T/codes.npy'); b = np.load('$T/rev.npy')
assert (a[-2:][::-1] == b).all(), 'rows are not in argument order'
assert (a[-1] != a[-2]).any(), 'two different clips gave the same code'
" || fail "row order"

# 1b. --remove-root-motion: the map's codes. The same clips' codes minus, per column, the
# least-squares fit on the clips' centred forward speed and turning rate (each scaled to
# unit spread), reproduced here with numpy from the root motion the JSON reports; column
# means kept. Fewer than 4 files: exit 2, nothing written.
"$BIN" embed --model "$MODEL" "${CLIPS[@]}" --out "$T/space.npy" --remove-root-motion --json >"$T/space.json" 2>"$T/space.err" \
  || { cat "$T/space.err"; fail "embed --remove-root-motion"; }
py "
import json, numpy as np
a = np.load('$T/codes.npy').astype(np.float64); s = np.load('$T/space.npy').astype(np.float64)
j = json.load(open('$T/space.json'))
assert j['root_motion_removed'] is True, j
x = np.array([[f['forward_mps'], f['turning_radps']] for f in j['files']])
assert (x[:, 0] > 0).any() and (np.abs(x[:, 1]) > 0.1).any(), x   # walks, runs and turns among the clips
x = x - x.mean(0); x = x[:, x.std(0) > 1e-9] / x.std(0)[x.std(0) > 1e-9]
y = a - a.mean(0)
beta = np.linalg.lstsq(x, y, rcond=None)[0]
want = a - x @ beta
assert np.abs(s - want).max() < 1e-4 * max(1.0, np.abs(a).max()), np.abs(s - want).max()
assert np.abs(s.mean(0) - a.mean(0)).max() < 1e-4, 'column means moved'
assert np.abs(s - a).max() > 1e-3, 'nothing was taken out'
print('embed --remove-root-motion ok')
" || fail "embed --remove-root-motion output"
"$BIN" embed --model "$MODEL" "${CLIPS[@]:0:3}" --out "$T/few.npy" --remove-root-motion 2>"$T/few.err"; [ $? -eq 2 ] || fail "3 files with --remove-root-motion: want exit 2"
grep -q "at least 4 files, got 3" "$T/few.err" || fail "the refusal does not say how many files it needs"
[ ! -e "$T/few.npy" ] || fail "a refused embed wrote its output"

# 2. tsne: (N, 2) float32, identical for the same seed and any thread count.
"$BIN" tsne "$T/codes.npy" --out "$T/xy.npy" --json >"$T/tsne.json" 2>"$T/tsne.err" || { cat "$T/tsne.err"; fail "tsne"; }
"$BIN" tsne "$T/codes.npy" --out "$T/xy1.npy" --threads 1 >/dev/null 2>&1 || fail "tsne --threads 1"
cmp -s "$T/xy.npy" "$T/xy1.npy" || fail "tsne differs between thread counts"
"$BIN" tsne "$T/codes.npy" --out "$T/r1.npy" --init random --seed 3 >/dev/null 2>&1 || fail "tsne random 1"
"$BIN" tsne "$T/codes.npy" --out "$T/r2.npy" --init random --seed 3 >/dev/null 2>&1 || fail "tsne random 2"
"$BIN" tsne "$T/codes.npy" --out "$T/r3.npy" --init random --seed 4 >/dev/null 2>&1 || fail "tsne random 3"
cmp -s "$T/r1.npy" "$T/r2.npy" || fail "tsne with the same seed differs"
cmp -s "$T/r1.npy" "$T/r3.npy" && fail "tsne with another seed is identical"
py "
import json, numpy as np
y = np.load('$T/xy.npy'); j = json.load(open('$T/tsne.json'))
assert y.dtype == np.float32 and y.shape == ($N, 2), (y.dtype, y.shape)
assert np.isfinite(y).all()
assert j['n'] == $N and j['method'] == 'exact' and j['kl_divergence'] >= 0, j
assert j['perplexity'] <= ($N - 1) / 3 + 1e-9, j
print('tsne ok: KL', round(j['kl_divergence'], 4))
" || fail "tsne output"
grep -q "too large" "$T/tsne.err" || fail "tsne did not say it lowered the perplexity"

# 3. pca: JSON with unit directions, ratios in decreasing order; --scores as npy.
"$BIN" pca "$T/codes.npy" --out "$T/pca.json" --k 3 --scores "$T/scores.npy" >"$T/pca.out" || fail "pca"
py "
import json, numpy as np
p = json.load(open('$T/pca.json')); s = np.load('$T/scores.npy'); c = np.load('$T/codes.npy').astype(np.float64)
assert p['format'] == 'flowstyle-pca' and p['k'] == 3 and p['dim'] == 126 and p['samples'] == $N, p['k']
V = np.array(p['components']); r = p['explained_variance_ratio']
assert V.shape == (3, 126) and np.allclose(V @ V.T, np.eye(3), atol=1e-5)
assert all(r[i] >= r[i + 1] for i in range(2)) and 0 < sum(r) <= 1 + 1e-9, r
assert s.dtype == np.float32 and s.shape == ($N, 3)
assert np.allclose((c - c.mean(0)) @ V.T, s, atol=1e-3)
assert np.allclose(np.array(p['scores']), s, atol=1e-5)
print('pca ok:', [round(x, 3) for x in r])
" || fail "pca output"

# 4. Bad inputs: error names the file, exit 1 (2 for usage), nothing written.
# A clip too short to encode: the first 8 frames of a sample clip.
/usr/bin/python3 - "$SRC/assets/clips/dataset-2_walk_normal_001.bvh" "$T/short.bvh" <<'PYEOF' || fail "could not make a short clip"
import sys
lines = open(sys.argv[1]).read().split('\n')
m = lines.index('MOTION')
out = lines[:m + 1] + ['Frames: 8', lines[m + 2]] + lines[m + 3:m + 11]
open(sys.argv[2], 'w').write('\n'.join(out) + '\n')
PYEOF
"$BIN" embed "${CLIPS[0]}" "$T/short.bvh" --out "$T/e1.npy" 2>"$T/e1.err"; [ $? -eq 1 ] || fail "short clip: want exit 1"
grep -q "short.bvh" "$T/e1.err" && grep -q "too short" "$T/e1.err" || fail "short clip error: $(cat "$T/e1.err")"
# A model file of another format version (the u32 after the 8-byte magic).
cp "$MODEL" "$T/v99.fsm"
printf '\x63\x00\x00\x00' | dd of="$T/v99.fsm" bs=1 seek=8 conv=notrunc 2>/dev/null
"$BIN" embed --model "$T/v99.fsm" "${CLIPS[0]}" --out "$T/e2.npy" 2>"$T/e2.err"; [ $? -eq 1 ] || fail "v99 model: want exit 1"
grep -q "v99.fsm" "$T/e2.err" && grep -q "version" "$T/e2.err" || fail "model version error: $(cat "$T/e2.err")"
"$BIN" embed "$T/nope.bvh" --out "$T/e3.npy" 2>"$T/e3.err"; [ $? -eq 1 ] || fail "missing clip: want exit 1"
grep -q "nope.bvh" "$T/e3.err" || fail "missing clip error: $(cat "$T/e3.err")"
"$BIN" embed "${CLIPS[0]}" 2>/dev/null; [ $? -eq 2 ] || fail "embed without --out: want usage error 2"
# Codes files of the wrong shape or dtype.
py "
import numpy as np
np.save('$T/one_d.npy', np.zeros(5, np.float32)); np.save('$T/three_d.npy', np.zeros((4, 2, 3), np.float32))
np.save('$T/ints.npy', np.zeros((5, 3), np.int64)); np.save('$T/one_row.npy', np.zeros((1, 3), np.float32))
c = np.ones((6, 3), np.float32); c[2, 1] = np.nan; np.save('$T/nan.npy', c)
"
for bad in one_d three_d ints one_row nan; do
  for cmd in tsne pca; do
    "$BIN" $cmd "$T/$bad.npy" --out "$T/o_${cmd}_$bad" 2>"$T/e.err"; [ $? -eq 1 ] || fail "$cmd $bad: want exit 1"
    grep -q "$bad.npy" "$T/e.err" || fail "$cmd $bad: error does not name the file: $(cat "$T/e.err")"
    [ ! -e "$T/o_${cmd}_$bad" ] || fail "$cmd $bad wrote an output"
  done
done
"$BIN" tsne "$T/nope.npy" --out "$T/o.npy" 2>"$T/e.err"; [ $? -eq 1 ] && grep -q "nope.npy" "$T/e.err" || fail "tsne missing file"
"$BIN" tsne "$T/codes.npy" --out "$T/o.npy" --perplexity -1 2>/dev/null; [ $? -eq 2 ] || fail "bad perplexity: want 2"
"$BIN" tsne "$T/codes.npy" --out "$T/o.npy" --seed x 2>/dev/null; [ $? -eq 2 ] || fail "bad seed: want 2"
"$BIN" tsne "$T/codes.npy" 2>/dev/null; [ $? -eq 2 ] || fail "tsne without --out: want 2"
"$BIN" pca "$T/codes.npy" --out "$T/o.json" --k 0 2>/dev/null; [ $? -eq 2 ] || fail "pca --k 0: want 2"
[ ! -e "$T/e1.npy" ] && [ ! -e "$T/e2.npy" ] && [ ! -e "$T/e3.npy" ] && [ ! -e "$T/o.npy" ] && [ ! -e "$T/o.json" ] \
  || fail "a failed command left an output file"
echo "space_cli: ok"
