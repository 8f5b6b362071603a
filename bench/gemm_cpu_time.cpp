// rynn's GEMM beside OpenBLAS's cblas_sgemm, single-threaded, timed by thread CPU time
// (CLOCK_THREAD_CPUTIME_ID), so the figures hold on a machine other jobs are using. Best of 6 runs per size,
// then the four transpose combinations at n = 1024. Prints one JSON object per line.
// Usage: env -u OPENBLAS_CORETYPE -u OPENBLAS_L2_SIZE build/bench/gemm_cpu_time
#include <cblas.h>

#include <algorithm>
#include <cstdio>
#include <vector>

#include "bench/cpu_time.h"
#include "core/ops/gemm.h"
#include "core/rng.h"
#include "core/threading.h"

namespace {
double best_gflops(int n, bool ta, bool tb, bool openblas, const std::vector<float>& A, const std::vector<float>& B,
                   std::vector<float>& C, int reps) {
  double best = 1e30;
  for (int r = 0; r < reps; ++r) {
    double t0 = thread_cpu_s();
    if (openblas)
      cblas_sgemm(CblasRowMajor, ta ? CblasTrans : CblasNoTrans, tb ? CblasTrans : CblasNoTrans, n, n, n, 1.0f,
                  A.data(), n, B.data(), n, 0.0f, C.data(), n);
    else
      rynn::gemm(ta, tb, n, n, n, 1.0f, A.data(), n, B.data(), n, 0.0f, C.data(), n);
    best = std::min(best, thread_cpu_s() - t0);
  }
  return 2.0 * n * n * n / best / 1e9;
}
}  // namespace

int main() {
  rynn::set_num_threads(1);
  openblas_set_num_threads(1);
  rynn::Rng rng(1);
  auto run = [&](int n, bool ta, bool tb, int reps) {
    std::vector<float> A(n * n), B(n * n), C(n * n);
    for (auto& v : A) v = (float)rng.uniform(-1, 1);
    for (auto& v : B) v = (float)rng.uniform(-1, 1);
    double r = best_gflops(n, ta, tb, false, A, B, C, reps), o = best_gflops(n, ta, tb, true, A, B, C, reps);
    std::printf("{\"n\":%d,\"trans_a\":%d,\"trans_b\":%d,\"rynn_gflops\":%.1f,\"openblas_gflops\":%.1f,\"ratio\":%.3f}\n",
                n, ta, tb, r, o, r / o);
  };
  for (int n : {256, 512, 1024, 2048}) run(n, false, false, 6);
  for (int ta = 0; ta < 2; ++ta)
    for (int tb = 0; tb < 2; ++tb) run(1024, ta, tb, 4);
  return 0;
}
