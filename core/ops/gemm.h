#pragma once
// rynn's own fp32 GEMM: packed panels, a register-blocked micro-kernel (AVX-512 or AVX2 + FMA where the build
// targets it, plain C++ otherwise), cache blocking, and threads that each own a block of C (no locks, no barriers
// inside). Every matmul, linear, conv and attention tile goes through it.
// With AVX-512 or AVX2 + FMA every element of C is the same sum, to the bit, on either instruction set and at any
// thread count: per depth block of kGemmDepthBlock (from k = 0), acc = fma(a_k, b_k, acc) in k order from 0, then
// C = alpha * acc + beta * C as one fused multiply-add (beta 1 after the first block; beta 0 never reads C).
#include <cstdint>

namespace rynn {

constexpr int64_t kGemmDepthBlock = 768;  // KC: sets where the k sums are cut, so it is part of the arithmetic

// C (M,N), row-major with leading dim ldc:  C = alpha * op(A) op(B) + beta * C.
// op(A) is (M,K): A is stored row-major (M,K) with leading dim lda when !trans_a, else stored (K,M).
// op(B) is (K,N): B is stored row-major (K,N) with leading dim ldb when !trans_b, else stored (N,K).
// beta == 0 never reads C (it may hold garbage). Uses num_threads() threads unless called inside a parallel
// region, where it runs on the calling thread only.
void gemm(bool trans_a, bool trans_b, int64_t M, int64_t N, int64_t K, float alpha, const float* A, int64_t lda,
          const float* B, int64_t ldb, float beta, float* C, int64_t ldc);

// The same product computed by the plain triple loop (double accumulation): the oracle for tests.
void gemm_reference(bool trans_a, bool trans_b, int64_t M, int64_t N, int64_t K, float alpha, const float* A,
                    int64_t lda, const float* B, int64_t ldb, float beta, float* C, int64_t ldc);

}  // namespace rynn
