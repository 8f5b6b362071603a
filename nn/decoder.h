#pragma once
// Chameleon-style decoder-only transformer with Hugging Face Chameleon parameter names, so an HF checkpoint
// loads as it is:
//   model.embed_tokens.weight (V, d)
//   model.layers.{i}.input_layernorm.weight (d)            pre-norm RMSNorm
//   model.layers.{i}.self_attn.{q,k,v,o}_proj.weight       (H*Dh, d) / (d, H*Dh)
//   model.layers.{i}.self_attn.{q,k}_norm.{weight,bias}    (H, Dh)
//   model.layers.{i}.post_attention_layernorm.weight (d)
//   model.layers.{i}.mlp.{gate,up,down}_proj.weight        (ffn, d) / (d, ffn)
//   model.norm.weight (d), lm_head.weight (V, d)
//   model.image_pos.{row,col}.weight (max_grid, d)        only with cfg.image_pos enabled (not in HF Chameleon)
// Block: x += o_proj(attn(input_layernorm(x))); x += mlp(post_attention_layernorm(x)).
// With cfg.dropout > 0, in training mode and given a dropout Rng, both residual branches go through dropout
// before the add (x += dropout(...)); otherwise the block is exactly the one above.
#include <memory>
#include <vector>

#include "core/rng.h"
#include "nn/decoder_config.h"
#include "nn/embedding.h"
#include "nn/kv_cache.h"
#include "nn/rms_norm.h"
#include "nn/self_attention.h"
#include "nn/swiglu_mlp.h"

namespace rynn::nn {

class DecoderLayer : public Module {
 public:
  DecoderLayer(const DecoderConfig& cfg, Rng& rng);
  Tensor forward(const Tensor& x, const Tensor& positions, const Tensor& mask, KVCache::Layer* cache,
                 Rng* drop_rng = nullptr) const;
  float dropout = 0.0f;
  RMSNorm input_layernorm;
  SelfAttention self_attn;
  RMSNorm post_attention_layernorm;
  SwiGluMlp mlp;
};

// "model.*": embedding, the layers and the final norm.
class DecoderBody : public Module {
 public:
  DecoderBody(const DecoderConfig& cfg, Rng& rng);
  Embedding embed_tokens;
  std::unique_ptr<ImagePosition> image_pos;  // null unless cfg.image_pos is enabled
  std::vector<std::unique_ptr<DecoderLayer>> layers;
  RMSNorm norm;
};

struct DecoderOutput {
  Tensor logits;  // (B, T, V)
  Tensor hidden;  // (B, T, d), after model.norm (what the Action Transformer head reads)
};

class Decoder : public Module {
 public:
  Decoder(const DecoderConfig& cfg, Rng& rng);
  // ids I64 (B, T); mask u8 (B, T, T) (1 = may attend); positions I64 (B, T) or (T), undefined = 0..T-1.
  // logits = false skips the LM head (hidden only). drop_rng: draws the residual dropout masks (cfg.dropout > 0,
  // training mode); null: no dropout.
  DecoderOutput forward(const Tensor& ids, const Tensor& mask, const Tensor& positions = Tensor(),
                        bool logits = true, Rng* drop_rng = nullptr) const;
  // One decoding step over new tokens ids (B, S) at positions (B, S) with block ids (B, S) (-1 = not an action
  // token): the mask is built by the rule of nn/attention_mask.h against the cached tokens and the new ones,
  // then the new keys/values are appended to `cache`. Returns the logits/hidden of the S new tokens.
  DecoderOutput forward_cached(const Tensor& ids, const Tensor& positions, const Tensor& blocks, KVCache& cache) const;

  const DecoderConfig& config() const { return cfg_; }

 private:
  // scan: the image-position count of each batch row (nn/image_position.h), continued and updated.
  DecoderOutput run(const Tensor& ids, const Tensor& mask, const Tensor& positions, KVCache* cache,
                    std::vector<ImageScan>& scan, bool logits, Rng* drop_rng) const;
  DecoderConfig cfg_;

 public:
  DecoderBody model;
  Linear lm_head;
};

}  // namespace rynn::nn
