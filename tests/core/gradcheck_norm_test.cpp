// Gradient checks and values for rms_norm, layer_norm (also per-head affine) and group_norm.
#include <cmath>

#include "core/check.h"
#include "core/ops/norm.h"
#include "core/ops/shape_ops.h"
#include "tests/core/gradcheck.h"

using namespace rynn;
using namespace rynn::test;
using V = std::vector<Tensor>;

GRADCHECK(rms_norm) {
  Rng rng(41);
  EXPECT_TRUE(gradcheck("rms_norm", [](const V& v) { return rms_norm(v[0], v[1]); },
                        {rand_leaf({2, 3, 6}, rng), rand_leaf({6}, rng, 0.5f, 1.5f)}));
  EXPECT_TRUE(gradcheck("rms_norm_nc", [](const V& v) { return rms_norm(v[0], v[1], 1e-3f); },
                        {non_contiguous(rand_leaf({5, 4}, rng)), rand_leaf({4}, rng, 0.5f, 1.5f)}));
  EXPECT_TRUE(gradcheck("rms_norm_noweight", [](const V& v) { return rms_norm(v[0], Tensor()); }, {rand_leaf({3, 5}, rng)}));
}

GRADCHECK(layer_norm) {
  Rng rng(42);
  EXPECT_TRUE(gradcheck("layer_norm", [](const V& v) { return layer_norm(v[0], v[1], v[2]); },
                        {rand_leaf({2, 3, 6}, rng), rand_leaf({6}, rng), rand_leaf({6}, rng)}));
  // Per-head affine (H, D) = (3, 5) on x (B, T, H, D), as Chameleon's QK-norm.
  EXPECT_TRUE(gradcheck("layer_norm_per_head", [](const V& v) { return layer_norm(v[0], v[1], v[2]); },
                        {rand_leaf({2, 2, 3, 5}, rng), rand_leaf({3, 5}, rng), rand_leaf({3, 5}, rng)}));
  for (int trial = 0; trial < 2; ++trial) {  // random (R, H, D) with per-head affine
    int64_t R = 1 + rng.randint(3), H = 1 + rng.randint(3), D = 4 + rng.randint(4);
    EXPECT_TRUE(gradcheck("layer_norm_random", [](const V& v) { return layer_norm(v[0], v[1], v[2]); },
                          {rand_leaf({R, H, D}, rng), rand_leaf({H, D}, rng), rand_leaf({H, D}, rng)}));
  }
  EXPECT_TRUE(gradcheck("layer_norm_nc_noaffine", [](const V& v) { return layer_norm(v[0], Tensor(), Tensor()); },
                        {non_contiguous(rand_leaf({6, 5}, rng))}));
}

GRADCHECK(group_norm) {
  Rng rng(43);
  EXPECT_TRUE(gradcheck("group_norm", [](const V& v) { return group_norm(v[0], 2, v[1], v[2]); },
                        {rand_leaf({2, 4, 3, 3}, rng), rand_leaf({4}, rng), rand_leaf({4}, rng)}));
  EXPECT_TRUE(gradcheck("group_norm_nc", [](const V& v) { return group_norm(v[0], 3, v[1], v[2], 1e-5f); },
                        {non_contiguous(rand_leaf({1, 6, 2, 4}, rng)), rand_leaf({6}, rng), rand_leaf({6}, rng)}));
}

// Hand computation in double of a normalisation over `n` consecutive values.
static void normalize(const float* x, int n, double eps, std::vector<double>& out, bool center) {
  double mu = 0, ss = 0;
  if (center) {
    for (int i = 0; i < n; ++i) mu += x[i];
    mu /= n;
  }
  for (int i = 0; i < n; ++i) ss += (x[i] - mu) * (x[i] - mu);
  double r = 1.0 / std::sqrt(ss / n + eps);
  out.resize(n);
  for (int i = 0; i < n; ++i) out[i] = (x[i] - mu) * r;
}

TEST(Norm, ValuesMatchHandComputation) {
  Rng rng(44);
  // rms_norm over D = 8.
  Tensor x = Tensor::uniform({3, 8}, rng, -2, 3), w = Tensor::uniform({8}, rng, 0.5, 2);
  auto y = rms_norm(x, w).to_vector();
  auto xv = x.to_vector(), wv = w.to_vector();
  std::vector<double> ref;
  for (int i = 0; i < 3; ++i) {
    normalize(&xv[i * 8], 8, 1e-5, ref, false);
    for (int j = 0; j < 8; ++j) EXPECT_NEAR(y[i * 8 + j], ref[j] * wv[j], 1e-5);
  }
  // layer_norm with a per-head (H=2, D=4) weight and bias on x (3, 2, 4).
  Tensor xh = Tensor::uniform({3, 2, 4}, rng, -2, 3), wh = Tensor::uniform({2, 4}, rng, -1, 1),
         bh = Tensor::uniform({2, 4}, rng, -1, 1);
  auto yh = layer_norm(xh, wh, bh).to_vector();
  auto xhv = xh.to_vector(), whv = wh.to_vector(), bhv = bh.to_vector();
  for (int r = 0; r < 6; ++r) {
    normalize(&xhv[r * 4], 4, 1e-5, ref, true);
    int h = r % 2;
    for (int j = 0; j < 4; ++j) EXPECT_NEAR(yh[r * 4 + j], ref[j] * whv[h * 4 + j] + bhv[h * 4 + j], 1e-5);
  }
  // group_norm: (2, 6, 2, 2) in 3 groups of 2 channels.
  Tensor xg = Tensor::uniform({2, 6, 2, 2}, rng, -2, 3), wg = Tensor::uniform({6}, rng, -1, 1),
         bg = Tensor::uniform({6}, rng, -1, 1);
  auto yg = group_norm(xg, 3, wg, bg).to_vector();
  auto xgv = xg.to_vector(), wgv = wg.to_vector(), bgv = bg.to_vector();
  for (int n = 0; n < 2; ++n)
    for (int g = 0; g < 3; ++g) {
      int base = (n * 6 + g * 2) * 4;
      normalize(&xgv[base], 8, 1e-6, ref, true);
      for (int k = 0; k < 8; ++k) {
        int c = g * 2 + k / 4;
        EXPECT_NEAR(yg[base + k], ref[k] * wgv[c] + bgv[c], 1e-5);
      }
    }
  EXPECT_THROW(group_norm(xg, 4, wg, bg), InternalError);       // 6 channels do not split in 4 groups
  EXPECT_THROW(layer_norm(xh, Tensor::ones({3, 4}), Tensor()), InternalError);  // (3, 4) is not x's trailing dims
}
