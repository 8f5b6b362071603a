// rynn's row exp (core/ops/row_math.h: exp_shift) beside Eigen 3.4's vectorised exp, which it replaced on
// 2026-12-24, on softmax-like rows of the small tier's sequence length (352), single-threaded, timed by thread
// CPU time (CLOCK_THREAD_CPUTIME_ID) so the figures hold on a busy machine; best of 15. Also prints how many of
// 2^20 results differ in their bits between the two, and a hash of rynn's results, which is the same on every
// machine (AVX-512, AVX2 or SSE build): 168cb03c921ea18d. One JSON object.
// Usage: build/bench/exp_row

#include <Eigen/Core>
#include <algorithm>
#include <bit>
#include <cstdint>
#include <cstdio>
#include <vector>

#include "bench/cpu_time.h"
#include "core/ops/row_math.h"
#include "core/rng.h"

namespace {
// Eigen's exp as the row kernel used it: fixed 16-float chunks (n here is a multiple of 16).
void eigen_exp_shift(const float* x, float shift, float* y, int64_t n) {
  using Chunk = Eigen::Array<float, 16, 1>;
  for (int64_t j = 0; j < n; j += 16) {
    Chunk c = (Eigen::Map<const Chunk, Eigen::Unaligned>(x + j) - shift).exp().eval();
    std::copy(c.data(), c.data() + 16, y + j);
  }
}

template <class F>
double best_ns_per_elem(F&& f, int64_t elems) {
  double best = 1e30;
  for (int r = 0; r < 15; ++r) {
    double t0 = thread_cpu_s();
    f();
    best = std::min(best, thread_cpu_s() - t0);
  }
  return best * 1e9 / (double)elems;
}
}  // namespace

int main() {
  const int64_t n = 352, rows = 2979;  // 2979 * 352 = 1048608 >= 2^20
  rynn::Rng rng(7);
  std::vector<float> x(n * rows), y(x.size()), z(x.size());
  for (auto& v : x) v = (float)rng.uniform(-30, 0);
  auto run_rynn = [&] {
    for (int64_t r = 0; r < rows; ++r) rynn::exp_shift(x.data() + r * n, 0.0f, 1.0f, y.data() + r * n, n);
  };
  auto run_eigen = [&] {
    for (int64_t r = 0; r < rows; ++r) eigen_exp_shift(x.data() + r * n, 0.0f, z.data() + r * n, n);
  };
  double rynn_ns = best_ns_per_elem(run_rynn, n * rows), eigen_ns = best_ns_per_elem(run_eigen, n * rows);
  const int64_t m = 1 << 20;
  int64_t differ = 0;
  uint64_t h = 1469598103934665603ull;  // FNV-1a over the bits of the first 2^20 results
  for (int64_t i = 0; i < m; ++i) {
    uint32_t a = std::bit_cast<uint32_t>(y[i]), b = std::bit_cast<uint32_t>(z[i]);
    differ += a != b;
    h = (h ^ a) * 1099511628211ull;
  }
  std::printf("{\"row\":%lld,\"rynn_ns_per_elem\":%.3f,\"eigen_ns_per_elem\":%.3f,\"rynn_over_eigen\":%.3f,"
              "\"bits_differ\":%lld,\"of\":%lld,\"rynn_hash\":\"%016llx\"}\n",
              (long long)n, rynn_ns, eigen_ns, rynn_ns / eigen_ns, (long long)differ, (long long)m,
              (unsigned long long)h);
  return 0;
}
