#!/usr/bin/env python3
"""Fixtures for tests/nn: a tiny Chameleon decoder under the action mask (logits, loss, every gradient), the
Action Transformer head (output and every gradient), and an HF-named tiny Chameleon checkpoint (bf16, two shards +
index.json, config.json, ids.txt) with the NLL torch computes for it.
Run: /usr/bin/python3 tests/reference/nn_make_fixtures.py   (writes tests/fixtures/nn/)"""
import json, os, sys

import torch
import torch.nn as nn
import torch.nn.functional as F

sys.path.insert(0, os.path.dirname(__file__))
from nn_common import chameleon_forward, chameleon_weights, save_safetensors

OUT = os.path.join(os.path.dirname(__file__), "..", "fixtures", "nn")
os.makedirs(OUT, exist_ok=True)


def rule_mask(pos, blk):
    # i attends j iff pos_j <= pos_i and not (blk_i >= 0 and blk_j >= 0 and blk_i != blk_j)
    pi, pj = pos[:, :, None], pos[:, None, :]
    bi, bj = blk[:, :, None], blk[:, None, :]
    return (pj <= pi) & ~((bi >= 0) & (bj >= 0) & (bi != bj))


def decoder_fixture():
    gen = torch.Generator().manual_seed(1)
    cfg = dict(vocab=40, d=16, layers=2, heads=2, ffn=24)
    W = chameleon_weights(cfg, gen, std=0.3)
    for v in W.values():
        v.requires_grad_(True)
    B, T = 2, 14
    ids = torch.randint(0, 40, (B, T), generator=gen)
    pos = torch.arange(T).repeat(B, 1)
    # sample 0: prefix 6 then 2 blocks of 4; sample 1: prefix 10 then 1 block of 4
    blk = torch.full((B, T), -1, dtype=torch.int64)
    blk[0, 6:10], blk[0, 10:14], blk[1, 10:14] = 0, 1, 0
    mask = rule_mask(pos, blk)
    logits, hid = chameleon_forward(W, cfg, ids, mask, pos)
    tgt = ids[:, 1:].reshape(-1)
    loss = F.cross_entropy(logits[:, :-1].reshape(-1, 40), tgt)
    loss.backward()
    t = {"ids": ids, "mask": mask.to(torch.uint8), "positions": pos, "logits": logits, "hidden": hid,
         "loss": loss.reshape(1)}
    for n, v in W.items():
        t["weight." + n] = v
        t["grad." + n] = v.grad
    save_safetensors(os.path.join(OUT, "decoder_action_mask.safetensors"), t, {"config": json.dumps(cfg)})


def action_head_fixture(per_scalar):
    gen = torch.Generator().manual_seed(2 + per_scalar)
    dm, dh, heads, ffn, K, D, mh, nb = 16, 12, 2, 20, 3, 2, 10, 1
    Q = K * D if per_scalar else K
    B, T = 2, 7
    plen = [5, 3]
    torch.manual_seed(3)
    in_proj = nn.Linear(dm, dh)
    queries = nn.Parameter(0.5 * torch.randn(Q, dh, generator=gen))
    layers = nn.ModuleList(nn.TransformerEncoderLayer(dh, heads, ffn, dropout=0.0, batch_first=True) for _ in range(2))
    out_dim = 1 if per_scalar else D
    mlp = nn.ModuleDict(dict(norm1=nn.LayerNorm(dh), fc1=nn.Linear(dh, mh), bnorm=nn.LayerNorm(mh),
                             bfc=nn.Linear(mh, mh), norm2=nn.LayerNorm(mh), fc2=nn.Linear(mh, out_dim)))
    with torch.no_grad():  # non-trivial affine params
        for m in list(mlp.values()) + [l.norm1 for l in layers] + [l.norm2 for l in layers]:
            if isinstance(m, nn.LayerNorm):
                m.weight.add_(0.1 * torch.randn(m.weight.shape, generator=gen))
                m.bias.add_(0.1 * torch.randn(m.bias.shape, generator=gen))
    hidden = torch.randn(B, T, dm, generator=gen, requires_grad=True)
    pmax = max(plen)
    ctx = in_proj(hidden[:, :pmax])
    x = torch.cat([ctx, queries.expand(B, Q, dh)], 1)
    pad = torch.zeros(B, pmax + Q, dtype=torch.bool)
    for b, p in enumerate(plen):
        pad[b, p:pmax] = True
    for l in layers:
        l.train()
        x = l(x, src_key_padding_mask=pad)
    h = x[:, pmax:]
    h = F.relu(mlp["fc1"](mlp["norm1"](h)))
    h = h + F.relu(mlp["bfc"](mlp["bnorm"](h)))
    y = mlp["fc2"](mlp["norm2"](h)).reshape(B, K, D)
    R = torch.randn(B, K, D, generator=gen)
    (y * R).sum().backward()
    P = {"in_proj.weight": in_proj.weight, "in_proj.bias": in_proj.bias, "queries": queries}
    for i, l in enumerate(layers):
        p = f"layers.{i}."
        wq, wk, wv = l.self_attn.in_proj_weight.chunk(3, 0)
        bq, bk, bv = l.self_attn.in_proj_bias.chunk(3, 0)
        gq, gk, gv = l.self_attn.in_proj_weight.grad.chunk(3, 0)
        hq, hk, hv = l.self_attn.in_proj_bias.grad.chunk(3, 0)
        for n, w, b, gw, gb in (("q", wq, bq, gq, hq), ("k", wk, bk, gk, hk), ("v", wv, bv, gv, hv)):
            P[p + f"self_attn.{n}_proj.weight"] = (w, gw)
            P[p + f"self_attn.{n}_proj.bias"] = (b, gb)
        P[p + "self_attn.o_proj.weight"] = l.self_attn.out_proj.weight
        P[p + "self_attn.o_proj.bias"] = l.self_attn.out_proj.bias
        for n in ("linear1", "linear2", "norm1", "norm2"):
            P[p + n + ".weight"] = getattr(l, n).weight
            P[p + n + ".bias"] = getattr(l, n).bias
    names = dict(norm1="out.norm1", fc1="out.fc1", bnorm="out.blocks.0.norm", bfc="out.blocks.0.fc",
                 norm2="out.norm2", fc2="out.fc2")
    for k, n in names.items():
        P[n + ".weight"] = mlp[k].weight
        P[n + ".bias"] = mlp[k].bias
    t = {"hidden": hidden, "out": y, "R": R, "grad_hidden": hidden.grad, "prefix_len": torch.tensor(plen)}
    for n, v in P.items():
        w, g = v if isinstance(v, tuple) else (v, v.grad)
        t["weight." + n] = w
        t["grad." + n] = g
    cfg = dict(d_model=dm, d_head=dh, heads=heads, ffn=ffn, chunk=K, action_dim=D, mlp_hidden=mh, mlp_blocks=nb,
               query_per_scalar=bool(per_scalar))
    save_safetensors(os.path.join(OUT, f"action_head_{'scalar' if per_scalar else 'step'}.safetensors"), t,
                     {"config": json.dumps(cfg)})


def score_fixture():
    gen = torch.Generator().manual_seed(4)
    cfg = dict(vocab=64, d=32, layers=2, heads=4, ffn=48)
    W = chameleon_weights(cfg, gen, std=0.15)
    W = {k: v.to(torch.bfloat16) for k, v in W.items()}  # hub checkpoints are bf16
    d = os.path.join(OUT, "tiny_chameleon")
    os.makedirs(d, exist_ok=True)
    names = sorted(W)
    shards = {"model-00001-of-00002.safetensors": names[: len(names) // 2],
              "model-00002-of-00002.safetensors": names[len(names) // 2:]}
    wm = {}
    for fn, ns in shards.items():
        extra = {"model.vqmodel.quantize.embedding.weight": torch.randn(8, 4, generator=gen)} if "00002" in fn else {}
        save_safetensors(os.path.join(d, fn), {**{n: W[n] for n in ns}, **extra}, {"format": "pt"})
        for n in list(ns) + list(extra):
            wm[n] = fn
    json.dump({"metadata": {"total_size": 0}, "weight_map": wm}, open(os.path.join(d, "model.safetensors.index.json"), "w"), indent=1)
    hf = {"architectures": ["ChameleonForConditionalGeneration"], "model_type": "chameleon", "hidden_size": 32,
          "intermediate_size": 48, "num_attention_heads": 4, "num_hidden_layers": 2, "num_key_value_heads": 4,
          "vocab_size": 64, "rms_norm_eps": 1e-5, "rope_theta": 10000.0, "max_position_embeddings": 4096,
          "tie_word_embeddings": False, "swin_norm": False, "torch_dtype": "bfloat16"}
    json.dump(hf, open(os.path.join(d, "config.json"), "w"), indent=1)
    Wf = {k: v.to(torch.float32) for k, v in W.items()}
    seqs = [torch.randint(0, 64, (n,), generator=gen) for n in (17, 5, 30)]
    total, count = 0.0, 0
    with torch.no_grad():
        for s in seqs:
            T = len(s)
            mask = torch.ones(1, T, T, dtype=torch.bool).tril()
            logits, _ = chameleon_forward(Wf, dict(cfg), s[None], mask, torch.arange(T)[None])
            nll = F.cross_entropy(logits[0, :-1].double(), s[1:], reduction="sum")
            total += nll.item()
            count += T - 1
    with open(os.path.join(d, "ids.txt"), "w") as f:
        for s in seqs:
            f.write(" ".join(str(int(v)) for v in s) + "\n")
    json.dump({"nll": total / count, "tokens": count}, open(os.path.join(d, "expected.json"), "w"))


if __name__ == "__main__":
    decoder_fixture()
    action_head_fixture(1)
    action_head_fixture(0)
    score_fixture()
    print("wrote", os.path.abspath(OUT))
