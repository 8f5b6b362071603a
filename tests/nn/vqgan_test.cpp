// VQ-GAN against the PyTorch fixture (forward, code indices, every gradient), quantiser options, losses.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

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

// A flat grey image with one 2x2 red square: the square and its rim get the weight, the far table stays at 1;
// an error on the square costs (with strength 4) several times the same error on the table, and strength 0 is
// the plain L1.
TEST(VqLosses, DetailWeightsRaiseSmallObjectsAndWeightedL1IsAWeightedMean) {
  const int64_t H = 16, W = 16;
  std::vector<float> px(3 * H * W, 0.2f);
  for (int64_t y = 7; y < 9; ++y)
    for (int64_t x = 7; x < 9; ++x) px[0 * H * W + y * W + x] = 0.9f;  // red channel only
  Tensor img = Tensor::from(px, {1, 3, H, W});
  Tensor w = detail_weights(img, 4.0f);
  ASSERT_EQ(w.shape(), (Shape{1, 1, H, W}));
  auto wv = w.to_vector();
  EXPECT_FLOAT_EQ(wv[0], 1.0f);              // corner: its 5x5 window is flat
  EXPECT_FLOAT_EQ(wv[2 * W + 12], 1.0f);     // far from the square
  EXPECT_GT(wv[7 * W + 7], 20.0f);           // on the square: d = (0.7 - 2.8/25) / 3, mean d small
  double mean_w = 0;
  for (float v : wv) mean_w += v;
  EXPECT_NEAR(mean_w / (H * W), 5.0, 1e-4);  // 1 + strength * mean(d / mean d)
  // By hand at (7, 7): d = |0.9 - (0.2 * 21 + 0.9 * 4) / 25| / 3 = 0.088 (only the red channel differs).
  double d77 = std::fabs(0.9 - (0.2 * 21 + 0.9 * 4) / 25.0) / 3.0;
  double dsum = 0;
  for (int64_t y = 0; y < H; ++y)
    for (int64_t x = 0; x < W; ++x) {
      double s = 0;
      for (int64_t dy = -2; dy <= 2; ++dy)
        for (int64_t dx = -2; dx <= 2; ++dx) {
          int64_t yy = std::clamp<int64_t>(y + dy, 0, H - 1), xx = std::clamp<int64_t>(x + dx, 0, W - 1);
          s += px[yy * W + xx];
        }
      dsum += std::fabs(px[y * W + x] - s / 25.0) / 3.0;
    }
  EXPECT_NEAR(wv[7 * W + 7], 1.0 + 4.0 * d77 / (dsum / (H * W)), 1e-3);

  // weighted_l1: strength 0 is l1_loss; an error on the square costs more than on the table.
  Rng rng(9);
  Tensor pred = add(img, Tensor::randn({1, 3, H, W}, rng, 0.1f));
  EXPECT_NEAR(weighted_l1(pred, img, detail_weights(img, 0.0f)).item(), l1_loss(pred, img).item(), 1e-6);
  std::vector<float> on(px), off(px);
  on[7 * W + 7] += 0.5f;
  off[2 * W + 12] += 0.5f;
  float e_on = weighted_l1(Tensor::from(on, {1, 3, H, W}), img, w).item();
  float e_off = weighted_l1(Tensor::from(off, {1, 3, H, W}), img, w).item();
  EXPECT_NEAR(e_off, 0.5 / (3 * mean_w), 1e-6);
  EXPECT_NEAR(e_on / e_off, wv[7 * W + 7], 1e-3);
  // Gradient by finite differences through pred.
  Tensor p = Tensor::from(pred.to_vector(), {1, 3, H, W}).requires_grad_();
  weighted_l1(p, img, w).backward();
  auto g = p.grad().to_vector(), base = p.to_vector();
  for (int64_t i : {int64_t{0}, 7 * W + 7, 2 * H * W + 40}) {
    auto up = base, dn = base;
    up[i] += 1e-3f;
    dn[i] -= 1e-3f;
    double fd = (weighted_l1(Tensor::from(up, {1, 3, H, W}), img, w).item() -
                 weighted_l1(Tensor::from(dn, {1, 3, H, W}), img, w).item()) / 2e-3;
    EXPECT_NEAR(g[i], fd, 2e-4 * std::max(1.0, std::fabs(fd)) + 1e-6) << "element " << i;
  }
  EXPECT_THROW(weighted_l1(pred, img, Tensor::ones({1, 3, H, W})), std::exception);
}
