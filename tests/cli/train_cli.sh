#!/usr/bin/env bash
# End to end: train on a few Bandai clips (features computed and cached), nll prints JSON
# (the same on the features directory and on the BVH files), --resume continues, Ctrl+C
# saves a checkpoint, corrupted and truncated model files give a clean error; the lstm
# configuration trains, saves, loads, encodes and synthesizes.
# Usage: train_cli.sh BIN_DIR SHARED_DIR SOURCE_DIR
source "$(dirname "$0")/cli_test.bash" "$@"
D2="$SHARED/data/bandai/dataset-2"
if [ ! -d "$D2" ]; then
  echo "train_cli: no $D2, skipped"
  exit 0
fi
json() { /usr/bin/python3 -c "import json,sys; d=json.loads(sys.stdin.read().strip().splitlines()[-1]); print(d$1)"; }

CLIPS=""
for s in active elderly; do for i in 001 002 003; do CLIPS="$CLIPS $D2/dataset-2_walk_${s}_$i.bvh"; done; done
COMMON="--batch 32 --test-fraction 0.34 --seed 3"

# 1. Train a few steps from BVH files.
"$BIN" train --data $CLIPS --out "$T/m.fsm" --steps 12 $COMMON --log "$T/train.csv" --json \
  >"$T/train1.json" 2>"$T/train1.err" || { cat "$T/train1.err"; fail "train exited $?"; }
[ -s "$T/m.fsm" ] || fail "no model file"
[ -s "$T/m.fsm.ckpt" ] || fail "no checkpoint"
[ -f "$T/m.fsm.features/poses.npy" ] || fail "no features cache"
grep -q "computed and cached" "$T/train1.err" || fail "first run did not compute features"
[ "$(json "['steps']" <"$T/train1.json")" = 12 ] || fail "steps != 12"
head -1 "$T/train.csv" | grep -q '^step,epoch,elapsed_s,train_nll_per_dim,test_nll_per_dim,lr,grad_norm,samples_per_s$' \
  || fail "CSV header"
TEST1=$(json "['test_nll_per_dim']" <"$T/train1.json")

# 2. nll: JSON, same figure from the features directory and from the BVH files.
"$BIN" nll --model "$T/m.fsm" --data "$T/m.fsm.features" --json >"$T/nll1.json" || fail "nll on features dir"
"$BIN" nll --model "$T/m.fsm" --data $CLIPS --test-fraction 0.34 --json >"$T/nll2.json" || fail "nll on BVH"
N1=$(json "['nll_per_dim']" <"$T/nll1.json")
N2=$(json "['nll_per_dim']" <"$T/nll2.json")
FR=$(json "['frames']" <"$T/nll1.json")
CL=$(json "['clips']" <"$T/nll1.json")
[ "$N1" = "$N2" ] || fail "nll differs between features dir ($N1) and BVH ($N2)"
[ "$N1" = "$TEST1" ] || fail "nll ($N1) differs from the trainer's held-out figure ($TEST1)"
[ "$FR" -gt 0 ] && [ "$CL" -gt 0 ] || fail "frames/clips"
"$BIN" nll --model "$T/m.fsm" --data "$T/m.fsm.features" --all --json >"$T/nll3.json" || fail "nll --all"
[ "$(json "['frames']" <"$T/nll3.json")" -gt "$FR" ] || fail "--all should count more frames"

# 3. Resume to 24 steps; the features come from the cache.
"$BIN" train --data $CLIPS --out "$T/m.fsm" --steps 24 $COMMON --log "$T/train.csv" --resume --json \
  >"$T/train2.json" 2>"$T/train2.err" || { cat "$T/train2.err"; fail "resume"; }
grep -q "from the cache" "$T/train2.err" || fail "second run did not use the features cache"
grep -q "resuming at step 12" "$T/train2.err" || fail "did not resume at step 12"
[ "$(json "['steps']" <"$T/train2.json")" = 24 ] || fail "resumed run did not reach 24 steps"
[ "$(tail -1 "$T/train.csv" | cut -d, -f1)" = 24 ] || fail "CSV does not end at step 24"

# 4. Ctrl+C: saves a checkpoint, exits 130; resume continues from it.
"$BIN" train --data "$T/m.fsm.features" --out "$T/i.fsm" --minutes 5 $COMMON --checkpoint-every 0 --json \
  >"$T/int.json" 2>"$T/int.err" &
PID=$!
for _ in $(seq 1 100); do grep -q "steps per epoch" "$T/int.err" 2>/dev/null && break; sleep 0.2; done
sleep 2
kill -INT $PID
wait $PID
RC=$?
[ $RC = 130 ] || { cat "$T/int.err"; fail "interrupted train exited $RC, expected 130"; }
grep -q "checkpoint saved" "$T/int.err" || fail "no checkpoint message"
[ -s "$T/i.fsm.ckpt" ] && [ -s "$T/i.fsm" ] || fail "interrupt did not save"
ISTEPS=$(json "['steps']" <"$T/int.json")
"$BIN" train --data "$T/m.fsm.features" --out "$T/i.fsm" --steps $((ISTEPS + 3)) $COMMON --resume --json --quiet \
  >"$T/int2.json" || fail "resume after interrupt"
[ "$(json "['steps']" <"$T/int2.json")" = $((ISTEPS + 3)) ] || fail "resume after interrupt: steps"

# 5. Corrupted and truncated model files: a clean error (exit 1, no crash).
cp "$T/m.fsm" "$T/bad.fsm"
/usr/bin/python3 -c "
import sys; p=sys.argv[1]; b=bytearray(open(p,'rb').read()); b[len(b)//2]^=0x20; open(p,'wb').write(b)" "$T/bad.fsm"
"$BIN" nll --model "$T/bad.fsm" --data "$T/m.fsm.features" --json >"$T/bad.out" 2>"$T/bad.err"
RC=$?
[ $RC = 1 ] || fail "corrupted model: exit $RC, expected 1"
grep -q "checksum mismatch" "$T/bad.err" || { cat "$T/bad.err"; fail "corrupted model: message"; }
head -c 5000 "$T/m.fsm" >"$T/short.fsm"
"$BIN" nll --model "$T/short.fsm" --data "$T/m.fsm.features" 2>"$T/short.err"
RC=$?
[ $RC = 1 ] || fail "truncated model: exit $RC"
grep -q "short.fsm" "$T/short.err" || fail "truncated model: the error does not name the file"
"$BIN" train --data "$T/m.fsm.features" --out "$T/x.fsm" --resume --steps 1 2>"$T/nock.err"
[ $? = 1 ] && grep -q "no checkpoint" "$T/nock.err" || fail "--resume without a checkpoint"
"$BIN" train --data "$T/m.fsm.features" --out "$T/x.fsm" --config nosuch --steps 1 2>/dev/null
[ $? = 2 ] || fail "unknown config should exit 2"

# 6. --config lstm: train, save, load (nll = the trainer's held-out figure), encode (embed),
#    synthesize (transfer), resume.
"$BIN" train --data "$T/m.fsm.features" --out "$T/l.fsm" --config lstm --steps 4 $COMMON --json \
  >"$T/l1.json" 2>"$T/l1.err" || { cat "$T/l1.err"; fail "train --config lstm"; }
[ "$(json "['config']" <"$T/l1.json")" = lstm ] || fail "lstm: config name"
"$BIN" nll --model "$T/l.fsm" --data "$T/m.fsm.features" --json >"$T/l_nll.json" || fail "lstm: nll"
[ "$(json "['nll_per_dim']" <"$T/l_nll.json")" = "$(json "['test_nll_per_dim']" <"$T/l1.json")" ] \
  || fail "lstm: nll of the saved model differs from the trainer's held-out figure"
"$BIN" embed --model "$T/l.fsm" $CLIPS --out "$T/l_codes.npy" >/dev/null || fail "lstm: embed"
/usr/bin/python3 -c "
import numpy as np, sys; c = np.load(sys.argv[1]); assert c.shape == (6, 126) and np.isfinite(c).all(), c.shape" "$T/l_codes.npy" \
  || fail "lstm: embed output"
set -- $CLIPS
"$BIN" transfer --adapt-steps 20 --model "$T/l.fsm" --style "$1" --content "$4" --out "$T/l_out.bvh" --canonical >/dev/null || fail "lstm: transfer"
grep -q '^MOTION' "$T/l_out.bvh" || fail "lstm: transfer wrote no BVH"
"$BIN" train --data "$T/m.fsm.features" --out "$T/l.fsm" --steps 6 $COMMON --resume --json --quiet >"$T/l2.json" \
  || fail "lstm: resume"
[ "$(json "['steps']" <"$T/l2.json")" = 6 ] || fail "lstm: resumed steps"

# 7. --precision bf16: refused for compact (no bf16 path) and where the CPU has no
#    AVX512_BF16; on wen2021 it trains, says so, and lands near the fp32 run of the same seed.
"$BIN" train --data "$T/m.fsm.features" --out "$T/b.fsm" --precision bf16 --steps 1 $COMMON 2>"$T/b_compact.err"
[ $? = 2 ] && grep -q "only the wen2021" "$T/b_compact.err" || { cat "$T/b_compact.err"; fail "bf16 on compact not refused"; }
# A small wen2021 (2 flow steps, 1 layer) keeps the model and checkpoint files small.
echo '{"name": "wen2021-small", "conditioner": "wen2021", "steps": 2, "heads": 2, "layers": 1, "d_ff": 256,
 "window": 22, "batch": 4, "train_frames": 32, "lr": 1e-4, "warmup_steps": 1, "clip_value": 5, "clip_norm": 100}' \
  >"$T/w21.json"
W21="--config $T/w21.json --steps 3 --test-fraction 0.34 --seed 3 --json --quiet"
"$BIN" train --data "$T/m.fsm.features" --out "$T/w32.fsm" $W21 >"$T/w32.json" || fail "wen2021 fp32"
"$BIN" train --data "$T/m.fsm.features" --out "$T/w16.fsm" $W21 --precision bf16 >"$T/w16.json" 2>"$T/w16.err"
RC=$?
if [ $RC = 2 ] && grep -q "AVX512_BF16" "$T/w16.err"; then
  echo "train_cli: bf16 training not checked here: $(cat "$T/w16.err")"
else
  [ $RC = 0 ] || { cat "$T/w16.err"; fail "wen2021 bf16 exited $RC"; }
  [ "$(json "['precision']" <"$T/w16.json")" = bf16 ] || fail "bf16: the final line does not say bf16"
  /usr/bin/python3 -c "
import json, sys
a, b = (json.loads(open(f).read().strip().splitlines()[-1])['test_nll_per_dim'] for f in sys.argv[1:])
assert abs(a - b) < 0.05, (a, b)" "$T/w32.json" "$T/w16.json" || fail "bf16 and fp32 held-out NLL differ by more than 0.05"
fi

echo "train_cli: ok (held-out NLL after 12 steps $N1 nats/dim over $FR frames)"
