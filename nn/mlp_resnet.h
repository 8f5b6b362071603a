#pragma once
// MLP-ResNet output head (OpenVLA-OFT style):
//   h = relu(fc1(norm1(x)));  h = h + relu(block_i.fc(block_i.norm(h))) for each block;  y = fc2(norm2(h))
#include <memory>
#include <vector>

#include "core/rng.h"
#include "nn/layer_norm.h"
#include "nn/linear.h"

namespace rynn::nn {

class MlpResNetBlock : public Module {
 public:
  MlpResNetBlock(int64_t d, Rng& rng);
  Tensor forward(const Tensor& x) const;
  LayerNorm norm;
  Linear fc;
};

class MlpResNet : public Module {
 public:
  MlpResNet(int64_t in, int64_t hidden, int64_t out, int64_t blocks, Rng& rng);
  Tensor forward(const Tensor& x) const;  // (..., in) -> (..., out)
  LayerNorm norm1;
  Linear fc1;
  std::vector<std::unique_ptr<MlpResNetBlock>> blocks;
  LayerNorm norm2;
  Linear fc2;
};

}  // namespace rynn::nn
