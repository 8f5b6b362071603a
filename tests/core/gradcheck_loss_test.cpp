// Gradient checks and values for cross_entropy, l1_loss and mse_loss.
#include <cmath>

#include "core/check.h"
#include "core/ops/loss.h"
#include "core/ops/shape_ops.h"
#include "tests/core/gradcheck.h"

using namespace rynn;
using namespace rynn::test;
using V = std::vector<Tensor>;

GRADCHECK(cross_entropy) {
  Rng rng(31);
  Tensor t = Tensor::from_i64({2, -100, 0, 4, 4, -100}, {6});
  EXPECT_TRUE(gradcheck("ce_plain", [t](const V& v) { return cross_entropy(v[0], t); }, {rand_leaf({6, 5}, rng, -2, 2)}));
  CrossEntropyOptions opt;
  opt.class_weights = Tensor::from({0.5f, 2.0f, 1.0f, 0.1f, 3.0f}, {5});
  opt.z_loss = 0.3f;
  EXPECT_TRUE(gradcheck("ce_weights_zloss", [t, opt](const V& v) { return cross_entropy(v[0], t, opt); },
                        {non_contiguous(rand_leaf({6, 5}, rng, -2, 2))}));
  CrossEntropyOptions ig;
  ig.ignore_index = 4;
  EXPECT_TRUE(gradcheck("ce_ignore4", [t, ig](const V& v) { return cross_entropy(v[0], Tensor::from_i64({2, 1, 0, 4, 4, 3}, {6}), ig); },
                        {rand_leaf({6, 5}, rng, -2, 2)}));
}

GRADCHECK(l1_loss) {
  Rng rng(32);
  // |pred - target| >= 0.1 everywhere (both signs), so the finite differences never straddle the kink.
  Tensor pred = rand_leaf({3, 4}, rng);
  std::vector<float> tv = pred.to_vector();
  for (auto& t : tv) t += (rng.uniform() < 0.5 ? -1.0f : 1.0f) * (float)rng.uniform(0.1, 0.5);
  Tensor target = Tensor::from(tv, {3, 4});
  target.requires_grad_();
  EXPECT_TRUE(gradcheck("l1", [](const V& v) { return l1_loss(v[0], v[1]); }, {pred, non_contiguous(target)}));
}

GRADCHECK(mse_loss) {
  Rng rng(33);
  EXPECT_TRUE(gradcheck("mse", [](const V& v) { return mse_loss(v[0], v[1]); },
                        {non_contiguous(rand_leaf({4, 3}, rng)), rand_leaf({4, 3}, rng)}));
}

// The loss computed by hand in double: weighted mean NLL plus z * mean(lse^2) over counted rows.
TEST(CrossEntropy, MatchesHandComputation) {
  Rng rng(34);
  const int N = 7, C = 6;
  Tensor x = Tensor::uniform({N, C}, rng, -3, 3);
  std::vector<int64_t> tv = {0, 5, -1, 3, 3, 2, -1};
  std::vector<float> wv = {1.0f, 0.2f, 3.0f, 0.7f, 1.5f, 2.5f};
  CrossEntropyOptions opt;
  opt.ignore_index = -1;
  opt.class_weights = Tensor::from(wv, {C});
  opt.z_loss = 1e-2f;
  float got = cross_entropy(x, Tensor::from_i64(tv, {N}), opt).item();
  auto xv = x.to_vector();
  double nll = 0, wsum = 0, z = 0;
  int count = 0;
  for (int i = 0; i < N; ++i) {
    if (tv[i] == -1) continue;
    double s = 0;
    for (int j = 0; j < C; ++j) s += std::exp((double)xv[i * C + j]);
    double lse = std::log(s);
    nll += wv[tv[i]] * (lse - xv[i * C + tv[i]]);
    wsum += wv[tv[i]];
    z += lse * lse;
    ++count;
  }
  EXPECT_NEAR(got, nll / wsum + 1e-2 * z / count, 1e-5);
  // Without options every row counts with weight 1.
  float plain = cross_entropy(x, Tensor::from_i64({0, 1, 2, 3, 4, 5, 0}, {N})).item();
  double ref = 0;
  for (int i = 0; i < N; ++i) {
    double s = 0;
    for (int j = 0; j < C; ++j) s += std::exp((double)xv[i * C + j]);
    ref += std::log(s) - xv[i * C + (i % C)];
  }
  EXPECT_NEAR(plain, ref / N, 1e-5);
}

TEST(CrossEntropy, AllRowsIgnoredGivesZeroAndNoGradient) {
  Tensor x = Tensor::ones({2, 3});
  x.requires_grad_();
  Tensor l = cross_entropy(x, Tensor::from_i64({-100, -100}, {2}));
  EXPECT_EQ(l.item(), 0.0f);
  l.backward();
  for (float g : x.grad().to_vector()) EXPECT_EQ(g, 0.0f);
  EXPECT_THROW(cross_entropy(x, Tensor::from_i64({3, 0}, {2})), InternalError);  // out of range target
}

TEST(Losses, L1AndMseValues) {
  Tensor p = Tensor::from({1, -2, 3, 0.5f}, {2, 2}), t = Tensor::from({0, 0, 1, 1}, {2, 2});
  EXPECT_NEAR(l1_loss(p, t).item(), (1 + 2 + 2 + 0.5) / 4, 1e-6);
  EXPECT_NEAR(mse_loss(p, t).item(), (1 + 4 + 4 + 0.25) / 4, 1e-6);
}
