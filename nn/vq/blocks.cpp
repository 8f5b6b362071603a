#include "nn/vq/blocks.h"

#include "core/ops/attention.h"
#include "core/ops/dropout.h"
#include "core/ops/elementwise.h"
#include "core/ops/shape_ops.h"
#include "core/ops/unary.h"

namespace rynn::nn::vq {

ResnetBlock::ResnetBlock(int64_t in, int64_t out, int64_t g, float p, Rng& rng)
    : dropout(p),
      norm1(g, in),
      conv1(in, out, 3, rng, Conv2d::same(3)),
      norm2(g, out),
      conv2(out, out, 3, rng, Conv2d::same(3)) {
  register_module("norm1", norm1);
  register_module("conv1", conv1);
  register_module("norm2", norm2);
  register_module("conv2", conv2);
  if (in != out) {
    nin_shortcut = std::make_unique<Conv2d>(in, out, 1, rng);
    register_module("nin_shortcut", *nin_shortcut);
  }
}

Tensor ResnetBlock::forward(const Tensor& x, Rng& r) const {
  Tensor h = conv1.forward(silu(norm1.forward(x)));
  h = conv2.forward(rynn::dropout(silu(norm2.forward(h)), dropout, training(), r));
  return add(nin_shortcut ? nin_shortcut->forward(x) : x, h);
}

AttnBlock::AttnBlock(int64_t c, int64_t g, Rng& rng)
    : norm(g, c), q(c, c, 1, rng), k(c, c, 1, rng), v(c, c, 1, rng), proj_out(c, c, 1, rng) {
  register_module("norm", norm);
  register_module("q", q);
  register_module("k", k);
  register_module("v", v);
  register_module("proj_out", proj_out);
}

Tensor AttnBlock::forward(const Tensor& x) const {
  int64_t N = x.size(0), C = x.size(1), H = x.size(2), W = x.size(3);
  Tensor h = norm.forward(x);
  // (N, C, H, W) -> (N, 1, HW, C): one head over all positions, no mask.
  auto seq = [&](const Tensor& t) { return reshape(permute(reshape(t, {N, C, H * W}), {0, 2, 1}), {N, 1, H * W, C}); };
  Tensor mask = Tensor::empty({H * W, H * W}, DType::U8);
  for (int64_t i = 0; i < H * W * H * W; ++i) mask.data_u8()[i] = 1;
  Tensor a = attention(seq(q.forward(h)), seq(k.forward(h)), seq(v.forward(h)), mask);  // (N, 1, HW, C)
  Tensor back = reshape(permute(reshape(a, {N, H * W, C}), {0, 2, 1}), {N, C, H, W});
  return add(x, proj_out.forward(back));
}

Downsample::Downsample(int64_t c, Rng& rng) : conv(c, c, 3, rng, Conv2dOptions{2, 0, 1, 0, 1}) {
  register_module("conv", conv);
}

Upsample::Upsample(int64_t c, Rng& rng) : conv(c, c, 3, rng, Conv2d::same(3)) { register_module("conv", conv); }

Tensor Upsample::forward(const Tensor& x) const { return conv.forward(upsample_nearest(x, 2)); }

}  // namespace rynn::nn::vq
