#!/usr/bin/env python3
# Issue 9, section 1's goal as one table: the NLL per dimension that a model gives clips on
# other rigs (../shared/data/foreign and the rig fixtures of tests/data/rigs), against the
# held-out Bandai walks (dataset 2, the features export's test split). Goal: the median
# foreign clip within 1.0 nats/dim of the Bandai walks' median, the worst within 3.0.
# Every clip is scored whole by `flowstyle-cli info --json --model M` (the same to_canonical
# and encode the transfer uses).
# A third group separates the rig from the motion: each held-out Bandai walk put on every
# fixture rig and on the CMU-21 rig (`flowstyle-cli convert --rig`, core/style/retarget.h)
# and scored there, against the same walk scored on its own rig. The CMU clips differ from
# Bandai's by performer and capture as well as by rig; the fixtures' motion is procedural.
# usage: foreign_nll.py [--model M.fsm] [--features DIR] [--json OUT.json]
#   DIR: a `flowstyle-cli features ../shared/data/bandai --out DIR` export (for its split);
#   made in a temporary folder when not given.
import argparse, json, os, statistics, subprocess, sys, tempfile

here = os.path.dirname(os.path.abspath(__file__))
root = os.path.abspath(os.path.join(here, "..", ".."))
cli = os.path.join(root, "build", "bin", "flowstyle-cli")
shared = os.path.abspath(os.path.join(root, "..", "shared", "data"))

ap = argparse.ArgumentParser()
ap.add_argument("--model", default=os.path.join(root, "assets", "models", "flowstyle.fsm"))
ap.add_argument("--features")
ap.add_argument("--json")
a = ap.parse_args()


def score(path):
    out = subprocess.run([cli, "info", path, "--json", "--model", a.model], capture_output=True, text=True)
    if out.returncode != 0:
        return None, out.stderr.strip().splitlines()[-1] if out.stderr.strip() else "exit %d" % out.returncode
    nll = json.loads(out.stdout)["nll"]
    return nll["nll_per_dim"], nll["error"]


with tempfile.TemporaryDirectory() as tmp:
    feats = a.features
    if not feats:
        feats = os.path.join(tmp, "features")
        subprocess.run([cli, "features", os.path.join(shared, "bandai"), "--out", feats], check=True,
                       stdout=subprocess.DEVNULL)
    clips = json.load(open(os.path.join(feats, "labels.json")))["clips"]
bandai = sorted(os.path.join(root, c["path"]) if not os.path.isabs(c["path"]) else c["path"] for c in clips
                if c["split"] == "test" and c["content"] == "walk" and c["dataset"] == "dataset-2")
foreign_dir = os.path.join(shared, "foreign", "cmu21-60fps")
rigs_dir = os.path.join(root, "tests", "data", "rigs")
foreign = [os.path.join(foreign_dir, f) for f in sorted(os.listdir(foreign_dir)) if f.endswith(".bvh")] + \
          [os.path.join(rigs_dir, f) for f in sorted(os.listdir(rigs_dir)) if f.endswith(".bvh")]

rows = {"model": a.model, "bandai": {}, "foreign": {}, "retargeted": {}, "not_scored": {}}
for group, files in (("bandai", bandai), ("foreign", foreign)):
    for f in files:
        nll, err = score(f)
        name = os.path.relpath(f, root)
        if nll is None:
            rows["not_scored"][name] = err
        else:
            rows[group][name] = nll
targets = [f for f in foreign if f.startswith(rigs_dir)] + [os.path.join(foreign_dir, "walk.bvh")]
with tempfile.TemporaryDirectory() as tmp:
    for rig in targets:
        rig_name = os.path.relpath(rig, root) if rig.startswith(root) else os.path.relpath(rig, shared)
        by_clip = rows["retargeted"].setdefault(rig_name, {})
        for f in bandai:
            out = os.path.join(tmp, "on_rig.bvh")
            conv = subprocess.run([cli, "convert", f, "--rig", rig, "--out", out], capture_output=True, text=True)
            nll, err = score(out) if conv.returncode == 0 else (None, conv.stderr.strip())
            if nll is None:
                rows["not_scored"]["%s on %s" % (os.path.basename(f), rig_name)] = err
            else:
                by_clip[os.path.relpath(f, root)] = nll
if not rows["bandai"] or not rows["foreign"]:
    sys.exit("foreign_nll.py: nothing scored in one group: %s" % rows["not_scored"])
ref = statistics.median(rows["bandai"].values())
fv = list(rows["foreign"].values())
rows["bandai_median"] = ref
rows["foreign_median"] = statistics.median(fv)
rows["gap_median"] = rows["foreign_median"] - ref
rows["gap_worst"] = max(fv) - ref
# The rig alone: every retargeted walk against the same walk on its own rig.
paired = {rig: [v - rows["bandai"][c] for c, v in by.items() if c in rows["bandai"]] for rig, by in rows["retargeted"].items()}
rv = [v for by in rows["retargeted"].values() for v in by.values()]
if rv:
    rows["retargeted_median"] = statistics.median(rv)
    rows["retargeted_gap_median"] = rows["retargeted_median"] - ref
    rows["retargeted_gap_worst"] = max(rv) - ref
    rows["retargeted_paired_gap_by_rig"] = {rig: statistics.median(g) for rig, g in paired.items() if g}

print("model: %s" % a.model)
print("| clip | NLL nats/dim | gap to the Bandai walks' median |")
print("|---|---|---|")
for name, v in rows["bandai"].items():
    print("| %s | %.3f | |" % (name, v))
for name, v in rows["foreign"].items():
    print("| %s | %.3f | %+.3f |" % (name, v, v - ref))
for name, e in rows["not_scored"].items():
    print("| %s | not scored: %s | |" % (name, e))
print("Bandai held-out walks: median %.3f (n = %d); foreign: median %.3f (n = %d)" %
      (ref, len(rows["bandai"]), rows["foreign_median"], len(fv)))
print("gap: median %.3f (goal 1.0), worst %.3f (goal 3.0)" % (rows["gap_median"], rows["gap_worst"]))
if rv:
    print("\nThe held-out Bandai walks on other rigs (convert --rig):")
    print("| rig | median NLL | median paired gap (same walk on its own rig) | worst gap to the Bandai median |")
    print("|---|---|---|---|")
    for rig, by in rows["retargeted"].items():
        if by:
            print("| %s | %.3f | %+.3f | %+.3f |" % (rig, statistics.median(by.values()), rows["retargeted_paired_gap_by_rig"][rig],
                                                  max(by.values()) - ref))
    print("retargeted walks: median %.3f (n = %d); gap: median %.3f, worst %.3f" %
          (rows["retargeted_median"], len(rv), rows["retargeted_gap_median"], rows["retargeted_gap_worst"]))
if a.json:
    with open(a.json + ".tmp", "w") as fh:
        json.dump(rows, fh, indent=1)
    os.replace(a.json + ".tmp", a.json)
