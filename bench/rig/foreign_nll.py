#!/usr/bin/env python3
# Issue 9, section 1's goal as one table: the NLL per dimension that a model gives clips on
# other rigs (../shared/data/foreign and the rig fixtures of tests/data/rigs), against the
# held-out Bandai walks (dataset 2, the features export's test split). Goal: the median
# foreign clip within 1.0 nats/dim of the Bandai walks' median, the worst within 3.0.
# Every clip is scored whole by `flowstyle-cli info --json --model M` (the same to_canonical
# and encode the transfer uses).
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

rows = {"model": a.model, "bandai": {}, "foreign": {}, "not_scored": {}}
for group, files in (("bandai", bandai), ("foreign", foreign)):
    for f in files:
        nll, err = score(f)
        name = os.path.relpath(f, root)
        if nll is None:
            rows["not_scored"][name] = err
        else:
            rows[group][name] = nll
if not rows["bandai"] or not rows["foreign"]:
    sys.exit("foreign_nll.py: nothing scored in one group: %s" % rows["not_scored"])
ref = statistics.median(rows["bandai"].values())
fv = list(rows["foreign"].values())
rows["bandai_median"] = ref
rows["foreign_median"] = statistics.median(fv)
rows["gap_median"] = rows["foreign_median"] - ref
rows["gap_worst"] = max(fv) - ref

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
if a.json:
    with open(a.json + ".tmp", "w") as fh:
        json.dump(rows, fh, indent=1)
    os.replace(a.json + ".tmp", a.json)
