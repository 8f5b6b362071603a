#!/usr/bin/env python3
"""How the expert's commands are shaped, per action dimension (a diagnostic for docs/RESULTS.md, not part of rynn).

For every demo of a LIBERO-format dataset: the share of steps whose command exceeds 0.5 in magnitude, the runs of
such steps (pulses) an episode and their mean length; with --bins (a run's tokenizer/action_bins.json) also the
L1 of one constant per dimension (the median over all steps) in that run's normalised [-1, 1] units, the error of
a head that has learnt nothing but the median.

Usage: scripts/action_pulses.py DATA_DIR [--bins RUN/tokenizer/action_bins.json] [--dims 0,1,2]
Needs python3-h5py and python3-numpy (Debian); a test/analysis tool only.
"""
import argparse
import json

import numpy as np

from libero_demos import demo_groups


def runs_over(a, thr):
    out, n = [], 0
    for v in a:
        if abs(v) > thr:
            n += 1
        elif n:
            out.append(n)
            n = 0
    if n:
        out.append(n)
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("data_dir")
    ap.add_argument("--bins", help="a run's tokenizer/action_bins.json: also the constant-median L1 per dim")
    ap.add_argument("--dims", default="0,1,2")
    a = ap.parse_args()
    eps = [np.asarray(g["actions"]) for _, g in demo_groups(a.data_dir)]
    acts = np.concatenate(eps)
    print(f"{len(eps)} demos, {len(acts)} steps")
    print("| dim | share of steps with |command| > 0.5 | pulses an episode | mean pulse length |")
    print("|---|---|---|---|")
    for d in (int(v) for v in a.dims.split(",")):
        p = sum((runs_over(e[:, d], 0.5) for e in eps), [])
        print(f"| {d} | {100 * (np.abs(acts[:, d]) > 0.5).mean():.1f}% | {len(p) / len(eps):.2f} | "
              f"{np.mean(p) if p else 0:.1f} |")
    if a.bins:
        b = json.load(open(a.bins))
        lo, hi = np.asarray(b["min"]), np.asarray(b["max"])
        u = np.clip(2 * (acts - lo) / (hi - lo + 1e-8) - 1, -1, 1)
        l1 = np.abs(u - np.median(u, axis=0)).mean(axis=0)
        print("constant (median) L1 per dim:", " ".join(f"{v:.3f}" for v in l1))


if __name__ == "__main__":
    main()
