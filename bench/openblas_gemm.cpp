// The reference for `rynn bench gemm`: same matrices, same repeats and median, through OpenBLAS.
// usage: openblas_gemm [--n 1024] [--threads 2] [--repeats R]   (threads via openblas_set_num_threads)
#include <cblas.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <nlohmann/json.hpp>
#include <random>
#include <vector>

extern "C" void openblas_set_num_threads(int);

int main(int argc, char** argv) {
  long n = 1024, threads = 2, reps = 0;
  for (int i = 1; i + 1 < argc; i += 2) {
    if (!std::strcmp(argv[i], "--n")) n = std::atol(argv[i + 1]);
    else if (!std::strcmp(argv[i], "--threads")) threads = std::atol(argv[i + 1]);
    else if (!std::strcmp(argv[i], "--repeats")) reps = std::atol(argv[i + 1]);
    else { std::fprintf(stderr, "openblas_gemm: unknown option %s\n", argv[i]); return 2; }
  }
  openblas_set_num_threads((int)threads);
  std::mt19937 g(0);
  std::uniform_real_distribution<float> u(-1, 1);
  std::vector<float> A(n * n), B(n * n), C(n * n);
  for (auto& v : A) v = u(g);
  for (auto& v : B) v = u(g);
  const double flops = 2.0 * n * n * n;
  if (reps <= 0) reps = std::max<long>(3, std::min<long>(50, (long)(2e10 / flops)));
  cblas_sgemm(CblasRowMajor, CblasNoTrans, CblasNoTrans, n, n, n, 1.0f, A.data(), n, B.data(), n, 0.0f, C.data(), n);
  std::vector<double> secs;
  for (long r = 0; r < reps; ++r) {
    auto t0 = std::chrono::steady_clock::now();
    cblas_sgemm(CblasRowMajor, CblasNoTrans, CblasNoTrans, n, n, n, 1.0f, A.data(), n, B.data(), n, 0.0f, C.data(), n);
    secs.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  }
  std::sort(secs.begin(), secs.end());
  nlohmann::json j{{"n", n}, {"threads", threads}, {"gflops", flops / secs[secs.size() / 2] / 1e9},
                   {"repeats", reps}, {"best_gflops", flops / secs.front() / 1e9}, {"library", "openblas"}};
  std::printf("%s\n", j.dump().c_str());
  return 0;
}
