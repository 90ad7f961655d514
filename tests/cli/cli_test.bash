# Sourced first by the end-to-end CLI scripts (tests/cli/NAME.sh BIN_DIR SHARED_DIR SOURCE_DIR,
# registered by tests/CMakeLists.txt; this file is not one: it does not end in .sh):
#   BIN     the flowstyle-cli binary (absolute path)
#   SHARED  the shared folder (data, bench, spec); SRC the source tree
#   T       a temporary folder, removed at exit unless KEEP is set
#   fail MESSAGE: "NAME: FAIL: MESSAGE" on stderr, exit 1;  py CODE: the system python
#   STYLE, CONTENT, OTHER: three sample walks (elderly, normal, exhausted) of assets/clips
set -u
BIN="$(cd "$1" && pwd)/flowstyle-cli"
SHARED="$2"
SRC="$3"
T=$(mktemp -d)
trap '[ -n "${KEEP:-}" ] || rm -rf "$T"' EXIT
CLI_TEST_NAME=$(basename "$0" .sh)
fail() { echo "$CLI_TEST_NAME: FAIL: $*" >&2; exit 1; }
py() { /usr/bin/python3 -c "$1"; }
STYLE="$SRC/assets/clips/dataset-2_walk_elderly_001.bvh"
CONTENT="$SRC/assets/clips/dataset-2_walk_normal_001.bvh"
OTHER="$SRC/assets/clips/dataset-2_walk_exhausted_001.bvh"
