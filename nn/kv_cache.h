#pragma once
// Key/value cache for decoding. Besides each layer's keys and values it keeps the positions and block ids
// of the cached tokens, so that a decoding step builds its mask with the same rule as training
// (nn/attention_mask.h).
#include <vector>

#include "core/tensor.h"
#include "nn/image_position.h"

namespace rynn::nn {

struct KVCache {
  struct Layer {
    Tensor k, v;  // (B, H, Tc, Dh), after QK-norm and RoPE
  };
  std::vector<Layer> layers;
  Tensor positions;  // I64 (B, Tc)
  Tensor blocks;     // I64 (B, Tc)
  std::vector<ImageScan> image_scan;  // per batch row, with DecoderConfig::image_pos enabled
  int64_t length() const { return positions.defined() ? positions.size(1) : 0; }
  void clear() { *this = KVCache(); }
};

}  // namespace rynn::nn
