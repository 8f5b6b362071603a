"""The demos of a directory of LIBERO-format .hdf5 files, for the analysis scripts beside this one (not part of rynn).

demo_groups(data_dir, numeric=False) yields (file name, h5py group data/demo_k) for every demo of every .hdf5
file, files in name order; demos in the file's key order, or by k (rynn's episode order) with numeric=True.
Exits with a message naming the directory when it holds no .hdf5 file. Needs python3-h5py (Debian).
"""
import os
import sys

import h5py


def demo_groups(data_dir, numeric=False):
    files = sorted(f for f in os.listdir(data_dir) if f.endswith(".hdf5"))
    if not files:
        sys.exit(f"{data_dir}: no .hdf5 files")
    for fn in files:
        with h5py.File(os.path.join(data_dir, fn)) as f:
            keys = sorted(f["data"], key=lambda s: int(s.split("_")[-1])) if numeric else list(f["data"])
            for k in keys:
                yield fn, f["data"][k]
