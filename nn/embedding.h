#pragma once
// Embedding table: ids I64 (...) -> (..., dim).
#include "core/rng.h"
#include "nn/module.h"

namespace rynn::nn {

class Embedding : public Module {
 public:
  Embedding(int64_t num, int64_t dim, Rng& rng, float init_std = 1.0f);  // N(0, init_std), torch default 1
  Tensor forward(const Tensor& ids) const;
  Tensor weight;  // (num, dim)
};

}  // namespace rynn::nn
