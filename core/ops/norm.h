#pragma once
// Normalisations. An undefined weight (or bias) means no affine term.
#include "core/tensor.h"

namespace rynn {

// x (..., D) * rsqrt(mean(x^2, -1) + eps) * weight (D).
Tensor rms_norm(const Tensor& x, const Tensor& weight, float eps = 1e-5f);
// Normalise over the last dim of x; weight and bias (optional) have the shape of x's trailing dims
// (D) or, as Chameleon's per-head QK-norm, (H, D) for x (..., H, D).
Tensor layer_norm(const Tensor& x, const Tensor& weight, const Tensor& bias, float eps = 1e-5f);
// x (N, C, H, W) in `groups` groups; weight, bias (C).
Tensor group_norm(const Tensor& x, int64_t groups, const Tensor& weight, const Tensor& bias, float eps = 1e-6f);

}  // namespace rynn
