#!/usr/bin/env bash
# The AVX-512 kernel objects (core/flow/packed_linear_avx512.cpp, attention16_avx512.cpp,
# gelu_avx512.cpp, layernorm_avx512.cpp, bf16_gemv_avx512.cpp, gemm_avx512.cpp and gemm_bf16_avx512.cpp, the files built with -mavx512f / -mavx512bf16)
# must define nothing another object could also define: no weak or COMDAT symbols (inline functions, template instances, Eigen or
# std:: code), or the linker may keep their AVX-512 copy and a CPU without it would fault
# in code that never dispatched.
# usage: avx512_object_symbols.sh LIBFS_FLOW.a
set -euo pipefail
lib=$1
check() {   # check OBJECT ENTRY_POINT_REGEX
  local obj=$1 entries=$2 syms bad
  syms=$(nm -C "$lib" | awk -v o="$obj:" '$0 == o {on = 1; next} /\.o:$/ {on = 0} on && NF')
  [ -n "$syms" ] || { echo "no $obj in $lib"; exit 1; }
  echo "$syms"
  # Allowed: references (U), local symbols (t, r, d, b) and the entry points.
  bad=$(echo "$syms" | awk -v e="$entries" '$1 == "U" {next} $1 !~ /^[0-9a-f]+$/ {print; next} $2 ~ /^[trdb]$/ {next}
    $2 == "T" && $3 ~ e {next} {print}')
  if [ -n "$bad" ]; then
    echo "FAIL: symbols $obj shares with others:"
    echo "$bad"
    exit 1
  fi
  echo "ok: $obj has only local symbols and the entry points"
}
check packed_linear_avx512.cpp.o '^fs::flow::detail::(gemm_rows_avx(512|2)\(|avx512_kernels_built\(\))'
check attention16_avx512.cpp.o '^fs::flow::detail::(attention16_(forward|backward)_avx512\(|attention16_avx512_built\(\))'
check gelu_avx512.cpp.o '^fs::flow::detail::(gelu_(forward|backward)_avx512\(|gelu_avx512_built\(\))'
check layernorm_avx512.cpp.o '^fs::flow::detail::(layernorm64_(forward|backward)_avx512\(|layernorm_avx512_built\(\))'
check bf16_gemv_avx512.cpp.o '^fs::flow::detail::(gemv_bf16_avx512\(|bf16_pairs_avx512\(|bf16_kernels_built\(\))'
check gemm_avx512.cpp.o '^fs::flow::detail::(gemm_f32_avx512\(|gemm_f32_in_place_avx512\(|gemm_workspace_floats\(|gemm_avx512_built\(\))'
check gemm_bf16_avx512.cpp.o '^fs::flow::detail::(gemm_bf16_avx512\(|gemm_bf16_built\(\))'
