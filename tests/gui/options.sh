#!/usr/bin/env bash
# GUI command line: --help prints the usage and exits 0; a bad option or value exits 2
# with a message naming it, before any window opens (so no display is needed).
# Usage: bash options.sh BIN_DIR SHARED_DIR SRC_DIR
set -uo pipefail
BIN_DIR=$1
APP=$BIN_DIR/flowstyle
fail() { echo "FAIL: $*"; exit 1; }

out=$(env -u DISPLAY "$APP" --help 2>&1); rc=$?
[ $rc -eq 0 ] || fail "--help exited $rc"
grep -q -- "--screenshot" <<<"$out" || fail "--help does not list --screenshot: $out"

expect_usage_error() {
  local want=$1; shift
  local err rc
  err=$(env -u DISPLAY "$APP" "$@" 2>&1 >/dev/null); rc=$?
  [ $rc -eq 2 ] || fail "'$*' exited $rc, expected 2 ($err)"
  grep -q -- "$want" <<<"$err" || fail "'$*': stderr lacks '$want': $err"
}
expect_usage_error "unknown option '--bogus'" --bogus
expect_usage_error "--size: expected WxH" --size 12x
expect_usage_error "--size: expected WxH" --size 100x100
expect_usage_error "--frames: expected a count" --frames 0
expect_usage_error "--style: expected a path" --style
expect_usage_error "--train-folder and --train-out go together" --train-folder /tmp
expect_usage_error "--train-minutes: expected a positive number" --train-minutes -3 --train-folder a --train-out b
expect_usage_error "--train-steps: expected a count" --train-steps 0
expect_usage_error "--mapping: expected a mapping file" --mapping
echo "gui options: ok"
