#pragma once
// GroupNorm module over (N, C, H, W); weight 1, bias 0. `groups` is reduced to the largest divisor of C not above it
// (so narrow test tiers work with the default 32).
#include "nn/module.h"

namespace rynn::nn {

class GroupNorm : public Module {
 public:
  GroupNorm(int64_t groups, int64_t channels, float eps = 1e-6f);
  Tensor forward(const Tensor& x) const;
  int64_t groups;
  float eps;
  Tensor weight, bias;
};

}  // namespace rynn::nn
