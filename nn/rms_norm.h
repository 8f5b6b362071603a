#pragma once
// RMSNorm over the last dim: x * rsqrt(mean(x^2) + eps) * weight; weight starts at 1.
#include "nn/module.h"

namespace rynn::nn {

class RMSNorm : public Module {
 public:
  explicit RMSNorm(int64_t dim, float eps = 1e-5f);
  Tensor forward(const Tensor& x) const;  // x (..., dim)
  float eps;
  Tensor weight;  // (dim)
};

}  // namespace rynn::nn
