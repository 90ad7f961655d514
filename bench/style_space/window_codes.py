"""What the style-space scripts share, defined once (window_metric.py,
cooccurrence_metric.py, style_metric.sh, ../table1/metric_rows.sh): dataset 2's locomotion
clips and the held-out ones scored, their windows as BVH files, and `flowstyle-cli embed`
codes of a folder of them."""
import json, os, subprocess

import numpy as np

LOCO = {"walk", "run", "walk-turn-left", "walk-turn-right"}


def locomotion_clips(features):
    """labels.json's clips of dataset 2's four locomotion contents, by name (file name without .bvh)."""
    clips = json.load(open(os.path.join(features, "labels.json")))["clips"]
    return {os.path.basename(c["path"])[:-4]: c for c in clips if c["dataset"] == "dataset-2" and c["content"] in LOCO}


def print_held_out(features):
    """The scored clips, dataset 2's held-out locomotion (the 83 of the Bandai export), one
    line each: path style content, in labels.json's order."""
    clips = json.load(open(os.path.join(features, "labels.json")))["clips"]
    for c in clips:
        if c["split"] == "test" and c["dataset"] == "dataset-2" and c["content"] in LOCO:
            print(c["path"], c["style"], c["content"])


def write_windows(clips, root, work, window, hop):
    """work/windows/NAME__START.bvh: every clip's windows of `window` frames every `hop`
    frames; work/whole/NAME.bvh: links to the whole clips. Files already there are kept."""
    for sub in ("windows", "whole"):
        os.makedirs(os.path.join(work, sub), exist_ok=True)
    for name, c in clips.items():
        path = os.path.normpath(os.path.join(root, c["path"]))
        lines = open(path).read().split("\n")
        i = next(k for k, l in enumerate(lines) if l.startswith("Frames:"))
        body = [l for l in lines[i + 2:] if l.strip()]
        whole = os.path.join(work, "whole", name + ".bvh")
        if not os.path.exists(whole):
            os.symlink(path, whole)
        for s in range(0, max(1, len(body) - window + 1), hop):
            f = os.path.join(work, "windows", f"{name}__{s:05d}.bvh")
            if not os.path.exists(f):
                w = body[s:s + window]
                open(f, "w").write("\n".join(lines[:i] + ["Frames:\t%d" % len(w), lines[i + 1]] + w) + "\n")


def embed(cli, model, work, sub):
    """`flowstyle-cli embed` of work/sub's *.bvh (sorted): (codes (files, 126), root motion
    (files, 2): mean forward m/s and turning rad/s, names). Kept in work/sub.{npy,json} and
    reused for the same model (the folder's files are written once, see write_windows)."""
    out, js = os.path.join(work, sub + ".npy"), os.path.join(work, sub + ".json")
    if not (os.path.exists(out) and os.path.exists(js) and json.load(open(js))["model"] == os.path.abspath(model)):
        info = json.loads(subprocess.run([cli, "embed", os.path.join(work, sub), "--model", model, "--out", out, "--json"],
                                         check=True, capture_output=True, text=True).stdout)
        json.dump({"model": os.path.abspath(model), "files": info["files"]}, open(js, "w"))
    info = json.load(open(js))["files"]
    return (np.load(out).astype(np.float64), np.array([[f["forward_mps"], f["turning_radps"]] for f in info]),
            [os.path.basename(f["file"])[:-4] for f in info])


def remove_root_motion(X, R, fit_X=None, fit_R=None):
    """core/style/style_space.cpp's removal: each dimension loses its least-squares fit on the
    centred, unit-spread [forward, turning], fitted on (fit_X, fit_R) (default: X, R itself)."""
    fit_X, fit_R = (X, R) if fit_X is None else (fit_X, fit_R)
    mu, sd = fit_R.mean(0), fit_R.std(0)
    B = np.linalg.lstsq(np.c_[np.ones(len(fit_R)), (fit_R - mu) / sd], fit_X, rcond=None)[0]
    return X - ((R - mu) / sd) @ B[1:]
