#pragma once
// VQ-GAN encoder and decoder (taming / Chameleon parameter names).
// Encoder: conv_in; per level i: res_blocks ResnetBlocks (+ AttnBlocks at the lowest level when enabled),
// Downsample except at the last level; mid (block_1, attn_1, block_2); norm_out, silu, conv_out -> z_channels.
// Decoder: conv_in; mid; levels from the lowest up, res_blocks + 1 blocks each, Upsample except at level 0;
// norm_out, silu, conv_out -> in_channels.
#include <memory>
#include <vector>

#include "nn/vq/blocks.h"
#include "nn/vq/vqgan_config.h"

namespace rynn::nn::vq {

struct Level : Module {
  std::vector<std::unique_ptr<ResnetBlock>> block;
  std::vector<std::unique_ptr<AttnBlock>> attn;
  std::unique_ptr<Downsample> downsample;
  std::unique_ptr<Upsample> upsample;
  void add_block(std::unique_ptr<ResnetBlock> b);
  void add_attn(std::unique_ptr<AttnBlock> a);
  Tensor forward(const Tensor& x, Rng& r) const;  // blocks (each followed by its attn, if any), then down/up
};

struct Mid : Module {
  Mid(int64_t c, const VqGanConfig& cfg, Rng& rng);
  Tensor forward(const Tensor& x, Rng& r) const;
  ResnetBlock block_1;
  std::unique_ptr<AttnBlock> attn_1;
  ResnetBlock block_2;
};

class Encoder : public Module {
 public:
  Encoder(const VqGanConfig& cfg, Rng& rng);
  Tensor forward(const Tensor& x, Rng& r) const;  // (N, 3, R, R) -> (N, z_channels, R/f, R/f)
  Conv2d conv_in;
  std::vector<std::unique_ptr<Level>> down;
  std::unique_ptr<Mid> mid;
  std::unique_ptr<GroupNorm> norm_out;
  std::unique_ptr<Conv2d> conv_out;
};

class Decoder : public Module {
 public:
  Decoder(const VqGanConfig& cfg, Rng& rng);
  Tensor forward(const Tensor& z, Rng& r) const;  // (N, z_channels, g, g) -> (N, 3, R, R)
  Conv2d conv_in;
  std::unique_ptr<Mid> mid;
  std::vector<std::unique_ptr<Level>> up;  // up[i] is level i; run from the last to 0
  std::unique_ptr<GroupNorm> norm_out;
  std::unique_ptr<Conv2d> conv_out;
};

}  // namespace rynn::nn::vq
