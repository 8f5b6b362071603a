// needs: core
// rynn bench gemm: fp32 matrix multiply throughput of core's GEMM (the one every matmul uses).
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <vector>

#include "apps/command.h"
#include "core/check.h"
#include "core/ops/matmul.h"
#include "core/rng.h"
#include "core/threading.h"

namespace {

int run(const std::vector<std::string>& argv) {
  rynn::app::Args a("bench gemm", argv, {"--n", "--threads", "--repeats"});
  long n = a.get_int("--n", 1024), threads = a.get_int("--threads", 2), reps = a.get_int("--repeats", 0);
  if (n < 1 || n > 16384) rynn::throw_error("rynn bench gemm: --n must be in [1, 16384], got ", n);
  if (threads < 1) rynn::throw_error("rynn bench gemm: --threads must be >= 1");
  rynn::set_num_threads((int)threads);
  rynn::Rng rng(0);
  std::vector<float> A(n * n), B(n * n), C(n * n);
  for (auto& v : A) v = (float)rng.uniform(-1, 1);
  for (auto& v : B) v = (float)rng.uniform(-1, 1);
  const double flops = 2.0 * n * n * n;
  if (reps <= 0) reps = std::max<long>(3, std::min<long>(50, (long)(2e10 / flops)));  // about a second of work
  rynn::gemm(false, false, n, n, n, 1.0f, A.data(), n, B.data(), n, 0.0f, C.data(), n);  // warm-up
  std::vector<double> secs;
  for (long r = 0; r < reps; ++r) {
    auto t0 = std::chrono::steady_clock::now();
    rynn::gemm(false, false, n, n, n, 1.0f, A.data(), n, B.data(), n, 0.0f, C.data(), n);
    secs.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  }
  std::sort(secs.begin(), secs.end());
  double med = secs[secs.size() / 2];
  nlohmann::json j{{"n", n}, {"threads", threads}, {"gflops", flops / med / 1e9}, {"repeats", reps},
                   {"best_gflops", flops / secs.front() / 1e9}};
  std::printf("%s\n", j.dump().c_str());
  return 0;
}

RYNN_COMMAND("bench gemm", "fp32 GEMM throughput (GFLOP/s) of rynn's matrix multiply",
             "usage: rynn bench gemm [--n 1024] [--threads 2] [--repeats R]\n"
             "Multiplies two random n x n fp32 matrices R times (default: about one second of work) and prints\n"
             "{\"n\":N,\"threads\":T,\"gflops\":median,\"best_gflops\":best,\"repeats\":R}.\n"
             "Compare with bench/openblas_gemm (same flags and output) in the same run.",
             run);

}  // namespace
