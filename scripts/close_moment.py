#!/usr/bin/env python3
"""How settled is the expert when it closes the gripper? (a diagnostic for docs/RESULTS.md, not part of rynn)

For every demo of each LIBERO-format HDF5 file given, finds the first step whose recorded gripper command
closes (a[6] > 0.5) and takes the largest |x|, |y| or |z| position command of the `--window` steps before it
(1.0 = 5 cm of correction). rynn's expert closes once its descent waypoint is reached within 6 mm and held,
or when that waypoint's steps run out, so clean demos close after small commands; a large command right before
the close means the arm was still being corrected when the gripper shut. Also prints how fast the ee moved over
those steps (obs/ee_pos, mm a step): clean demos close nearly at rest. And how many steps pass from the first
step the ee comes within 1 cm (2 cm) of the point where it closes to the close: spread wide, the moment of the
close is hard to read from the frames (the expert closes 2 steps after it first comes within 6 mm, which DART's
noise makes a chance event).

Usage: scripts/close_moment.py FILE.hdf5 [...] [--window 3]
Needs python3-h5py and python3-numpy (Debian); a test/analysis tool only.
"""
import argparse

import h5py
import numpy as np


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("files", nargs="+")
    ap.add_argument("--window", type=int, default=3)
    args = ap.parse_args()
    for path in args.files:
        with h5py.File(path, "r") as f:
            before, speed, near1, near2 = [], [], [], []
            for name in f["data"]:
                a = f["data"][name]["actions"][:]  # (T, 7)
                pos = f["data"][name]["obs"]["ee_pos"][:]  # (T, 3), m
                closes = np.where(a[:, 6] > 0.5)[0]
                if len(closes) == 0 or closes[0] == 0:
                    continue
                i = closes[0]
                j = max(i - args.window, 0)
                before.append(np.abs(a[j:i, :3]).max())
                speed.append(1000 * np.linalg.norm(pos[i] - pos[j]) / (i - j))
                dist = np.linalg.norm(pos[: i + 1] - pos[i], axis=1)
                near1.append(i - np.where(dist < 0.01)[0][0])
                near2.append(i - np.where(dist < 0.02)[0][0])
        before = np.array(before)
        if len(before) == 0:
            print(f"{path}: no demo closes the gripper")
            continue
        print(f"{path}: {len(before)} demos, largest |xyz| command in the {args.window} steps before the first close: "
              f"median {np.median(before):.3f}, above 0.12 (6 mm) in {(before > 0.12).sum()}; "
              f"ee speed over them: median {np.median(speed):.2f} mm a step; steps from within 1 cm of the close point "
              f"to the close: median {np.median(near1):.0f}, IQR {np.percentile(near1, 25):.0f}-{np.percentile(near1, 75):.0f}; "
              f"from within 2 cm: median {np.median(near2):.0f}, IQR {np.percentile(near2, 25):.0f}-{np.percentile(near2, 75):.0f}")


if __name__ == "__main__":
    main()
