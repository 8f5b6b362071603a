#pragma once
// Parameter initialisers, drawn from rynn::Rng so that a seed gives the same model on every machine.
#include "core/rng.h"
#include "core/tensor.h"

namespace rynn::nn {
Tensor init_normal(const Shape& shape, Rng& rng, float std);
Tensor init_uniform(const Shape& shape, Rng& rng, float bound);  // U(-bound, bound)
}  // namespace rynn::nn
