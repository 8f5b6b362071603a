#!/usr/bin/env python3
"""Observation-blind floors of the open-loop action error on a two-task, shared-layout dataset.

For the chunks `rynn eval --open-loop N --open-loop-stride S --open-loop-until T` compares (every S-th step t < T
of the given episodes, chunk K, normalised with the run's action_bins.json, mean over the 7 dims with the gripper
counted as in rynn), the error of predictors built from the run's training episodes (split.json):
  median           per step: what rynn reports as median_trajectory (a cross-check of the C++);
  median_per_task  per step and instruction: knows the task, sees no frame;
  median_per_layout per step and layout (demo k of every task shares layout k): knows the scene, not the task.
Test/analysis tool (Debian python3 with h5py, numpy); rynn does not need it.
  /usr/bin/python3 scripts/open_loop_floors.py runs/_data/small_goal_t23_shared runs/exp/gs_text \
      --train 0,20,1,21 --val 9,38,13,19
"""
import argparse
import glob
import json
import os

import h5py
import numpy as np


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("data")
    ap.add_argument("run")
    ap.add_argument("--train", required=True, help="episode ids of the probe's training split")
    ap.add_argument("--val", required=True, help="episode ids of the probe's held-out split")
    ap.add_argument("--chunk", type=int, default=5)
    ap.add_argument("--stride", type=int, default=2)
    ap.add_argument("--until", type=int, default=20)
    a = ap.parse_args()

    eps, task = [], []  # episodes in rynn's order: files sorted by name, demos by index
    for ti, f in enumerate(sorted(glob.glob(os.path.join(a.data, "*.hdf5")))):
        with h5py.File(f, "r") as h:
            keys = sorted(h["data"].keys(), key=lambda k: int(k.split("_")[1]))
            for k in keys:
                eps.append(h["data"][k]["actions"][:].astype(np.float64))
                task.append(ti)
    layout = [i % (len(eps) // (max(task) + 1)) for i in range(len(eps))]
    b = json.load(open(os.path.join(a.run, "tokenizer", "action_bins.json")))
    lo, hi = np.array(b["min"]), np.array(b["max"])
    norm = [np.clip(2 * (e - lo) / (hi - lo + 1e-8) - 1, -1, 1) for e in eps]
    ref = json.load(open(os.path.join(a.run, "split.json")))["train"]
    K, D = a.chunk, norm[0].shape[1]

    def median_of(ids):
        longest = max(len(norm[i]) for i in ids)
        m = np.zeros((longest, D))
        for t in range(longest):
            m[t] = np.median([norm[i][t] for i in ids if t < len(norm[i])], axis=0)
        return m

    def floor(pick, ids):
        err, n = 0.0, 0
        for i in ids:
            m = pick(i)
            for t in range(0, len(norm[i]) - K + 1, a.stride):
                if t >= a.until:
                    break
                pred = m[np.minimum(np.arange(t, t + K), len(m) - 1)]
                err += np.abs(pred - norm[i][t:t + K]).mean()
                n += 1
        return err / n

    all_m = median_of(ref)
    task_m = {k: median_of([i for i in ref if task[i] == k]) for k in set(task)}
    lay_m = {}
    for i in ref:
        lay_m.setdefault(layout[i], []).append(i)
    lay_m = {k: median_of(v) for k, v in lay_m.items()}
    out = {}
    for name, ids in (("train", a.train), ("val", a.val)):
        ids = [int(x) for x in ids.split(",")]
        out[name] = {
            "median": floor(lambda i: all_m, ids),
            "median_per_task": floor(lambda i: task_m[task[i]], ids),
            "median_per_layout": floor(lambda i: lay_m.get(layout[i], all_m), ids),
        }
    print(json.dumps(out, indent=1))


if __name__ == "__main__":
    main()
