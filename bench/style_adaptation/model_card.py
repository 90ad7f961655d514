#!/usr/bin/env python3
"""Every issue-12 section-2 figure of one `flowstyle-cli eval --json` report, as the Markdown
rows of assets/models/README.md: held-out NLL, style-space silhouette and CHI, and per group
(same / across content type) and method (the flow and the baselines) SRA, content accuracy,
SC, CC, sliding and jitter against the content's, and the outputs' NLL under the model.

usage: model_card.py EVAL.json [LABEL]   (LABEL names the flow's row, e.g. "flow, feet locked")
       model_card.py --row TAG EVAL.json  (one row a method, same and across side by side: the
                                           rows of bench/results/style-adaptation.md; eval.sh)
"""
import json
import sys

NAMES = {
    "flow": None,
    "content": "baseline: content unchanged",
    "style": "baseline: the style clip itself",
    "match_mean": "baseline: mean matching",
    "match_mean_spread": "baseline: mean + spread matching",
    "match_analogy": "posture analogy on C (neutral renditions)",
    "flow_analogy": "flow, then the posture analogy",
}


def summary_rows(d):
    return {(s["method"], s["group"]): s for s in d["summary"]}


def print_rows(tag, d):
    r = summary_rows(d)
    for m in ("flow", "match_mean", "match_mean_spread", "match_analogy", "flow_analogy"):
        if (m, "same") not in r:   # reports from before the analogy
            continue
        a, b = r[(m, "same")], r[(m, "across")]
        print(f"| {tag} | {m} | {a['sra']:.2f} | {b['sra']:.2f} | {a['content_accuracy']:.2f} | {b['content_accuracy']:.2f} "
              f"| {a['sliding_ratio']:.2f} / {b['sliding_ratio']:.2f} | {a['jitter_ratio']:.2f} / {b['jitter_ratio']:.2f} "
              f"| {r[(m, 'all')]['nll_per_dim']:.2f} |"
              + (f" frames: {a['sra_frames']:.2f} / {b['sra_frames']:.2f} / {a['content_accuracy_frames']:.2f} / {b['content_accuracy_frames']:.2f}"
                 if "sra_frames" in a else ""))


def main():
    if len(sys.argv) == 4 and sys.argv[1] == "--row":
        print_rows(sys.argv[2], json.load(open(sys.argv[3])))
        return
    if len(sys.argv) not in (2, 3):
        sys.exit(__doc__)
    d = json.load(open(sys.argv[1]))
    label = sys.argv[2] if len(sys.argv) == 3 else "flow"
    t, sp = d["transfer"], d["style_space"]
    print(f"Held-out NLL {d['held_out_nll_per_dim']:.3f} nats/dim over {d['held_out_nll_frames']:,} frames "
          f"of {len(d['held_out_clips'])} clips; style space ({sp['clips']} clips, {sp['styles']} styles): "
          f"silhouette {sp['silhouette']:.3f}, CHI {sp['chi']:.2f}"
          + (f" (codes as they are: {sp['raw_silhouette']:.3f}, {sp['raw_chi']:.2f})" if "raw_silhouette" in sp else "")
          + f" (raw posture statistics: {sp['statistics_silhouette']:.3f}, {sp['statistics_chi']:.2f}).")
    steps = t["adapt"]["steps"] if "adapt" in t else t.get("adapt_steps", 0)   # the older reports' flat keys
    print(f"Transfer: adapt_steps {steps}, temperature {t['temperature']}, strength {t['strength']}, "
          f"style_start {t['style_start']}, foot_lock {t['foot_lock']}, seed {t['seed']}; "
          f"{d['max_pairs_per_group']} pairs a group, {d['max_frames']} frames.")
    print()
    print("| method | group | SRA | content acc | SC | CC | sliding / C | jitter / C | NLL of outputs |")
    print("|---|---|---|---|---|---|---|---|---|")
    rows = summary_rows(d)
    for m in NAMES:
        if (m, "same") not in rows:
            continue
        for g in ("same", "across"):
            s = rows[(m, g)]
            name = NAMES[m] or label
            print(f"| {name} | {g} | {s['sra']:.2f} | {s['content_accuracy']:.2f} | {s['sc']:.2f} | {s['cc']:.2f} "
                  f"| {s['sliding_ratio']:.2f} | {s['jitter_ratio']:.2f} | {s['nll_per_dim']:.2f} |")


if __name__ == "__main__":
    main()
