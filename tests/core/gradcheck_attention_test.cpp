// Gradient checks of the fused attention, and fused vs the unfused reference on random masks.
#include <algorithm>
#include <cmath>

#include "core/autograd.h"
#include "core/check.h"
#include "core/ops/attention.h"
#include "core/ops/elementwise.h"
#include "core/ops/matmul.h"
#include "core/ops/reduce.h"
#include "core/ops/shape_ops.h"
#include "tests/core/gradcheck.h"

using namespace rynn;
using namespace rynn::test;
using V = std::vector<Tensor>;

namespace {
// u8 mask of `shape` (..., Tq, Tk): each entry visible with probability `p`; rows listed in `dead` fully masked.
Tensor random_mask(const Shape& shape, Rng& rng, double p, const std::vector<int64_t>& dead = {}) {
  Tensor m = Tensor::empty(shape, DType::U8);
  int64_t Tk = shape.back(), Tq = shape[shape.size() - 2];
  for (int64_t i = 0; i < m.numel(); ++i) {
    int64_t row = (i / Tk) % Tq;
    bool d = std::find(dead.begin(), dead.end(), row) != dead.end();
    m.data_u8()[i] = !d && rng.uniform() < p;
  }
  return m;
}

Tensor causal_mask(int64_t T) {
  Tensor m = Tensor::empty({T, T}, DType::U8);
  for (int64_t i = 0; i < T; ++i)
    for (int64_t j = 0; j < T; ++j) m.data_u8()[i * T + j] = j <= i;
  return m;
}

double max_abs_diff(const Tensor& a, const Tensor& b) {
  auto x = a.to_vector(), y = b.to_vector();
  EXPECT_EQ(x.size(), y.size());
  double d = 0;
  for (size_t i = 0; i < x.size(); ++i) d = std::max(d, (double)std::fabs(x[i] - y[i]));
  return d;
}

// Forward and the three gradients of sum(out * R), fused vs reference. q, k, v are leaves (maybe strided).
void compare_fused_to_reference(const Tensor& q, const Tensor& k, const Tensor& v, const Tensor& mask,
                                const char* what) {
  Rng rng(99);
  Tensor outs[2];
  std::vector<float> grads[2][3];
  for (int pass = 0; pass < 2; ++pass) {
    for (auto t : {q, k, v}) t.zero_grad();
    Tensor o = pass == 0 ? attention(q, k, v, mask) : attention_reference(q, k, v, mask);
    Rng r(7);
    Tensor R = Tensor::uniform(o.shape(), r, -1, 1);
    sum(mul(o, R)).backward();
    outs[pass] = o.detach();
    grads[pass][0] = q.grad().to_vector();
    grads[pass][1] = k.grad().to_vector();
    grads[pass][2] = v.grad().to_vector();
  }
  EXPECT_LT(max_abs_diff(outs[0], outs[1]), 2e-6) << what << ": forward";
  const char* names[3] = {"dq", "dk", "dv"};
  for (int i = 0; i < 3; ++i) {
    double d = 0;
    for (size_t j = 0; j < grads[0][i].size(); ++j) d = std::max(d, (double)std::fabs(grads[0][i][j] - grads[1][i][j]));
    EXPECT_LT(d, 1e-5) << what << ": " << names[i];
  }
}
}  // namespace

GRADCHECK(attention) {
  Rng rng(61);
  // Per-sample masks with fully masked rows (rows 1 and 4).
  Tensor mask = random_mask({2, 5, 6}, rng, 0.6, {1, 4});
  auto f = [mask](const V& v) { return attention(v[0], v[1], v[2], mask); };
  EXPECT_TRUE(gradcheck("attention", f, {rand_leaf({2, 2, 5, 4}, rng), rand_leaf({2, 2, 6, 4}, rng), rand_leaf({2, 2, 6, 4}, rng)}));
  // Shared (Tq, Tk) causal mask, q/k/v read through a permuted (B, T, H, Dh) view, explicit scale.
  Tensor cm = causal_mask(4);
  auto g = [cm](const V& v) {
    return attention(permute(v[0], {0, 2, 1, 3}), permute(v[1], {0, 2, 1, 3}), permute(v[2], {0, 2, 1, 3}), cm, 0.7f);
  };
  // Random shapes (cross attention when Tq != Tk), random per-sample masks.
  for (int trial = 0; trial < 3; ++trial) {
    int64_t B = 1 + rng.randint(2), H = 1 + rng.randint(2), Tq = 1 + rng.randint(6), Tk = 1 + rng.randint(6),
            Dh = 2 * (1 + rng.randint(3));
    Tensor m = random_mask({B, Tq, Tk}, rng, 0.7);
    EXPECT_TRUE(gradcheck("attention_random_shape", [m](const V& v) { return attention(v[0], v[1], v[2], m); },
                          {rand_leaf({B, H, Tq, Dh}, rng), rand_leaf({B, H, Tk, Dh}, rng), rand_leaf({B, H, Tk, Dh}, rng)}))
        << B << "x" << H << "x" << Tq << "x" << Tk << "x" << Dh;
  }
  EXPECT_TRUE(gradcheck("attention_causal_strided", g, {rand_leaf({1, 4, 3, 4}, rng), rand_leaf({1, 4, 3, 4}, rng), rand_leaf({1, 4, 3, 4}, rng)}));
}

TEST(Attention, FullyMaskedRowsOutputZeroAndPassNoGradient) {
  Rng rng(62);
  Tensor q = rand_leaf({1, 2, 3, 4}, rng), k = rand_leaf({1, 2, 3, 4}, rng), v = rand_leaf({1, 2, 3, 4}, rng);
  Tensor mask = Tensor::from_u8({1, 1, 0, 0, 0, 0, 1, 0, 1}, {1, 3, 3});  // row 1 sees nothing
  Tensor o = attention(q, k, v, mask);
  auto ov = o.to_vector();
  for (int h = 0; h < 2; ++h)
    for (int d = 0; d < 4; ++d) EXPECT_EQ(ov[(h * 3 + 1) * 4 + d], 0.0f);
  sum(o).backward();
  auto gq = q.grad().to_vector();
  for (int h = 0; h < 2; ++h)
    for (int d = 0; d < 4; ++d) EXPECT_EQ(gq[(h * 3 + 1) * 4 + d], 0.0f);
  // Row 0 sees keys 0 and 1 only: its output is a convex mix of v[0] and v[1].
  auto vv = v.to_vector();
  Tensor sc = matmul(slice(q.detach(), 2, 0, 1), transpose(slice(k.detach(), 2, 0, 2), -1, -2));  // (1, 2, 1, 2)
  auto s = sc.to_vector();
  for (int h = 0; h < 2; ++h) {
    double a = std::exp(s[h * 2] / 2.0), b = std::exp(s[h * 2 + 1] / 2.0);  // scale 1/sqrt(4)
    for (int d = 0; d < 4; ++d)
      EXPECT_NEAR(ov[(h * 3) * 4 + d], (a * vv[(h * 3) * 4 + d] + b * vv[(h * 3 + 1) * 4 + d]) / (a + b), 1e-6);
  }
}

TEST(Attention, FusedMatchesReferenceOnRandomMasks) {
  Rng rng(63);
  // Tq = 70 spans two row blocks; cross attention (Tq != Tk); per-sample masks with dead rows.
  Tensor q = rand_leaf({2, 3, 70, 8}, rng), k = rand_leaf({2, 3, 45, 8}, rng), v = rand_leaf({2, 3, 45, 8}, rng);
  compare_fused_to_reference(q, k, v, random_mask({2, 70, 45}, rng, 0.3, {0, 5, 66}), "random (B, Tq, Tk)");
  compare_fused_to_reference(q, k, v, random_mask({1, 70, 45}, rng, 0.05), "sparse (1, Tq, Tk)");
  compare_fused_to_reference(q, k, v, Tensor(), "no mask");
  // Causal over 130 tokens (three row blocks, the upper triangle skipped), strided inputs.
  Tensor qs = rand_leaf({1, 130, 2, 16}, rng), ks = rand_leaf({1, 130, 2, 16}, rng), vs = rand_leaf({1, 130, 2, 16}, rng);
  Tensor cm = causal_mask(130);
  // Block structure as the action mask: rows of the last block may not see the block before it.
  for (int64_t i = 100; i < 130; ++i)
    for (int64_t j = 70; j < 100; ++j) cm.data_u8()[i * 130 + j] = 0;
  Tensor qp = permute(qs, {0, 2, 1, 3}), kp = permute(ks, {0, 2, 1, 3}), vp = permute(vs, {0, 2, 1, 3});
  Tensor o1 = attention(qp, kp, vp, cm), o2 = attention_reference(qp, kp, vp, cm);
  EXPECT_LT(max_abs_diff(o1, o2), 2e-6);
  Tensor qc = rand_leaf({1, 2, 130, 16}, rng), kc = rand_leaf({1, 2, 130, 16}, rng), vc = rand_leaf({1, 2, 130, 16}, rng);
  compare_fused_to_reference(qc, kc, vc, cm, "causal + action block");
}

TEST(Attention, RejectsBadMasks) {
  Rng rng(64);
  Tensor q = Tensor::uniform({1, 1, 3, 4}, rng, -1, 1);
  EXPECT_THROW(attention(q, q, q, Tensor::ones({3, 3})), InternalError);                      // f32 mask
  EXPECT_THROW(attention(q, q, q, Tensor::zeros({3, 4}, DType::U8)), InternalError);          // wrong Tk
  EXPECT_THROW(attention(q, q, q, Tensor::zeros({2, 3, 3}, DType::U8)), InternalError);       // wrong batch
}
