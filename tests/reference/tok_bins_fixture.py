"""Writes tests/fixtures/tokenizers/tok_bins_expected.json for tests/tokenizers/bins_test.cpp.

The reference (RynnVLA-002 item processor) bins a value as
    u = clip(2 (x - min) / (max - min + 1e-8) - 1, -1, 1);  i = np.digitize(u, np.linspace(-1, 1, 256))
and decodes i back as bin_centers[clip(i - 1, 0, 254)], bin_centers = (bins[:-1] + bins[1:]) / 2.
rynn stores bin = i - 1. This script applies those numpy calls to float32 data (min/max and 1st/99th
percentile statistics) plus edge cases (exact min/max, out of range, values on bin edges).
Run: /usr/bin/python3 tests/reference/tok_bins_fixture.py
"""
import json
import os

import numpy as np

rng = np.random.default_rng(7)
N, D = 200, 7
x = rng.normal(0.0, 1.0, size=(N, D)).astype(np.float32) * np.array([0.3, 0.3, 0.5, 0.1, 0.1, 0.2, 1.0], np.float32)
x[:, 6] = np.sign(x[:, 6])  # a gripper-like dimension: only -1 and 1
x = x.astype(np.float32)
bins = np.linspace(-1, 1, 256)
centers = (bins[:-1] + bins[1:]) / 2.0


def encode(values, lo, hi):
    u = 2 * (values.astype(np.float64) - lo) / (hi - lo + 1e-8) - 1
    u = np.clip(u, -1, 1)
    i = np.digitize(u, bins)
    return (i - 1).astype(int), u


def decode(b, lo, hi):
    c = centers[np.clip(b, 0, 254)]
    return (c + 1) / 2 * (hi - lo + 1e-8) + lo, c


out = {"data": x.tolist(), "n": N, "d": D, "modes": []}
for mode in ["min_max", "percentile"]:
    if mode == "min_max":
        lo, hi = x.min(axis=0).astype(np.float64), x.max(axis=0).astype(np.float64)
    else:
        lo = np.percentile(x.astype(np.float64), 1, axis=0)
        hi = np.percentile(x.astype(np.float64), 99, axis=0)
    # Probe values: the data, the stats themselves, far outside, and values whose u lands on bin edges.
    probes = [x[i] for i in range(20)]
    probes.append(lo.astype(np.float32))
    probes.append(hi.astype(np.float32))
    probes.append((lo - 5 * (hi - lo)).astype(np.float32))
    probes.append((hi + 5 * (hi - lo)).astype(np.float32))
    for k in [1, 2, 127, 128, 254]:
        probes.append(((bins[k] + 1) / 2 * (hi - lo + 1e-8) + lo).astype(np.float32))
    probes = np.stack(probes).astype(np.float32)
    b, u = encode(probes, lo, hi)
    dec, c = decode(b, lo, hi)
    out["modes"].append({
        "mode": mode, "min": lo.tolist(), "max": hi.tolist(),
        "probes": probes.tolist(), "normalised": u.tolist(), "bins": b.tolist(), "decoded": dec.tolist(),
    })

path = os.path.join(os.path.dirname(__file__), "..", "fixtures", "tokenizers", "tok_bins_expected.json")
with open(path, "w") as f:
    json.dump(out, f)
print("wrote", path)
