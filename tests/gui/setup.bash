# (Not a test itself: the ctest glob takes tests/gui/*.sh only.)
# Sourced by the GUI end-to-end scripts (bash SCRIPT.sh BIN_DIR SHARED_DIR SRC_DIR):
# re-runs the calling script under Xvfb when there is no display, then sets BIN_DIR,
# SHARED_DIR, SRC_DIR, PY (python3), TMP (removed on exit) and the sample clips STYLE,
# CONTENT and OTHER, checking that they exist. The editor's settings go to $TMP/config
# (XDG_CONFIG_HOME) and its cache (the library's style codes) to $TMP/cache
# (XDG_CACHE_HOME), never the user's own.
set -euo pipefail
BIN_DIR=$1 SHARED_DIR=$2 SRC_DIR=$3
if [ -z "${DISPLAY:-}" ]; then
  exec xvfb-run -a -s "-screen 0 1280x800x24" bash "$0" "$@"
fi
PY=$(command -v python3)
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT
export XDG_CONFIG_HOME=$TMP/config
STYLE=$SRC_DIR/assets/clips/dataset-2_walk_elderly_001.bvh
CONTENT=$SRC_DIR/assets/clips/dataset-2_walk_normal_001.bvh
OTHER=$SRC_DIR/assets/clips/dataset-2_walk_exhausted_001.bvh
for f in "$STYLE" "$CONTENT" "$OTHER"; do [ -f "$f" ] || { echo "missing sample clip $f"; exit 1; }; done
export XDG_CACHE_HOME=$TMP/cache
export BIN_DIR SHARED_DIR SRC_DIR
