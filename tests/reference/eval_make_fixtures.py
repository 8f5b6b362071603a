#!/usr/bin/python3
"""Writes the fixtures of tests/eval/ under tests/fixtures/eval/ (run with Debian's /usr/bin/python3):
images and feature matrices plus the numbers scikit-image / SciPy compute for them (expected.json).

  PSNR : skimage.metrics.peak_signal_noise_ratio(a, b, data_range=1)
  SSIM : skimage.metrics.structural_similarity(a, b, gaussian_weights=True, sigma=1.5,
         use_sample_covariance=False, data_range=1, channel_axis=-1)      (inputs in float64)
  FD   : |mu1-mu2|^2 + Tr(S1 + S2 - 2 sqrtm(S1 S2)),  S = numpy.cov(X, rowvar=False), scipy.linalg.sqrtm
  bad .npy files for the reader's error paths.
Deterministic (fixed seeds); the outputs are committed so the test suite never needs Python.
"""
import json
import os

import numpy as np
import scipy
import scipy.linalg
import skimage
from PIL import Image
from skimage.metrics import peak_signal_noise_ratio, structural_similarity
from scipy.ndimage import gaussian_filter

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
OUT = os.path.join(ROOT, "fixtures", "eval")


def render(rng, h, w):
    """A structured RGB image in [0, 1]: a colour gradient plus random discs and rectangles."""
    y, x = np.mgrid[0:h, 0:w].astype(np.float64)
    c0, c1 = rng.uniform(0, 1, 3), rng.uniform(0, 1, 3)
    t = (x / max(w - 1, 1))[..., None]
    img = (1 - t) * c0 + t * c1
    for _ in range(6):
        col = rng.uniform(0, 1, 3)
        cy, cx = rng.uniform(0, h), rng.uniform(0, w)
        r = rng.uniform(2, max(h, w) / 4)
        if rng.uniform() < 0.5:
            m = (y - cy) ** 2 + (x - cx) ** 2 < r * r
        else:
            m = (np.abs(y - cy) < r) & (np.abs(x - cx) < r * 0.7)
        img[m] = col
    return img


def degrade(rng, img, blur, noise):
    out = gaussian_filter(img, sigma=(blur, blur, 0)) if blur > 0 else img.copy()
    out = out + rng.normal(0, noise, img.shape)
    return np.clip(out, 0, 1)


def q8(img):
    return np.round(np.clip(img, 0, 1) * 255).astype(np.uint8)


def save_png(name, u8):
    mode = "L" if u8.ndim == 2 else "RGB"
    Image.fromarray(u8, mode).save(os.path.join(OUT, name))


def metrics(a, b):
    a = np.asarray(a, np.float64)
    b = np.asarray(b, np.float64)
    if a.ndim == 2:
        a, b = a[..., None], b[..., None]
    return {
        "psnr": float(peak_signal_noise_ratio(a, b, data_range=1)),
        "ssim": float(structural_similarity(a, b, gaussian_weights=True, sigma=1.5, use_sample_covariance=False,
                                            data_range=1, channel_axis=-1)),
    }


def fd_scipy(x, y):
    x = np.asarray(x, np.float64)
    y = np.asarray(y, np.float64)
    mu1, mu2 = x.mean(0), y.mean(0)
    s1, s2 = np.cov(x, rowvar=False), np.cov(y, rowvar=False)
    covmean = scipy.linalg.sqrtm(s1 @ s2)
    if np.iscomplexobj(covmean):
        covmean = covmean.real
    return float(np.sum((mu1 - mu2) ** 2) + np.trace(s1) + np.trace(s2) - 2 * np.trace(covmean))


def fd_eigh(x, y):
    """The stable form, independently in numpy: Tr sqrt(A S2 A), A = sqrt(S1), eigenvalues clamped at 0."""
    x = np.asarray(x, np.float64)
    y = np.asarray(y, np.float64)
    s1, s2 = np.cov(x, rowvar=False), np.cov(y, rowvar=False)
    l, v = np.linalg.eigh(s1)
    a = (v * np.sqrt(np.clip(l, 0, None))) @ v.T
    m = a @ s2 @ a
    ev = np.linalg.eigvalsh((m + m.T) / 2)
    return float(np.sum((x.mean(0) - y.mean(0)) ** 2) + np.trace(s1) + np.trace(s2)
                 - 2 * np.sum(np.sqrt(np.clip(ev, 0, None))))


def main():
    os.makedirs(OUT, exist_ok=True)
    rng = np.random.default_rng(20261213)
    exp = {"versions": {"skimage": skimage.__version__, "scipy": scipy.__version__, "numpy": np.__version__},
           "image_pairs": [], "frechet": []}

    # 8-bit PNG pairs (the values compared are the decoded uint8 / 255, as `rynn metrics images` reads them).
    pairs = [("img0", 48, 64, 1.0, 0.05), ("img1", 29, 37, 0.0, 0.1), ("img2", 64, 64, 2.0, 0.02)]
    for name, h, w, blur, noise in pairs:
        a = q8(render(rng, h, w))
        b = q8(degrade(rng, a / 255.0, blur, noise))
        save_png(name + "_a.png", a)
        save_png(name + "_b.png", b)
        exp["image_pairs"].append({"a": name + "_a.png", "b": name + "_b.png", **metrics(a / 255.0, b / 255.0)})
    # Grey PNGs: rynn replicates grey to RGB, which leaves PSNR and SSIM unchanged.
    g = q8(render(rng, 30, 24).mean(-1))
    gb = q8(degrade(rng, g[..., None] / 255.0, 0.7, 0.05)[..., 0])
    save_png("grey_a.png", g)
    save_png("grey_b.png", gb)
    exp["image_pairs"].append({"a": "grey_a.png", "b": "grey_b.png", **metrics(g / 255.0, gb / 255.0)})

    # Float images as .npy (H, W, C) float32: not quantised, so SSIM is checked away from 8-bit steps.
    for name, h, w, c in [("float0", 40, 36, 3), ("float1", 32, 32, 1)]:
        a = render(rng, h, w)
        if c == 1:
            a = a.mean(-1, keepdims=True)
        b = degrade(rng, a, 0.8, 0.08)
        a32, b32 = a.astype(np.float32), b.astype(np.float32)
        np.save(os.path.join(OUT, name + "_a.npy"), a32)
        np.save(os.path.join(OUT, name + "_b.npy"), b32)
        exp["image_pairs"].append({"a": name + "_a.npy", "b": name + "_b.npy", **metrics(a32, b32)})

    # Feature matrices for the Frechet distance.
    def feats(n, d, shift, scale, seed_rng):
        mix = seed_rng.normal(0, 1, (d, d)) / np.sqrt(d) * scale + np.eye(d)
        return seed_rng.normal(0, 1, (n, d)) @ mix + shift

    cases = [
        ("fd_a", feats(300, 8, 0.0, 0.5, rng), feats(250, 8, 0.3, 0.8, rng), np.float64),
        ("fd_b", feats(120, 32, 0.1, 1.0, rng), feats(150, 32, -0.2, 0.6, rng), np.float32),
        ("fd_c", feats(200, 16, 0.0, 0.3, rng), feats(200, 16, 0.01, 0.3, rng), np.float64),
    ]
    for name, x, y, dt in cases:
        x, y = x.astype(dt), y.astype(dt)
        np.save(os.path.join(OUT, name + "_x.npy"), x)
        np.save(os.path.join(OUT, name + "_y.npy"), y)
        exp["frechet"].append({"x": name + "_x.npy", "y": name + "_y.npy", "scipy": fd_scipy(x, y),
                               "eigh": fd_eigh(x, y), "full_rank": True})
    # Fewer samples than features: covariances are singular; scipy's sqrtm is then unreliable, so the
    # expected value is the stable eigh form (scipy's number is kept for information).
    x, y = feats(20, 40, 0.0, 1.0, rng), feats(25, 40, 0.5, 1.0, rng)
    np.save(os.path.join(OUT, "fd_lowrank_x.npy"), x)
    np.save(os.path.join(OUT, "fd_lowrank_y.npy"), y)
    exp["frechet"].append({"x": "fd_lowrank_x.npy", "y": "fd_lowrank_y.npy", "scipy": fd_scipy(x, y),
                           "eigh": fd_eigh(x, y), "full_rank": False})

    # Bad .npy files.
    np.save(os.path.join(OUT, "bad_int32.npy"), np.arange(12, dtype=np.int32).reshape(4, 3))
    np.save(os.path.join(OUT, "bad_rank3.npy"), np.zeros((2, 3, 4), np.float32))
    np.save(os.path.join(OUT, "bad_rank1.npy"), np.zeros(5, np.float64))
    np.save(os.path.join(OUT, "bad_fortran.npy"), np.asfortranarray(np.ones((3, 4), np.float64)))
    np.save(os.path.join(OUT, "bad_bigendian.npy"), np.ones((3, 4), ">f8"))
    np.save(os.path.join(OUT, "one_row.npy"), np.ones((1, 8), np.float64))
    full = os.path.join(OUT, "bad_truncated.npy")
    np.save(full, np.ones((10, 8), np.float64))
    with open(full, "rb") as f:
        data = f.read()
    with open(full, "wb") as f:
        f.write(data[:128 + 100])  # header (128 bytes) and 100 of the 640 data bytes
    with open(os.path.join(OUT, "not_npy.npy"), "w") as f:
        f.write("this is not a numpy file\n")
    with open(os.path.join(OUT, "not_image.png"), "w") as f:
        f.write("this is not a PNG\n")

    with open(os.path.join(OUT, "expected.json"), "w") as f:
        json.dump(exp, f, indent=1)
        f.write("\n")


if __name__ == "__main__":
    main()
