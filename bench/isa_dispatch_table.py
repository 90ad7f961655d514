"""Markdown table of bench/isa_dispatch.sh's rows: per side and `what`, each round's median
and the median over rounds; ratios of those medians (dispatch / avx2, ours / peer best).
Where the rows carry the FMA peak measured just before and after each run, a second table
puts every run at the same ceiling: its rate times (the median of every probe) / (the mean
of its own two), so a drift of the cores' clock between runs counts against no side (a drift
in the shared cache or memory it does not see: bench/results/compact-stop34.md).

  python3 bench/isa_dispatch_table.py RESULTS.jsonl [FIELD] [MAX_OTHERS]

FIELD: the row's field to tabulate (default median; frames_per_cpu_s for our rates per CPU
second, which another job's load disturbs less). MAX_OTHERS: leave out runs during which
other processes took more than this share of the cores (rows with others_during).
"""
import json
import statistics
import sys

field = sys.argv[2] if len(sys.argv) > 2 else "median"
max_others = float(sys.argv[3]) if len(sys.argv) > 3 else None
vals = {}   # (side, what) -> {round: median}
loads = {}
records = [json.loads(line) for line in open(sys.argv[1])]
runs = {(r["side"], r["round"]): r for r in records}   # a run writes several rows with the same probes


def probe(r, key):   # a probe's value, or None (older rows have none; a failed probe is null)
    v = r.get(key)
    return v if isinstance(v, (int, float)) else None


probes = [probe(r, k) for r in runs.values() for k in ("peak_before", "peak_after") if probe(r, k) is not None]
ref_peak = statistics.median(probes) if probes else None
scaled = {}   # as vals, each run at the reference peak
for r in records:
    row, side = r["row"], r["side"]
    what = row.get("what", "")
    if side.startswith("peer"):
        if not what.startswith("best_"):
            continue
        what = what[5:]
    if field not in row:
        continue
    if max_others is not None and r.get("others_during", 0) > max_others:
        continue
    vals.setdefault((side, what), {})[r["round"]] = row[field]
    if ref_peak and probe(r, "peak_before") and probe(r, "peak_after"):
        scaled.setdefault((side, what), {})[r["round"]] = row[field] * ref_peak / (0.5 * (r["peak_before"] + r["peak_after"]))
    loads.setdefault(side, []).append((r["load1"], r.get("idle_before", float("nan")), r.get("others_during", float("nan"))))

sides = [s for s in ("base", "ours-avx2", "ours-dispatch", "peer-haswell", "peer-avx512") if any(k[0] == s for k in vals)]
whats = [w for w in ("train_step", "encode", "synthesize") if any(k[1] == w for k in vals)]
peers = [p for p in sides if p.startswith("peer")]
ours = [o for o in sides if not o.startswith("peer")]
own = [("ours-dispatch", b) for b in ("ours-avx2", "base") if b in sides and "ours-dispatch" in sides]
head = ["what"] + [f"{s} (rounds; median)" for s in sides] + [f"{a} / {b}" for a, b in own]
head += [f"{o} / {p}" for p in peers for o in ours]


def table(vals):
    med = {k: statistics.median(v.values()) for k, v in vals.items()}
    print("| " + " | ".join(head) + " |")
    print("|---" * len(head) + "|")
    for w in whats:
        cells = [w]
        for s in sides:
            v = vals.get((s, w), {})
            cells.append(" / ".join(f"{v[k]:.0f}" for k in sorted(v)) + (f"; **{med[(s, w)]:.0f}**" if v else "-"))
        ratio = lambda a, b: f"{med[(a, w)] / med[(b, w)]:.2f}" if (a, w) in med and (b, w) in med else "-"
        cells += [ratio(a, b) for a, b in own]
        cells += [ratio(o, p) for p in peers for o in ours]
        print("| " + " | ".join(cells) + " |")


table(vals)
if scaled:
    print()
    print(f"At the same ceiling (each run's rate x {ref_peak:.0f} GFLOP/s, the median FMA peak of {len(probes)} probes, "
          f"/ the mean of its own two probes; probes {min(probes):.0f}-{max(probes):.0f}):")
    print()
    table(scaled)
# Paired by round: ours against the better peer side of the same round, which ran minutes
# (with --quick, seconds) from it, so a host that drifts meets both sides alike.
rounds = sorted({k for v in vals.values() for k in v})
if peers and len(rounds) > 1:
    print()
    print("Paired by round (ours / the round's better peer side; median, then the range over rounds):")
    print()
    print("| what | " + " | ".join(f"{o} / best peer" for o in ours) + " |")
    print("|---" * (1 + len(ours)) + "|")
    for w in whats:
        cells = [w]
        for o in ours:
            ratios = [vals[(o, w)][k] / max(vals[(p, w)][k] for p in peers if k in vals.get((p, w), {}))
                      for k in rounds if k in vals.get((o, w), {}) and any(k in vals.get((p, w), {}) for p in peers)]
            cells.append(f"**{statistics.median(ratios):.2f}** ({min(ratios):.2f}-{max(ratios):.2f}, {len(ratios)} rounds)" if ratios else "-")
        print("| " + " | ".join(cells) + " |")
if any(probe(r, "l3_before") for r in runs.values()):
    print()
    print("Each run's probes (FMA peak GFLOP/s and L3 read GB/s, before -> after) beside its rates:")
    print()
    print("| side | round | FMA peak | L3 read | " + " | ".join(whats) + " |")
    print("|---" * (4 + len(whats)) + "|")
    for (side, rnd), r in sorted(runs.items(), key=lambda kv: (kv[0][1], kv[0][0])):
        rates = [vals.get((side, w), {}).get(rnd) for w in whats]
        print(f"| {side} | {rnd} | {r.get('peak_before')} -> {r.get('peak_after')} | {r.get('l3_before')} -> {r.get('l3_after')} | "
              + " | ".join("-" if v is None else f"{v:.0f}" for v in rates) + " |")
print()
print("Per side, over its runs: load1 at the start, the idle share of the 3 s before, the other processes' share "
      "of the cores during the run: "
      + "; ".join(f"{s} load {min(x[0] for x in l):.2f}-{max(x[0] for x in l):.2f}, idle {min(x[1] for x in l):.2f}-"
                  f"{max(x[1] for x in l):.2f}, others {min(x[2] for x in l):.2f}-{max(x[2] for x in l):.2f}"
                  for s, l in loads.items()))
