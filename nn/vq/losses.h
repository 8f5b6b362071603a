#pragma once
// VQ-GAN training losses:
//  - L1 reconstruction (core l1_loss).
//  - Perceptual-feature loss over a fixed, seeded random conv net (a stand-in for LPIPS's pretrained VGG; no
//    weights to download): features at 3 depths, unit-normalised over channels, mean squared difference summed
//    over depths. Its weights never train.
//  - PatchGAN discriminator (conv 4x4 stride 2, GroupNorm, leaky ReLU 0.2; a logit per patch) with the hinge loss:
//    d = mean(relu(1 - D(real))) + mean(relu(1 + D(fake))), g = -mean(D(fake)).
//  - Detail-weighted L1: at 8x8 codes a grocery of 3x3 pixels is a fraction of one code, and a plain mean error
//    lets the codebook spend itself on the table and wall (they are most of the pixels). The weights raise the
//    pixels whose colour differs from their 5x5 surroundings (edges and small objects).
#include <vector>

#include "core/rng.h"
#include "nn/conv2d.h"
#include "nn/group_norm.h"

namespace rynn::nn::vq {

class PerceptualLoss {
 public:
  explicit PerceptualLoss(uint64_t seed = 1234, int64_t in_channels = 3);
  Tensor operator()(const Tensor& x, const Tensor& y) const;  // (N, 3, H, W) each -> scalar
  std::vector<Tensor> features(const Tensor& x) const;

 private:
  std::vector<Tensor> w_, b_;
  std::vector<int64_t> stride_;
};

class PatchDiscriminator : public Module {
 public:
  PatchDiscriminator(int64_t in_channels, int64_t width, int64_t layers, Rng& rng);
  Tensor forward(const Tensor& x) const;  // (N, 3, H, W) -> (N, 1, h, w) logits
  std::vector<std::unique_ptr<Conv2d>> convs;
  std::vector<std::unique_ptr<GroupNorm>> norms;  // after every conv but the first and the last
};

// w (N, 1, H, W) = 1 + strength * d / mean(d) per image, d(y, x) = mean over channels of |x - box5(x)| (the 5x5
// mean, clamped at the borders). No history. x (N, C, H, W).
Tensor detail_weights(const Tensor& x, float strength);
// sum(w * |pred - target|) / (C * sum(w)): a mean absolute error weighted by w (N, 1, H, W), broadcast over the
// C channels; equals l1_loss when w is constant.
Tensor weighted_l1(const Tensor& pred, const Tensor& target, const Tensor& w);

Tensor leaky_relu(const Tensor& x, float slope = 0.2f);  // relu(x) - slope * relu(-x)
Tensor hinge_d_loss(const Tensor& real_logits, const Tensor& fake_logits);
Tensor hinge_g_loss(const Tensor& fake_logits);

}  // namespace rynn::nn::vq
