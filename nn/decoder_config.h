#pragma once
// Chameleon-style decoder dimensions (HF ChameleonConfig names in comments). Defaults: Chameleon-7B.
#include <cstdint>

#include "nn/image_position.h"

namespace rynn::nn {

struct DecoderConfig {
  int64_t vocab = 65536;    // vocab_size
  int64_t d_model = 4096;   // hidden_size
  int64_t layers = 32;      // num_hidden_layers
  int64_t heads = 32;       // num_attention_heads (= num_key_value_heads)
  int64_t ffn = 11008;      // intermediate_size
  int64_t head_dim = 0;     // 0: d_model / heads
  float rms_eps = 1e-5f;    // rms_norm_eps
  float qk_norm_eps = 1e-5f;
  bool qk_norm = true;      // Chameleon's per-head LayerNorm on q and k
  float rope_theta = 10000.0f;
  float init_std = 0.02f;   // initializer_range
  float dropout = 0.0f;     // residual dropout on the attention and MLP outputs, training mode with a dropout Rng only
                            // (rynn's; HF Chameleon has none there)
  ImagePositionConfig image_pos;  // learned 2-D place of image codes (nn/image_position.h); off by default
  int64_t hd() const { return head_dim > 0 ? head_dim : d_model / heads; }
  // Parameter count without allocating (embedding + layers + norm + lm_head [+ image_pos]).
  int64_t num_parameters() const;
};

}  // namespace rynn::nn
