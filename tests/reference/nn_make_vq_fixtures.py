#!/usr/bin/env python3
"""VQ-GAN forward/backward fixture for tests/nn (taming/Chameleon layout and names): a tiny VQ-GAN with
attention, its reconstruction, code indices, quantiser loss and the gradient of L1 + quantiser loss for every
parameter. Run: /usr/bin/python3 tests/reference/nn_make_vq_fixtures.py"""
import json, math, os, sys

import torch
import torch.nn.functional as F

sys.path.insert(0, os.path.dirname(__file__))
from nn_common import save_safetensors

OUT = os.path.join(os.path.dirname(__file__), "..", "fixtures", "nn")
CFG = dict(resolution=16, channels=8, channel_mult=[1, 2], res_blocks=1, attention=True, z_channels=8, code_dim=4,
           codebook=16, groups=4, beta=0.25)
gen = torch.Generator().manual_seed(6)
W = {}


def conv_p(name, i, o, k):
    b = 1 / math.sqrt(i * k * k)
    W[name + ".weight"] = (torch.rand(o, i, k, k, generator=gen) * 2 - 1) * b
    W[name + ".bias"] = (torch.rand(o, generator=gen) * 2 - 1) * b


def gn_p(name, c):
    W[name + ".weight"] = 1 + 0.1 * torch.randn(c, generator=gen)
    W[name + ".bias"] = 0.1 * torch.randn(c, generator=gen)


def res_p(n, i, o):
    gn_p(n + ".norm1", i); conv_p(n + ".conv1", i, o, 3); gn_p(n + ".norm2", o); conv_p(n + ".conv2", o, o, 3)
    if i != o:
        conv_p(n + ".nin_shortcut", i, o, 1)


def attn_p(n, c):
    gn_p(n + ".norm", c)
    for k in ("q", "k", "v", "proj_out"):
        conv_p(n + "." + k, c, c, 1)


def groups(c):
    g = min(CFG["groups"], c)
    while c % g:
        g -= 1
    return g


def conv(x, n, stride=1, pad=None):
    w = W[n + ".weight"]
    k = w.shape[-1]
    if pad is None:
        return F.conv2d(x, w, W[n + ".bias"], stride=stride, padding=k // 2)
    return F.conv2d(F.pad(x, pad), w, W[n + ".bias"], stride=stride)


def gn(x, n):
    return F.group_norm(x, groups(x.shape[1]), W[n + ".weight"], W[n + ".bias"], eps=1e-6)


def res(x, n):
    h = conv(F.silu(gn(x, n + ".norm1")), n + ".conv1")
    h = conv(F.silu(gn(h, n + ".norm2")), n + ".conv2")
    return (conv(x, n + ".nin_shortcut") if n + ".nin_shortcut.weight" in W else x) + h


def attn(x, n):
    N, C, H, Wd = x.shape
    h = gn(x, n + ".norm")
    q, k, v = (conv(h, n + "." + s).reshape(N, C, H * Wd).transpose(1, 2) for s in "qkv")
    a = torch.softmax(q @ k.transpose(1, 2) / math.sqrt(C), -1) @ v
    return x + conv(a.transpose(1, 2).reshape(N, C, H, Wd), n + ".proj_out")


def build():
    c = CFG
    n, ch = len(c["channel_mult"]), c["channels"]
    conv_p("encoder.conv_in", 3, ch, 3)
    cin = ch
    for i in range(n):
        cout = ch * c["channel_mult"][i]
        for j in range(c["res_blocks"]):
            res_p(f"encoder.down.{i}.block.{j}", cin, cout); cin = cout
            if c["attention"] and i == n - 1:
                attn_p(f"encoder.down.{i}.attn.{j}", cout)
        if i != n - 1:
            conv_p(f"encoder.down.{i}.downsample.conv", cout, cout, 3)
    res_p("encoder.mid.block_1", cin, cin); attn_p("encoder.mid.attn_1", cin); res_p("encoder.mid.block_2", cin, cin)
    gn_p("encoder.norm_out", cin); conv_p("encoder.conv_out", cin, c["z_channels"], 3)
    conv_p("quant_conv", c["z_channels"], c["code_dim"], 1)
    W["quantize.embedding.weight"] = torch.randn(c["codebook"], c["code_dim"], generator=gen) * 0.5
    conv_p("post_quant_conv", c["code_dim"], c["z_channels"], 1)
    top = ch * c["channel_mult"][-1]
    conv_p("decoder.conv_in", c["z_channels"], top, 3)
    res_p("decoder.mid.block_1", top, top); attn_p("decoder.mid.attn_1", top); res_p("decoder.mid.block_2", top, top)
    cin = top
    for i in reversed(range(n)):
        cout = ch * c["channel_mult"][i]
        for j in range(c["res_blocks"] + 1):
            res_p(f"decoder.up.{i}.block.{j}", cin, cout); cin = cout
            if c["attention"] and i == n - 1:
                attn_p(f"decoder.up.{i}.attn.{j}", cout)
        if i != 0:
            conv_p(f"decoder.up.{i}.upsample.conv", cout, cout, 3)
    gn_p("decoder.norm_out", cin); conv_p("decoder.conv_out", cin, 3, 3)


def forward(x):
    c = CFG
    n = len(c["channel_mult"])
    h = conv(x, "encoder.conv_in")
    for i in range(n):
        for j in range(c["res_blocks"]):
            h = res(h, f"encoder.down.{i}.block.{j}")
            if c["attention"] and i == n - 1:
                h = attn(h, f"encoder.down.{i}.attn.{j}")
        if i != n - 1:
            h = conv(h, f"encoder.down.{i}.downsample.conv", stride=2, pad=(0, 1, 0, 1))
    h = res(attn(res(h, "encoder.mid.block_1"), "encoder.mid.attn_1"), "encoder.mid.block_2")
    z = conv(conv(F.silu(gn(h, "encoder.norm_out")), "encoder.conv_out"), "quant_conv")
    N, C, hh, ww = z.shape
    zf = z.permute(0, 2, 3, 1).reshape(-1, C)
    E = W["quantize.embedding.weight"]
    d = (zf.detach() ** 2).sum(1, keepdim=True) - 2 * zf.detach() @ E.detach().T + (E.detach() ** 2).sum(1)
    idx = d.argmin(1)
    srt = d.sort(1).values
    margin = (srt[:, 1] - srt[:, 0]).min().item()
    zq = E[idx]
    qloss = F.mse_loss(zq, zf.detach()) + c["beta"] * F.mse_loss(zf, zq.detach())
    st = zf + (zq - zf).detach()
    h = conv(st.reshape(N, hh, ww, C).permute(0, 3, 1, 2), "post_quant_conv")
    h = conv(h, "decoder.conv_in")
    h = res(attn(res(h, "decoder.mid.block_1"), "decoder.mid.attn_1"), "decoder.mid.block_2")
    for i in reversed(range(n)):
        for j in range(c["res_blocks"] + 1):
            h = res(h, f"decoder.up.{i}.block.{j}")
            if c["attention"] and i == n - 1:
                h = attn(h, f"decoder.up.{i}.attn.{j}")
        if i != 0:
            h = conv(F.interpolate(h, scale_factor=2, mode="nearest"), f"decoder.up.{i}.upsample.conv")
    rec = conv(F.silu(gn(h, "decoder.norm_out")), "decoder.conv_out")
    return rec, idx.reshape(N, hh, ww), qloss, margin


if __name__ == "__main__":
    build()
    for v in W.values():
        v.requires_grad_(True)
    x = torch.rand(2, 3, 16, 16, generator=gen) * 2 - 1
    rec, idx, qloss, margin = forward(x)
    assert margin > 2e-4, margin  # no near-ties: the C++ argmin must pick the same codes
    loss = F.l1_loss(rec, x) + qloss
    loss.backward()
    t = {"x": x, "recon": rec, "indices": idx, "qloss": qloss.reshape(1), "loss": loss.reshape(1)}
    for n, v in W.items():
        t["weight." + n] = v
        t["grad." + n] = v.grad
    save_safetensors(os.path.join(OUT, "vqgan_tiny.safetensors"), t, {"config": json.dumps(CFG)})
    print("wrote vqgan_tiny.safetensors, codes used", len(set(idx.flatten().tolist())), "margin", margin)
