#include "core/ops/row_math.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>

namespace rynn {

namespace {
constexpr int kLanes = 16;

// y[k] = exp(x[k] - shift) * scale for one 16-float chunk. exp(u): u = m ln2 + r with m = floor(u log2(e) + 1/2),
// exp(r) by a degree-5 polynomial in r, times 2^m built in the exponent bits (0 for m = -127, so exp(-inf) = 0).
// These are the steps and the (Cephes) constants of Eigen 3.4's AVX-512 pexp, each multiply-add a std::fma, so the
// result is one function of u on every machine and the AVX-512 numbers of before are kept (tests/core/
// row_math_test.cpp): Eigen's AVX2 pexp is another polynomial, which gave 36% of the exps a different last bit or
// two on an AVX2 build and made a run on a Zen 3 part from the same run on a Zen 5. The file is built with
// -ffp-contract=off, so nothing but these fmas is fused, and -fno-trapping-math, so GCC vectorises the floor
// (core/CMakeLists.txt). Eigen's final max(result, u) is left out: exp(u) > u wherever u is not NaN.
inline void exp_chunk(const float* x, float shift, float scale, float* y) {
  constexpr float kHi = 88.3762626647950f, kLo = -88.3762626647949f;
  constexpr float kLog2e = 1.44269504088896341f, kNegLn2 = -0.6931471805599453f;
  constexpr float kP0 = 1.9875691500E-4f, kP1 = 1.3981999507E-3f, kP2 = 8.3334519073E-3f;
  constexpr float kP3 = 4.1665795894E-2f, kP4 = 1.6666665459E-1f, kP5 = 5.0000001201E-1f;
#pragma omp simd
  for (int k = 0; k < kLanes; ++k) {
    float u = x[k] - shift;
    float v = kHi < u ? kHi : u;  // clamp; NaN stays NaN
    v = v < kLo ? kLo : v;
    float m = std::floor(std::fma(v, kLog2e, 0.5f));
    float r = std::fma(m, kNegLn2, v);
    float r2 = r * r, r3 = r2 * r;
    float a = std::fma(kP0, r, kP1), b = std::fma(kP3, r, kP4), c = r + 1.0f;
    a = std::fma(a, r, kP2);
    b = std::fma(b, r, kP5);
    a = std::fma(a, r3, b);
    float p = std::fma(a, r2, c);
    // 2^m: m + 127 is a whole number in [0, 255], so m + 127 + 2^23 holds it in its low mantissa bits, and the
    // shift moves them into the exponent field (and everything above out). No float-to-int conversion, so a NaN
    // input (whose m is NaN) is no undefined behaviour: whatever its bits shift to, p is NaN and so is y.
    float pow2 = std::bit_cast<float>(std::bit_cast<uint32_t>(m + 127.0f + 8388608.0f) << 23);
    y[k] = p * pow2 * scale;
  }
}
}  // namespace

void exp_shift(const float* x, float shift, float scale, float* y, int64_t n) {
  int64_t j = 0;
  for (; j + kLanes <= n; j += kLanes) exp_chunk(x + j, shift, scale, y + j);
  if (j < n) {  // the tail goes through the same chunk, padded
    float in[kLanes], out[kLanes];
    int64_t r = n - j;
    for (int k = 0; k < kLanes; ++k) in[k] = k < r ? x[j + k] : shift;
    exp_chunk(in, shift, scale, out);
    std::copy(out, out + r, y + j);
  }
}

double sum_f64(const float* x, int64_t n) {
  double lane[kLanes] = {};
  int64_t j = 0;
  for (; j + kLanes <= n; j += kLanes)
    for (int k = 0; k < kLanes; ++k) lane[k] += (double)x[j + k];
  for (int k = 0; j + k < n; ++k) lane[k] += (double)x[j + k];
  double s = 0;
  for (int k = 0; k < kLanes; ++k) s += lane[k];
  return s;
}

float max_f32(const float* x, int64_t n) {
  float m = -std::numeric_limits<float>::infinity();
  for (int64_t j = 0; j < n; ++j) m = std::max(m, x[j]);
  return m;
}

}  // namespace rynn
