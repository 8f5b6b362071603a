#include "nn/group_norm.h"

#include "core/ops/norm.h"

namespace rynn::nn {

GroupNorm::GroupNorm(int64_t g, int64_t c, float eps_) : groups(g), eps(eps_) {
  if (groups > c) groups = c;
  while (c % groups) --groups;
  weight = register_parameter("weight", Tensor::ones({c}));
  bias = register_parameter("bias", Tensor::zeros({c}));
}

Tensor GroupNorm::forward(const Tensor& x) const { return group_norm(x, groups, weight, bias, eps); }

}  // namespace rynn::nn
