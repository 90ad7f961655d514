#!/usr/bin/env bash
# End-to-end: flowstyle-cli bench flow --json names, in every row, the compile target
# ("isa") and the row kernels' instruction set it ran ("kernels", core/flow/isa.h):
# FLOWSTYLE_ISA=avx2 gives avx2; by default the CPU's best; an unknown value warns.
# (A smoke run of the inference half: speed is measured in bench/, not here.)
# Usage: bench_flow_cli.sh BIN_DIR SHARED_DIR SOURCE_DIR
set -u
BIN="$1/flowstyle-cli"
TMP=$(mktemp -d); trap 'rm -rf "$TMP"' EXIT
fails=0
fail() { echo "FAIL: $*"; fails=$((fails + 1)); }
bench() {   # bench OUT [env...]: the quick inference rows as JSON
  local out=$1; shift
  env "$@" "$BIN" bench flow --config compact --quick --only inference --threads 1 --json > "$TMP/$out" 2> "$TMP/$out.err" \
    || fail "bench ($*) exited $?: $(cat "$TMP/$out.err")"
}
kernels() { grep -o '"kernels":"[a-z0-9]*"' "$TMP/$1" | sort -u | tr '\n' ' '; }

bench forced.jsonl FLOWSTYLE_ISA=avx2
[ "$(grep -c '^{"what":' "$TMP/forced.jsonl")" = 2 ] || fail "expected 2 rows: $(cat "$TMP/forced.jsonl")"
[ "$(kernels forced.jsonl)" = '"kernels":"avx2" ' ] || fail "FLOWSTYLE_ISA=avx2: $(kernels forced.jsonl)"
grep -q '"isa":"avx' "$TMP/forced.jsonl" || fail "no isa field: $(head -1 "$TMP/forced.jsonl")"

bench auto.jsonl -u FLOWSTYLE_ISA
case "$(kernels auto.jsonl)" in
  '"kernels":"avx2" ' | '"kernels":"avx512" ') ;;
  *) fail "default: $(kernels auto.jsonl)" ;;
esac
# The choice follows the CPU: AVX-512 where /proc/cpuinfo lists avx512f (this build's
# compiler takes -mavx512f; GCC and Clang do).
if grep -qw avx512f /proc/cpuinfo; then want=avx512; else want=avx2; fi
grep -q "\"kernels\":\"$want\"" "$TMP/auto.jsonl" || fail "default: $(kernels auto.jsonl), CPU wants $want"

bench bogus.jsonl FLOWSTYLE_ISA=sse9
grep -q "FLOWSTYLE_ISA: unknown value" "$TMP/bogus.jsonl.err" || fail "no warning for FLOWSTYLE_ISA=sse9"
grep -q "\"kernels\":\"$want\"" "$TMP/bogus.jsonl" || fail "FLOWSTYLE_ISA=sse9: $(kernels bogus.jsonl)"

# --precision: wen2021's synthesize row names the precision and the kernels it ran
# ("synth_kernels"); bf16 runs where /proc/cpuinfo lists avx512_bf16 and is refused with a
# clear error elsewhere, and always under FLOWSTYLE_ISA=avx512 (which rules it out).
# A small wen2021 (2 steps) keeps this quick; --synthesis generic names the Eigen path.
cat > "$TMP/wen.json" <<'JSON'
{"name": "wen2021-small", "conditioner": "wen2021", "steps": 2, "d_model": 694, "heads": 2, "layers": 2, "d_ff": 64,
 "window": 22, "batch": 100, "train_frames": 32}
JSON
synth() {   # synth OUT [env...] -- ARGS...
  local out=$1; shift
  local envs=()
  while [ "$1" != "--" ]; do envs+=("$1"); shift; done; shift
  env "${envs[@]}" "$BIN" bench flow --config "$TMP/wen.json" --quick --only synthesize --threads 2 --json "$@" \
    > "$TMP/$out" 2> "$TMP/$out.err"
}
field() { grep -o "\"$2\":\"[a-z0-9-]*\"" "$TMP/$1" | head -1; }
synth fp32.jsonl -u FLOWSTYLE_ISA -- --precision fp32 || fail "fp32 exited $?: $(cat "$TMP/fp32.jsonl.err")"
[ "$(grep -c '"what":"synthesize"' "$TMP/fp32.jsonl")" = 1 ] || fail "--only synthesize: $(cat "$TMP/fp32.jsonl")"
[ "$(field fp32.jsonl precision)" = '"precision":"fp32"' ] || fail "fp32: $(cat "$TMP/fp32.jsonl")"
[ "$(field fp32.jsonl synth_kernels)" = "\"synth_kernels\":\"gemv-fp32-$want\"" ] || fail "fp32 kernels: $(cat "$TMP/fp32.jsonl")"
grep -q '"weight_gb_per_s":[0-9]' "$TMP/fp32.jsonl" || fail "no weight_gb_per_s: $(cat "$TMP/fp32.jsonl")"
synth generic.jsonl -u FLOWSTYLE_ISA -- --synthesis generic || fail "generic exited $?: $(cat "$TMP/generic.jsonl.err")"
[ "$(field generic.jsonl synth_kernels)" = '"synth_kernels":"eigen"' ] || fail "generic: $(cat "$TMP/generic.jsonl")"
if grep -qw avx512_bf16 /proc/cpuinfo; then
  synth bf16.jsonl -u FLOWSTYLE_ISA -- --precision bf16 || fail "bf16 exited $?: $(cat "$TMP/bf16.jsonl.err")"
  [ "$(field bf16.jsonl precision)" = '"precision":"bf16"' ] || fail "bf16: $(cat "$TMP/bf16.jsonl")"
  [ "$(field bf16.jsonl synth_kernels)" = '"synth_kernels":"gemv-bf16-avx512bf16"' ] || fail "bf16 kernels: $(cat "$TMP/bf16.jsonl")"
else
  synth bf16.jsonl -u FLOWSTYLE_ISA -- --precision bf16 && fail "bf16 ran on a CPU without avx512_bf16"
  grep -q "AVX512_BF16" "$TMP/bf16.jsonl.err" || fail "no clear bf16 error: $(cat "$TMP/bf16.jsonl.err")"
fi
synth ruled.jsonl FLOWSTYLE_ISA=avx512 -- --precision bf16 && fail "bf16 ran under FLOWSTYLE_ISA=avx512"
grep -q "bf16 synthesis: .*AVX512_BF16" "$TMP/ruled.jsonl.err" || fail "FLOWSTYLE_ISA=avx512, bf16: $(cat "$TMP/ruled.jsonl.err")"
"$BIN" bench flow --config compact --quick --only synthesize --precision bf16 > /dev/null 2> "$TMP/compact.err" \
  && fail "bf16 ran on compact"
grep -q "bf16 synthesis" "$TMP/compact.err" || fail "compact bf16: $(cat "$TMP/compact.err")"

if [ "$fails" -gt 0 ]; then echo "bench_flow_cli: $fails failure(s)"; exit 1; fi
echo "bench_flow_cli: ok"
