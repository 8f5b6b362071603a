"""Shared helpers for the nn fixture scripts: a safetensors writer and the torch mirror of nn/ modules."""
import json, math, struct

import numpy as np
import torch
import torch.nn.functional as F

DT = {torch.float32: "F32", torch.int64: "I64", torch.uint8: "U8", torch.bfloat16: "BF16", torch.float16: "F16"}


def save_safetensors(path, tensors, metadata=None):
    header, blobs, off = {}, [], 0
    for name in sorted(tensors):
        t = tensors[name].detach().contiguous().cpu()
        if t.dtype == torch.bfloat16:
            raw = t.view(torch.int16).numpy().tobytes()
        elif t.dtype == torch.bool:
            t = t.to(torch.uint8)
            raw = t.numpy().tobytes()
        else:
            raw = t.numpy().tobytes()
        header[name] = {"dtype": DT[t.dtype], "shape": list(t.shape), "data_offsets": [off, off + len(raw)]}
        blobs.append(raw)
        off += len(raw)
    if metadata:
        header["__metadata__"] = metadata
    h = json.dumps(header).encode()
    h += b" " * ((8 - len(h) % 8) % 8)
    with open(path, "wb") as f:
        f.write(struct.pack("<Q", len(h)))
        f.write(h)
        for b in blobs:
            f.write(b)


def rms(x, w, eps=1e-5):
    return x * torch.rsqrt(x.pow(2).mean(-1, keepdim=True) + eps) * w


def rope(x, pos, theta=10000.0):
    # x (B, H, T, Dh), pos (B, T); rotate half (HF Chameleon/Llama)
    dh = x.shape[-1]
    inv = 1.0 / (theta ** (torch.arange(0, dh, 2, dtype=torch.float64) / dh))
    ang = pos.to(torch.float64)[..., None] * inv  # (B, T, Dh/2)
    ang = torch.cat([ang, ang], -1)[:, None].to(torch.float32)
    h = dh // 2
    rot = torch.cat([-x[..., h:], x[..., :h]], -1)
    return x * ang.cos() + rot * ang.sin()


def masked_attention(q, k, v, mask):
    # mask (B, Tq, Tk) bool; a fully masked row gives 0
    s = (q @ k.transpose(-1, -2)) / math.sqrt(q.shape[-1])
    s = s.masked_fill(~mask[:, None], float("-inf"))
    p = torch.softmax(s, -1).nan_to_num(0.0)
    return p @ v


def chameleon_forward(W, cfg, ids, mask, pos):
    """HF Chameleon decoder (pre-norm, QK LayerNorm with per-head affine, rotate-half RoPE, SwiGLU).
    W: dict of HF-named tensors. Returns (logits, hidden after model.norm)."""
    H = cfg["heads"]
    x = W["model.embed_tokens.weight"][ids]
    B, T, d = x.shape
    dh = d // H
    eps = cfg.get("eps", 1e-5)
    for i in range(cfg["layers"]):
        p = f"model.layers.{i}."
        h = rms(x, W[p + "input_layernorm.weight"], eps)
        q = (h @ W[p + "self_attn.q_proj.weight"].T).view(B, T, H, dh)
        k = (h @ W[p + "self_attn.k_proj.weight"].T).view(B, T, H, dh)
        v = (h @ W[p + "self_attn.v_proj.weight"].T).view(B, T, H, dh).transpose(1, 2)
        q = F.layer_norm(q, (dh,), eps=eps) * W[p + "self_attn.q_norm.weight"] + W[p + "self_attn.q_norm.bias"]
        k = F.layer_norm(k, (dh,), eps=eps) * W[p + "self_attn.k_norm.weight"] + W[p + "self_attn.k_norm.bias"]
        q, k = rope(q.transpose(1, 2), pos, cfg.get("theta", 10000.0)), rope(k.transpose(1, 2), pos, cfg.get("theta", 10000.0))
        a = masked_attention(q, k, v, mask).transpose(1, 2).reshape(B, T, d)
        x = x + a @ W[p + "self_attn.o_proj.weight"].T
        h = rms(x, W[p + "post_attention_layernorm.weight"], eps)
        g = h @ W[p + "mlp.gate_proj.weight"].T
        u = h @ W[p + "mlp.up_proj.weight"].T
        x = x + (F.silu(g) * u) @ W[p + "mlp.down_proj.weight"].T
    hid = rms(x, W["model.norm.weight"], eps)
    return hid @ W["lm_head.weight"].T, hid


def chameleon_weights(cfg, gen, std=0.2):
    d, f, V, H, L = cfg["d"], cfg["ffn"], cfg["vocab"], cfg["heads"], cfg["layers"]
    dh = d // H
    W = {"model.embed_tokens.weight": torch.randn(V, d, generator=gen),
         "model.norm.weight": 1 + 0.1 * torch.randn(d, generator=gen),
         "lm_head.weight": std * torch.randn(V, d, generator=gen)}
    for i in range(L):
        p = f"model.layers.{i}."
        for n in "qkvo":
            W[p + f"self_attn.{n}_proj.weight"] = std * torch.randn(d, d, generator=gen)
        for n in "qk":
            W[p + f"self_attn.{n}_norm.weight"] = 1 + 0.1 * torch.randn(H, dh, generator=gen)
            W[p + f"self_attn.{n}_norm.bias"] = 0.1 * torch.randn(H, dh, generator=gen)
        W[p + "mlp.gate_proj.weight"] = std * torch.randn(f, d, generator=gen)
        W[p + "mlp.up_proj.weight"] = std * torch.randn(f, d, generator=gen)
        W[p + "mlp.down_proj.weight"] = std * torch.randn(d, f, generator=gen)
        W[p + "input_layernorm.weight"] = 1 + 0.1 * torch.randn(d, generator=gen)
        W[p + "post_attention_layernorm.weight"] = 1 + 0.1 * torch.randn(d, generator=gen)
    return W
