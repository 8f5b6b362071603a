#pragma once
// Elementwise functions of one tensor.
#include "core/tensor.h"

namespace rynn {

Tensor exp(const Tensor& x);
Tensor log(const Tensor& x);
Tensor sqrt(const Tensor& x);
Tensor rsqrt(const Tensor& x);
Tensor abs(const Tensor& x);  // gradient sign(x), 0 at 0
Tensor tanh(const Tensor& x);
Tensor sigmoid(const Tensor& x);
Tensor relu(const Tensor& x);
Tensor silu(const Tensor& x);                      // x * sigmoid(x)
Tensor gelu(const Tensor& x, bool tanh_approx = false);  // exact (erf) by default, as torch

}  // namespace rynn
