#!/usr/bin/env python3
"""Tables of bench/gemm/ab.sh's rounds: frames/s per side and round (median of the repeats),
the median over rounds, and the ratios the issue asks for.
   bench/gemm/table.py bench/results/gemm-ab.jsonl"""
import json
import statistics
import sys
from collections import defaultdict

rows = [json.loads(l) for l in open(sys.argv[1]) if l.strip()]
# side -> what -> [round medians]; the peer's best_* rows are its best thread count.
val = defaultdict(lambda: defaultdict(list))
for r in rows:
    what = r.get("what", "")
    if r["side"].startswith("peer"):
        if not what.startswith("best_"):
            continue
        what = what[5:]
    if "median" in r:
        val[r["side"]][what].append(r["median"])
    if what == "train_step" and "gflop_per_s" in r:
        val[r["side"]]["train_gflops"].append(r["gflop_per_s"])

def med(side, what):
    v = val[side].get(what)
    return statistics.median(v) if v else float("nan")

def cell(side, what):
    v = val[side].get(what)
    if not v:
        return "-"
    return " / ".join(f"{x:.0f}" for x in v) + f"; **{statistics.median(v):.0f}**"

print("| what | base (main before) | new fp32 | new bf16 | peer, AVX-512 OpenBLAS (best thread count) | new / base | new / peer | bf16 / fp32 |")
print("|---|---|---|---|---|---|---|---|")
for what in ("train_step", "encode", "synthesize"):
    b, n, h, p = (med(s, what) for s in ("base-wen2021", "new-wen2021", "new-wen2021-bf16", "peer-wen2021-avx512"))
    print(f"| wen2021 {what} | {cell('base-wen2021', what)} | {cell('new-wen2021', what)} | {cell('new-wen2021-bf16', what)} | "
          f"{cell('peer-wen2021-avx512', what)} | {n / b:.2f} | {n / p:.2f} | {h / n:.2f} |")
print(f"| wen2021 train GFLOP/s | {cell('base-wen2021', 'train_gflops')} | {cell('new-wen2021', 'train_gflops')} | "
      f"{cell('new-wen2021-bf16', 'train_gflops')} | | | | |")
print()
print("| what | base | new | new / base |")
print("|---|---|---|---|")
for what in ("train_step", "encode", "synthesize"):
    b, n = med("base-compact", what), med("new-compact", what)
    print(f"| compact {what} | {cell('base-compact', what)} | {cell('new-compact', what)} | {n / b:.2f} |")
