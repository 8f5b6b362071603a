#include "nn/swiglu_mlp.h"

#include "core/ops/elementwise.h"
#include "core/ops/unary.h"

namespace rynn::nn {

SwiGluMlp::SwiGluMlp(int64_t d, int64_t ffn, Rng& rng, float init_std)
    : gate_proj(d, ffn, false, rng, init_std), up_proj(d, ffn, false, rng, init_std), down_proj(ffn, d, false, rng, init_std) {
  register_module("gate_proj", gate_proj);
  register_module("up_proj", up_proj);
  register_module("down_proj", down_proj);
}

Tensor SwiGluMlp::forward(const Tensor& x) const {
  return down_proj.forward(mul(silu(gate_proj.forward(x)), up_proj.forward(x)));
}

}  // namespace rynn::nn
