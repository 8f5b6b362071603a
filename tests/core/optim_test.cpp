// AdamW against PyTorch (fixture from tests/reference/core_optim_make_fixtures.py), SGD, clipping, schedules.
#include <gtest/gtest.h>

#include <cmath>

#include "core/ops.h"
#include "core/optim.h"
#include "core/safetensors.h"

using namespace rynn;

static std::string fixture(const std::string& name) { return std::string(RYNN_SOURCE_DIR) + "/tests/fixtures/core/" + name; }

TEST(AdamW, TenStepsOfAnMlpMatchPyTorch) {
  auto f = load_safetensors(fixture("adamw_mlp.safetensors"));
  Tensor w1 = f["init.l1.weight"].clone(), b1 = f["init.l1.bias"].clone();
  Tensor w2 = f["init.l2.weight"].clone(), b2 = f["init.l2.bias"].clone();
  for (Tensor* t : {&w1, &b1, &w2, &b2}) t->requires_grad_();
  AdamW opt({ParamGroup{{w1, w2}, 0.1f}, ParamGroup{{b1, b2}, 0.0f}}, AdamWConfig{1e-2f, 0.9f, 0.95f, 1e-8f, 0.0f});
  auto expected = f["losses"].to_vector();
  ASSERT_EQ(expected.size(), 10u);
  for (int step = 0; step < 10; ++step) {
    opt.zero_grad();
    Tensor pred = linear(silu(linear(f["x"], w1, b1)), w2, b2);
    Tensor d = sub(pred, f["y"]);
    Tensor loss = mean(mul(d, d));
    EXPECT_NEAR(loss.item(), expected[step], 1e-5 * std::fabs(expected[step])) << "step " << step;
    loss.backward();
    opt.step(1e-2f);
  }
  auto fw = f["final.l1.weight"].to_vector(), w = w1.to_vector();
  for (size_t i = 0; i < w.size(); ++i) EXPECT_NEAR(w[i], fw[i], 1e-5);
  EXPECT_EQ(opt.steps(), 10);
}

TEST(AdamW, StateRoundTripContinuesIdentically) {
  Rng rng(3);
  Tensor a = Tensor::randn({5}, rng), b = a.clone();
  a.requires_grad_();
  b.requires_grad_();
  AdamW oa({ParamGroup{{a}, 0.01f}}, {}), ob({ParamGroup{{b}, 0.01f}}, {});
  for (int s = 0; s < 3; ++s) {
    oa.zero_grad();
    sum(mul(a, a)).backward();
    oa.step(0.1f);
  }
  // b: load a's weights and optimizer state, then both take one more step.
  std::copy(a.data(), a.data() + 5, b.data());
  ob.load_state(oa.state());
  oa.zero_grad();
  sum(mul(a, a)).backward();
  oa.step(0.1f);
  sum(mul(b, b)).backward();
  ob.step(0.1f);
  EXPECT_EQ(a.to_vector(), b.to_vector());
}

TEST(Optim, ClipGradNormScalesToMax) {
  Tensor a = Tensor::from({3, 0}, {2}), b = Tensor::from({4}, {1});
  a.requires_grad_();
  b.requires_grad_();
  a.set_grad(Tensor::from({3, 0}, {2}));
  b.set_grad(Tensor::from({4}, {1}));
  float n = clip_grad_norm({a, b}, 1.0f);
  EXPECT_NEAR(n, 5.0f, 1e-6);
  EXPECT_NEAR(a.grad().to_vector()[0], 0.6f, 1e-5);
  EXPECT_NEAR(b.grad().to_vector()[0], 0.8f, 1e-5);
}

TEST(Optim, SgdMomentumFollowsTorchConvention) {
  Tensor p = Tensor::from({1.0f}, {1});
  p.requires_grad_();
  SGD opt({ParamGroup{{p}, 0.0f}}, 0.9f);
  p.set_grad(Tensor::from({1.0f}, {1}));
  opt.step(0.1f);  // buf = 1, p = 0.9
  opt.step(0.1f);  // buf = 1.9, p = 0.71
  EXPECT_NEAR(p.to_vector()[0], 0.71f, 1e-6);
}

TEST(Optim, WarmupThenCosine) {
  LrSchedule s;
  s.kind = LrSchedule::Kind::Cosine;
  s.base_lr = 1.0f;
  s.warmup_steps = 4;
  s.total_steps = 14;
  EXPECT_FLOAT_EQ(s.at(0), 0.25f);
  EXPECT_FLOAT_EQ(s.at(3), 1.0f);
  EXPECT_FLOAT_EQ(s.at(4), 1.0f);
  EXPECT_NEAR(s.at(9), 0.5f, 1e-6);
  EXPECT_NEAR(s.at(14), 0.0f, 1e-6);
  s.kind = LrSchedule::Kind::Constant;
  EXPECT_FLOAT_EQ(s.at(100), 1.0f);
}
