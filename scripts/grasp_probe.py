#!/usr/bin/env python3
"""How well the first front frame tells where the expert will grasp (a diagnostic for docs/RESULTS.md, not part of rynn).

For each demo of a LIBERO-format dataset, the grasp point is the end-effector position (obs/ee_pos) at the first
step whose gripper action (actions[:, 6]) closes (> 0). Leave-one-out over the demos, it is predicted from the
demo's first front frame (obs/agentview_rgb, area-resized to --size px as rynn's data path does) by the mean of
the k nearest other demos, under each of these distances:
  blind      : no frame (the mean grasp point of the others), the floor;
  pixels     : Euclidean distance between the resized frames;
  codes      : Hamming distance between the frames' VQ code ids (what rynn's decoder reads), from --codes;
and, for the codes, by ridge regression on their one-hot encoding (what a linear read-out of the embeddings could
find). Prints the error per axis in cm (mean absolute) and how much each predictor takes off the blind floor.

--codes FILE: the JSON lines of `rynn data tokens CONFIG --episode all --t 0` (one sample per episode); the
  codes are the token_ids of the first image segment that lie in the image_code range of its vocab.

--codebook VQ.safetensors: also ridge regression on the codes' (l2-normalised) codebook vectors, a dense view
  of what the codes say, closer to what learned embeddings can read than the one-hot ids.

Usage: scripts/grasp_probe.py DATA_DIR [--size 64] [--crop T,L,H,W] [--k 5] [--codes FILE [--codebook VQ.safetensors]]
Needs python3-h5py and python3-numpy (Debian); a test/analysis tool only.
"""
import argparse
import json
import struct
import sys

import numpy as np

from libero_demos import demo_groups


def area_resize(img, size):
    # Block means when the size divides the frame (as OpenCV's INTER_AREA), else per-pixel weights of the overlap.
    h, w = img.shape[:2]
    if h % size == 0 and w % size == 0:
        return img.reshape(size, h // size, size, w // size, 3).mean(axis=(1, 3))
    def weights(n):
        m = np.zeros((size, n))
        for i in range(size):
            a, b = i * n / size, (i + 1) * n / size
            for j in range(int(a), min(n, int(np.ceil(b)))):
                m[i, j] = min(b, j + 1) - max(a, j)
        return m / m.sum(1, keepdims=True)
    return np.einsum("ij,jkc,lk->ilc", weights(h), img, weights(w))


def upright_crop(img, crop):
    # img as LIBERO stores it (OpenGL order): rotate to upright, then rynn's data.crop box in fractions.
    img = img[::-1, ::-1]
    if not crop:
        return img
    top, left, hh, ww = crop
    H, W = img.shape[:2]
    y0, x0 = round(top * H), round(left * W)
    return img[y0:min(H, round((top + hh) * H)), x0:min(W, round((left + ww) * W))]


def read_codebook(path):
    # quantize.embedding.weight (codebook, code_dim) F32 of a rynn VQ-GAN (safetensors: u64 header size, JSON, data).
    with open(path, "rb") as f:
        n = struct.unpack("<Q", f.read(8))[0]
        h = json.loads(f.read(n))
        e = h["quantize.embedding.weight"]
        f.seek(8 + n + e["data_offsets"][0])
        return np.frombuffer(f.read(e["data_offsets"][1] - e["data_offsets"][0]), np.float32).reshape(e["shape"])


def knn_predict(dist, targets, k):
    # dist: (N, N) with the diagonal excluded; returns the leave-one-out prediction for each demo.
    d = dist.copy()
    np.fill_diagonal(d, np.inf)
    nn = np.argsort(d, axis=1)[:, :k]
    return targets[nn].mean(axis=1)


def ridge_loo(x, y, lam):
    # Closed-form leave-one-out residuals of ridge regression (with an intercept) via the hat matrix.
    xm = x - x.mean(0)
    ym = y - y.mean(0)
    g = xm @ xm.T
    h = g @ np.linalg.inv(g + lam * np.eye(len(x)))
    h += 1.0 / len(x)  # the intercept's share
    pred = h @ ym + y.mean(0)
    res = (y - pred) / (1 - np.diag(h))[:, None]
    return y - res


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("data_dir")
    ap.add_argument("--size", type=int, default=64)
    ap.add_argument("--k", type=int, default=5)
    ap.add_argument("--crop", default="", help="top,left,height,width: the frames cut as data.crop before the resize")
    ap.add_argument("--codes", default="")
    ap.add_argument("--codebook", default="", help="the tokenizer's vq.safetensors: ridge on the code vectors too")
    a = ap.parse_args()
    a.crop = [float(v) for v in a.crop.split(",")] if a.crop else None
    frames, grasps = [], []
    for _, g in demo_groups(a.data_dir, numeric=True):
        act = np.asarray(g["actions"])
        close = np.nonzero(act[:, 6] > 0)[0]
        if len(close) == 0:
            continue
        grasps.append(np.asarray(g["obs/ee_pos"])[close[0]])
        img = upright_crop(np.asarray(g["obs/agentview_rgb"][0], dtype=np.float64), a.crop)
        frames.append(area_resize(img, a.size))
    grasps = np.array(grasps)
    n = len(grasps)
    x = np.array([f.ravel() / 255.0 for f in frames])
    print(f"{n} demos with a grasp; grasp x range {grasps[:, 0].min():.3f}..{grasps[:, 0].max():.3f} m, "
          f"y {grasps[:, 1].min():.3f}..{grasps[:, 1].max():.3f} m")
    rows = []
    blind = np.array([(grasps.sum(0) - grasps[i]) / (n - 1) for i in range(n)])
    rows.append(("blind (mean of the others)", blind))
    sq = (x * x).sum(1)
    dpix = sq[:, None] + sq[None, :] - 2 * x @ x.T
    rows.append((f"pixels, {a.k}-NN", knn_predict(dpix, grasps, a.k)))
    rows.append(("pixels, 1-NN", knn_predict(dpix, grasps, 1)))
    for lam in (0.1, 1.0, 10.0):
        rows.append((f"pixels, ridge {lam}", ridge_loo(x, grasps, lam)))
    if a.codes:
        codes = {}
        with open(a.codes) as f:
            for line in f:
                j = json.loads(line)
                r = next(r for r in j["vocab"]["ranges"] if r["name"] == "image_code")
                seg = next(s for s in j["segments"] if s["kind"] == "image")
                codes[j["episode"]] = [i - r["begin"] for i in seg["token_ids"] if r["begin"] <= i < r["end"]]
        c = np.array([codes[e] for e in range(len(codes))])
        if len(c) != n:
            sys.exit(f"{a.codes}: {len(c)} episodes, the data has {n} with a grasp")
        dham = (c[:, None, :] != c[None, :, :]).sum(2).astype(np.float64)
        rows.append((f"codes (Hamming), {a.k}-NN", knn_predict(dham, grasps, a.k)))
        rows.append(("codes (Hamming), 1-NN", knn_predict(dham, grasps, 1)))
        vocab = np.unique(c)
        onehot = np.zeros((n, c.shape[1] * len(vocab)))
        idx = np.searchsorted(vocab, c)
        for p in range(c.shape[1]):
            onehot[np.arange(n), p * len(vocab) + idx[:, p]] = 1
        for lam in (0.3, 1.0, 3.0):
            rows.append((f"codes one-hot, ridge {lam}", ridge_loo(onehot, grasps, lam)))
        if a.codebook:
            book = read_codebook(a.codebook)
            book = book / np.maximum(np.linalg.norm(book, axis=1, keepdims=True), 1e-12)  # vq.l2_codes
            vec = book[c].reshape(n, -1)
            for lam in (0.1, 1.0, 10.0):
                rows.append((f"code vectors, ridge {lam}", ridge_loo(vec, grasps, lam)))
    base = np.abs(blind - grasps).mean(0)
    print(f"| predictor | x error cm | y error cm | x / blind | y / blind |")
    print("|---|---|---|---|---|")
    for name, p in rows:
        e = np.abs(p - grasps).mean(0)
        print(f"| {name} | {100 * e[0]:.2f} | {100 * e[1]:.2f} | {e[0] / base[0]:.2f} | {e[1] / base[1]:.2f} |")


if __name__ == "__main__":
    main()
