#!/usr/bin/python3
"""Reads a LIBERO HDF5 file with h5py and prints what it holds as one JSON object (for the round-trip test).

Usage: /usr/bin/python3 tests/reference/data_verify_libero.py FILE.hdf5
"""
import json
import sys

import h5py
import numpy as np


def main(path):
    out = {"attrs": {}, "demos": {}}
    with h5py.File(path, "r") as f:
        d = f["data"]
        for k, v in d.attrs.items():
            out["attrs"][k] = v.decode() if isinstance(v, bytes) else (v.item() if hasattr(v, "item") else v)
        out["problem_info"] = json.loads(out["attrs"]["problem_info"])
        for name in d:
            g = d[name]
            demo = {"num_samples": int(g.attrs["num_samples"])}
            for key in ["actions", "rewards", "dones", "robot_states", "obs/ee_pos", "obs/ee_ori", "obs/ee_states", "obs/gripper_states"]:
                arr = g[key][()]
                demo[key] = {"dtype": str(arr.dtype), "shape": list(arr.shape), "values": arr.astype(np.float64).ravel().tolist()}
            for key in ["obs/agentview_rgb", "obs/eye_in_hand_rgb"]:
                arr = g[key][()]
                up = arr[:, ::-1, ::-1, :]  # as policies see them
                demo[key] = {"dtype": str(arr.dtype), "shape": list(arr.shape), "upright": up.ravel().tolist()}
            out["demos"][name] = demo
    print(json.dumps(out))


if __name__ == "__main__":
    main(sys.argv[1])
