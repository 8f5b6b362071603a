// The row kernels give bit-identical results wherever the row sits in memory (the property exact resume needs),
// the same bits on every machine (the exp is one fixed sequence of IEEE operations), and the right values.
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <cmath>
#include <algorithm>
#include <bit>
#include <cstdint>
#include <cstring>
#include <limits>
#include <vector>

#include "core/ops/row_math.h"
#include "core/rng.h"

using namespace rynn;

TEST(RowMath, SameBitsAtEveryAlignmentAndCorrectValues) {
  Rng rng(3);
  for (int64_t n : {1, 7, 16, 17, 33, 100, 1001}) {
    std::vector<float> x(n);
    for (auto& v : x) v = (float)rng.uniform(-8, 8);
    std::vector<float> ref_y;
    double ref_s = 0;
    for (int off = 0; off < 16; ++off) {
      std::vector<float> buf(n + 32), out(n + 32);
      std::memcpy(buf.data() + off, x.data(), n * sizeof(float));
      exp_shift(buf.data() + off, 1.5f, 0.25f, out.data() + off, n);
      std::vector<float> y(out.begin() + off, out.begin() + off + n);
      double s = sum_f64(y.data(), n);
      if (off == 0) {
        ref_y = y, ref_s = s;
        double want = 0;
        for (int64_t j = 0; j < n; ++j) {
          EXPECT_NEAR(y[j], std::exp(x[j] - 1.5) * 0.25, 2e-6 * std::exp(x[j] - 1.5)) << n << " " << j;
          want += y[j];
        }
        EXPECT_NEAR(s, want, 1e-9 * std::fabs(want));
      } else {
        EXPECT_EQ(std::memcmp(y.data(), ref_y.data(), n * sizeof(float)), 0) << "n=" << n << " offset=" << off;
        EXPECT_EQ(s, ref_s) << "n=" << n << " offset=" << off;
      }
    }
    EXPECT_EQ(max_f32(x.data(), n), *std::max_element(x.begin(), x.end()));
  }
}

TEST(RowMath, InPlaceEqualsOutOfPlace) {
  std::vector<float> x = {0.1f, -2.f, 3.f, 4.5f, -0.5f, 1.f, 2.f, 9.f, -9.f, 0.f, 0.3f, 0.7f, 1.1f, -1.1f, 5.f, 6.f, 7.f};
  std::vector<float> y(x.size());
  exp_shift(x.data(), 9.f, 1.f, y.data(), (int64_t)x.size());
  exp_shift(x.data(), 9.f, 1.f, x.data(), (int64_t)x.size());
  EXPECT_EQ(x, y);
}

namespace {
uint32_t bits_of(float v) { return std::bit_cast<uint32_t>(v); }

// The exp every machine must give, one element at a time, written differently from the kernel: 2^m by ldexp
// (exact), the clamp and the final max as comparisons. Eigen's AVX-512 exponent-bit trick makes 2^-127 zero.
float reference_exp(float x) {
  if (std::isnan(x)) return x;
  float v = x > 88.3762626647950f ? 88.3762626647950f : x < -88.3762626647949f ? -88.3762626647949f : x;
  float m = std::floor(std::fma(v, 1.44269504088896341f, 0.5f));
  float r = std::fma(m, -0.6931471805599453f, v);
  float r2 = r * r, r3 = r2 * r;
  float p = std::fma(std::fma(std::fma(1.9875691500E-4f, r, 1.3981999507E-3f), r, 8.3334519073E-3f), r3,
                     std::fma(std::fma(4.1665795894E-2f, r, 1.6666665459E-1f), r, 5.0000001201E-1f));
  p = std::fma(p, r2, r + 1.0f);
  float e = m <= -127.0f ? 0.0f : p * std::ldexp(1.0f, (int)m);
  return std::max(e, x);
}

std::vector<float> exp_inputs() {
  const float inf = std::numeric_limits<float>::infinity();
  std::vector<float> x = {0.0f, -0.0f, inf, -inf, std::numeric_limits<float>::quiet_NaN(), 1e-45f, -1e-45f,
                          std::numeric_limits<float>::max(), -std::numeric_limits<float>::max(), 88.3762626647950f,
                          -88.3762626647949f, 88.7f, -87.5f, -88.0f, -103.0f, 0.5f, -0.5f};
  for (float v = -100.0f; v <= 100.0f; v += 0.0137f) x.push_back(v);
  Rng rng(11);
  for (int i = 0; i < 20000; ++i) x.push_back((float)rng.uniform(-20, 5));
  return x;
}
}  // namespace

TEST(RowMath, ExpIsOneFixedSequenceOfIeeeOperations) {
  std::vector<float> x = exp_inputs(), y(x.size());
  exp_shift(x.data(), 0.0f, 1.0f, y.data(), (int64_t)x.size());
  int64_t checked = 0;
  for (size_t i = 0; i < x.size(); ++i) {
    float want = reference_exp(x[i]);
    if (std::isnan(want)) {
      EXPECT_TRUE(std::isnan(y[i])) << x[i];
      continue;
    }
    ASSERT_EQ(bits_of(y[i]), bits_of(want)) << "x=" << x[i] << " got " << y[i] << " want " << want;
    ++checked;
    if (x[i] > -87.0f && x[i] < 88.0f) {  // and it is exp: within a few ulp of libm's
      EXPECT_NEAR(y[i], std::exp((double)x[i]), 4e-7 * std::exp((double)x[i])) << x[i];
    }
  }
  EXPECT_GT(checked, 30000);
  EXPECT_EQ(y[3], 0.0f);                                         // exp(-inf), a masked logit
  EXPECT_EQ(y[2], std::numeric_limits<float>::infinity());      // exp(+inf)
  EXPECT_EQ(y[7], std::numeric_limits<float>::infinity());      // exp(FLT_MAX)
  EXPECT_EQ(y[8], 0.0f);                                         // exp(-FLT_MAX)
}

// On an AVX-512 build the kernel gives what Eigen's vectorised exp gave before it (the numbers of the runs in
// docs/RESULTS.md made on a Zen 5); elsewhere Eigen's exp is another function and there is nothing to compare.
TEST(RowMath, ExpEqualsEigensAvx512Exp) {
#if defined(__AVX512F__)
  using Chunk = Eigen::Array<float, 16, 1>;
  std::vector<float> x = exp_inputs();
  x.resize(x.size() / 16 * 16);
  std::vector<float> y(x.size());
  exp_shift(x.data(), 0.0f, 1.0f, y.data(), (int64_t)x.size());
  for (size_t j = 0; j < x.size(); j += 16) {
    Chunk c = Eigen::Map<const Chunk, Eigen::Unaligned>(x.data() + j).exp().eval();
    for (int k = 0; k < 16; ++k) {
      if (std::isnan(c[k])) {
        EXPECT_TRUE(std::isnan(y[j + k]));
        continue;
      }
      ASSERT_EQ(bits_of(y[j + k]), bits_of(c[k])) << "x=" << x[j + k];
    }
  }
#else
  GTEST_SKIP() << "not an AVX-512 build: Eigen's exp here is not the one the kernel reproduces";
#endif
}
