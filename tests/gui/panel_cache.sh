#!/usr/bin/env bash
# GUI end to end, the panel cache (app/gui/panel_cache.h): with --check-panel-cache every
# frame's window is compared with a full redraw of the same frame in its cacheable regions.
# The script changes what the side panels show (a slider, the strength, a map scrub, an
# undo) between frames of playback, so a panel copied from a stale cache would differ.
# Checks: the cache copied regions (it is used), every frame was compared, none differed
# by more than the blend rounding.
# Usage: bash panel_cache.sh BIN_DIR SHARED_DIR SRC_DIR
source "$(dirname "$0")/setup.bash"
MODEL=$SRC_DIR/assets/models/flowstyle.fsm
[ -f "$MODEL" ] || { echo "panel_cache: no shipped model at $MODEL"; exit 1; }

# Without adaptation: the map scrub would fine-tune for every clip of its blend, and this
# test is about the panels' pixels.
cat > "$TMP/script.txt" <<SCRIPT
adapt 0
style $STYLE
content $CONTENT
wait
play 20
slider 1 1.5
play 10
wait
strength 0.4
play 10
map 0.3 0.6
play 10
wait
undo
play 20
quit
SCRIPT

"$BIN_DIR/flowstyle" --script "$TMP/script.txt" --size 1280x720 --stats --check-panel-cache \
  > "$TMP/stdout.txt" 2> "$TMP/stderr.txt" || { echo "flowstyle exited with $?"; cat "$TMP/stdout.txt" "$TMP/stderr.txt"; exit 1; }
tail -1 "$TMP/stdout.txt" > "$TMP/stats.json"
"$PY" - "$TMP/stats.json" <<'PYEOF'
import json, sys
st = json.load(open(sys.argv[1]))
c = st["panel_cache_check"]
print("panel cache:", {k: st[k] for k in ("panel_regions_copied", "panel_regions_drawn")}, c)
assert st["panel_regions_copied"] > 0, st          # the cache is in use
assert c["frames"] >= 70, c                        # every played frame was compared
assert c["frames_differing"] == 0 and c["pixels_differing"] == 0, c
PYEOF
echo "gui panel_cache: ok"
