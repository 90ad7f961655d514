#!/usr/bin/env python3
"""Tabulates bench/wen2021_synthesis.sh's output: per side and thread count the median and
range of frames/s over the rounds, the weights' GB/s against the read bandwidth measured in
the same run, and the ratios the goals of issue 11 ask about.

    bench/wen2021_synthesis_table.py RUN.jsonl
"""
import json
import statistics
import sys
from collections import defaultdict

fps = defaultdict(list)       # (side, threads) -> frames/s per round
gbs = defaultdict(list)       # (side, threads) -> weight GB/s per round
others = defaultdict(list)
kernels = {}
bw = defaultdict(list)        # threads -> read GB/s per round
peer = defaultdict(list)      # (what, threads) -> frames/s per round
peer_best = []
for line in open(sys.argv[1]):
    e = json.loads(line)
    row, side = e["row"], e["side"]
    if side == "read-bw":
        bw[row["threads"]].append(row["gb_per_s"])
    elif side == "peer":
        if row.get("what", "").startswith("synthesize"):
            peer[(row["what"], row["threads"])].append(row["median"])
        if row.get("what") == "best_synthesize":
            peer_best.append((row["median"], row.get("from_what"), row.get("threads")))
    elif row.get("what") == "synthesize":
        key = (side.rsplit("-", 1)[0], row["threads"])
        fps[key].append(row["median"])
        gbs[key].append(row.get("weight_gb_per_s", 0))
        others[key].append(e["others_during"])
        kernels[key] = row.get("synth_kernels")

med = lambda v: statistics.median(v) if v else float("nan")
rng = lambda v: f"{min(v):.1f}-{max(v):.1f}" if v else "-"
# The quiet machine's ceiling (bench/results/read-bandwidth-avx512.jsonl), beside this run's.
quiet = {}
try:
    for line in open(__file__.rsplit("/", 2)[0] + "/bench/results/read-bandwidth-avx512.jsonl"):
        r = json.loads(line)
        quiet[r["threads"]] = r["gb_per_s"]
except OSError:
    pass
print("| side | threads | kernels | frames/s median (range) | weight GB/s median | of this run's read BW | of the quiet read BW | others' share |")
print("|---|---|---|---|---|---|---|---|")
for side in ("generic", "fast-fp32", "bf16"):
    for t in (1, 2):
        k = (side, t)
        if k not in fps: continue
        ceiling = med(bw[t])
        q = f"{med(gbs[k]) / quiet[t] * 100:.0f}%" if t in quiet else "-"
        print(f"| {side} | {t} | {kernels[k]} | {med(fps[k]):.1f} ({rng(fps[k])}) | {med(gbs[k]):.1f} | "
              f"{med(gbs[k]) / ceiling * 100:.0f}% | {q} | {rng(others[k])} |")
for (what, t), v in sorted(peer.items()):
    print(f"| peer {what} | {t} | torch | {med(v):.1f} ({rng(v)}) | | | | |")
print()
for t in sorted(bw): print(f"read bandwidth, {t} thread(s): median {med(bw[t]):.1f} GB/s ({rng(bw[t])}), n={len(bw[t])}")
pb = med([p[0] for p in peer_best])
if peer_best: print(f"peer best synthesize: median {pb:.1f} frames/s ({', '.join(f'{p[1]}@{p[2]}' for p in peer_best)})")
print()
for t in (1, 2):
    g, f, b = med(fps[("generic", t)]), med(fps[("fast-fp32", t)]), med(fps[("bf16", t)])
    print(f"{t} thread(s): fast fp32 / generic {f / g:.2f}x, bf16 / fast fp32 {b / f:.2f}x"
          + (f", fast fp32 / peer best {f / pb:.2f}x, generic / peer best {g / pb:.2f}x, bf16 / peer best {b / pb:.2f}x" if peer_best else ""))
# Per round: bf16 / fp32 in the same round (the noise of the host cancels better).
for t in (1, 2):
    pairs = [b / f for f, b in zip(fps[("fast-fp32", t)], fps[("bf16", t)])]
    if pairs: print(f"{t} thread(s): bf16 / fast fp32 per round: {', '.join(f'{p:.2f}' for p in pairs)}")
