// rynn's GEMM against the plain triple loop: every transpose combination, odd sizes that leave partial
// micro-tiles and partial cache blocks, padded leading dimensions, alpha/beta, and 1 vs 2 threads.
#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <vector>

#include "core/ops/gemm.h"
#include "core/rng.h"
#include "core/threading.h"

using namespace rynn;

namespace {

struct Case {
  int64_t M, N, K;
  bool ta, tb;
  float alpha, beta;
  int pad;  // extra elements on every leading dimension
};

// Returns the largest |gemm - reference| over C, relative to alpha sqrt(K) (the size of the rounding error; a wrong result is off by O(1)).
double run_case(const Case& c, int threads, uint64_t seed) {
  Rng rng(seed);
  int64_t lda = (c.ta ? c.M : c.K) + c.pad, ldb = (c.tb ? c.K : c.N) + c.pad, ldc = c.N + c.pad;
  std::vector<float> A((c.ta ? c.K : c.M) * lda), B((c.tb ? c.N : c.K) * ldb), C(c.M * ldc);
  for (auto& v : A) v = (float)rng.uniform(-1, 1);
  for (auto& v : B) v = (float)rng.uniform(-1, 1);
  for (auto& v : C) v = (float)rng.uniform(-1, 1);
  std::vector<float> R = C;
  if (c.beta == 0.0f)  // beta == 0 must not read C: fill it with NaN, which would poison any read
    for (auto& v : C) v = std::numeric_limits<float>::quiet_NaN();
  if (threads > 0) set_num_threads(threads);  // 0: leave the thread count alone (inside a parallel region)
  gemm(c.ta, c.tb, c.M, c.N, c.K, c.alpha, A.data(), lda, B.data(), ldb, c.beta, C.data(), ldc);
  gemm_reference(c.ta, c.tb, c.M, c.N, c.K, c.alpha, A.data(), lda, B.data(), ldb, c.beta, R.data(), ldc);
  double worst = 0;
  for (int64_t i = 0; i < c.M; ++i)
    for (int64_t j = 0; j < c.N; ++j) {
      double d = std::fabs((double)C[i * ldc + j] - R[i * ldc + j]);
      if (!(d == d)) return 1e30;  // NaN
      worst = std::max(worst, d);
    }
  // The padding columns of C must be untouched.
  for (int64_t i = 0; i < c.M; ++i)
    for (int64_t j = c.N; j < ldc; ++j)
      if (c.beta != 0.0f && C[i * ldc + j] != R[i * ldc + j]) return 1e30;
  return worst / (std::fabs(c.alpha) * std::sqrt((double)std::max<int64_t>(c.K, 1)));
}

}  // namespace

TEST(Gemm, MatchesReferenceOnEveryLayoutAndEdge) {
  Rng rng(7);
  int n = 0;
  for (int trial = 0; trial < 160; ++trial) {
    Case c;
    c.M = 1 + (int64_t)(rng.uniform(0, 1) * 140);
    c.N = 1 + (int64_t)(rng.uniform(0, 1) * 140);
    c.K = 1 + (int64_t)(rng.uniform(0, 1) * 900);  // crosses the 768-deep block
    c.ta = trial % 2, c.tb = (trial / 2) % 2;
    c.alpha = trial % 3 == 0 ? 0.5f : 1.0f;
    c.beta = trial % 5 == 0 ? 1.5f : trial % 5 == 1 ? 1.0f : 0.0f;
    c.pad = trial % 4;
    double e = run_case(c, 1 + trial % 2, 100 + trial);
    EXPECT_LT(e, 2e-6) << "M=" << c.M << " N=" << c.N << " K=" << c.K << " ta=" << c.ta << " tb=" << c.tb
                       << " alpha=" << c.alpha << " beta=" << c.beta << " pad=" << c.pad;
    ++n;
  }
  EXPECT_EQ(n, 160);
}

TEST(Gemm, LargeBlocksAcrossEveryCacheLevelAndThreadSplit) {
  // Sizes beyond MC, NC and KC so each blocking loop runs more than once; both thread-grid orientations.
  for (Case c : {Case{130, 2100, 800, false, false, 1.0f, 0.0f, 0}, Case{1100, 70, 1600, true, true, 1.0f, 1.0f, 3},
                 Case{257, 1030, 769, false, true, 2.0f, 0.0f, 1}}) {
    EXPECT_LT(run_case(c, 2, 5), 2e-6) << c.M << "x" << c.N << "x" << c.K;
  }
}

TEST(Gemm, ZeroDepthScalesCAndEmptyShapesAreNoOps) {
  std::vector<float> C = {1, 2, 3, 4};
  gemm(false, false, 2, 2, 0, 1.0f, nullptr, 1, nullptr, 2, 0.5f, C.data(), 2);
  EXPECT_EQ(C, (std::vector<float>{0.5f, 1, 1.5f, 2}));
  gemm(false, false, 2, 2, 0, 1.0f, nullptr, 1, nullptr, 2, 0.0f, C.data(), 2);
  EXPECT_EQ(C, (std::vector<float>{0, 0, 0, 0}));
  gemm(false, false, 0, 2, 3, 1.0f, nullptr, 3, nullptr, 2, 0.0f, nullptr, 2);  // must not touch anything
}

TEST(Gemm, InsideAParallelRegionEachThreadGetsItsOwnCorrectProduct) {
  // Attention and batched matmul call gemm from OpenMP loops; each call must be independent and correct.
  set_num_threads(2);
  std::vector<double> err(8, 0);
#pragma omp parallel for num_threads(2)
  for (int i = 0; i < 8; ++i) {
    Case c{40 + i, 70 + 3 * i, 50 + 7 * i, i % 2 == 1, i % 3 == 0, 1.0f, 0.0f, 0};
    err[i] = run_case(c, 0, 900 + i);
  }
  for (int i = 0; i < 8; ++i) EXPECT_LT(err[i], 2e-6) << i;
}

#if defined(__AVX512F__) || (defined(__AVX2__) && defined(__FMA__))
// The vector kernels compute each element as gemm.h says: std::fma in k order within depth blocks of
// kGemmDepthBlock, then alpha * acc + beta * C fused. Equal to the bit, so an AVX2 build and an AVX-512 build
// (other tile shapes, other thread splits) give the same numbers; a kernel that summed in another order, cut the
// depth elsewhere or rounded alpha * acc + beta * C twice would differ in the last bits.
TEST(Gemm, EveryElementIsTheFusedSumInDepthOrder) {
  Rng rng(11);
  for (const Case& c : {Case{37, 45, 1700, false, false, 0.7f, 0.3f, 0}, Case{13, 50, 769, true, true, 1.0f, 0.0f, 3},
                        Case{70, 33, 500, false, true, -1.3f, 1.0f, 1}, Case{9, 130, 2000, true, false, 1.0f, 1.0f, 0}}) {
    const int64_t lda = (c.ta ? c.M : c.K) + c.pad, ldb = (c.tb ? c.K : c.N) + c.pad, ldc = c.N + c.pad;
    std::vector<float> A((c.ta ? c.K : c.M) * lda), B((c.tb ? c.N : c.K) * ldb), C(c.M * ldc);
    for (auto& v : A) v = (float)rng.uniform(-1, 1);
    for (auto& v : B) v = (float)rng.uniform(-1, 1);
    for (auto& v : C) v = (float)rng.uniform(-1, 1);
    std::vector<float> want = C;
    for (int64_t i = 0; i < c.M; ++i)
      for (int64_t j = 0; j < c.N; ++j) {
        float acc_c = want[i * ldc + j];
        for (int64_t p0 = 0; p0 < c.K; p0 += kGemmDepthBlock) {
          float acc = 0.0f;
          for (int64_t k = p0; k < std::min(c.K, p0 + kGemmDepthBlock); ++k)
            acc = std::fma(c.ta ? A[k * lda + i] : A[i * lda + k], c.tb ? B[j * ldb + k] : B[k * ldb + j], acc);
          const float r = c.alpha * acc, bet = p0 == 0 ? c.beta : 1.0f;
          acc_c = bet != 0.0f ? std::fma(bet, acc_c, r) : r;
        }
        want[i * ldc + j] = acc_c;
      }
    for (int threads : {1, 2}) {
      std::vector<float> got = C;
      set_num_threads(threads);
      gemm(c.ta, c.tb, c.M, c.N, c.K, c.alpha, A.data(), lda, B.data(), ldb, c.beta, got.data(), ldc);
      int64_t diff = 0;
      for (size_t e = 0; e < got.size(); ++e) diff += std::memcmp(&got[e], &want[e], sizeof(float)) != 0;
      EXPECT_EQ(diff, 0) << c.M << "x" << c.N << "x" << c.K << " threads " << threads;
    }
  }
}
#endif
