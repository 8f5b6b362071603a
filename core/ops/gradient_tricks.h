#pragma once
// Stop-gradient and straight-through helpers.
#include "core/tensor.h"

namespace rynn {
inline Tensor stop_gradient(const Tensor& x) { return x.detach(); }
// Forward value `hard`, gradient passed to `soft` unchanged (VQ straight-through estimator).
Tensor straight_through(const Tensor& soft, const Tensor& hard);
}  // namespace rynn
