#include "nn/decoder.h"

#include <string>

#include "core/check.h"
#include "core/ops/dropout.h"
#include "core/ops/elementwise.h"
#include "core/ops/shape_ops.h"
#include "nn/attention_mask.h"

namespace rynn::nn {

int64_t DecoderConfig::num_parameters() const {
  int64_t hdim = heads * hd();
  int64_t attn = 4 * d_model * hdim + (qk_norm ? 4 * hdim : 0);
  int64_t mlp = 3 * d_model * ffn;
  int64_t layer = attn + mlp + 2 * d_model;
  return vocab * d_model * 2 + layers * layer + d_model + 2 * image_pos.max_grid * d_model;
}

DecoderLayer::DecoderLayer(const DecoderConfig& c, Rng& rng)
    : dropout(c.dropout),
      input_layernorm(c.d_model, c.rms_eps),
      self_attn(c, rng),
      post_attention_layernorm(c.d_model, c.rms_eps),
      mlp(c.d_model, c.ffn, rng, c.init_std) {
  register_module("self_attn", self_attn);
  register_module("mlp", mlp);
  register_module("input_layernorm", input_layernorm);
  register_module("post_attention_layernorm", post_attention_layernorm);
}

Tensor DecoderLayer::forward(const Tensor& x, const Tensor& positions, const Tensor& mask, KVCache::Layer* cache,
                             Rng* drop_rng) const {
  const bool drop = drop_rng && training() && dropout > 0.0f;
  auto branch = [&](const Tensor& y) { return drop ? rynn::dropout(y, dropout, true, *drop_rng) : y; };
  Tensor h = add(x, branch(self_attn.forward(input_layernorm.forward(x), positions, mask, cache)));
  return add(h, branch(mlp.forward(post_attention_layernorm.forward(h))));
}

DecoderBody::DecoderBody(const DecoderConfig& c, Rng& rng) : embed_tokens(c.vocab, c.d_model, rng, c.init_std), norm(c.d_model, c.rms_eps) {
  register_module("embed_tokens", embed_tokens);
  if (c.image_pos.enabled()) {
    // Its own stream, seeded from a copy of rng: every other weight starts as in a model without it.
    Rng ahead = rng;
    Rng own(ahead.next_u64() ^ 0x1a6e'9051'7105ull);
    image_pos = std::make_unique<ImagePosition>(c.image_pos, c.d_model, own, c.init_std);
    register_module("image_pos", *image_pos);
  }
  for (int64_t i = 0; i < c.layers; ++i) {
    layers.push_back(std::make_unique<DecoderLayer>(c, rng));
    register_module("layers." + std::to_string(i), *layers.back());
  }
  register_module("norm", norm);
}

Decoder::Decoder(const DecoderConfig& c, Rng& rng)
    : cfg_(c), model(c, rng), lm_head(c.d_model, c.vocab, false, rng, c.init_std) {
  RYNN_CHECK(c.heads > 0 && c.hd() % 2 == 0) << "decoder: head_dim must be even for RoPE, got " << c.hd();
  RYNN_CHECK(c.dropout >= 0.0f && c.dropout <= 1.0f) << "decoder: dropout " << c.dropout << " must be in [0, 1]";
  register_module("model", model);
  register_module("lm_head", lm_head);
}

DecoderOutput Decoder::run(const Tensor& ids, const Tensor& mask, const Tensor& positions, KVCache* cache,
                           std::vector<ImageScan>& scan, bool want_logits, Rng* drop_rng) const {
  Tensor x = model.embed_tokens.forward(ids);  // (B, T, d)
  if (model.image_pos) x = add(x, model.image_pos->forward(ids, scan));
  for (size_t i = 0; i < model.layers.size(); ++i)
    x = model.layers[i]->forward(x, positions, mask, cache ? &cache->layers[i] : nullptr, drop_rng);
  DecoderOutput out;
  out.hidden = model.norm.forward(x);
  if (want_logits) out.logits = lm_head.forward(out.hidden);
  return out;
}

DecoderOutput Decoder::forward(const Tensor& ids, const Tensor& mask, const Tensor& positions, bool logits,
                               Rng* drop_rng) const {
  RYNN_CHECK(ids.dim() == 2 && ids.dtype() == DType::I64) << "decoder: ids must be I64 (B, T), got "
                                                          << to_string(ids.shape());
  int64_t B = ids.size(0), T = ids.size(1);
  RYNN_CHECK(mask.dtype() == DType::U8 && mask.shape() == (Shape{B, T, T}))
      << "decoder: mask must be u8 (B, T, T) = " << to_string({B, T, T}) << ", got " << to_string(mask.shape());
  Tensor pos = positions.defined() ? positions : default_positions(B, T);
  if (pos.dim() == 1) pos = contiguous(expand(reshape(pos, {1, T}), {B, T}));
  std::vector<ImageScan> scan;  // a full sequence starts outside any image block
  return run(ids, mask, pos, nullptr, scan, logits, drop_rng);
}

DecoderOutput Decoder::forward_cached(const Tensor& ids, const Tensor& positions, const Tensor& blocks,
                                      KVCache& cache) const {
  RYNN_CHECK(ids.dim() == 2 && positions.shape() == ids.shape() && blocks.shape() == ids.shape())
      << "decoder: forward_cached ids " << to_string(ids.shape()) << ", positions " << to_string(positions.shape())
      << ", blocks " << to_string(blocks.shape());
  if (cache.layers.empty()) cache.layers.resize(model.layers.size());
  Tensor kpos = cache.length() ? concat({cache.positions, positions}, 1) : positions.contiguous();
  Tensor kblk = cache.length() ? concat({cache.blocks, blocks}, 1) : blocks.contiguous();
  Tensor mask = rule_mask(positions, blocks, kpos, kblk);
  DecoderOutput out = run(ids, mask, positions.contiguous(), &cache, cache.image_scan, true, nullptr);
  cache.positions = kpos;
  cache.blocks = kblk;
  return out;
}

}  // namespace rynn::nn
