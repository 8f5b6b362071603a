#include "nn/layer_norm.h"

#include "core/ops/norm.h"

namespace rynn::nn {

LayerNorm::LayerNorm(Shape affine_shape, float eps_, bool has_bias) : eps(eps_) {
  weight = register_parameter("weight", Tensor::ones(affine_shape));
  if (has_bias) bias = register_parameter("bias", Tensor::zeros(affine_shape));
}

Tensor LayerNorm::forward(const Tensor& x) const { return layer_norm(x, weight, bias, eps); }

}  // namespace rynn::nn
