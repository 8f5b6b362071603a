#!/usr/bin/env python3
# Writes tests/fixtures/core/{adamw_mlp,dtypes}.safetensors with Debian's PyTorch (run with /usr/bin/python3).
#  adamw_mlp: a 2-layer MLP, its inputs, and the loss before each of 10 AdamW steps plus the final weights.
#  dtypes:    the same values stored as F32, F16 and BF16 (and I64), to check widening on load.
import json, os, struct
import torch

OUT = os.path.join(os.path.dirname(__file__), "..", "fixtures", "core")


def save(path, tensors, dtypes=None):
    """Minimal safetensors writer (the `safetensors` module is not in Debian 12)."""
    dtypes = dtypes or {}
    names = {torch.float32: "F32", torch.float16: "F16", torch.bfloat16: "BF16", torch.int64: "I64"}
    header, blobs, off = {}, [], 0
    for name in sorted(tensors):
        t = tensors[name].contiguous()
        raw = t.view(torch.int16).numpy().tobytes() if t.dtype in (torch.float16, torch.bfloat16) else t.numpy().tobytes()
        header[name] = {"dtype": names[t.dtype], "shape": list(t.shape), "data_offsets": [off, off + len(raw)]}
        blobs.append(raw)
        off += len(raw)
    h = json.dumps(header).encode()
    h += b" " * ((8 - len(h) % 8) % 8)
    with open(path, "wb") as f:
        f.write(struct.pack("<Q", len(h)))
        f.write(h)
        for b in blobs:
            f.write(b)


def adamw_mlp():
    torch.manual_seed(0)
    x = torch.randn(16, 4)
    y = torch.randn(16, 3)
    l1 = torch.nn.Linear(4, 8)
    l2 = torch.nn.Linear(8, 3)
    init = {"l1.weight": l1.weight.detach().clone(), "l1.bias": l1.bias.detach().clone(),
            "l2.weight": l2.weight.detach().clone(), "l2.bias": l2.bias.detach().clone()}
    # Weights decay, biases do not: two parameter groups, as rynn's trainer builds them.
    opt = torch.optim.AdamW([{"params": [l1.weight, l2.weight], "weight_decay": 0.1},
                             {"params": [l1.bias, l2.bias], "weight_decay": 0.0}],
                            lr=1e-2, betas=(0.9, 0.95), eps=1e-8)
    losses = []
    for _ in range(10):
        opt.zero_grad()
        loss = torch.nn.functional.mse_loss(l2(torch.nn.functional.silu(l1(x))), y)
        losses.append(loss.item())
        loss.backward()
        opt.step()
    out = {"x": x, "y": y, "losses": torch.tensor(losses, dtype=torch.float32)}
    for k, v in init.items():
        out["init." + k] = v
    for k, v in {"l1.weight": l1.weight, "l1.bias": l1.bias, "l2.weight": l2.weight, "l2.bias": l2.bias}.items():
        out["final." + k] = v.detach().clone()
    save(os.path.join(OUT, "adamw_mlp.safetensors"), out)


def dtypes():
    v = torch.tensor([0.0, 1.0, -2.5, 3.140625, 65504.0, 6.1e-5, 1e-7, -0.333], dtype=torch.float32)
    save(os.path.join(OUT, "dtypes.safetensors"),
         {"f32": v, "f16": v.half(), "bf16": v.bfloat16(), "i64": torch.tensor([[1, -2], [3, 1 << 40]]),
          "f16_as_f32": v.half().float(), "bf16_as_f32": v.bfloat16().float()})


if __name__ == "__main__":
    os.makedirs(OUT, exist_ok=True)
    adamw_mlp()
    dtypes()
    print("wrote", OUT)
