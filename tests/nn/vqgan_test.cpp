// VQ-GAN against the PyTorch fixture (forward, code indices, every gradient), quantiser options, losses.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "core/autograd.h"
#include "core/ops/elementwise.h"
#include "core/ops/loss.h"
#include "core/ops/reduce.h"
#include "nn/vq/losses.h"
#include "nn/vq/vqgan.h"
#include "nn_fixture.h"

using namespace rynn;
using namespace rynn::nn::vq;
using rynn::test::expect_close;

namespace {
VqGanConfig tiny_from(const nlohmann::json& j) {
  VqGanConfig c;
  c.resolution = j["resolution"];
  c.channels = j["channels"];
  c.channel_mult = j["channel_mult"].get<std::vector<int64_t>>();
  c.res_blocks = j["res_blocks"];
  c.attention = j["attention"];
  c.z_channels = j["z_channels"];
  c.code_dim = j["code_dim"];
  c.codebook = j["codebook"];
  c.groups = j["groups"];
  c.beta = j["beta"];
  return c;
}
}  // namespace

TEST(VqGan, ForwardAndEveryGradientMatchTorch) {
  std::map<std::string, std::string> meta;
  auto fx = load_safetensors(rynn::test::nn_fixture("vqgan_tiny.safetensors"), &meta);
  VqGanConfig c = tiny_from(nlohmann::json::parse(meta.at("config")));
  Rng rng(0);
  VqGan m(c, rng);
  auto w = rynn::test::with_prefix(fx, "weight.");
  ASSERT_EQ(w.size(), m.named_parameters().size());
  m.load_state_dict(w);
  EXPECT_EQ(m.num_parameters(), c.num_parameters());
  auto o = m.forward(fx.at("x"), rng);
  EXPECT_EQ(o.indices.to_vector_i64(), fx.at("indices").to_vector_i64());
  expect_close(o.recon, fx.at("recon"), 1e-4, 1e-4, "recon");
  EXPECT_NEAR(o.q.loss.item(), fx.at("qloss").to_vector()[0], 1e-5);
  Tensor loss = add(l1_loss(o.recon, fx.at("x")), o.q.loss);
  EXPECT_NEAR(loss.item(), fx.at("loss").to_vector()[0], 1e-5);
  loss.backward();
  auto g = rynn::test::with_prefix(fx, "grad.");
  for (auto& [n, p] : m.named_parameters()) expect_close(p.grad(), g.at(n), 2e-5, 2e-4, "grad " + n);
  // encode -> decode reproduces the forward reconstruction.
  m.eval();
  Tensor idx = m.encode(fx.at("x"), rng);
  EXPECT_EQ(idx.to_vector_i64(), fx.at("indices").to_vector_i64());
  NoGradGuard ng;
  expect_close(m.decode(idx, rng), fx.at("recon"), 1e-4, 1e-4, "decode(encode(x))");
}

TEST(VqGan, TiersGiveTheirCodeGrids) {
  Rng rng(1);
  VqGanConfig tiny;  // defaults: 32x32 -> 4x4
  tiny.channels = 8;
  tiny.z_channels = 8;
  tiny.code_dim = 4;
  VqGan t(tiny, rng);
  EXPECT_EQ(t.encode(Tensor::uniform({1, 3, 32, 32}, rng, -1, 1), rng).shape(), (Shape{1, 4, 4}));
  VqGanConfig small = tiny;
  small.resolution = 64;
  small.codebook = 1024;
  small.attention = true;
  EXPECT_EQ(small.grid(), 8);
  VqGan s(small, rng);
  EXPECT_EQ(s.encode(Tensor::uniform({1, 3, 64, 64}, rng, -1, 1), rng).shape(), (Shape{1, 8, 8}));
  EXPECT_EQ(s.num_parameters(), small.num_parameters());
}

TEST(Quantizer, EmaMovesCodesTowardTheirInputsAndDeadCodesRestart) {
  VqGanConfig c;
  c.code_dim = 2;
  c.codebook = 4;
  c.ema = true;
  c.ema_decay = 0.5f;
  c.restart_dead_codes = true;
  c.dead_after = 2;
  Rng rng(3);
  VectorQuantizer q(c, rng);
  // Every input is (3, 3): one code takes them all; EMA pulls it to (3, 3); the others go idle and restart
  // onto an input after 2 steps.
  Tensor z = Tensor::full({1, 2, 2, 2}, 3.0f);
  int64_t restarted = 0;
  for (int s = 0; s < 6; ++s) restarted += q.forward(z, rng).restarted;
  EXPECT_GE(restarted, 3);
  auto e = q.embedding.weight.to_vector();
  int at_input = 0;
  for (int k = 0; k < 4; ++k) at_input += std::fabs(e[2 * k] - 3.0f) < 0.3f && std::fabs(e[2 * k + 1] - 3.0f) < 0.3f;
  EXPECT_GE(at_input, 2);
  // With EMA the loss is the commitment term only: beta * mean((z - e)^2).
  auto o = q.forward(z, rng);
  auto zq = o.z_q.to_vector();
  double mse = 0;
  for (float v : zq) mse += (v - 3.0) * (v - 3.0) / zq.size();
  EXPECT_NEAR(o.loss.item(), 0.25 * mse, 1e-6);
}

TEST(Quantizer, L2CodesAreUnitVectorsAndStraightThroughPassesGradient) {
  VqGanConfig c;
  c.code_dim = 3;
  c.codebook = 8;
  c.l2_codes = true;
  Rng rng(4);
  VectorQuantizer q(c, rng);
  Tensor z = Tensor::randn({2, 3, 2, 2}, rng);
  z.requires_grad_(true);
  auto o = q.forward(z, rng);
  auto v = o.z_q.to_vector();
  for (int n = 0; n < 2; ++n)
    for (int p = 0; p < 4; ++p) {
      double s = 0;
      for (int ch = 0; ch < 3; ++ch) s += v[(n * 3 + ch) * 4 + p] * v[(n * 3 + ch) * 4 + p];
      EXPECT_NEAR(s, 1.0, 1e-5);
    }
  sum(o.z_q).backward();
  ASSERT_TRUE(z.grad().defined());
  double gs = 0;
  for (float g : z.grad().to_vector()) gs += std::fabs(g);
  EXPECT_GT(gs, 0.0);  // the gradient reaches z through the normalisation
}

TEST(VqLosses, PerceptualIsZeroOnlyForEqualImagesAndHingeLossesHaveTheirValues) {
  Rng rng(5);
  PerceptualLoss perc;
  Tensor x = Tensor::uniform({2, 3, 16, 16}, rng, -1, 1);
  EXPECT_NEAR(perc(x, x).item(), 0.0, 1e-7);
  Tensor y = add(x, Tensor::randn({2, 3, 16, 16}, rng, 0.3f));
  float far = perc(x, y).item(), near = perc(x, add(x, Tensor::randn({2, 3, 16, 16}, rng, 0.03f))).item();
  EXPECT_GT(far, near);
  EXPECT_GT(near, 0.0f);
  // hinge: real logits 2 and 0.5 -> mean(relu(1 - r)) = 0.25; fake -2 and 0 -> mean(relu(1 + f)) = 0.5.
  Tensor r = Tensor::from({2.0f, 0.5f}, {2}), f = Tensor::from({-2.0f, 0.0f}, {2});
  EXPECT_NEAR(hinge_d_loss(r, f).item(), 0.75, 1e-6);
  EXPECT_NEAR(hinge_g_loss(f).item(), 1.0, 1e-6);
  EXPECT_EQ(leaky_relu(Tensor::from({-1.0f, 2.0f}, {2})).to_vector(), (std::vector<float>{-0.2f, 2.0f}));
  PatchDiscriminator d(3, 8, 2, rng);
  EXPECT_EQ(d.forward(Tensor::uniform({1, 3, 32, 32}, rng, -1, 1)).shape(), (Shape{1, 1, 7, 7}));  // 32 -> 16 -> 8, then 4x4 stride 1 pad 1
}
