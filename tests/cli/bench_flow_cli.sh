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

if [ "$fails" -gt 0 ]; then echo "bench_flow_cli: $fails failure(s)"; exit 1; fi
echo "bench_flow_cli: ok"
