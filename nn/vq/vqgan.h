#pragma once
// VQ-GAN: encoder -> quant_conv (1x1, z_channels -> code_dim) -> quantize -> post_quant_conv (1x1) -> decoder.
// Parameter names as Chameleon's VQ model: encoder.*, quant_conv.*, quantize.embedding.weight, post_quant_conv.*,
// decoder.*.
#include "nn/vq/coders.h"
#include "nn/vq/quantizer.h"

namespace rynn::nn::vq {

struct VqGanOutput {
  Tensor recon;    // (N, 3, R, R)
  Tensor indices;  // I64 (N, g, g)
  QuantizerOutput q;
};

class VqGan : public Module {
 public:
  VqGan(const VqGanConfig& cfg, Rng& rng);
  VqGanOutput forward(const Tensor& x, Rng& rng);  // x (N, 3, R, R) in [-1, 1]
  Tensor encode(const Tensor& x, Rng& rng);        // -> I64 (N, g, g)
  Tensor decode(const Tensor& indices, Rng& rng) const;  // I64 (N, g, g) -> (N, 3, R, R)
  const VqGanConfig& config() const { return cfg_; }

 private:
  VqGanConfig cfg_;

 public:
  Encoder encoder;
  Conv2d quant_conv;
  VectorQuantizer quantize;
  Conv2d post_quant_conv;
  Decoder decoder;
};

}  // namespace rynn::nn::vq
