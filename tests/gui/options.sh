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
for flag in --screenshot --train-steps --script --stats --no-model --adapt-steps; do
  grep -q -- "$flag" <<<"$out" || fail "--help does not list $flag: $out"
done

expect_usage_error() {
  local want=$1; shift
  local err rc
  err=$(env -u DISPLAY "$APP" "$@" 2>&1 >/dev/null); rc=$?
  [ $rc -eq 2 ] || fail "'$*' exited $rc, expected 2 ($err)"
  grep -q -- "$want" <<<"$err" || fail "'$*': stderr lacks '$want': $err"
}
expect_usage_error "not expected: --bogus" --bogus
expect_usage_error "--size: expected WxH" --size 12x
expect_usage_error "--size: expected WxH" --size 100x100
expect_usage_error "--frames: expected an integer in \[1, 1000000\], got '0'" --frames 0
expect_usage_error "--samples: expected an integer in \[0, 16\]" --samples 17
expect_usage_error "--adapt-steps: expected an integer in \[0, 1048576\], got '-1'" --adapt-steps -1
expect_usage_error "--adapt-steps: expected an integer in \[0, 1048576\], got '1048577'" --adapt-steps 1048577
expect_usage_error "--style: 1 required" --style
expect_usage_error "--train-folder requires --train-out" --train-folder /tmp
expect_usage_error "--train-out requires --train-folder" --train-out m.fsm
expect_usage_error "--train-minutes: expected a number in (0, 1e+06\]" --train-minutes -3 --train-folder a --train-out b
expect_usage_error "--train-steps: expected an integer" --train-steps 0
expect_usage_error "--mapping: 1 required" --mapping
expect_usage_error "--model excludes --no-model" --no-model --model m.fsm
expect_usage_error "--screenshot excludes --script" --script s.txt --screenshot x.png
# Every usage error points at --help.
expect_usage_error "flowstyle --help lists the options" --bogus
echo "gui options: ok"
