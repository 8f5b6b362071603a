#include "nn/linear.h"

#include <cmath>

#include "core/ops/matmul.h"
#include "nn/init.h"

namespace rynn::nn {

Linear::Linear(int64_t in, int64_t out, bool has_bias, Rng& rng, float init_std) : in_features(in), out_features(out) {
  float bound = 1.0f / std::sqrt((float)in);
  weight = register_parameter("weight", init_std > 0 ? init_normal({out, in}, rng, init_std)
                                                     : init_uniform({out, in}, rng, bound));
  if (has_bias)
    bias = register_parameter("bias", init_std > 0 ? Tensor::zeros({out}) : init_uniform({out}, rng, bound));
}

Tensor Linear::forward(const Tensor& x) const { return linear(x, weight, bias); }

}  // namespace rynn::nn
