#include "nn/transformer_encoder.h"

#include "core/ops/attention.h"
#include "core/ops/dropout.h"
#include "core/ops/elementwise.h"
#include "core/ops/shape_ops.h"
#include "core/ops/unary.h"

namespace rynn::nn {

MultiHeadAttention::MultiHeadAttention(int64_t d, int64_t h, Rng& rng)
    : heads(h), q_proj(d, d, true, rng), k_proj(d, d, true, rng), v_proj(d, d, true, rng), o_proj(d, d, true, rng) {
  register_module("q_proj", q_proj);
  register_module("k_proj", k_proj);
  register_module("v_proj", v_proj);
  register_module("o_proj", o_proj);
}

Tensor MultiHeadAttention::forward(const Tensor& x, const Tensor& mask) const {
  int64_t B = x.size(0), S = x.size(1), d = x.size(2), dh = d / heads;
  auto split = [&](const Tensor& t) { return permute(reshape(t, {B, S, heads, dh}), {0, 2, 1, 3}); };
  Tensor a = attention(split(q_proj.forward(x)), split(k_proj.forward(x)), split(v_proj.forward(x)), mask);
  return o_proj.forward(reshape(permute(a, {0, 2, 1, 3}), {B, S, d}));
}

EncoderLayer::EncoderLayer(int64_t d, int64_t heads, int64_t ffn, float p, bool nf, Rng& rng)
    : dropout(p),
      norm_first(nf),
      self_attn(d, heads, rng),
      linear1(d, ffn, true, rng),
      linear2(ffn, d, true, rng),
      norm1({d}),
      norm2({d}) {
  register_module("self_attn", self_attn);
  register_module("linear1", linear1);
  register_module("linear2", linear2);
  register_module("norm1", norm1);
  register_module("norm2", norm2);
}

Tensor EncoderLayer::forward(const Tensor& x, const Tensor& mask, Rng& r) const {
  bool tr = training();
  auto ffn = [&](const Tensor& h) {
    return rynn::dropout(linear2.forward(rynn::dropout(relu(linear1.forward(h)), dropout, tr, r)), dropout, tr, r);
  };
  if (norm_first) {
    Tensor h = add(x, rynn::dropout(self_attn.forward(norm1.forward(x), mask), dropout, tr, r));
    return add(h, ffn(norm2.forward(h)));
  }
  Tensor h = norm1.forward(add(x, rynn::dropout(self_attn.forward(x, mask), dropout, tr, r)));
  return norm2.forward(add(h, ffn(h)));
}

}  // namespace rynn::nn
