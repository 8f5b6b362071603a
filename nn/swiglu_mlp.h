#pragma once
// Chameleon MLP: down_proj(silu(gate_proj(x)) * up_proj(x)), no biases.
#include "core/rng.h"
#include "nn/decoder_config.h"
#include "nn/linear.h"

namespace rynn::nn {

class SwiGluMlp : public Module {
 public:
  SwiGluMlp(int64_t d_model, int64_t ffn, Rng& rng, float init_std);
  Tensor forward(const Tensor& x) const;  // (..., d) -> (..., d)
  Linear gate_proj, up_proj, down_proj;
};

}  // namespace rynn::nn
