#pragma once
// LayerNorm over the last dim with an affine of shape `affine_shape`: (D) as torch, or (H, D) for Chameleon's
// per-head QK-norm (x (..., H, D) is normalised over D, then scaled and shifted per head). Weight 1, bias 0.
#include "nn/module.h"

namespace rynn::nn {

class LayerNorm : public Module {
 public:
  explicit LayerNorm(Shape affine_shape, float eps = 1e-5f, bool bias = true);
  Tensor forward(const Tensor& x) const;
  float eps;
  Tensor weight, bias;
};

}  // namespace rynn::nn
