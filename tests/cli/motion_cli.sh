#!/usr/bin/env bash
# End-to-end: flowstyle-cli fk and bench bvh.
# usage: motion_cli.sh BIN_DIR SHARED_DIR SOURCE_DIR
set -u
BIN="$1/flowstyle-cli"
SHARED="$2"
SRC="$3"
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT
failures=0
fail() { echo "FAIL: $*" >&2; failures=$((failures + 1)); }
# numpy lives in the system Python (/usr/bin/python3) here; the other checks need only the stdlib.
NUMPY_PY=python3
[ -x /usr/bin/python3 ] && NUMPY_PY=/usr/bin/python3

# npy_check FILE "d0,d1,d2" [frame joint x y z]: shape and dtype (and one position).
npy_check() {
    python3 - "$@" <<'PY'
import ast, struct, sys
path, shape = sys.argv[1], tuple(int(x) for x in sys.argv[2].split(","))
data = open(path, "rb").read()
assert data[:6] == b"\x93NUMPY", "not an npy file"
major = data[6]
hlen = struct.unpack("<H", data[8:10])[0] if major == 1 else struct.unpack("<I", data[8:12])[0]
start = 10 if major == 1 else 12
header = ast.literal_eval(data[start:start + hlen].decode("latin-1"))
assert header["descr"] == "<f4", header
assert header["fortran_order"] is False, header
assert tuple(header["shape"]) == shape, (header["shape"], shape)
payload = data[start + hlen:]
n = shape[0] * shape[1] * shape[2]
assert len(payload) == 4 * n, (len(payload), n)
vals = struct.unpack("<%df" % n, payload)
assert all(v == v and abs(v) < 1e7 for v in vals), "non-finite or absurd value"
if len(sys.argv) > 3:
    f, j = int(sys.argv[3]), int(sys.argv[4])
    want = [float(x) for x in sys.argv[5:8]]
    base = (f * shape[1] + j) * 3
    got = vals[base:base + 3]
    assert all(abs(a - b) < 1e-5 for a, b in zip(got, want)), (got, want)
PY
}

# 1. fk on the small test file: 6 joints, 1 End Site excluded -> (2, 5, 3); Tip at frame 0
#    is (2.25, 8.125, 3.5) (computed by hand in tests/motion/fk_test.cpp).
if "$BIN" fk "$SRC/tests/data/bvh/channels_mix.bvh" --out "$TMP/mix.npy"; then
    npy_check "$TMP/mix.npy" 2,5,3 0 4 2.25 8.125 3.5 || fail "fk channels_mix.npy has the wrong content"
else
    fail "fk channels_mix.bvh exited non-zero"
fi

# 2. fk on real clips: frames from the file, joints without End Sites.
clip_check() {   # FILE JOINTS
    local file="$1" joints="$2" frames
    frames=$(awk '/^Frames:/ {print $2; exit}' "$file" | tr -d '\r')
    if "$BIN" fk "$file" --out "$TMP/real.npy"; then
        npy_check "$TMP/real.npy" "$frames,$joints,3" || fail "fk $(basename "$file"): wrong shape (want $frames,$joints,3)"
    else
        fail "fk $(basename "$file") exited non-zero"
    fi
}
CMU="$SHARED/data/foreign/cmu21-60fps/walk.bvh"
BANDAI="$SHARED/data/bandai/dataset-2/dataset-2_walk_active_024.bvh"
if [ -f "$CMU" ] && [ -f "$BANDAI" ]; then
    clip_check "$CMU" 21
    clip_check "$BANDAI" 22
else
    echo "notice: $SHARED/data is absent; real-clip fk checks skipped"
fi

# 3. A malformed file: non-zero exit, file:line:col error on stderr, no output written.
mkdir -p "$TMP/bad"
BAD="$TMP/bad/offset_abc.bvh"
printf 'HIERARCHY\nROOT Hips\n{\n\tOFFSET 0 abc 0\n\tCHANNELS 3 Xposition Yposition Zposition\n\tEnd Site\n\t{\n\t\tOFFSET 0 1 0\n\t}\n}\nMOTION\nFrames: 2\nFrame Time: 0.0333333\n0 0 0\n1 1 1\n' > "$BAD"
if "$BIN" fk "$BAD" --out "$TMP/bad.npy" 2>"$TMP/err.txt"; then
    fail "fk on a malformed file exited 0"
fi
grep -qF "$BAD:4:11: expected a number after OFFSET, found 'abc'" "$TMP/err.txt" ||
    fail "fk malformed: stderr lacks the file:line:col error: $(cat "$TMP/err.txt")"
[ -e "$TMP/bad.npy" ] && fail "fk malformed: an output file was written"

# 4. Usage errors and a missing file.
"$BIN" fk "$SRC/tests/data/bvh/channels_mix.bvh" 2>/dev/null && fail "fk without --out exited 0"
"$BIN" fk "$TMP/nope.bvh" --out "$TMP/x.npy" 2>"$TMP/err2.txt" && fail "fk on a missing file exited 0"
grep -qF "$TMP/nope.bvh" "$TMP/err2.txt" || fail "fk missing file: error does not name the path"

# 5. bench bvh --json: one JSON object per line with the documented keys.
if "$BIN" bench bvh "$SRC/tests/data/bvh" --json --repeats 2 >"$TMP/bench.json"; then
    python3 - "$TMP/bench.json" <<'PY' || fail "bench bvh --json output is wrong: $(cat "$TMP/bench.json")"
import json, sys
lines = [json.loads(l) for l in open(sys.argv[1]) if l.strip()]
read = [l for l in lines if l["what"] == "bvh_read"]
assert len(read) == 1, lines
r = read[0]
assert r["files"] == 6 and r["bytes"] > 0 and r["mb_per_s"] > 0 and r["files_per_s"] > 0, r
for k in ("mb_per_s_min", "mb_per_s_max", "files_per_s_min", "files_per_s_max", "repeats"):
    assert k in r, k
PY
else
    fail "bench bvh exited non-zero"
fi
"$BIN" bench bvh "$TMP/bad" --json >/dev/null 2>&1 && fail "bench bvh on malformed files exited 0"

# 6. fk on real clips against an independent reference (numpy, 3x3 matrices, its own
#    tokenizer): Bandai (6 channels on every joint, position channels on non-root joints)
#    and CMU (ZYX, 3 channels).
if [ -f "$CMU" ] && [ -f "$BANDAI" ] && "$NUMPY_PY" -c 'import numpy' 2>/dev/null; then
    for clip in "$BANDAI" "$CMU"; do
        "$BIN" fk "$clip" --out "$TMP/ref.npy" || { fail "fk $(basename "$clip") exited non-zero"; continue; }
        "$NUMPY_PY" - "$clip" "$TMP/ref.npy" <<'PY' || fail "fk $(basename "$clip") differs from the numpy reference"
import sys
import numpy as np
toks = open(sys.argv[1]).read().split()
i, joints, stack = 0, [], []
while toks[i] != "MOTION":
    t = toks[i]
    if t in ("ROOT", "JOINT"):
        joints.append({"parent": stack[-1] if stack else -1, "end": False, "ch": []}); i += 2
    elif t == "End":
        joints.append({"parent": stack[-1], "end": True, "ch": []}); i += 2
    elif t == "{": stack.append(len(joints) - 1); i += 1
    elif t == "}": stack.pop(); i += 1
    elif t == "OFFSET": joints[-1]["off"] = np.array([float(x) for x in toks[i + 1:i + 4]]); i += 4
    elif t == "CHANNELS":
        n = int(toks[i + 1]); joints[-1]["ch"] = toks[i + 2:i + 2 + n]; i += 2 + n
    else: i += 1
frames = int(toks[i + 2])
vals = np.array([float(x) for x in toks[i + 6:]]).reshape(frames, -1)
def rot(axis, deg):
    a = np.radians(deg); c, s = np.cos(a), np.sin(a)
    return {"X": np.array([[1, 0, 0], [0, c, -s], [0, s, c]]),
            "Y": np.array([[c, 0, s], [0, 1, 0], [-s, 0, c]]),
            "Z": np.array([[c, -s, 0], [s, c, 0], [0, 0, 1]])}[axis]
ref = []
for f in range(frames):
    col, W, P = 0, [], []
    for j in joints:
        t, r = j["off"].copy(), np.eye(3)
        for c in j["ch"]:
            v = vals[f, col]; col += 1
            if c.endswith("position"): t["XYZ".index(c[0])] = v
            else: r = r @ rot(c[0], v)
        if j["parent"] < 0: P.append(t); W.append(r)
        else: P.append(P[j["parent"]] + W[j["parent"]] @ t); W.append(W[j["parent"]] @ r)
    ref.append([p for p, j in zip(P, joints) if not j["end"]])
ref = np.array(ref)
got = np.load(sys.argv[2])
assert got.shape == ref.shape, (got.shape, ref.shape)
err = np.abs(got - ref).max()
assert err < 1e-4 * max(1.0, np.abs(ref).max()), err
PY
    done
else
    echo "notice: numpy or $SHARED/data is absent; FK reference check skipped"
fi

if [ "$failures" -ne 0 ]; then
    echo "motion_cli: $failures failure(s)" >&2
    exit 1
fi
echo "motion_cli: ok"
