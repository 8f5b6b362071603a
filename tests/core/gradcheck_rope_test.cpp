// Gradient checks and properties of rotary position embedding (rotate-half).
#include <cmath>

#include "core/ops/rope.h"
#include "core/ops/shape_ops.h"
#include "tests/core/gradcheck.h"

using namespace rynn;
using namespace rynn::test;
using V = std::vector<Tensor>;

GRADCHECK(rope) {
  Rng rng(51);
  Tensor pos = Tensor::from_i64({0, 3, 7, 100}, {4});
  EXPECT_TRUE(gradcheck("rope", [pos](const V& v) { return rope(v[0], pos); }, {rand_leaf({2, 2, 4, 6}, rng)}));
  Tensor pos2 = Tensor::from_i64({5, 1, 2, 9, 0, 4}, {2, 3});
  // x as a permuted (B, T, H, Dh) projection: a non-contiguous view.
  EXPECT_TRUE(gradcheck("rope_batch_positions_nc", [pos2](const V& v) { return rope(permute(v[0], {0, 2, 1, 3}), pos2, 500.0f); },
                        {rand_leaf({2, 3, 2, 8}, rng)}));
}

TEST(Rope, RotatesHalvesByPositionTimesFrequency) {
  Rng rng(52);
  const int Dh = 8, half = 4;
  Tensor x = Tensor::uniform({1, 1, 3, Dh}, rng, -1, 1);
  Tensor pos = Tensor::from_i64({0, 5, 1000}, {3});
  auto y = rope(x, pos).to_vector();
  auto xv = x.to_vector();
  const int64_t p[3] = {0, 5, 1000};
  for (int t = 0; t < 3; ++t)
    for (int i = 0; i < half; ++i) {
      double a = p[t] * std::pow(10000.0, -2.0 * i / Dh);
      double x1 = xv[t * Dh + i], x2 = xv[t * Dh + i + half];
      EXPECT_NEAR(y[t * Dh + i], x1 * std::cos(a) - x2 * std::sin(a), 1e-6) << t << " " << i;
      EXPECT_NEAR(y[t * Dh + i + half], x2 * std::cos(a) + x1 * std::sin(a), 1e-6) << t << " " << i;
    }
}

TEST(Rope, DotProductDependsOnlyOnRelativePosition) {
  Rng rng(53);
  Tensor q = Tensor::uniform({1, 1, 1, 16}, rng, -1, 1), k = Tensor::uniform({1, 1, 1, 16}, rng, -1, 1);
  auto dot_at = [&](int64_t m, int64_t n) {
    auto a = rope(q, Tensor::from_i64({m}, {1})).to_vector(), b = rope(k, Tensor::from_i64({n}, {1})).to_vector();
    double s = 0;
    for (int i = 0; i < 16; ++i) s += a[i] * b[i];
    return s;
  };
  EXPECT_NEAR(dot_at(3, 1), dot_at(12, 10), 1e-5);
  EXPECT_NEAR(dot_at(7, 7), dot_at(0, 0), 1e-5);
  EXPECT_GT(std::fabs(dot_at(3, 1) - dot_at(1, 3)), 1e-4);  // not symmetric: the sign of m - n matters
}
