#pragma once
// VQ-GAN building blocks (taming / Chameleon names):
//  ResnetBlock: h = conv1(silu(norm1(x))); h = conv2(drop(silu(norm2(h)))); out = nin_shortcut(x) + h
//  AttnBlock:   h = norm(x); q, k, v = 1x1 convs; softmax(q k^T / sqrt(C)) v over the H*W positions; x + proj_out(.)
//  Downsample:  conv 3x3 stride 2 after zero padding (left 0, right 1, top 0, bottom 1)
//  Upsample:    nearest x2, then conv 3x3
#include <memory>

#include "core/rng.h"
#include "nn/conv2d.h"
#include "nn/group_norm.h"

namespace rynn::nn::vq {

class ResnetBlock : public Module {
 public:
  ResnetBlock(int64_t in, int64_t out, int64_t groups, float dropout, Rng& rng);
  Tensor forward(const Tensor& x, Rng& drop_rng) const;
  float dropout;
  GroupNorm norm1;
  Conv2d conv1;
  GroupNorm norm2;
  Conv2d conv2;
  std::unique_ptr<Conv2d> nin_shortcut;  // when in != out
};

class AttnBlock : public Module {
 public:
  AttnBlock(int64_t c, int64_t groups, Rng& rng);
  Tensor forward(const Tensor& x) const;
  GroupNorm norm;
  Conv2d q, k, v, proj_out;
};

class Downsample : public Module {
 public:
  Downsample(int64_t c, Rng& rng);
  Tensor forward(const Tensor& x) const { return conv.forward(x); }
  Conv2d conv;
};

class Upsample : public Module {
 public:
  Upsample(int64_t c, Rng& rng);
  Tensor forward(const Tensor& x) const;
  Conv2d conv;
};

}  // namespace rynn::nn::vq
