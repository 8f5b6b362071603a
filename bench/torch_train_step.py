#!/usr/bin/env python3
"""The model of `rynn bench train-step` in PyTorch: same flags, same JSON output.

Run with Debian's torch, with OpenBLAS free to use its AVX-512 kernels:
  env -u OPENBLAS_CORETYPE -u OPENBLAS_L2_SIZE /usr/bin/python3 bench/torch_train_step.py --threads 2
"""
import argparse, json, math, resource, sys, time

import torch
import torch.nn as nn
import torch.nn.functional as F


class Block(nn.Module):
    def __init__(s, d, h, ffn):
        super().__init__()
        s.h, s.dh = h, d // h
        s.q, s.k, s.v, s.o = (nn.Linear(d, d, bias=False) for _ in range(4))
        s.qn_w, s.qn_b = nn.Parameter(torch.ones(h, s.dh)), nn.Parameter(torch.zeros(h, s.dh))
        s.kn_w, s.kn_b = nn.Parameter(torch.ones(h, s.dh)), nn.Parameter(torch.zeros(h, s.dh))
        s.gate, s.up = nn.Linear(d, ffn, bias=False), nn.Linear(d, ffn, bias=False)
        s.down = nn.Linear(ffn, d, bias=False)
        s.n1, s.n2 = nn.Parameter(torch.ones(d)), nn.Parameter(torch.ones(d))

    def forward(s, x, cos, sin, mask):
        B, T, d = x.shape
        h = rms(x, s.n1)
        q = s.q(h).view(B, T, s.h, s.dh)
        k = s.k(h).view(B, T, s.h, s.dh)
        v = s.v(h).view(B, T, s.h, s.dh).transpose(1, 2)
        q = F.layer_norm(q, (s.dh,), eps=1e-5) * s.qn_w + s.qn_b
        k = F.layer_norm(k, (s.dh,), eps=1e-5) * s.kn_w + s.kn_b
        q, k = rope(q.transpose(1, 2), cos, sin), rope(k.transpose(1, 2), cos, sin)
        att = (q @ k.transpose(-1, -2)) * (1.0 / math.sqrt(s.dh))
        a = att.masked_fill(~mask, float("-inf")).softmax(-1) @ v
        x = x + s.o(a.transpose(1, 2).reshape(B, T, d))
        h = rms(x, s.n2)
        return x + s.down(F.silu(s.gate(h)) * s.up(h))


def rms(x, w, eps=1e-5):
    return x * torch.rsqrt(x.pow(2).mean(-1, keepdim=True) + eps) * w


def rope(x, cos, sin):
    h = x.shape[-1] // 2
    rot = torch.cat([-x[..., h:], x[..., :h]], -1)
    return x * cos + rot * sin


class Model(nn.Module):
    def __init__(s, a):
        super().__init__()
        s.emb = nn.Embedding(a.vocab, a.d)
        s.layers = nn.ModuleList(Block(a.d, a.heads, a.ffn) for _ in range(a.layers))
        s.norm = nn.Parameter(torch.ones(a.d))
        s.head = nn.Linear(a.d, a.vocab, bias=False)
        for p in s.parameters():
            if p.dim() == 2:
                nn.init.normal_(p, std=0.02)

    def forward(s, ids, cos, sin, mask):
        x = s.emb(ids)
        for l in s.layers:
            x = l(x, cos, sin, mask)
        return s.head(rms(x, s.norm))


def cpu_ms():
    r = resource.getrusage(resource.RUSAGE_SELF)
    return (r.ru_utime + r.ru_stime) * 1000


def median(v):
    v, n = sorted(v), len(v)
    return v[n // 2] if n % 2 else 0.5 * (v[n // 2 - 1] + v[n // 2])


def main():
    p = argparse.ArgumentParser()
    for k, v in dict(d=256, layers=6, heads=8, ffn=688, vocab=4096, seq=352, batch=8, threads=0, steps=5,
                     warmup=1, seed=0).items():
        p.add_argument("--" + k, type=int, default=v)
    a = p.parse_args()
    if a.threads > 0:
        torch.set_num_threads(a.threads)
    torch.manual_seed(a.seed)
    m = Model(a)
    opt = torch.optim.AdamW(m.parameters(), lr=1e-4, betas=(0.9, 0.95), weight_decay=0.1)
    B, T, dh = a.batch, a.seq, a.d // a.heads
    ids = torch.randint(0, a.vocab, (B, T + 1))
    inp, tgt = ids[:, :T], ids[:, 1:].reshape(-1)
    inv = 1.0 / (10000.0 ** (torch.arange(0, dh, 2).float() / dh))
    ang = torch.arange(T).float()[:, None] * inv[None, :]
    ang = torch.cat([ang, ang], -1)
    cos, sin = ang.cos(), ang.sin()
    mask = torch.ones(T, T, dtype=torch.bool).tril()
    times, cpu, first = [], [], None
    for s in range(a.warmup + a.steps):
        t0, c0 = time.perf_counter(), cpu_ms()
        opt.zero_grad(set_to_none=True)
        loss = F.cross_entropy(m(inp, cos, sin, mask).reshape(B * T, a.vocab), tgt)
        loss.backward()
        opt.step()
        dt = (time.perf_counter() - t0) * 1000
        first = loss.item() if first is None else first
        if s >= a.warmup:
            times.append(dt)
            cpu.append(cpu_ms() - c0)
        print(f"step {s}: {dt:.1f} ms, loss {loss.item():.4f}", file=sys.stderr)
    med = median(times)
    print(json.dumps(dict(step_ms_median=med, tokens_per_s=B * T / (med / 1000),
                          cpu_ms_median=median(cpu), peak_rss_mb=resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024,
                          params=sum(p.numel() for p in m.parameters()), loss_first=first, loss_last=loss.item(),
                          threads=torch.get_num_threads())))


if __name__ == "__main__":
    main()
