#include "nn/conv2d.h"

#include <cmath>

#include "nn/init.h"

namespace rynn::nn {

Conv2d::Conv2d(int64_t in, int64_t out, int64_t k, Rng& rng, Conv2dOptions o, bool has_bias) : opt(o) {
  float bound = 1.0f / std::sqrt((float)(in * k * k));
  weight = register_parameter("weight", init_uniform({out, in, k, k}, rng, bound));
  if (has_bias) bias = register_parameter("bias", init_uniform({out}, rng, bound));
}

Tensor Conv2d::forward(const Tensor& x) const { return conv2d(x, weight, bias, opt); }

}  // namespace rynn::nn
