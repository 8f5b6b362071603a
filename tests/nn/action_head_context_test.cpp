// The Action Transformer's optional extra context position (ActionWorldModelConfig::act_start_id,
// model.head_context: act_start): the first action block's start token, right after the prefix. Training (a whole
// sequence) and inference (the prefix and that token) must hand the head the same decoder states.
#include <gtest/gtest.h>

#include <cmath>

#include "core/autograd.h"
#include "core/check.h"
#include "nn/action_world_model.h"
#include "nn/attention_mask.h"
#include "tests/nn/small_head.h"

using namespace rynn;
using namespace rynn::nn;

namespace {

constexpr int64_t kStart = 5;  // the action-start id of these tests

// Two VLA rows of T 12: row 0 has a prefix of 6 (bos, text 12 13, "image" ids), row 1 of 7; the start token
// follows each prefix, then "action" ids 40.. fill the rest.
Tensor two_rows(int64_t T) {
  std::vector<int64_t> ids(2 * T);
  const int64_t plen[2] = {6, 7};
  for (int64_t r = 0; r < 2; ++r)
    for (int64_t t = 0; t < T; ++t)
      ids[r * T + t] = t == 0 ? 1 : t < 3 ? 11 + t + r : t < plen[r] ? 30 + (t * 7 + r * 3) % 9
                     : t == plen[r] ? kStart : 40 + (t + r) % 8;
  return Tensor::from_i64(ids, {2, T});
}

Tensor first_cols(const Tensor& ids, int64_t row, int64_t n) {
  Tensor c = ids.contiguous();
  const int64_t T = ids.size(1);
  return Tensor::from_i64(std::vector<int64_t>(c.data_i64() + row * T, c.data_i64() + row * T + n), {1, n});
}

}  // namespace

TEST(ActionHeadContext, TrainingAndInferenceGiveTheHeadTheSameStartTokenState) {
  ActionWorldModelConfig c = test::small_model(12, 2, false);
  c.act_start_id = kStart;
  ActionWorldModelConfig plain = c;
  plain.act_start_id = -1;
  Rng r1(4), r2(4);
  ActionWorldModel m(c, r1), p(plain, r2);  // the same weights, the context differs
  m.eval();
  p.eval();
  NoGradGuard ng;
  const int64_t B = 2, T = 12;
  Rng rng(7);
  ActionWorldModelBatch b;
  b.ids = two_rows(T);
  b.labels = Tensor::from_i64(std::vector<int64_t>(B * T, -100), {B, T});
  b.loss_kind = Tensor::from_i64(std::vector<int64_t>(B * T, 0), {B, T});
  b.mask = causal_mask(B, T);
  b.prefix_len = {6, 7};
  b.actions = Tensor::uniform({B, 2, 3}, rng, -1, 1);
  const float train_l1 = m.forward(b, rng).l1.item(), plain_l1 = p.forward(b, rng).l1.item();

  // Inference: each row's prefix and its start token alone, under a causal mask.
  double sum = 0, moved = 0;
  for (int64_t r = 0; r < B; ++r) {
    const int64_t P = b.prefix_len[r];
    Tensor ids = first_cols(b.ids, r, P + 1);
    Tensor y = m.predict_actions(ids, causal_mask(1, P + 1), {P}, rng).contiguous();  // (1, 2, 3)
    Tensor y0 = p.predict_actions(first_cols(b.ids, r, P), causal_mask(1, P), {P}, rng).contiguous();
    Tensor want = b.actions.contiguous();
    for (int64_t i = 0; i < 6; ++i) {
      sum += std::abs(y.data()[i] - want.data()[r * 6 + i]);
      moved += std::abs(y.data()[i] - y0.data()[i]);
    }
  }
  EXPECT_NEAR(train_l1, sum / 12, 1e-5);  // the L1 of training is the L1 of the chunks predicted at inference
  EXPECT_GT(moved / 12, 1e-3);            // and the start token's state changes the chunk
  EXPECT_GT(std::abs(train_l1 - plain_l1), 1e-4f);

  // A prompt without the start token after its prefix is refused, in training and at inference.
  EXPECT_THROW(m.predict_actions(first_cols(b.ids, 0, 6), causal_mask(1, 6), {6}, rng), rynn::InternalError);
  EXPECT_THROW(m.predict_actions(first_cols(b.ids, 1, 8), causal_mask(1, 8), {6}, rng), rynn::InternalError);
  b.prefix_len = {5, 7};
  EXPECT_THROW(m.forward(b, rng), rynn::InternalError);
}
