#!/usr/bin/env python3
"""Does a policy predict when to close the gripper, or copy the gripper state it is given? (a diagnostic for
docs/RESULTS.md, not part of rynn)

Reads the chunks `rynn eval RUN --trials 0 --policy-only --open-loop 4 --open-loop-stride 1 --open-loop-dump F`
writes (one JSON line a chunk: split, predictor, episode, t, pred, truth; K x D raw actions, the gripper last).
Counts, per split, the chunks whose recorded gripper starts open (< 0) and ends closed (> 0), i.e. the expert
closes inside the chunk, and how many of them the policy's chunk also ends closed. A policy that reads the moment
from the frames closes in most; one that copies the fingers' state predicts the whole chunk open until the fingers
have begun to move, and closes in few. With --show N it prints the N steps before each episode's first close.

Usage: scripts/close_anticipation.py DUMP.jsonl [...] [--show 0]
Needs only the Python standard library; a test/analysis tool only.
"""
import argparse
import collections
import json


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("dumps", nargs="+")
    ap.add_argument("--show", type=int, default=0)
    args = ap.parse_args()
    for path in args.dumps:
        with open(path) as f:
            rows = [json.loads(line) for line in f if line.strip()]
        pol = [r for r in rows if r["predictor"] == "policy"]
        if not pol:
            print(f"{path}: no policy chunks")
            continue
        for split in sorted({r["split"] for r in pol}):
            closing = anticipated = 0
            for r in pol:
                if r["split"] != split:
                    continue
                truth = [a[-1] for a in r["truth"]]
                pred = [a[-1] for a in r["pred"]]
                if truth[0] < 0 and truth[-1] > 0:
                    closing += 1
                    anticipated += pred[-1] > 0
            print(f"{path} {split}: {closing} chunks in which the expert closes, the policy's chunk closed by its "
                  f"end in {anticipated}")
        if args.show > 0:
            by = collections.defaultdict(list)
            for r in pol:
                by[(r["split"], r["episode"])].append(r)
            for key, rs in sorted(by.items()):
                rs.sort(key=lambda r: r["t"])
                tc = next((r["t"] for r in rs if r["truth"][0][-1] > 0), None)
                if tc is None:
                    continue
                print(f"  {key[0]} episode {key[1]}: first close at step {tc}")
                for r in rs:
                    if tc - args.show <= r["t"] <= tc:
                        print(f"    t {r['t']}: pred {[round(a[-1]) for a in r['pred']]} "
                              f"truth {[round(a[-1]) for a in r['truth']]}")


if __name__ == "__main__":
    main()
