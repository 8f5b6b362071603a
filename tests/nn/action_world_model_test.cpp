// The action-world model's three losses, their counts and weights, against a hand computation from the logits.
#include <gtest/gtest.h>

#include <cmath>

#include "core/autograd.h"
#include "core/ops/loss.h"
#include "nn/action_world_model.h"
#include "nn/attention_mask.h"

using namespace rynn;
using namespace rynn::nn;

TEST(ActionWorldModel, LossesMatchAHandComputation) {
  ActionWorldModelConfig c;
  c.decoder.vocab = 30;
  c.decoder.d_model = 16;
  c.decoder.layers = 1;
  c.decoder.heads = 2;
  c.decoder.ffn = 24;
  c.head.d_head = 8;
  c.head.heads = 2;
  c.head.ffn = 16;
  c.head.layers = 1;
  c.head.chunk = 2;
  c.head.action_dim = 3;
  c.head.mlp_hidden = 8;
  c.head.query_per_scalar = false;
  c.alpha = 10.0f;
  c.z_loss = 0.0f;
  c.image_id_lo = 20;  // ids 20..29 are image codes: class weight 0.04
  c.image_id_hi = 30;
  Rng rng(9);
  ActionWorldModel m(c, rng);
  m.eval();
  auto names = m.named_parameters();
  EXPECT_EQ(names.front().first, "model.embed_tokens.weight");
  EXPECT_EQ(names.back().first.rfind("action_head.", 0), 0u);

  const int64_t B = 2, T = 12;
  // Sample 0 (VLA): prefix 6 tokens, then 2 action blocks [start 5 values.. end]: positions 6..11, kind 1.
  // Sample 1 (WM): prefix 5, image tokens at 5..11 (kind 2): targets mix image codes (>= 20) and specials (< 20).
  std::vector<int64_t> ids(B * T), labels(B * T, -100), kind(B * T, 0);
  for (int64_t t = 0; t < T; ++t) {
    ids[t] = t < 6 ? t : 10 + (t % 5);
    ids[T + t] = t < 5 ? t + 1 : (t % 3 == 0 ? 7 : 20 + t % 10);
  }
  for (int64_t t = 6; t < T; ++t) labels[t] = ids[t], kind[t] = 1;
  for (int64_t t = 5; t < T; ++t) labels[T + t] = ids[T + t], kind[T + t] = 2;
  ActionWorldModelBatch b;
  b.ids = Tensor::from_i64(ids, {B, T});
  b.labels = Tensor::from_i64(labels, {B, T});
  b.loss_kind = Tensor::from_i64(kind, {B, T});
  Tensor blk = action_block_ids(T, {6, -1}, {2, 0}, 3);
  Tensor pos = default_positions(B, T);
  b.mask = rule_mask(pos, blk, pos, blk);
  b.prefix_len = {6, 0};
  b.actions = Tensor::uniform({B, 2, 3}, rng, -1, 1);
  auto L = m.forward(b, rng);
  EXPECT_EQ(L.action_tokens, 6);
  EXPECT_EQ(L.image_tokens, 7);
  EXPECT_EQ(L.l1_samples, 1);
  L.total.backward();  // one backward reaches the decoder and the head
  ASSERT_TRUE(m.action_head->in_proj.weight.grad().defined());
  ASSERT_TRUE(m.decoder.model.embed_tokens.weight.grad().defined());
  ASSERT_TRUE(m.decoder.lm_head.weight.grad().defined());

  NoGradGuard ng;
  Tensor logits = m.decoder.forward(b.ids, b.mask).logits.contiguous();
  auto nll = [&](int64_t s, int64_t t) {  // -log p(labels[s][t] | logits[s][t-1])
    const float* r = logits.data() + (s * T + t - 1) * 30;
    double mx = r[0], se = 0;
    for (int v = 1; v < 30; ++v) mx = std::max(mx, (double)r[v]);
    for (int v = 0; v < 30; ++v) se += std::exp(r[v] - mx);
    return mx + std::log(se) - r[labels[s * T + t]];
  };
  double a = 0, wsum = 0, im = 0;
  for (int64_t t = 6; t < T; ++t) a += nll(0, t) / 6.0;
  for (int64_t t = 5; t < T; ++t) {
    double w = labels[T + t] >= 20 ? 0.04 : 1.0;
    im += w * nll(1, t);
    wsum += w;
  }
  im /= wsum;
  EXPECT_NEAR(L.action_ce.item(), a, 1e-5);
  EXPECT_NEAR(L.image_ce.item(), im, 1e-5);
  Tensor hidden = m.decoder.forward(b.ids, b.mask).hidden;
  Tensor pred = m.action_head->forward(hidden, {6, 6}, rng);  // sample 0's prediction is row 0
  auto p = pred.to_vector(), y = b.actions.to_vector();
  double l1 = 0;
  for (int i = 0; i < 6; ++i) l1 += std::fabs(p[i] - y[i]) / 6.0;
  EXPECT_NEAR(L.l1.item(), l1, 1e-5);
  // Per dimension (row 0 only: sample 1 is a WM row): mean over the K = 2 steps of |pred - target| of that dim.
  ASSERT_EQ(L.l1_dim.size(), 3u);
  for (int d = 0; d < 3; ++d)
    EXPECT_NEAR(L.l1_dim[d], (std::fabs(p[d] - y[d]) + std::fabs(p[3 + d] - y[3 + d])) / 2.0, 1e-5) << "dim " << d;
  EXPECT_NEAR(L.total.item(), a + im + 10.0 * l1, 1e-4);

  // model.head_loss: mse: the same weights (same seed) give the chunk term as a mean squared error; the
  // per-dimension figures stay L1.
  c.head_mse = true;
  Rng rng2(9);
  ActionWorldModel m2(c, rng2);
  m2.eval();
  auto L2 = m2.forward(b, rng2);
  double mse = 0;
  for (int i = 0; i < 6; ++i) mse += (p[i] - y[i]) * (p[i] - y[i]) / 6.0;
  EXPECT_GT(std::fabs(mse - l1), 1e-3);
  EXPECT_NEAR(L2.l1.item(), mse, 1e-5);
  EXPECT_NEAR(L2.total.item(), a + im + 10.0 * mse, 1e-4);
  for (int d = 0; d < 3; ++d) EXPECT_NEAR(L2.l1_dim[d], L.l1_dim[d], 1e-6);
}
