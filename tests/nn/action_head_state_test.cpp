// The Action Transformer's optional state token (ActionHeadConfig::state_dim, model.head_state): a head given the
// state learns a chunk that only the state determines, one without it cannot; shapes and misuse are errors.
#include <gtest/gtest.h>

#include <cmath>

#include "core/autograd.h"
#include "core/check.h"
#include "core/ops/loss.h"
#include "core/optim.h"
#include "nn/action_head.h"
#include "tests/nn/small_head.h"

using namespace rynn;
using namespace rynn::nn;

namespace {

using test::small_head;

// Trains a head for `steps` AdamW steps on one batch where every sample has the same decoder states but its own
// state, and the target chunk is a function of the state alone; returns the final L1.
float fit(int64_t state_dim, int steps) {
  const int64_t B = 32, T = 5, S = 4;
  Rng rng(3);
  ActionHead head(small_head(state_dim), rng);
  head.train();
  Tensor one = Tensor::uniform({1, T, 12}, rng, -1, 1);
  Tensor hidden = Tensor::zeros({B, T, 12});
  for (int64_t b = 0; b < B; ++b)
    for (int64_t i = 0; i < T * 12; ++i) hidden.data()[b * T * 12 + i] = one.data()[i];
  Tensor state = Tensor::uniform({B, S}, rng, -1, 1);
  Tensor target = Tensor::zeros({B, 2, 3});
  for (int64_t b = 0; b < B; ++b)
    for (int64_t k = 0; k < 2; ++k)
      for (int64_t d = 0; d < 3; ++d)
        target.data()[(b * 2 + k) * 3 + d] = 0.8f * state.data()[b * S + d] * (k == 0 ? 1.0f : -0.5f);
  std::vector<int64_t> plen(B, T);
  AdamWConfig oc;
  oc.weight_decay = 0.0f;
  AdamW opt({ParamGroup{head.parameters(), 0.0f, 1.0f}}, oc);
  float l1 = 0;
  for (int s = 0; s < steps; ++s) {
    opt.zero_grad();
    Tensor pred = head.forward(hidden, plen, rng, state_dim > 0 ? state : Tensor());
    Tensor loss = l1_loss(pred, target);
    loss.backward();
    opt.step(3e-3f);
    l1 = loss.item();
  }
  return l1;
}

}  // namespace

TEST(ActionHeadState, LearnsAChunkThatOnlyTheStateDetermines) {
  // Mean |target| is 0.8 * 0.5 * (1 + 0.5) / 2 = 0.3; a head without the state can do no better than the
  // per-element median (about that); with the state it fits the map.
  const float with = fit(4, 300), without = fit(0, 300);
  EXPECT_LT(with, 0.06f);
  EXPECT_GT(without, 0.2f);
}

TEST(ActionHeadState, ParametersShapesAndMisuse) {
  Rng rng(1);
  ActionHead with(small_head(4), rng), without(small_head(0), rng);
  int64_t n = 0;
  for (auto& p : with.parameters()) n += p.numel();
  EXPECT_EQ(n, small_head(4).num_parameters());
  EXPECT_EQ(small_head(4).num_parameters() - small_head(0).num_parameters(), 4 * 16 + 16);  // state_proj
  bool found = false;
  for (auto& [name, p] : with.named_parameters()) found |= name == "state_proj.weight";
  EXPECT_TRUE(found);
  with.eval();
  without.eval();
  NoGradGuard ng;
  Tensor hidden = Tensor::uniform({2, 5, 12}, rng, -1, 1);
  Tensor state = Tensor::uniform({2, 4}, rng, -1, 1);
  Tensor y = with.forward(hidden, {5, 3}, rng, state);
  EXPECT_EQ(y.shape(), (Shape{2, 2, 3}));
  // The state token changes the output; padding beyond a sample's prefix still does not.
  Tensor other = Tensor::uniform({2, 4}, rng, -1, 1);
  Tensor y2 = with.forward(hidden, {5, 3}, rng, other);
  EXPECT_GT(std::abs(y2.data()[0] - y.data()[0]) + std::abs(y2.data()[6] - y.data()[6]), 1e-4f);
  Tensor h2 = hidden.clone();
  for (int64_t i = 3 * 12; i < 5 * 12; ++i) h2.data()[5 * 12 + i] += 5.0f;  // sample 1's padding rows 3, 4
  Tensor y3 = with.forward(h2, {5, 3}, rng, state);
  for (int64_t i = 6; i < 12; ++i) EXPECT_NEAR(y3.data()[i], y.data()[i], 1e-5) << i;
  EXPECT_THROW(with.forward(hidden, {5, 3}, rng), rynn::InternalError);             // state missing
  EXPECT_THROW(without.forward(hidden, {5, 3}, rng, state), rynn::InternalError);   // state not expected
  EXPECT_THROW(with.forward(hidden, {5, 3}, rng, Tensor::zeros({2, 3})), rynn::InternalError);  // wrong size
}
