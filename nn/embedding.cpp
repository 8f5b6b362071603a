#include "nn/embedding.h"

#include "core/ops/shape_ops.h"
#include "nn/init.h"

namespace rynn::nn {

Embedding::Embedding(int64_t num, int64_t dim, Rng& rng, float init_std) {
  weight = register_parameter("weight", init_normal({num, dim}, rng, init_std));
}

Tensor Embedding::forward(const Tensor& ids) const { return embedding(weight, ids); }

}  // namespace rynn::nn
