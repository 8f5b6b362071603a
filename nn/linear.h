#pragma once
// Linear: y = x W^T (+ b), W (out, in) as torch stores it.
#include "core/rng.h"
#include "nn/module.h"

namespace rynn::nn {

class Linear : public Module {
 public:
  // init_std > 0: W ~ N(0, init_std) (HF transformers); init_std == 0: torch's default U(-1/sqrt(in), 1/sqrt(in)).
  // The bias starts at 0 for the normal init and U(-1/sqrt(in), 1/sqrt(in)) otherwise.
  Linear(int64_t in, int64_t out, bool bias, Rng& rng, float init_std = 0.0f);
  Tensor forward(const Tensor& x) const;  // x (..., in) -> (..., out)
  int64_t in_features, out_features;
  Tensor weight, bias;  // (out, in), (out) or undefined
};

}  // namespace rynn::nn
