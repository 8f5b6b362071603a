#pragma once
// Matrix products (rynn's GEMM, core/ops/gemm.h). Transposed views (from transpose()) are read in place, without copies.
#include "core/ops/gemm.h"
#include "core/tensor.h"

namespace rynn {

// a (..., M, K) . b (..., K, N) -> (..., M, N). Batch dims must be equal, or b is 2-D (shared by every batch).
Tensor matmul(const Tensor& a, const Tensor& b);
// x (..., in) . w^T with w (out, in) as Linear layers store it; bias (out) optional.
Tensor linear(const Tensor& x, const Tensor& w, const Tensor& bias = Tensor());

}  // namespace rynn
