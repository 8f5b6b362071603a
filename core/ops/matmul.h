#pragma once
// Matrix products (Eigen GEMM). Transposed views (from transpose()) are read in place, without copies.
#include "core/tensor.h"

namespace rynn {

// a (..., M, K) . b (..., K, N) -> (..., M, N). Batch dims must be equal, or b is 2-D (shared by every batch).
Tensor matmul(const Tensor& a, const Tensor& b);
// x (..., in) . w^T with w (out, in) as Linear layers store it; bias (out) optional.
Tensor linear(const Tensor& x, const Tensor& w, const Tensor& bias = Tensor());

// Raw GEMM on f32 buffers: C (M,N, row-major, ldc) = alpha * op(A) op(B) + beta * C.
// A is (M,K) when !trans_a (row-major, lda) else stored (K,M); likewise B.
void gemm(bool trans_a, bool trans_b, int64_t M, int64_t N, int64_t K, float alpha, const float* A, int64_t lda,
          const float* B, int64_t ldb, float beta, float* C, int64_t ldc);

}  // namespace rynn
