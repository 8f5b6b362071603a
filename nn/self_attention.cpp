#include "nn/self_attention.h"

#include "core/ops/attention.h"
#include "core/ops/rope.h"
#include "core/ops/shape_ops.h"

namespace rynn::nn {

SelfAttention::SelfAttention(const DecoderConfig& c, Rng& rng)
    : heads(c.heads),
      head_dim(c.hd()),
      rope_theta(c.rope_theta),
      qk_norm(c.qk_norm),
      q_proj(c.d_model, c.heads * c.hd(), false, rng, c.init_std),
      k_proj(c.d_model, c.heads * c.hd(), false, rng, c.init_std),
      v_proj(c.d_model, c.heads * c.hd(), false, rng, c.init_std),
      o_proj(c.heads * c.hd(), c.d_model, false, rng, c.init_std),
      q_norm({c.heads, c.hd()}, c.qk_norm_eps),
      k_norm({c.heads, c.hd()}, c.qk_norm_eps) {
  register_module("q_proj", q_proj);
  register_module("k_proj", k_proj);
  register_module("v_proj", v_proj);
  register_module("o_proj", o_proj);
  if (qk_norm) {
    register_module("q_norm", q_norm);
    register_module("k_norm", k_norm);
  }
}

Tensor SelfAttention::forward(const Tensor& x, const Tensor& positions, const Tensor& mask,
                              KVCache::Layer* cache) const {
  int64_t B = x.size(0), T = x.size(1);
  // (B, T, H*Dh) -> (B, T, H, Dh): QK-norm over Dh with per-head affine, then (B, H, T, Dh) for RoPE/attention.
  // (A fused q/k/v GEMM on concatenated weights measured no faster here and held more memory.)
  Tensor q = reshape(q_proj.forward(x), {B, T, heads, head_dim});
  Tensor k = reshape(k_proj.forward(x), {B, T, heads, head_dim});
  Tensor v = reshape(v_proj.forward(x), {B, T, heads, head_dim});
  if (qk_norm) {
    q = q_norm.forward(q);
    k = k_norm.forward(k);
  }
  q = rope(permute(q, {0, 2, 1, 3}), positions, rope_theta);
  k = rope(permute(k, {0, 2, 1, 3}), positions, rope_theta);
  v = permute(v, {0, 2, 1, 3});
  if (cache) {
    if (cache->k.defined()) {
      k = concat({cache->k, k}, 2);
      v = concat({cache->v, contiguous(v)}, 2);
    } else {
      v = contiguous(v);
    }
    cache->k = k.detach();
    cache->v = v.detach();
  }
  Tensor a = attention(q, k, v, mask);  // (B, H, T, Dh)
  return o_proj.forward(reshape(permute(a, {0, 2, 1, 3}), {B, T, heads * head_dim}));
}

}  // namespace rynn::nn
