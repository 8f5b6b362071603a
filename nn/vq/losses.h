#pragma once
// VQ-GAN training losses:
//  - L1 reconstruction (core l1_loss).
//  - Perceptual-feature loss over a fixed, seeded random conv net (a stand-in for LPIPS's pretrained VGG; no
//    weights to download): features at 3 depths, unit-normalised over channels, mean squared difference summed
//    over depths. Its weights never train.
//  - PatchGAN discriminator (conv 4x4 stride 2, GroupNorm, leaky ReLU 0.2; a logit per patch) with the hinge loss:
//    d = mean(relu(1 - D(real))) + mean(relu(1 + D(fake))), g = -mean(D(fake)).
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

Tensor leaky_relu(const Tensor& x, float slope = 0.2f);  // relu(x) - slope * relu(-x)
Tensor hinge_d_loss(const Tensor& real_logits, const Tensor& fake_logits);
Tensor hinge_g_loss(const Tensor& fake_logits);

}  // namespace rynn::nn::vq
