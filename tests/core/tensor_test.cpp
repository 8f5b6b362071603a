// Tensor geometry, views and the autograd tape.
#include <gtest/gtest.h>

#include <cmath>

#include "core/rng.h"

#include "core/autograd.h"
#include "core/check.h"
#include "core/ops/elementwise.h"
#include "core/ops/matmul.h"
#include "core/ops/reduce.h"
#include "core/ops/shape_ops.h"
#include "core/ops/unary.h"

using namespace rynn;

TEST(Tensor, ViewsShareStorageAndContiguousCopies) {
  Tensor a = Tensor::from({1, 2, 3, 4, 5, 6}, {2, 3});
  Tensor t = a.transpose(0, 1);
  EXPECT_EQ(t.shape(), (Shape{3, 2}));
  EXPECT_FALSE(t.is_contiguous());
  EXPECT_EQ(t.to_vector(), (std::vector<float>{1, 4, 2, 5, 3, 6}));
  Tensor s = a.slice(1, 1, 3);
  EXPECT_EQ(s.to_vector(), (std::vector<float>{2, 3, 5, 6}));
  a.data()[1] = 20;  // views see writes to the base
  EXPECT_EQ(s.to_vector()[0], 20);
  Tensor c = t.contiguous();
  EXPECT_TRUE(c.is_contiguous());
  EXPECT_NE(c.data(), a.data());
  Tensor r = a.reshape({3, -1});
  EXPECT_EQ(r.shape(), (Shape{3, 2}));
  EXPECT_EQ(r.data(), a.data());  // reshape of contiguous data is a view
}

TEST(Tensor, BroadcastingValues) {
  Tensor a = Tensor::from({1, 2, 3, 4, 5, 6}, {2, 3});
  Tensor b = Tensor::from({10, 20, 30}, {3});
  EXPECT_EQ((a + b).to_vector(), (std::vector<float>{11, 22, 33, 14, 25, 36}));
  Tensor c = Tensor::from({2, 3}, {2, 1});
  EXPECT_EQ((a * c).to_vector(), (std::vector<float>{2, 4, 6, 12, 15, 18}));
  EXPECT_EQ(sum(a, {0}).to_vector(), (std::vector<float>{5, 7, 9}));
  EXPECT_EQ(sum(a, {1}).to_vector(), (std::vector<float>{6, 15}));
  EXPECT_EQ(argmax(a, 1).to_vector_i64(), (std::vector<int64_t>{2, 2}));
  EXPECT_THROW(a + Tensor::zeros({4}), InternalError);
}

TEST(Tensor, MatmulMatchesNaive) {
  Rng rng(1);
  Tensor a = Tensor::randn({2, 5, 7}, rng), b = Tensor::randn({2, 7, 3}, rng);
  Tensor c = matmul(a, b);
  auto av = a.to_vector(), bv = b.to_vector(), cv = c.to_vector();
  for (int n = 0; n < 2; ++n)
    for (int i = 0; i < 5; ++i)
      for (int j = 0; j < 3; ++j) {
        double s = 0;
        for (int k = 0; k < 7; ++k) s += av[n * 35 + i * 7 + k] * bv[n * 21 + k * 3 + j];
        EXPECT_NEAR(cv[n * 15 + i * 3 + j], s, 1e-4);
      }
  // Transposed view operand gives the same result as its contiguous copy.
  Tensor bt = Tensor::randn({2, 3, 7}, rng);
  auto c1 = matmul(a, bt.transpose(1, 2)).to_vector();
  auto c2 = matmul(a, bt.transpose(1, 2).contiguous()).to_vector();
  for (size_t i = 0; i < c1.size(); ++i) EXPECT_NEAR(c1[i], c2[i], 1e-5);
}

TEST(Autograd, AccumulatesAcrossBackwardCallsAndUses) {
  Tensor x = Tensor::from({1, 2, 3}, {3});
  x.requires_grad_();
  Tensor y = sum(mul(x, x));  // x used twice: d/dx = 2x
  y.backward();
  EXPECT_EQ(x.grad().to_vector(), (std::vector<float>{2, 4, 6}));
  sum(scale(x, 3)).backward();  // accumulates
  EXPECT_EQ(x.grad().to_vector(), (std::vector<float>{5, 7, 9}));
  x.zero_grad();
  EXPECT_FALSE(x.grad().defined());
}

TEST(Autograd, DetachAndNoGradStopTheTape) {
  Tensor x = Tensor::from({1, 2}, {2});
  x.requires_grad_();
  Tensor d = x.detach();
  EXPECT_FALSE(d.requires_grad());
  {
    NoGradGuard ng;
    Tensor y = mul(x, x);
    EXPECT_FALSE(y.requires_grad());
  }
  Tensor z = sum(mul(x, d));  // d is a constant: dz/dx = d
  z.backward();
  EXPECT_EQ(x.grad().to_vector(), (std::vector<float>{1, 2}));
}

TEST(Autograd, BackwardWithGivenGradient) {
  Tensor x = Tensor::from({1, 2, 3, 4}, {2, 2});
  x.requires_grad_();
  Tensor y = exp(x);
  y.backward(Tensor::from({1, 0, 0, 2}, {2, 2}));
  auto g = x.grad().to_vector();
  EXPECT_NEAR(g[0], std::exp(1.0f), 1e-5);
  EXPECT_EQ(g[1], 0);
  EXPECT_NEAR(g[3], 2 * std::exp(4.0f), 1e-3);
  EXPECT_THROW(y.backward(Tensor::ones({3})), InternalError);
}

TEST(Storage, PoolReusesFreedBlocks) {
  { Tensor a = Tensor::empty({1000}); }
  auto before = pool_stats();
  { Tensor b = Tensor::empty({1000}); }
  auto after = pool_stats();
  EXPECT_EQ(after.allocations - before.allocations, 1u);
  EXPECT_EQ(after.pool_hits - before.pool_hits, 1u);
}
