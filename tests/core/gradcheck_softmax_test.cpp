// Gradient checks and values for softmax and log_softmax.
#include <cmath>

#include "core/ops/shape_ops.h"
#include "core/ops/softmax.h"
#include "tests/core/gradcheck.h"

using namespace rynn;
using namespace rynn::test;
using V = std::vector<Tensor>;

GRADCHECK(softmax) {
  Rng rng(21);
  EXPECT_TRUE(gradcheck("softmax_last", [](const V& v) { return softmax(v[0], -1); }, {rand_leaf({3, 7}, rng, -2, 2)}));
  EXPECT_TRUE(gradcheck("softmax_mid", [](const V& v) { return softmax(v[0], 1); }, {rand_leaf({2, 5, 3}, rng, -2, 2)}));
  for (int trial = 0; trial < 2; ++trial) {  // random shape and dim
    Shape s = {1 + rng.randint(3), 1 + rng.randint(4), 1 + rng.randint(5)};
    int64_t d = rng.randint(3);
    EXPECT_TRUE(gradcheck("softmax_random", [d](const V& v) { return softmax(v[0], d); }, {rand_leaf(s, rng, -2, 2)}));
  }
  EXPECT_TRUE(gradcheck("softmax_nc", [](const V& v) { return softmax(v[0], 0); },
                        {non_contiguous(rand_leaf({4, 3}, rng, -2, 2))}));
}

GRADCHECK(log_softmax) {
  Rng rng(22);
  EXPECT_TRUE(gradcheck("log_softmax_last", [](const V& v) { return log_softmax(v[0], -1); },
                        {rand_leaf({3, 6}, rng, -2, 2)}));
  EXPECT_TRUE(gradcheck("log_softmax_first", [](const V& v) { return log_softmax(v[0], 0); },
                        {non_contiguous(rand_leaf({5, 4}, rng, -2, 2))}));
}

TEST(Softmax, KnownValuesAndStability) {
  Tensor x = Tensor::from({1, 2, 3, 1000, 1001, 1002}, {2, 3});
  auto y = softmax(x, -1).to_vector();
  const float e[3] = {0.09003057f, 0.24472847f, 0.66524096f};
  for (int i = 0; i < 6; ++i) EXPECT_NEAR(y[i], e[i % 3], 1e-6) << i;  // large logits: no overflow
  auto ly = log_softmax(x, -1).to_vector();
  for (int i = 0; i < 6; ++i) EXPECT_NEAR(ly[i], std::log(e[i % 3]), 1e-5) << i;
  // Over dim 0 of the transposed view: columns of x^T are the rows of x.
  auto yt = softmax(transpose(x, 0, 1), 0).to_vector();  // (3, 2)
  for (int j = 0; j < 3; ++j) {
    EXPECT_NEAR(yt[j * 2 + 0], e[j], 1e-6);
    EXPECT_NEAR(yt[j * 2 + 1], e[j], 1e-6);
  }
}
