#pragma once
// VQ-GAN dimensions (taming / Chameleon layout). Tiers: tiny 32x32 -> 4x4 codes (channel_mult 4 entries),
// small 64x64 -> 8x8 (4 entries), paper 256x256 -> 16x16 (5 entries, ch 128, res_blocks 2, codebook 8192 x 256).
#include <cstdint>
#include <vector>

namespace rynn::nn::vq {

struct VqGanConfig {
  int64_t in_channels = 3;
  int64_t resolution = 32;
  int64_t channels = 32;                             // base width `ch`
  std::vector<int64_t> channel_mult = {1, 2, 2, 4};  // one entry per resolution; 2^(n-1) downsampling
  int64_t res_blocks = 1;                            // per resolution (the decoder uses res_blocks + 1)
  bool attention = false;                            // attention blocks at the lowest resolution (and mid)
  int64_t z_channels = 64;                           // encoder output before quant_conv
  int64_t codebook = 512;                            // number of codes
  int64_t code_dim = 32;                             // embedding dim
  int64_t groups = 32;                               // GroupNorm groups (reduced to divide the width)
  float dropout = 0.0f;
  // Quantiser options.
  float beta = 0.25f;            // commitment weight
  bool l2_codes = false;         // cosine-similarity lookup on l2-normalised codes and inputs
  bool ema = false;              // codebook by exponential moving average (no codebook loss term)
  float ema_decay = 0.99f;
  bool restart_dead_codes = false;
  int64_t dead_after = 100;      // a code unused for this many training steps is restarted
  int64_t downsample() const { return int64_t(1) << (channel_mult.size() - 1); }
  int64_t grid() const { return resolution / downsample(); }
  int64_t num_parameters() const;  // encoder + decoder + quant convs + codebook (no discriminator)
};

}  // namespace rynn::nn::vq
