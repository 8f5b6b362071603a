#!/usr/bin/env python3
"""What the state alone says about the next action chunk (a diagnostic for docs/RESULTS.md, not part of rynn).

For every 5th step of a held-out demo, the K-step chunk is predicted as the per-element median of the chunks of
the 5 nearest steps (end-effector position and finger positions, Euclidean) in the other demos of the same task,
and compared with the recorded chunk in the normalised [-1, 1] action space of rynn (per-dim min/max over the
dataset), as `rynn eval`'s open-loop error does. It knows the task (no instruction to read) and sees no image;
with --any-task the neighbours come from the demos of every task (it knows nothing but the state).

Usage: scripts/knn_baseline.py DATA_DIR [--chunk 10] [--test 20] [--seed 0] [--any-task]
  DATA_DIR: a directory of LIBERO-format .hdf5 files (one per task), e.g. runs/_data/small_spatial.
Needs python3-h5py and python3-numpy (Debian); a test/analysis tool only.
"""
import argparse

import numpy as np

from libero_demos import demo_groups


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("data_dir")
    ap.add_argument("--chunk", type=int, default=10)
    ap.add_argument("--test", type=int, default=20, help="held-out demos (each against the others of its task)")
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--any-task", action="store_true", help="neighbours from every task's demos")
    a = ap.parse_args()
    eps = []
    for fn, g in demo_groups(a.data_dir):
        x = np.concatenate([np.asarray(g["obs/ee_pos"]), np.asarray(g["obs/gripper_states"])], 1)
        eps.append((fn, x, np.asarray(g["actions"])))
    files = sorted({e[0] for e in eps})
    acts = np.concatenate([e[2] for e in eps])
    lo, hi = acts.min(0), acts.max(0)

    def samples(e):
        fn, x, act = e
        an = 2 * (act - lo) / np.maximum(hi - lo, 1e-8) - 1
        n = len(act)
        ts = range(0, n, 5)
        return fn, x[list(ts)], np.stack([an[[min(t + i, n - 1) for i in range(a.chunk)]] for t in ts])

    S = [samples(e) for e in eps]
    rng = np.random.default_rng(a.seed)
    err, zero = [], []
    for i in rng.choice(len(S), size=min(a.test, len(S)), replace=False):
        fn, xt, yt = S[i]
        pool = [s for j, s in enumerate(S) if j != i and (a.any_task or s[0] == fn)]
        xr, yr = np.concatenate([s[1] for s in pool]), np.concatenate([s[2] for s in pool])
        d = ((xt[:, None, :] - xr[None]) ** 2).sum(-1)
        pred = np.median(yr[np.argsort(d, 1)[:, :5]], axis=1)
        err.append(np.abs(pred - yt).mean((0, 1)))
        zero.append(np.abs(yt).mean((0, 1)))
    e, z = np.mean(err, 0), np.mean(zero, 0)
    print(f"{len(eps)} demos in {len(files)} files, {len(err)} held out, chunk {a.chunk}, "
          f"neighbours from {'every task' if a.any_task else 'the same task'}")
    print("kNN(state) L1 per dim:", " ".join(f"{v:.3f}" for v in e), f" mean {e.mean():.3f}")
    print("zero chunk L1 per dim:", " ".join(f"{v:.3f}" for v in z), f" mean {z.mean():.3f}")


if __name__ == "__main__":
    main()
