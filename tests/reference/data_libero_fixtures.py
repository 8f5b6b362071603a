#!/usr/bin/python3
"""Writes LIBERO-layout HDF5 fixtures with h5py (an independent writer) for tests/data.

Run: /usr/bin/python3 tests/reference/data_libero_fixtures.py   (from the repository root)
Values follow closed formulas that tests/data/fixture_formulas.h recomputes in C++ (keep the two in sync).
"""
import json
import os

import h5py
import numpy as np

OUT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "fixtures", "data", "libero")
H = W = 16
INSTRUCTION = "put the bowl on the plate"


def length(d):
    return 6 + d


def actions(d, T):
    t, k = np.meshgrid(np.arange(T), np.arange(7), indexing="ij")
    return ((t * 7 + k * 3 + d) % 19) / 9.0 - 1.0


def ee_pos(d, T):
    t, k = np.meshgrid(np.arange(T), np.arange(3), indexing="ij")
    return 0.1 * k + 0.01 * t + 0.001 * d


def ee_ori(d, T):
    t, k = np.meshgrid(np.arange(T), np.arange(3), indexing="ij")
    return 0.5 - 0.05 * k - 0.02 * t


def gripper(d, T):
    t = np.arange(T)[:, None]
    sign = np.array([[1.0, -1.0]])
    return 0.02 * (t % 3) * sign


def joints(d, T):
    t, k = np.meshgrid(np.arange(T), np.arange(7), indexing="ij")
    return 0.1 * k - 0.03 * t + 0.002 * d


def sim_states(d, T):
    t, k = np.meshgrid(np.arange(T), np.arange(5), indexing="ij")
    return t + k / 8.0 + d * 100.0


def image(d, T, wrist):
    t, y, x, c = np.meshgrid(np.arange(T), np.arange(H), np.arange(W), np.arange(3), indexing="ij")
    if wrist:
        up = (t * 17 + y * 5 + x * 13 + c * 29 + d * 3) % 256
    else:
        up = (t * 31 + y * 7 + x * 3 + c * 11 + d * 5) % 256
    return up.astype(np.uint8)[:, ::-1, ::-1, :]  # stored as OpenGL renders: bottom row first


def write_demo(grp, d, dtype, ee_split=True, with_joints=True):
    T = length(d)
    g = grp.create_group(f"demo_{d}")
    g.attrs["num_samples"] = T
    g.attrs["model_file"] = "<mujoco/>"
    g.attrs["init_state"] = sim_states(d, T)[0]
    g.create_dataset("actions", data=actions(d, T).astype(dtype))
    g.create_dataset("states", data=sim_states(d, T))
    g.create_dataset("robot_states", data=np.zeros((T, 9)))
    r = np.zeros(T, np.uint8)
    r[-1] = 1
    g.create_dataset("rewards", data=r)
    g.create_dataset("dones", data=r)
    o = g.create_group("obs")
    o.create_dataset("agentview_rgb", data=image(d, T, False))
    o.create_dataset("eye_in_hand_rgb", data=image(d, T, True))
    o.create_dataset("gripper_states", data=gripper(d, T).astype(dtype))
    if with_joints:
        o.create_dataset("joint_states", data=joints(d, T).astype(dtype))
    o.create_dataset("ee_states", data=np.concatenate([ee_pos(d, T), ee_ori(d, T)], 1).astype(dtype))
    if ee_split:
        o.create_dataset("ee_pos", data=ee_pos(d, T).astype(dtype))
        o.create_dataset("ee_ori", data=ee_ori(d, T).astype(dtype))
    return g


def data_attrs(grp, n, total):
    grp.attrs["env_name"] = "Libero_Tabletop_Manipulation"
    grp.attrs["problem_info"] = json.dumps({"problem_name": "libero_tabletop_manipulation", "domain_name": "robosuite",
                                            "language_instruction": INSTRUCTION})
    grp.attrs["bddl_file_name"] = "libero/bddl_files/put_the_bowl_on_the_plate.bddl"
    grp.attrs["env_args"] = json.dumps({"type": 1, "env_name": "Libero_Tabletop_Manipulation", "env_kwargs": {}})
    grp.attrs["macros_image_convention"] = "opengl"
    grp.attrs["num_demos"] = n
    grp.attrs["total"] = total


def good_files():
    # float64, demo indices with gaps; demo_10 sorts after demo_5 numerically.
    ids = [0, 2, 5, 10]
    with h5py.File(os.path.join(OUT, "put_the_bowl_on_the_plate_demo.hdf5"), "w") as f:
        g = f.create_group("data")
        data_attrs(g, len(ids), sum(length(d) for d in ids))
        for d in ids:
            write_demo(g, d, np.float64)
    # float32 arrays, only ee_states (no ee_pos / ee_ori), no joint_states.
    with h5py.File(os.path.join(OUT, "float32_demo.hdf5"), "w") as f:
        g = f.create_group("data")
        data_attrs(g, 2, length(0) + length(1))
        for d in [0, 1]:
            write_demo(g, d, np.float32, ee_split=False, with_joints=False)
    # OpenVLA "no-noops" style: no attributes on /data, instruction from the file name; gaps 1, 3.
    with h5py.File(os.path.join(OUT, "no_noops", "KITCHEN_SCENE3_turn_on_the_stove_and_put_the_moka_pot_on_it_demo.hdf5"), "w") as f:
        g = f.create_group("data")
        for d in [1, 3]:
            write_demo(g, d, np.float64)


def bad_files():
    def one(name, mutate):
        path = os.path.join(OUT, "bad", name)
        with h5py.File(path, "w") as f:
            g = f.create_group("data")
            data_attrs(g, 1, length(0))
            demo = write_demo(g, 0, np.float64)
            mutate(demo)
        return path

    def missing(demo):
        del demo["obs/gripper_states"]

    def shape(demo):
        del demo["actions"]
        demo.create_dataset("actions", data=actions(0, length(0))[:, :6])

    def dtype(demo):
        del demo["actions"]
        demo.create_dataset("actions", data=(actions(0, length(0)) * 10).astype(np.int32))

    def nan(demo):
        a = actions(0, length(0))
        a[3, 2] = np.nan
        del demo["actions"]
        demo.create_dataset("actions", data=a)

    one("missing_dataset.hdf5", missing)
    one("wrong_shape.hdf5", shape)
    one("wrong_dtype.hdf5", dtype)
    one("nan_actions.hdf5", nan)
    good = one("good.hdf5", lambda d: None)
    with open(good, "rb") as f:
        b = f.read()
    with open(os.path.join(OUT, "bad", "truncated.hdf5"), "wb") as f:
        f.write(b[: len(b) * 6 // 10])
    os.remove(good)


if __name__ == "__main__":
    for sub in ["", "no_noops", "bad"]:
        os.makedirs(os.path.join(OUT, sub), exist_ok=True)
    good_files()
    bad_files()
    print("wrote", OUT)
