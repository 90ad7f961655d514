#!/usr/bin/env bash
# The editor's speed targets (issue 10), measured by its own --stats under Xvfb with Mesa
# llvmpipe at 1600x900: load the sample style and content clips, play 240 frames, move a
# latent slider, play 240 more while the result resynthesizes, quit. Prints one JSON line
# per run (frame_ms_mean/p95 while playing, frame_ms_idle_* with no worker running,
# edit_to_first_frame_ms and edit_to_complete_ms of the slider edit, startup_ms).
#   [FLOWSTYLE_ARGS="--samples 1"] bench/gui/stats.sh [RUNS] [BIN_DIR]   default 3 runs, build/bin
set -euo pipefail
here="$(cd "$(dirname "$0")/../.." && pwd)"
runs=${1:-3}
bin=${2:-$here/build/bin}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
export XDG_CONFIG_HOME=$tmp/config XDG_CACHE_HOME=$tmp/cache   # never the user's settings
cat > "$tmp/script.txt" <<SCRIPT
style $here/assets/clips/dataset-2_walk_elderly_001.bvh
content $here/assets/clips/dataset-2_walk_normal_001.bvh
wait
play 240
slider 1 1.0
play 240
wait
quit
SCRIPT
echo "# $(nproc) cores, load $(cut -d' ' -f1-3 /proc/loadavg), $(date -u +%FT%TZ)" >&2
for i in $(seq 1 "$runs"); do
  xvfb-run -a -s "-screen 0 1600x900x24" "$bin/flowstyle" --script "$tmp/script.txt" --size ${SIZE:-1600x900} --stats ${FLOWSTYLE_ARGS:-} \
    >"$tmp/out.txt" 2>"$tmp/err.txt" || { cat "$tmp/out.txt" "$tmp/err.txt" >&2; exit 1; }
  tail -1 "$tmp/out.txt"
done
