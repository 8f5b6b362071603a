#pragma once
// Inverted dropout: zero with probability p, scale the rest by 1/(1-p). Identity when !training or p == 0.
#include "core/rng.h"
#include "core/tensor.h"

namespace rynn {
Tensor dropout(const Tensor& x, float p, bool training, Rng& rng);
}  // namespace rynn
