#include "nn/vq/vqgan.h"

#include "core/autograd.h"
#include "core/check.h"

namespace rynn::nn::vq {

VqGan::VqGan(const VqGanConfig& c, Rng& rng)
    : cfg_(c),
      encoder(c, rng),
      quant_conv(c.z_channels, c.code_dim, 1, rng),
      quantize(c, rng),
      post_quant_conv(c.code_dim, c.z_channels, 1, rng),
      decoder(c, rng) {
  RYNN_CHECK(c.resolution % c.downsample() == 0) << "vq-gan: resolution " << c.resolution << " not divisible by "
                                                 << c.downsample();
  register_module("encoder", encoder);
  register_module("quant_conv", quant_conv);
  register_module("quantize", quantize);
  register_module("post_quant_conv", post_quant_conv);
  register_module("decoder", decoder);
}

VqGanOutput VqGan::forward(const Tensor& x, Rng& rng) {
  VqGanOutput o;
  o.q = quantize.forward(quant_conv.forward(encoder.forward(x, rng)), rng);
  o.indices = o.q.indices;
  o.recon = decoder.forward(post_quant_conv.forward(o.q.z_q), rng);
  return o;
}

Tensor VqGan::encode(const Tensor& x, Rng& rng) {
  NoGradGuard ng;
  bool was = quantize.training();
  quantize.train(false);  // no EMA / restarts while tokenising
  Tensor idx = quantize.forward(quant_conv.forward(encoder.forward(x, rng)), rng).indices;
  quantize.train(was);
  return idx;
}

Tensor VqGan::decode(const Tensor& indices, Rng& rng) const {
  return decoder.forward(post_quant_conv.forward(quantize.lookup(indices)), rng);
}

}  // namespace rynn::nn::vq
