#!/usr/bin/env python3
"""Does the policy give each episode its own chunk? (a diagnostic for docs/RESULTS.md, not part of rynn)

Reads the JSON lines of `rynn eval RUN --trials 0 --policy-only --open-loop 8 --open-loop-until 40
--open-loop-dump FILE` and, per split and chunk start t, compares the policy's predicted chunks across episodes
with the recorded ones: the standard deviation over episodes of each chunk's mean x (action dim 0) and y (dim 1)
command, and the correlation of the predicted with the recorded chunk means. A policy that predicts the same
chunk for every episode has a spread near 0 however large the recorded one is.

Usage: scripts/chunk_spread.py DUMP.jsonl [--t 5,10,15]
Needs python3-numpy (Debian); a test/analysis tool only.
"""
import argparse
import json

import numpy as np


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("dump")
    ap.add_argument("--t", default="5,10,15")
    a = ap.parse_args()
    rows = [json.loads(l) for l in open(a.dump)]
    print("| split | t | episodes | recorded x spread | policy x spread | corr x | recorded y spread | policy y spread | corr y |")
    print("|---|---|---|---|---|---|---|---|---|")
    for split in ("val", "train"):
        for t in (int(v) for v in a.t.split(",")):
            sel = [r for r in rows if r["split"] == split and r["predictor"] == "policy" and r["t"] == t]
            if len(sel) < 2:
                continue
            p = np.array([r["pred"] for r in sel]).mean(axis=1)  # (episodes, D): the chunk's mean command
            q = np.array([r["truth"] for r in sel]).mean(axis=1)
            def corr(d):
                return np.corrcoef(p[:, d], q[:, d])[0, 1] if p[:, d].std() > 1e-9 and q[:, d].std() > 1e-9 else float("nan")
            print(f"| {split} | {t} | {len(sel)} | {q[:, 0].std():.3f} | {p[:, 0].std():.3f} | {corr(0):.2f} | "
                  f"{q[:, 1].std():.3f} | {p[:, 1].std():.3f} | {corr(1):.2f} |")


if __name__ == "__main__":
    main()
