// Gradient checks and values for conv2d (stride, asymmetric padding, 1x1) and upsample_nearest.
#include <cmath>

#include "core/ops/conv.h"
#include "core/ops/shape_ops.h"
#include "tests/core/gradcheck.h"

using namespace rynn;
using namespace rynn::test;
using V = std::vector<Tensor>;

GRADCHECK(conv2d) {
  Rng rng(71);
  // Chameleon's downsample: stride 2, pad left 0 right 1 top 0 bottom 1; odd sizes, 3 images.
  Conv2dOptions down{2, 0, 1, 0, 1};
  EXPECT_TRUE(gradcheck("conv2d_stride2_asym", [down](const V& v) { return conv2d(v[0], v[1], v[2], down); },
                        {rand_leaf({3, 2, 5, 6}, rng), rand_leaf({3, 2, 3, 3}, rng), rand_leaf({3}, rng)}));
  // Same padding, one image (threaded GEMM path), non-contiguous x, no bias.
  EXPECT_TRUE(gradcheck("conv2d_same_nc", [](const V& v) { return conv2d(v[0], v[1], Tensor(), Conv2dOptions::same(1)); },
                        {non_contiguous(rand_leaf({1, 3, 4, 4}, rng)), rand_leaf({2, 3, 3, 3}, rng)}));
  // Asymmetric everything: a 2x3 kernel, different paddings on all four sides.
  Conv2dOptions odd{1, 1, 0, 2, 1};
  EXPECT_TRUE(gradcheck("conv2d_2x3_odd_pad", [odd](const V& v) { return conv2d(v[0], v[1], v[2], odd); },
                        {rand_leaf({2, 2, 3, 4}, rng), rand_leaf({2, 2, 2, 3}, rng), rand_leaf({2}, rng)}));
  for (int trial = 0; trial < 2; ++trial) {  // random shapes, strides and paddings
    int64_t N = 1 + rng.randint(2), C = 1 + rng.randint(3), H = 3 + rng.randint(4), W = 3 + rng.randint(4),
            O = 1 + rng.randint(3), kh = 1 + rng.randint(3), kw = 1 + rng.randint(3);
    Conv2dOptions o{1 + rng.randint(2), rng.randint(2), rng.randint(2), rng.randint(2), rng.randint(2)};
    EXPECT_TRUE(gradcheck("conv2d_random", [o](const V& v) { return conv2d(v[0], v[1], v[2], o); },
                          {rand_leaf({N, C, H, W}, rng), rand_leaf({O, C, kh, kw}, rng), rand_leaf({O}, rng)}));
  }
  EXPECT_TRUE(gradcheck("conv2d_1x1", [](const V& v) { return conv2d(v[0], v[1], v[2]); },
                        {rand_leaf({2, 3, 2, 3}, rng), rand_leaf({4, 3, 1, 1}, rng), rand_leaf({4}, rng)}));
}

GRADCHECK(upsample_nearest) {
  Rng rng(72);
  EXPECT_TRUE(gradcheck("upsample2", [](const V& v) { return upsample_nearest(v[0], 2); }, {rand_leaf({2, 2, 3, 2}, rng)}));
  EXPECT_TRUE(gradcheck("upsample3_nc", [](const V& v) { return upsample_nearest(v[0], 3); },
                        {non_contiguous(rand_leaf({1, 1, 2, 3}, rng))}));
}

// Direct 7-loop convolution as the oracle.
static std::vector<float> naive_conv(const Tensor& x, const Tensor& w, const Tensor& b, const Conv2dOptions& o,
                                     int64_t Ho, int64_t Wo) {
  int64_t N = x.size(0), C = x.size(1), H = x.size(2), W = x.size(3), O = w.size(0), kh = w.size(2), kw = w.size(3);
  auto xv = x.to_vector(), wv = w.to_vector(), bv = b.to_vector();
  std::vector<float> out(N * O * Ho * Wo);
  for (int64_t n = 0; n < N; ++n)
    for (int64_t oc = 0; oc < O; ++oc)
      for (int64_t oy = 0; oy < Ho; ++oy)
        for (int64_t ox = 0; ox < Wo; ++ox) {
          double acc = bv[oc];
          for (int64_t c = 0; c < C; ++c)
            for (int64_t i = 0; i < kh; ++i)
              for (int64_t j = 0; j < kw; ++j) {
                int64_t iy = oy * o.stride - o.pad_top + i, ix = ox * o.stride - o.pad_left + j;
                if (iy < 0 || iy >= H || ix < 0 || ix >= W) continue;
                acc += (double)xv[((n * C + c) * H + iy) * W + ix] * wv[((oc * C + c) * kh + i) * kw + j];
              }
          out[((n * O + oc) * Ho + oy) * Wo + ox] = (float)acc;
        }
  return out;
}

TEST(Conv2d, MatchesDirectConvolution) {
  Rng rng(73);
  struct Case {
    Shape x, w;
    Conv2dOptions o;
    int64_t Ho, Wo;
  } cases[] = {
      {{2, 3, 8, 8}, {4, 3, 3, 3}, {2, 0, 1, 0, 1}, 4, 4},   // Chameleon downsample
      {{3, 2, 7, 5}, {5, 2, 3, 3}, Conv2dOptions::same(1), 7, 5},
      {{1, 4, 6, 6}, {2, 4, 4, 2}, {3, 2, 1, 0, 2}, 2, 3},
      {{2, 3, 4, 5}, {6, 3, 1, 1}, {}, 4, 5},
  };
  for (auto& c : cases) {
    Tensor x = Tensor::uniform(c.x, rng, -1, 1), w = Tensor::uniform(c.w, rng, -1, 1), b = Tensor::uniform({c.w[0]}, rng, -1, 1);
    Tensor y = conv2d(x, w, b, c.o);
    ASSERT_EQ(y.shape(), (Shape{c.x[0], c.w[0], c.Ho, c.Wo}));
    auto ref = naive_conv(x, w, b, c.o, c.Ho, c.Wo);
    auto got = y.to_vector();
    for (size_t i = 0; i < got.size(); ++i) ASSERT_NEAR(got[i], ref[i], 1e-5) << i;
  }
}

TEST(Upsample, NearestRepeatsEachPixel) {
  Tensor x = Tensor::from({1, 2, 3, 4}, {1, 1, 2, 2});
  EXPECT_EQ(upsample_nearest(x, 2).to_vector(),
            (std::vector<float>{1, 1, 2, 2, 1, 1, 2, 2, 3, 3, 4, 4, 3, 3, 4, 4}));
}
