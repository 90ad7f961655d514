#!/usr/bin/env bash
# The AVX-512 row kernel's object (core/flow/packed_linear_avx512.cpp, the one file built
# with -mavx512f) must define nothing another object could also define: no weak or COMDAT
# symbols (inline functions, template instances, Eigen or std:: code), or the linker may
# keep its AVX-512 copy and an AVX2 CPU would fault in code that never dispatched.
# usage: avx512_object_symbols.sh LIBFS_FLOW.a
set -euo pipefail
lib=$1
syms=$(nm -C "$lib" | awk '/^packed_linear_avx512\.cpp\.o:$/ {on = 1; next} /\.o:$/ {on = 0} on && NF')
[ -n "$syms" ] || { echo "no packed_linear_avx512.cpp.o in $lib"; exit 1; }
echo "$syms"
# Allowed: references (U), local symbols (t, r, d, b) and the entry points.
bad=$(echo "$syms" | awk '$1 == "U" {next} $1 !~ /^[0-9a-f]+$/ {print; next} $2 ~ /^[trdb]$/ {next}
  $2 == "T" && ($3 ~ /^fs::flow::detail::gemm_rows_avx(512|2)\(/ || $3 ~ /^fs::flow::detail::avx512_kernels_built\(\)/) {next} {print}')
if [ -n "$bad" ]; then
  echo "FAIL: symbols the AVX-512 object shares with others:"
  echo "$bad"
  exit 1
fi
echo "ok: only local symbols and the entry points"
