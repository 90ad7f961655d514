# Sourced by the benchmarks that interleave rounds on a shared host (isa_dispatch.sh,
# wen2021_synthesis.sh): run one side of a round and measure the other jobs' share of the
# cores meanwhile, all busy CPU time (/proc/stat) less the command's own (this shell's
# children's rusage, from `times`), so a reader sees which rows were disturbed.
#   others_share_run TMPDIR OUT CMD...   CMD's stdout into OUT; sets $others (0.00-1.00)

children_cpu() {   # user + system seconds of this shell's finished children, from `times` in FILE
  awk 'NR == 2 { split($1, u, /[ms]/); split($2, s, /[ms]/); print u[1] * 60 + u[2] + s[1] * 60 + s[2] }' "$1"
}

others_share_run() {
  local tmp=$1 out=$2 c0 c1 tot idle_ticks j
  local -a s0 s1
  shift 2
  times > "$tmp/times"; c0=$(children_cpu "$tmp/times"); s0=($(head -1 /proc/stat))
  "$@" > "$out"
  s1=($(head -1 /proc/stat)); times > "$tmp/times"; c1=$(children_cpu "$tmp/times")
  tot=0; for j in 1 2 3 4 5 6 7 8; do tot=$((tot + s1[j] - s0[j])); done
  idle_ticks=$((s1[4] + s1[5] - s0[4] - s0[5]))
  others=$(awk -v t="$tot" -v i="$idle_ticks" -v own="$(awk -v a="$c0" -v b="$c1" 'BEGIN {print b - a}')" \
    -v hz="$(getconf CLK_TCK)" 'BEGIN { o = (t - i) / hz - own; if (o < 0) o = 0; printf "%.2f", t ? o / (t / hz) : 0 }')
}
