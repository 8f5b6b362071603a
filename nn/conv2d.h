#pragma once
// Conv2d module, NCHW: weight (O, C, k, k), bias (O); torch's default init U(-1/sqrt(C k k), +).
#include "core/ops/conv.h"
#include "core/rng.h"
#include "nn/module.h"

namespace rynn::nn {

class Conv2d : public Module {
 public:
  Conv2d(int64_t in, int64_t out, int64_t k, Rng& rng, Conv2dOptions opt = {}, bool bias = true);
  // Padding `same`: k / 2 on every side, stride 1.
  static Conv2dOptions same(int64_t k) { return Conv2dOptions::same(k / 2); }
  Tensor forward(const Tensor& x) const;  // (N, C, H, W) -> (N, O, H', W')
  Conv2dOptions opt;
  Tensor weight, bias;
};

}  // namespace rynn::nn
