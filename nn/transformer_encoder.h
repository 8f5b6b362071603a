#pragma once
// Bidirectional transformer encoder layer as torch.nn.TransformerEncoderLayer (post-norm by default, ReLU FFN):
//   x = norm1(x + drop(attn(x)));  x = norm2(x + drop(linear2(drop(relu(linear1(x))))))
// norm_first: x += drop(attn(norm1(x))); x += drop(ffn(norm2(x))). Attention has biases; the key-padding mask
// is a full (B, S, S) u8 mask. Dropout acts on the attention output and in the FFN (not on the probabilities).
#include "core/rng.h"
#include "nn/layer_norm.h"
#include "nn/linear.h"

namespace rynn::nn {

class MultiHeadAttention : public Module {
 public:
  MultiHeadAttention(int64_t d, int64_t heads, Rng& rng);
  Tensor forward(const Tensor& x, const Tensor& mask) const;  // x (B, S, d), mask u8 (B, S, S) -> (B, S, d)
  int64_t heads;
  Linear q_proj, k_proj, v_proj, o_proj;
};

class EncoderLayer : public Module {
 public:
  EncoderLayer(int64_t d, int64_t heads, int64_t ffn, float dropout, bool norm_first, Rng& rng);
  Tensor forward(const Tensor& x, const Tensor& mask, Rng& drop_rng) const;
  float dropout;
  bool norm_first;
  MultiHeadAttention self_attn;
  Linear linear1, linear2;
  LayerNorm norm1, norm2;
};

}  // namespace rynn::nn
