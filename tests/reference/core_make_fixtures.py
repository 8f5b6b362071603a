#!/usr/bin/python3
"""Writes the PyTorch reference fixtures for the core ops: tests/fixtures/core/*.safetensors.

Run with Debian's torch:  /usr/bin/python3 tests/reference/core_make_fixtures.py
Read by tests/core/reference_test.cpp. Inputs are drawn in float32 and every reference value is computed in
float64 from those exact inputs, then stored as float32 (so the fixture holds the true answer to f32 rounding).

  core_decoder_block.safetensors  a Chameleon-style pre-norm decoder block (RMSNorm, q/k/v/o without bias,
                                  per-head LayerNorm QK-norm with weight and bias before rotate-half RoPE,
                                  attention with a per-sample boolean mask, SwiGLU MLP): inputs, weights,
                                  output, and d sum(out * R) / d (input and every parameter)
  core_cross_entropy.safetensors  cross-entropy with ignore_index and class weights (loss, d logits), and the
                                  same plus a z-loss term
  core_conv_stack.safetensors     conv(stride 2, pad (0,1,0,1)) -> GroupNorm -> SiLU -> conv(pad 1): output and
                                  all gradients of sum(out * R)
"""
import json
import os
import struct

import torch
import torch.nn.functional as F

OUT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "fixtures", "core")
DT = {torch.float32: "F32", torch.int64: "I64", torch.uint8: "U8"}


def save_safetensors(path, tensors):
    """Minimal safetensors writer: 8-byte LE header length, JSON header, raw little-endian data."""
    header, blobs, off = {}, [], 0
    for name in sorted(tensors):
        t = tensors[name].detach().contiguous().cpu()
        if t.dtype == torch.float64:
            t = t.float()
        if t.dtype == torch.bool:
            t = t.to(torch.uint8)
        data = t.numpy().tobytes()
        header[name] = {"dtype": DT[t.dtype], "shape": list(t.shape), "data_offsets": [off, off + len(data)]}
        blobs.append(data)
        off += len(data)
    header["__metadata__"] = {"generator": "tests/reference/core_make_fixtures.py", "torch": torch.__version__}
    h = json.dumps(header, separators=(",", ":")).encode()
    h += b" " * ((8 - len(h) % 8) % 8)
    with open(path, "wb") as f:
        f.write(struct.pack("<Q", len(h)))
        f.write(h)
        for b in blobs:
            f.write(b)
    print(f"{path}: {8 + len(h) + off} bytes, {len(tensors)} tensors")


def leaf(*shape, scale=1.0):
    """N(0, scale^2) drawn in float32, promoted to float64 (C++ gets exactly these inputs), requiring a gradient."""
    return (torch.randn(*shape) * scale).float().double().requires_grad_()


def uniform_leaf(*shape, lo, hi):
    return torch.empty(*shape).uniform_(lo, hi).float().double().requires_grad_()


# ---------------------------------------------------------------- decoder block
def rms_norm(x, w, eps=1e-5):
    return x * torch.rsqrt(x.pow(2).mean(-1, keepdim=True) + eps) * w


def layer_norm_last(x, w, b, eps=1e-5):
    """Chameleon QK-norm: normalise over head_dim, affine of shape (H, Dh)."""
    mu = x.mean(-1, keepdim=True)
    var = (x - mu).pow(2).mean(-1, keepdim=True)
    return (x - mu) / torch.sqrt(var + eps) * w + b


def rotate_half(x):
    h = x.shape[-1] // 2
    return torch.cat([-x[..., h:], x[..., :h]], dim=-1)


def rope(x, pos, theta=10000.0):
    """x (B, H, T, Dh); angles in double as the C++ kernel computes them."""
    dh = x.shape[-1]
    inv_freq = 1.0 / (theta ** (torch.arange(0, dh, 2, dtype=torch.float64) / dh))
    ang = pos.double()[:, None] * inv_freq[None, :]
    emb = torch.cat([ang, ang], dim=-1)
    return x * emb.cos() + rotate_half(x) * emb.sin()


def decoder_block(x, p, mask, H):
    B, T, d = x.shape
    dh = d // H
    h = rms_norm(x, p["input_layernorm.weight"])
    q = (h @ p["self_attn.q_proj.weight"].T).view(B, T, H, dh)
    k = (h @ p["self_attn.k_proj.weight"].T).view(B, T, H, dh)
    v = (h @ p["self_attn.v_proj.weight"].T).view(B, T, H, dh)
    q = layer_norm_last(q, p["self_attn.q_norm.weight"], p["self_attn.q_norm.bias"])
    k = layer_norm_last(k, p["self_attn.k_norm.weight"], p["self_attn.k_norm.bias"])
    q, k, v = (t.transpose(1, 2) for t in (q, k, v))  # (B, H, T, dh)
    pos = torch.arange(T)
    q, k = rope(q, pos), rope(k, pos)
    s = (q @ k.transpose(-1, -2)) / dh**0.5
    s = s.masked_fill(~mask[:, None], float("-inf"))
    a = s.softmax(-1) @ v
    a = a.transpose(1, 2).reshape(B, T, d)
    x = x + a @ p["self_attn.o_proj.weight"].T
    h = rms_norm(x, p["post_attention_layernorm.weight"])
    m = F.silu(h @ p["mlp.gate_proj.weight"].T) * (h @ p["mlp.up_proj.weight"].T)
    return x + m @ p["mlp.down_proj.weight"].T


def make_decoder_block():
    B, T, d, H, ffn = 2, 12, 16, 2, 24
    dh = d // H
    x = leaf(B, T, d)
    p = {
        "input_layernorm.weight": uniform_leaf(d, lo=0.5, hi=1.5),
        "self_attn.q_proj.weight": leaf(d, d, scale=d**-0.5),
        "self_attn.k_proj.weight": leaf(d, d, scale=d**-0.5),
        "self_attn.v_proj.weight": leaf(d, d, scale=d**-0.5),
        "self_attn.o_proj.weight": leaf(d, d, scale=d**-0.5),
        "self_attn.q_norm.weight": uniform_leaf(H, dh, lo=0.5, hi=1.5),
        "self_attn.q_norm.bias": leaf(H, dh, scale=0.1),
        "self_attn.k_norm.weight": uniform_leaf(H, dh, lo=0.5, hi=1.5),
        "self_attn.k_norm.bias": leaf(H, dh, scale=0.1),
        "post_attention_layernorm.weight": uniform_leaf(d, lo=0.5, hi=1.5),
        "mlp.gate_proj.weight": leaf(ffn, d, scale=d**-0.5),
        "mlp.up_proj.weight": leaf(ffn, d, scale=d**-0.5),
        "mlp.down_proj.weight": leaf(d, ffn, scale=ffn**-0.5),
    }
    # Sample 0: causal. Sample 1: the action mask of Fig. 5b: causal, but the action block [8, 12) may not see
    # the earlier action block [4, 8) (it still sees the prefix [0, 4) and itself causally).
    causal = torch.tril(torch.ones(T, T, dtype=torch.bool))
    action = causal.clone()
    action[8:12, 4:8] = False
    mask = torch.stack([causal, action])
    out = decoder_block(x, p, mask, H)
    R = torch.empty_like(out).uniform_(-1, 1).float().double()
    (out * R).sum().backward()
    t = {"x": x, "mask": mask, "R": R, "out": out, "grad.x": x.grad}
    for name, w in p.items():
        t["param." + name] = w
        t["grad." + name] = w.grad
    save_safetensors(os.path.join(OUT, "core_decoder_block.safetensors"), t)


# ---------------------------------------------------------------- cross-entropy
def make_cross_entropy():
    N, C = 9, 11
    logits = leaf(N, C, scale=2.0)
    targets = torch.randint(0, C, (N,))
    targets[[2, 6]] = -100
    weights = torch.empty(C).uniform_(0.2, 2.0).float().double()
    loss = F.cross_entropy(logits, targets, weight=weights, ignore_index=-100)
    loss.backward()
    g = logits.grad.clone()
    logits.grad = None
    # z-loss: coef * mean over counted rows of logsumexp^2, added to the weighted mean.
    zc = 0.05
    counted = targets != -100
    lse = torch.logsumexp(logits, dim=-1)
    loss_z = F.cross_entropy(logits, targets, weight=weights, ignore_index=-100) + zc * lse[counted].pow(2).mean()
    loss_z.backward()
    t = {"logits": logits, "targets": targets, "weights": weights, "loss": loss.reshape(1), "grad.logits": g,
         "z_coef": torch.tensor([zc]), "loss_z": loss_z.reshape(1), "grad_z.logits": logits.grad}
    save_safetensors(os.path.join(OUT, "core_cross_entropy.safetensors"), t)


# ---------------------------------------------------------------- conv stack
def make_conv_stack():
    N, C, Hh, W = 2, 4, 9, 8
    x = leaf(N, C, Hh, W)
    p = {
        "conv1.weight": leaf(8, C, 3, 3, scale=(C * 9) ** -0.5),
        "conv1.bias": leaf(8, scale=0.1),
        "norm.weight": uniform_leaf(8, lo=0.5, hi=1.5),
        "norm.bias": leaf(8, scale=0.1),
        "conv2.weight": leaf(6, 8, 3, 3, scale=(8 * 9) ** -0.5),
        "conv2.bias": leaf(6, scale=0.1),
    }
    h = F.conv2d(F.pad(x, (0, 1, 0, 1)), p["conv1.weight"], p["conv1.bias"], stride=2)  # pad (l, r, t, b)
    h = F.group_norm(h, 4, p["norm.weight"], p["norm.bias"], eps=1e-6)
    h = F.silu(h)
    out = F.conv2d(h, p["conv2.weight"], p["conv2.bias"], padding=1)
    R = torch.empty_like(out).uniform_(-1, 1).float().double()
    (out * R).sum().backward()
    t = {"x": x, "R": R, "out": out, "grad.x": x.grad}
    for name, w in p.items():
        t["param." + name] = w
        t["grad." + name] = w.grad
    save_safetensors(os.path.join(OUT, "core_conv_stack.safetensors"), t)


if __name__ == "__main__":
    torch.manual_seed(20261213)
    os.makedirs(OUT, exist_ok=True)
    make_decoder_block()
    make_cross_entropy()
    make_conv_stack()
