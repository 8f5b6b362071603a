// Gradient check and statistics of inverted dropout.
#include <cmath>

#include "core/ops/dropout.h"
#include "tests/core/gradcheck.h"

using namespace rynn;
using namespace rynn::test;
using V = std::vector<Tensor>;

GRADCHECK(dropout) {
  Rng rng(81);
  // The Rng is re-seeded inside f, so every evaluation draws the same mask.
  auto f = [](const V& v) {
    Rng r(5);
    return dropout(v[0], 0.4f, true, r);
  };
  EXPECT_TRUE(gradcheck("dropout", f, {rand_leaf({4, 6}, rng)}));
  EXPECT_TRUE(gradcheck("dropout_nc", f, {non_contiguous(rand_leaf({5, 3}, rng))}));
}

TEST(Dropout, DropsAboutPAndScalesTheRest) {
  Rng rng(82);
  Tensor x = Tensor::full({100000}, 2.0f);
  auto y = dropout(x, 0.25f, true, rng).to_vector();
  int64_t zeros = 0;
  for (float v : y) {
    if (v == 0.0f)
      ++zeros;
    else
      ASSERT_FLOAT_EQ(v, 2.0f / 0.75f);
  }
  EXPECT_NEAR(zeros / 1e5, 0.25, 0.01);
  // Same seed, same mask; eval mode and p = 0 are the identity.
  Rng a(3), b(3);
  EXPECT_EQ(dropout(x, 0.5f, true, a).to_vector(), dropout(x, 0.5f, true, b).to_vector());
  EXPECT_EQ(dropout(x, 0.5f, false, a).to_vector(), x.to_vector());
  EXPECT_EQ(dropout(x, 0.0f, true, a).to_vector(), x.to_vector());
  for (float v : dropout(x, 1.0f, true, a).to_vector()) ASSERT_EQ(v, 0.0f);
}
