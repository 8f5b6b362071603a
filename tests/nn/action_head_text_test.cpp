// The Action Transformer's optional instruction path (ActionHeadConfig::text, model.head_text): the mean decoder
// state over the prompt's text positions, projected and added to every query. A head given it learns chunks that
// only the instruction tells apart, one without it cannot; the pooling weights pick exactly the text positions.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "core/autograd.h"
#include "core/check.h"
#include "core/ops/loss.h"
#include "core/optim.h"
#include "nn/action_head.h"
#include "nn/action_world_model.h"
#include "nn/attention_mask.h"
#include "tests/nn/small_head.h"

using namespace rynn;
using namespace rynn::nn;

namespace {

ActionHeadConfig small_head(bool text) { return test::small_head(0, text); }

// Two "instructions" (two pooled vectors) over the same decoder states; the target chunk is +c for the first and
// -c for the second. Returns the L1 after `steps` AdamW steps on that batch.
float fit(bool text, int steps) {
  const int64_t B = 16, T = 5;
  Rng rng(3);
  ActionHead head(small_head(text), rng);
  head.train();
  Tensor one = Tensor::uniform({1, T, 12}, rng, -1, 1), instr = Tensor::uniform({2, 12}, rng, -1, 1);
  Tensor hidden = Tensor::zeros({B, T, 12}), pooled = Tensor::zeros({B, 12}), target = Tensor::zeros({B, 2, 3});
  const float c[6] = {0.6f, -0.3f, 0.5f, 0.2f, 0.7f, -0.4f};
  for (int64_t b = 0; b < B; ++b) {
    for (int64_t i = 0; i < T * 12; ++i) hidden.data()[b * T * 12 + i] = one.data()[i];
    for (int64_t i = 0; i < 12; ++i) pooled.data()[b * 12 + i] = instr.data()[(b % 2) * 12 + i];
    for (int64_t i = 0; i < 6; ++i) target.data()[b * 6 + i] = (b % 2 ? -1.0f : 1.0f) * c[i];
  }
  std::vector<int64_t> plen(B, T);
  AdamWConfig oc;
  oc.weight_decay = 0.0f;
  AdamW opt({ParamGroup{head.parameters(), 0.0f, 1.0f}}, oc);
  float l1 = 0;
  for (int s = 0; s < steps; ++s) {
    opt.zero_grad();
    Tensor loss = l1_loss(head.forward(hidden, plen, rng, Tensor(), text ? pooled : Tensor()), target);
    loss.backward();
    opt.step(3e-3f);
    l1 = loss.item();
  }
  return l1;
}

}  // namespace

TEST(ActionHeadText, LearnsChunksThatOnlyTheInstructionTellsApart) {
  // Mean |target| is 0.45; without the instruction the best constant is 0 (L1 0.45), with it the head fits both.
  const float with = fit(true, 200), without = fit(false, 200);
  EXPECT_LT(with, 0.05f);
  EXPECT_GT(without, 0.4f);
}

TEST(ActionHeadText, ParametersShapesAndMisuse) {
  Rng rng(1);
  ActionHead with(small_head(true), rng), without(small_head(false), rng);
  int64_t n = 0;
  for (auto& p : with.parameters()) n += p.numel();
  EXPECT_EQ(n, small_head(true).num_parameters());
  EXPECT_EQ(small_head(true).num_parameters() - small_head(false).num_parameters(), 12 * 16 + 16);  // text_proj
  with.eval();
  NoGradGuard ng;
  Tensor hidden = Tensor::uniform({2, 5, 12}, rng, -1, 1), text = Tensor::uniform({2, 12}, rng, -1, 1);
  Tensor y = with.forward(hidden, {5, 3}, rng, Tensor(), text);
  EXPECT_EQ(y.shape(), (Shape{2, 2, 3}));
  Tensor other = Tensor::uniform({2, 12}, rng, -1, 1);
  Tensor y2 = with.forward(hidden, {5, 3}, rng, Tensor(), other);
  EXPECT_GT(std::abs(y2.data()[0] - y.data()[0]) + std::abs(y2.data()[6] - y.data()[6]), 1e-4f);
  EXPECT_THROW(with.forward(hidden, {5, 3}, rng), rynn::InternalError);                             // text missing
  EXPECT_THROW(without.forward(hidden, {5, 3}, rng, Tensor(), text), rynn::InternalError);          // not expected
  EXPECT_THROW(with.forward(hidden, {5, 3}, rng, Tensor(), Tensor::zeros({2, 7})), rynn::InternalError);  // width
}

TEST(ActionWorldModelText, PoolWeightsAverageTheTextPositionsOfEachPrefix) {
  // Text ids are [10, 20). Row 0: bos 1, text 12 13 14, then 30 31; row 1: bos, text 10, then 40, text 19 past its
  // prefix; row 2: no text.
  Tensor ids = Tensor::from_i64({1, 12, 13, 14, 30, 31,  //
                                 1, 10, 40, 19, 40, 40,  //
                                 1, 30, 30, 30, 30, 30},
                                {3, 6});
  Tensor w = ActionWorldModel::text_pool_weights(ids, {2, 0, 1}, {4, 6, 3}, 10, 20);  // (3, 1, 6)
  ASSERT_EQ(w.shape(), (Shape{3, 1, 6}));
  const float want[18] = {0, 0, 0, 0, 0, 0,                    // sample 2 has no text
                          0, 1.f / 3, 1.f / 3, 1.f / 3, 0, 0,  // sample 0, prefix 6
                          0, 1, 0, 0, 0, 0};                   // sample 1, prefix 3: the 19 at t 3 is outside
  for (int i = 0; i < 18; ++i) EXPECT_FLOAT_EQ(w.data()[i], want[i]) << i;
}

TEST(ActionWorldModelText, PredictActionsFeedsTheHeadTheMeanStateOfTheTextTokens) {
  // A tiny model with the text path: its chunk equals the head run by hand on the decoder states with the mean
  // of the states at the two text positions (ids 12 and 17 in [10, 20)), and differs from the head given the
  // mean over all positions.
  ActionWorldModelConfig c = test::small_model(12, 1, true);
  Rng rng(5);
  ActionWorldModel m(c, rng);
  m.eval();
  NoGradGuard ng;
  Tensor ids = Tensor::from_i64({1, 12, 17, 30, 31, 32}, {1, 6});
  Tensor mask = Tensor::from_u8(std::vector<uint8_t>(36, 1), {1, 6, 6});
  Rng r0(0);
  Tensor y = m.predict_actions(ids, mask, {6}, r0).contiguous();
  Tensor h = m.decoder.forward(ids, mask, Tensor(), false).hidden.contiguous();  // (1, 6, 12)
  Tensor text = Tensor::zeros({1, 12}), all = Tensor::zeros({1, 12});
  for (int64_t t = 0; t < 6; ++t)
    for (int64_t j = 0; j < 12; ++j) {
      if (t == 1 || t == 2) text.data()[j] += h.data()[t * 12 + j] / 2;
      all.data()[j] += h.data()[t * 12 + j] / 6;
    }
  Tensor want = m.action_head->forward(h, {6}, r0, Tensor(), text).contiguous();
  Tensor wrong = m.action_head->forward(h, {6}, r0, Tensor(), all).contiguous();
  float d_wrong = 0;
  ASSERT_EQ(y.numel(), 6);
  for (int64_t i = 0; i < 6; ++i) {
    EXPECT_NEAR(y.data()[i], want.data()[i], 1e-5f) << i;
    d_wrong += std::abs(y.data()[i] - wrong.data()[i]);
  }
  EXPECT_GT(d_wrong, 1e-3f);
}

namespace {

// A tiny action-world model trained on prompts [bos, 12, 13, X, 14, 40 random "image" ids] whose chunk is +c for
// X = 15 and -c for X = 16: only one text token tells the two apart, among many that vary at random. Returns the
// L1 of the last 20 steps.
// Scale: the decoder width and depth, the prompt length T (5 text + T-5 image ids), the learning rate, and the
// Action Transformer of the small benchmark (d_head 128, 2 layers, 4 heads, dropout 0.1; and 8 decoder heads)
// instead of the test's.
struct FitScale {
  int64_t d_model = 16, layers = 2, T = 45;
  float lr = 2e-3f;
  bool real_head = false;
};

float fit_one_token(bool text, int steps, float noise = 0.0f, FitScale sc = {}) {
  ActionWorldModelConfig c = test::small_model(sc.d_model, sc.layers, text);
  if (sc.real_head) {
    c.decoder.heads = 8;
    c.head.d_head = 128;
    c.head.layers = 2;
    c.head.heads = 4;
    c.head.ffn = 512;
    c.head.mlp_hidden = 128;
    c.head.dropout = 0.1f;
  }
  Rng rng(7);
  ActionWorldModel m(c, rng);
  m.train();
  const int64_t B = 8, T = sc.T;
  const float cv[6] = {0.6f, -0.3f, 0.5f, 0.2f, 0.7f, -0.4f};
  AdamWConfig oc;
  oc.weight_decay = 0.0f;
  AdamW opt({ParamGroup{m.parameters(), 0.0f, 1.0f}}, oc);
  Tensor mask = causal_mask(B, T);
  double tail = 0;
  for (int s = 0; s < steps; ++s) {
    std::vector<int64_t> ids(B * T);
    std::vector<float> target(B * 6);
    for (int64_t b = 0; b < B; ++b) {
      const bool plus = (b + s) % 2 == 0;
      const int64_t head[5] = {1, 12, 13, plus ? 15 : 16, 14};
      for (int64_t t = 0; t < T; ++t) ids[b * T + t] = t < 5 ? head[t] : 30 + (int64_t)(rng.uniform() * 34) % 34;
      for (int i = 0; i < 6; ++i) target[b * 6 + i] = (plus ? 1.0f : -1.0f) * cv[i] + noise * (float)rng.uniform(-1, 1);
    }
    ActionWorldModelBatch batch;
    batch.ids = Tensor::from_i64(ids, {B, T});
    batch.labels = Tensor::from_i64(std::vector<int64_t>(B * T, -100), {B, T});
    batch.loss_kind = Tensor::from_i64(std::vector<int64_t>(B * T, 0), {B, T});
    batch.mask = mask;
    batch.prefix_len.assign(B, T);
    batch.actions = Tensor::from(target, {B, 2, 3});
    opt.zero_grad();
    auto L = m.forward(batch, rng);
    L.total.backward();
    opt.step(sc.lr);
    if (s >= steps - 20) tail += L.l1.item() / 20;
  }
  return (float)tail;
}

}  // namespace

// The whole path, decoder and head, learns a chunk that one text token decides (the constant floor is 0.45): with
// the pooled-text path, and through the head's attention alone. RYNN_TEXT_NOISE_SWEEP=1 also prints the same fit
// with uniform noise of half-width 0.5 and 1 added to the targets (best possible L1: 0.25 and 0.5), a diagnostic
// quoted in docs/RESULTS.md. RYNN_TEXT_SCALE_SWEEP=1 prints the fit at the small benchmark's width, depth, prompt
// length and head, one change at a time (minutes).
TEST(ActionWorldModelText, LearnsAChunkThatOneTextTokenDecides) {
  const float with = fit_one_token(true, 300), without = fit_one_token(false, 300);
  std::printf("L1 of the last 20 of 300 steps: with the text path %.4f, without %.4f (floor 0.45)\n", with, without);
  EXPECT_LT(with, 0.1f);
  EXPECT_LT(without, 0.1f);
  if (std::getenv("RYNN_TEXT_NOISE_SWEEP"))
    for (float noise : {0.5f, 1.0f})
      for (int steps : {300, 1000})
        std::printf("noise %.1f, %d steps: with %.4f, without %.4f\n", noise, steps, fit_one_token(true, steps, noise),
                    fit_one_token(false, steps, noise));
  if (std::getenv("RYNN_TEXT_SCALE_SWEEP"))  // toward the small benchmark's model, one change at a time
    for (FitScale sc : {FitScale{16, 2, 300, 2e-3f, false}, FitScale{256, 6, 45, 5e-4f, false},
                        FitScale{256, 6, 45, 5e-4f, true}, FitScale{256, 6, 300, 5e-4f, true}}) {
      const float w = fit_one_token(true, 300, 0.0f, sc);
      std::printf("d %lld, %lld layers, T %lld, lr %.0e, %s head, 300 steps: with the text path %.4f\n",
                  (long long)sc.d_model, (long long)sc.layers, (long long)sc.T, sc.lr, sc.real_head ? "benchmark" : "test", w);
      std::fflush(stdout);
    }
}
