#include "nn/vq/coders.h"

#include <string>

#include "core/ops/unary.h"

namespace rynn::nn::vq {

void Level::add_block(std::unique_ptr<ResnetBlock> b) {
  block.push_back(std::move(b));
  register_module("block." + std::to_string(block.size() - 1), *block.back());
}

void Level::add_attn(std::unique_ptr<AttnBlock> a) {
  attn.push_back(std::move(a));
  register_module("attn." + std::to_string(attn.size() - 1), *attn.back());
}

Tensor Level::forward(const Tensor& x, Rng& r) const {
  Tensor h = x;
  for (size_t j = 0; j < block.size(); ++j) {
    h = block[j]->forward(h, r);
    if (j < attn.size()) h = attn[j]->forward(h);
  }
  if (downsample) h = downsample->forward(h);
  if (upsample) h = upsample->forward(h);
  return h;
}

Mid::Mid(int64_t c, const VqGanConfig& cfg, Rng& rng)
    : block_1(c, c, cfg.groups, cfg.dropout, rng), block_2(c, c, cfg.groups, cfg.dropout, rng) {
  register_module("block_1", block_1);
  if (cfg.attention) {
    attn_1 = std::make_unique<AttnBlock>(c, cfg.groups, rng);
    register_module("attn_1", *attn_1);
  }
  register_module("block_2", block_2);
}

Tensor Mid::forward(const Tensor& x, Rng& r) const {
  Tensor h = block_1.forward(x, r);
  if (attn_1) h = attn_1->forward(h);
  return block_2.forward(h, r);
}

Encoder::Encoder(const VqGanConfig& c, Rng& rng) : conv_in(c.in_channels, c.channels, 3, rng, Conv2d::same(3)) {
  register_module("conv_in", conv_in);
  const int64_t n = c.channel_mult.size();
  int64_t cin = c.channels;
  for (int64_t i = 0; i < n; ++i) {
    auto lv = std::make_unique<Level>();
    int64_t cout = c.channels * c.channel_mult[i];
    for (int64_t j = 0; j < c.res_blocks; ++j) {
      lv->add_block(std::make_unique<ResnetBlock>(cin, cout, c.groups, c.dropout, rng));
      cin = cout;
      if (c.attention && i == n - 1) lv->add_attn(std::make_unique<AttnBlock>(cout, c.groups, rng));
    }
    if (i != n - 1) {
      lv->downsample = std::make_unique<Downsample>(cout, rng);
      lv->register_module("downsample", *lv->downsample);
    }
    down.push_back(std::move(lv));
    register_module("down." + std::to_string(i), *down.back());
  }
  mid = std::make_unique<Mid>(cin, c, rng);
  register_module("mid", *mid);
  norm_out = std::make_unique<GroupNorm>(c.groups, cin);
  register_module("norm_out", *norm_out);
  conv_out = std::make_unique<Conv2d>(cin, c.z_channels, 3, rng, Conv2d::same(3));
  register_module("conv_out", *conv_out);
}

Tensor Encoder::forward(const Tensor& x, Rng& r) const {
  Tensor h = conv_in.forward(x);
  for (auto& lv : down) h = lv->forward(h, r);
  h = mid->forward(h, r);
  return conv_out->forward(silu(norm_out->forward(h)));
}

Decoder::Decoder(const VqGanConfig& c, Rng& rng)
    : conv_in(c.z_channels, c.channels * c.channel_mult.back(), 3, rng, Conv2d::same(3)) {
  register_module("conv_in", conv_in);
  const int64_t n = c.channel_mult.size();
  int64_t cin = c.channels * c.channel_mult.back();
  mid = std::make_unique<Mid>(cin, c, rng);
  register_module("mid", *mid);
  std::vector<std::unique_ptr<Level>> levels(n);
  for (int64_t i = n - 1; i >= 0; --i) {
    auto lv = std::make_unique<Level>();
    int64_t cout = c.channels * c.channel_mult[i];
    for (int64_t j = 0; j < c.res_blocks + 1; ++j) {
      lv->add_block(std::make_unique<ResnetBlock>(cin, cout, c.groups, c.dropout, rng));
      cin = cout;
      if (c.attention && i == n - 1) lv->add_attn(std::make_unique<AttnBlock>(cout, c.groups, rng));
    }
    if (i != 0) {
      lv->upsample = std::make_unique<Upsample>(cout, rng);
      lv->register_module("upsample", *lv->upsample);
    }
    levels[i] = std::move(lv);
  }
  up = std::move(levels);
  for (int64_t i = 0; i < n; ++i) register_module("up." + std::to_string(i), *up[i]);
  norm_out = std::make_unique<GroupNorm>(c.groups, cin);
  register_module("norm_out", *norm_out);
  conv_out = std::make_unique<Conv2d>(cin, c.in_channels, 3, rng, Conv2d::same(3));
  register_module("conv_out", *conv_out);
}

Tensor Decoder::forward(const Tensor& z, Rng& r) const {
  Tensor h = mid->forward(conv_in.forward(z), r);
  for (int64_t i = (int64_t)up.size() - 1; i >= 0; --i) h = up[i]->forward(h, r);
  return conv_out->forward(silu(norm_out->forward(h)));
}

}  // namespace rynn::nn::vq
