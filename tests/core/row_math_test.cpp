// The row kernels give bit-identical results wherever the row sits in memory (the property exact resume needs),
// and the right values.
#include <gtest/gtest.h>

#include <cmath>
#include <algorithm>
#include <cstring>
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
