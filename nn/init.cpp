#include "nn/init.h"

namespace rynn::nn {
Tensor init_normal(const Shape& shape, Rng& rng, float std) { return Tensor::randn(shape, rng, std); }
Tensor init_uniform(const Shape& shape, Rng& rng, float bound) { return Tensor::uniform(shape, rng, -bound, bound); }
}  // namespace rynn::nn
