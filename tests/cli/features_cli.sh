#!/usr/bin/env bash
# End to end: flowstyle-cli features on a handful of real Bandai clips (plus a broken and a
# too-short file), checking the summary, the skipped reasons, the export's shapes and
# standardization, --exclude-style, and the refusals of bad arguments.
#   bash features_cli.sh BIN_DIR SHARED_DIR SRC_DIR
set -u
BIN="$1/flowstyle-cli"
SHARED="$2"
DATA="$SHARED/data/bandai"
fail() { echo "FAIL: $*" >&2; exit 1; }

if [ ! -d "$DATA" ]; then
    echo "notice: no $DATA, skipping features_cli"
    exit 0
fi
[ -x "$BIN" ] || fail "no $BIN"

TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT

# Inputs: real clips given as files, and a folder holding a broken and a short file.
FILES=(
    "$DATA/dataset-1/dataset-1_walk_normal_001.bvh"
    "$DATA/dataset-1/dataset-1_run_old_001.bvh"
    "$DATA/dataset-2/dataset-2_walk-turn-left_elderly_001.bvh"
    "$DATA/dataset-2/dataset-2_walk-turn-right_active_001.bvh"
    "$DATA/dataset-2/dataset-2_run_feminine_021.bvh"
    "$DATA/dataset-2/dataset-2_walk_youthful_001.bvh"
)
for f in "${FILES[@]}"; do [ -f "$f" ] || fail "missing input $f"; done
mkdir -p "$TMP/extra/sub"
printf 'HIERARCHY\nROOT Hips\n{\n  OFFSET 0 abc 0\n' > "$TMP/extra/sub/broken.bvh"
cp "$DATA/dataset-1/dataset-1_dash_normal_001.bvh" "$TMP/extra/short.BVH"   # 20 frames
echo "not a clip" > "$TMP/extra/readme.txt"

OUT="$TMP/out"
"$BIN" features "${FILES[@]}" "$TMP/extra" --out "$OUT" > "$TMP/summary.txt" 2> "$TMP/err.txt" \
    || { cat "$TMP/err.txt"; fail "features exited non-zero"; }
cat "$TMP/summary.txt"
grep -q '^clips: 6 (6 labeled)$' "$TMP/summary.txt" || fail "summary should count 6 labeled clips"
grep -q '^skipped: 2$' "$TMP/summary.txt" || fail "summary should list 2 skipped files"
grep -q 'broken.bvh:4:.*abc' "$TMP/summary.txt" || fail "the broken file's reason should name line 4 and 'abc'"
grep -q 'short.BVH: 20 frames, fewer than the minimum 32' "$TMP/summary.txt" || fail "the short file's reason"
grep -Eq '^train: [0-9]+ clips, [0-9]+ frames$' "$TMP/summary.txt" || fail "no train line"
grep -Eq '^test: [1-9][0-9]* clips, [0-9]+ frames$' "$TMP/summary.txt" || fail "no test line, or no test clip"
for f in poses controls pose_mean pose_std control_mean control_std clip_starts split; do
    [ -s "$OUT/$f.npy" ] || fail "missing $OUT/$f.npy"
done
[ -s "$OUT/labels.json" ] || fail "missing labels.json"
grep -q '"content": "walk-turn-left"' "$OUT/labels.json" || fail "labels.json lacks the walk-turn-left clip"
ls "$OUT" | grep -q '\.tmp\.' && fail "temporary files left in $OUT"

# Same inputs, same bytes (reproducible split and order), whatever the thread count.
"$BIN" features "${FILES[@]}" "$TMP/extra" --out "$TMP/out1" --threads 1 > /dev/null || fail "--threads 1 run"
for f in poses controls clip_starts split pose_mean pose_std; do
    cmp -s "$OUT/$f.npy" "$TMP/out1/$f.npy" || fail "$f.npy differs between 2 and 1 threads"
done

# Shapes, dtypes, standardization, as train.py reads them (when numpy is around).
PY=/usr/bin/python3
if [ -x "$PY" ] && "$PY" -c "import numpy" 2>/dev/null; then
    "$PY" - "$OUT" <<'EOF' || fail "export check"
import sys, numpy as np
d = sys.argv[1]
P, C = np.load(d + "/poses.npy"), np.load(d + "/controls.npy")
s, sp = np.load(d + "/clip_starts.npy"), np.load(d + "/split.npy")
assert P.dtype == np.float32 and P.ndim == 2 and P.shape[1] == 63, P.shape
assert C.dtype == np.float32 and C.shape == (P.shape[0], 3), C.shape
assert s.dtype == np.int64 and s.shape == (6,) and s[0] == 0 and (np.diff(s) > 0).all(), s
assert sp.dtype == np.uint8 and sp.shape == (6,) and 0 < sp.sum() < 6, sp
for n, k in (("pose_mean", 63), ("pose_std", 63), ("control_mean", 3), ("control_std", 3)):
    a = np.load(d + "/" + n + ".npy")
    assert a.dtype == np.float32 and a.shape == (k,), (n, a.shape)
e = np.append(s[1:], len(P))
tr = np.repeat(sp == 0, e - s)
X = np.concatenate([P, C], 1)[tr].astype(np.float64)
m, sd = X.mean(0), X.std(0)
live = np.load(d + "/pose_std.npy").tolist() + np.load(d + "/control_std.npy").tolist()
live = np.array(live) > 1e-5
assert np.abs(m).max() < 1e-3, m
assert np.abs(sd[live] - 1).max() < 1e-3, sd
assert (sd[~live] == 0).all()
raw_fwd = C[:, 0] * np.load(d + "/control_std.npy")[0] + np.load(d + "/control_mean.npy")[0]
assert 0.3 < raw_fwd.mean() < 4, raw_fwd.mean()   # walking and running forward, m/s
print("export ok:", P.shape, "frames,", int(sp.sum()), "test clips")
EOF
else
    echo "notice: no numpy, export contents not checked beyond presence"
fi

# Refusals: exit non-zero with a message on stderr.
"$BIN" features "${FILES[0]}" 2> "$TMP/e1" && fail "missing --out should fail"
grep -q -- '--out' "$TMP/e1" || fail "missing --out message"
"$BIN" features "$TMP/nowhere" --out "$TMP/o2" 2> "$TMP/e2" && fail "missing input should fail"
grep -q "nowhere" "$TMP/e2" || fail "missing input not named"
"$BIN" features "${FILES[0]}" --out "$TMP/o3" --test-fraction 2 2> "$TMP/e3" && fail "bad --test-fraction should fail"
grep -q -- '--test-fraction' "$TMP/e3" || fail "bad --test-fraction message"
"$BIN" features "$TMP/extra/sub" --out "$TMP/o4" 2> "$TMP/e4" && fail "no usable clip should fail"
grep -q "no usable clip" "$TMP/e4" || fail "no usable clip message"

# --exclude-style leaves one style out; the other clips keep their split.
"$BIN" features "${FILES[@]}" --out "$TMP/ex" --exclude-style elderly > "$TMP/ex.txt" 2>&1 || { cat "$TMP/ex.txt"; fail "--exclude-style run"; }
grep -q '^clips: 5 (5 labeled)$' "$TMP/ex.txt" || fail "--exclude-style elderly should keep 5 clips"
grep -q "^excluded: 1 clips of style 'elderly'$" "$TMP/ex.txt" || fail "--exclude-style summary line"
grep -q 'elderly' "$TMP/ex/labels.json" && fail "labels.json still lists the excluded style"
"$BIN" features "${FILES[@]}" --out "$TMP/o5" --exclude-style eldery 2> "$TMP/e5" && fail "an unknown excluded style should fail"
grep -q "'eldery'" "$TMP/e5" || fail "unknown excluded style not named"
"$BIN" features "${FILES[0]}" --out "$TMP/o6" --exclude-style 2> /dev/null; [ $? -eq 2 ] || fail "--exclude-style without a name should exit 2"
echo "features_cli: ok"
