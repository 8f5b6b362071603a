#pragma once
// The small Action Transformer (and action-world model) the head tests train in seconds: d_model 12, d_head 16,
// 1 layer, chunk 2 x 3 per-step queries, no dropout.
#include "nn/action_head.h"
#include "nn/action_world_model.h"

namespace rynn::nn::test {

inline ActionHeadConfig small_head(int64_t state_dim = 0, bool text = false) {
  ActionHeadConfig c;
  c.d_model = 12;
  c.d_head = 16;
  c.layers = 1;
  c.heads = 2;
  c.ffn = 32;
  c.dropout = 0.0f;
  c.chunk = 2;
  c.action_dim = 3;
  c.query_per_scalar = false;
  c.mlp_hidden = 32;
  c.state_dim = state_dim;
  c.text = text;
  return c;
}

// A decoder of `layers` x d_model over 64 ids with that head; text ids are [10, 20).
inline ActionWorldModelConfig small_model(int64_t d_model, int64_t layers, bool text) {
  ActionWorldModelConfig c;
  c.decoder.vocab = 64;
  c.decoder.d_model = d_model;
  c.decoder.layers = layers;
  c.decoder.heads = 2;
  c.decoder.ffn = 2 * d_model;
  c.head = small_head(0, text);
  c.head.d_model = d_model;
  c.text_id_lo = 10;
  c.text_id_hi = 20;
  return c;
}

}  // namespace rynn::nn::test
