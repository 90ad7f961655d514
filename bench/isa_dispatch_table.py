"""Markdown table of bench/isa_dispatch.sh's rows: per side and `what`, each round's median
and the median over rounds; ratios of those medians (dispatch / avx2, ours / peer best).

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
for line in open(sys.argv[1]):
    r = json.loads(line)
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
    loads.setdefault(side, []).append((r["load1"], r.get("idle_before", float("nan")), r.get("others_during", float("nan"))))

sides = [s for s in ("base", "ours-avx2", "ours-dispatch", "peer-haswell", "peer-avx512") if any(k[0] == s for k in vals)]
whats = [w for w in ("train_step", "encode", "synthesize") if any(k[1] == w for k in vals)]
med = {k: statistics.median(v.values()) for k, v in vals.items()}
peers = [p for p in sides if p.startswith("peer")]
ours = [o for o in sides if not o.startswith("peer")]
own = [("ours-dispatch", b) for b in ("ours-avx2", "base") if b in sides and "ours-dispatch" in sides]
head = ["what"] + [f"{s} (rounds; median)" for s in sides] + [f"{a} / {b}" for a, b in own]
head += [f"{o} / {p}" for p in peers for o in ours]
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
print()
print("Per side, over its runs: load1 at the start, the idle share of the 3 s before, the other processes' share "
      "of the cores during the run: "
      + "; ".join(f"{s} load {min(x[0] for x in l):.2f}-{max(x[0] for x in l):.2f}, idle {min(x[1] for x in l):.2f}-"
                  f"{max(x[1] for x in l):.2f}, others {min(x[2] for x in l):.2f}-{max(x[2] for x in l):.2f}"
                  for s, l in loads.items()))
