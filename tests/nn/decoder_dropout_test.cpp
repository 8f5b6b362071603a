// The decoder's residual dropout (`model.dropout`): off it is exactly the plain block; at p = 1 every layer adds
// nothing, so the output is the final norm of the embedding; its masks follow the dropout Rng and backpropagate.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "core/autograd.h"
#include "core/ops/reduce.h"
#include "core/rng.h"
#include "nn/attention_mask.h"
#include "nn/decoder.h"

using namespace rynn;
using namespace rynn::nn;

namespace {
DecoderConfig tiny(float dropout) {
  DecoderConfig c;
  c.vocab = 40;
  c.d_model = 16;
  c.layers = 2;
  c.heads = 2;
  c.ffn = 24;
  c.dropout = dropout;
  return c;
}
Tensor ids() { return Tensor::from_i64({3, 7, 1, 12, 30, 5, 9, 2, 8, 21, 4, 6}, {2, 6}); }
std::vector<float> values(const Tensor& t) {
  Tensor c = t.contiguous();
  return std::vector<float>(c.data(), c.data() + c.numel());
}
std::vector<uint64_t> state(const Rng& r) {
  std::vector<uint64_t> s(4);
  r.get_state(s.data());
  return s;
}
}  // namespace

TEST(DecoderDropout, OffIsExactlyThePlainBlock) {
  Rng init(1);
  Decoder m(tiny(0.3f), init);
  Tensor mask = causal_mask(2, 6);
  NoGradGuard ng;
  m.eval();
  const auto plain = values(m.forward(ids(), mask).logits);
  Rng drop(5);
  EXPECT_EQ(values(m.forward(ids(), mask, Tensor(), true, &drop).logits), plain) << "eval mode: no dropout";
  m.train();
  EXPECT_EQ(values(m.forward(ids(), mask).logits), plain) << "training mode without a dropout Rng: no dropout";
  EXPECT_NE(values(m.forward(ids(), mask, Tensor(), true, &drop).logits), plain) << "training mode with one: dropout";

  // dropout 0 in training mode: the plain block, and no number drawn (runs without dropout keep their streams).
  Rng init0(1);
  Decoder z(tiny(0.0f), init0);
  z.train();
  Rng drop0(5);
  const auto before = state(drop0);
  EXPECT_EQ(values(z.forward(ids(), mask, Tensor(), true, &drop0).logits), plain);
  EXPECT_EQ(state(drop0), before);
}

TEST(DecoderDropout, AtOneTheLayersAddNothing) {
  Rng init(2);
  Decoder m(tiny(1.0f), init);
  m.train();
  Tensor mask = causal_mask(2, 6);
  NoGradGuard ng;
  Rng drop(3);
  auto out = m.forward(ids(), mask, Tensor(), true, &drop);
  const auto want = values(m.model.norm.forward(m.model.embed_tokens.forward(ids())));
  const auto got = values(out.hidden);
  ASSERT_EQ(got.size(), want.size());
  for (size_t i = 0; i < got.size(); ++i) EXPECT_FLOAT_EQ(got[i], want[i]) << i;
  m.eval();
  EXPECT_NE(values(m.forward(ids(), mask).hidden), want) << "the layers do add something without dropout";
}

TEST(DecoderDropout, MasksFollowTheRngAndBackpropagate) {
  Rng init(4);
  Decoder m(tiny(0.5f), init);
  m.train();
  Tensor mask = causal_mask(2, 6);
  std::vector<float> first, again, other;
  {
    NoGradGuard ng;
    Rng a(7), b(7), c(8);
    first = values(m.forward(ids(), mask, Tensor(), true, &a).logits);
    again = values(m.forward(ids(), mask, Tensor(), true, &b).logits);
    other = values(m.forward(ids(), mask, Tensor(), true, &c).logits);
  }
  EXPECT_EQ(first, again);
  EXPECT_NE(first, other);
  Rng d(7);
  Tensor loss = sum(m.forward(ids(), mask, Tensor(), true, &d).logits);
  double want = 0, scale = 0;
  for (float v : first) want += v, scale += std::fabs(v);
  EXPECT_NEAR(loss.item(), want, 1e-5 * scale) << "the same masks with and without the tape";
  loss.backward();
  for (auto* l : {m.model.layers[0].get(), m.model.layers[1].get()}) {
    ASSERT_TRUE(l->mlp.down_proj.weight.grad().defined());
    ASSERT_TRUE(l->self_attn.o_proj.weight.grad().defined());
  }
}
