#include "nn/mlp_resnet.h"

#include <string>

#include "core/ops/elementwise.h"
#include "core/ops/unary.h"

namespace rynn::nn {

MlpResNetBlock::MlpResNetBlock(int64_t d, Rng& rng) : norm({d}), fc(d, d, true, rng) {
  register_module("norm", norm);
  register_module("fc", fc);
}

Tensor MlpResNetBlock::forward(const Tensor& x) const { return add(x, relu(fc.forward(norm.forward(x)))); }

MlpResNet::MlpResNet(int64_t in, int64_t hidden, int64_t out, int64_t nblocks, Rng& rng)
    : norm1({in}), fc1(in, hidden, true, rng), norm2({hidden}), fc2(hidden, out, true, rng) {
  register_module("norm1", norm1);
  register_module("fc1", fc1);
  for (int64_t i = 0; i < nblocks; ++i) {
    blocks.push_back(std::make_unique<MlpResNetBlock>(hidden, rng));
    register_module("blocks." + std::to_string(i), *blocks.back());
  }
  register_module("norm2", norm2);
  register_module("fc2", fc2);
}

Tensor MlpResNet::forward(const Tensor& x) const {
  Tensor h = relu(fc1.forward(norm1.forward(x)));
  for (auto& b : blocks) h = b->forward(h);
  return fc2.forward(norm2.forward(h));
}

}  // namespace rynn::nn
