#pragma once
// Chameleon self-attention: q/k/v/o projections without bias, per-head LayerNorm on q and k (affine (H, Dh))
// before RoPE (rotate half), fused masked attention.
#include "core/rng.h"
#include "nn/decoder_config.h"
#include "nn/kv_cache.h"
#include "nn/layer_norm.h"
#include "nn/linear.h"

namespace rynn::nn {

class SelfAttention : public Module {
 public:
  SelfAttention(const DecoderConfig& cfg, Rng& rng);
  // x (B, T, d), positions I64 (B, T), mask u8 (B, T, Tc + T). With a cache layer, this step's keys/values are
  // appended to it and the queries attend over the cached ones too. -> (B, T, d)
  Tensor forward(const Tensor& x, const Tensor& positions, const Tensor& mask, KVCache::Layer* cache = nullptr) const;

  int64_t heads, head_dim;
  float rope_theta;
  bool qk_norm;
  Linear q_proj, k_proj, v_proj, o_proj;
  LayerNorm q_norm, k_norm;
};

}  // namespace rynn::nn
