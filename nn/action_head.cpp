#include "nn/action_head.h"

#include <algorithm>
#include <string>

#include "core/check.h"
#include "core/ops/elementwise.h"
#include "core/ops/shape_ops.h"
#include "nn/init.h"

namespace rynn::nn {

int64_t ActionHeadConfig::num_parameters() const {
  int64_t d = d_head;
  int64_t layer = 4 * (d * d + d) + (d * ffn + ffn) + (ffn * d + d) + 4 * d;
  int64_t out_dim = query_per_scalar ? 1 : action_dim;
  int64_t mlp = 2 * d + (d * mlp_hidden + mlp_hidden) + mlp_blocks * (2 * mlp_hidden + mlp_hidden * mlp_hidden + mlp_hidden) +
                2 * mlp_hidden + (mlp_hidden * out_dim + out_dim);
  return (d_model * d + d) + (state_dim > 0 ? state_dim * d + d : 0) + (text ? d_model * d + d : 0) + num_queries() * d + layers * layer + mlp;
}

ActionHead::ActionHead(const ActionHeadConfig& c, Rng& rng)
    : cfg_(c), in_proj(c.d_model, c.d_head, true, rng), out(c.d_head, c.mlp_hidden, c.query_per_scalar ? 1 : c.action_dim, c.mlp_blocks, rng) {
  RYNN_CHECK(c.d_head % c.heads == 0) << "action head: d_head " << c.d_head << " not divisible by heads " << c.heads;
  register_module("in_proj", in_proj);
  if (c.state_dim > 0) {
    state_proj = std::make_unique<Linear>(c.state_dim, c.d_head, true, rng);
    register_module("state_proj", *state_proj);
  }
  if (c.text) {
    text_proj = std::make_unique<Linear>(c.d_model, c.d_head, true, rng);
    register_module("text_proj", *text_proj);
  }
  queries = register_parameter("queries", init_normal({c.num_queries(), c.d_head}, rng, 0.02f));
  for (int64_t i = 0; i < c.layers; ++i) {
    layers.push_back(std::make_unique<EncoderLayer>(c.d_head, c.heads, c.ffn, c.dropout, c.norm_first, rng));
    register_module("layers." + std::to_string(i), *layers.back());
  }
  register_module("out", out);
}

Tensor ActionHead::padding_mask(const std::vector<int64_t>& prefix_len, int64_t pmax, int64_t Q, int64_t extra) {
  int64_t B = prefix_len.size(), S = pmax + extra + Q;
  Tensor m = Tensor::empty({B, S, S}, DType::U8);
  for (int64_t b = 0; b < B; ++b)
    for (int64_t i = 0; i < S; ++i)
      for (int64_t j = 0; j < S; ++j) m.data_u8()[(b * S + i) * S + j] = (j < prefix_len[b] || j >= pmax) ? 1 : 0;
  return m;
}

Tensor ActionHead::forward(const Tensor& hidden, const std::vector<int64_t>& prefix_len, Rng& drop_rng,
                           const Tensor& state, const Tensor& text) const {
  RYNN_CHECK(hidden.dim() == 3 && hidden.size(2) == cfg_.d_model && (int64_t)prefix_len.size() == hidden.size(0))
      << "action head: hidden " << to_string(hidden.shape()) << " with " << prefix_len.size() << " prefix lengths";
  int64_t B = hidden.size(0), T = hidden.size(1), Q = cfg_.num_queries();
  int64_t pmax = 0;
  for (auto p : prefix_len) {
    RYNN_CHECK(p >= 1 && p <= T) << "action head: prefix length " << p << " outside [1, " << T << "]";
    pmax = std::max(pmax, p);
  }
  RYNN_CHECK(state.defined() == (cfg_.state_dim > 0))
      << "action head: state_dim " << cfg_.state_dim << " but the state was " << (state.defined() ? "" : "not ") << "given";
  RYNN_CHECK(text.defined() == cfg_.text)
      << "action head: text " << (cfg_.text ? "on" : "off") << " but the pooled text was " << (text.defined() ? "" : "not ") << "given";
  Tensor ctx = in_proj.forward(slice(hidden, 1, 0, pmax));                      // (B, Pmax, d_head)
  Tensor q = add(Tensor::zeros({B, Q, cfg_.d_head}), queries);                    // (B, Q, d_head)
  if (text.defined()) {
    RYNN_CHECK(text.dim() == 2 && text.size(0) == B && text.size(1) == cfg_.d_model)
        << "action head: text " << to_string(text.shape()) << ", expected (" << B << ", " << cfg_.d_model << ")";
    q = add(q, reshape(text_proj->forward(text), {B, 1, cfg_.d_head}));          // + (B, 1, d_head)
  }
  std::vector<Tensor> parts{ctx};
  if (state.defined()) {
    RYNN_CHECK(state.dim() == 2 && state.size(0) == B && state.size(1) == cfg_.state_dim)
        << "action head: state " << to_string(state.shape()) << ", expected (" << B << ", " << cfg_.state_dim << ")";
    parts.push_back(reshape(state_proj->forward(state), {B, 1, cfg_.d_head}));  // (B, 1, d_head)
  }
  const int64_t extra = (int64_t)parts.size() - 1;
  parts.push_back(q);
  Tensor x = concat(parts, 1);                                                    // (B, S, d_head)
  Tensor mask = padding_mask(prefix_len, pmax, Q, extra);
  for (auto& l : layers) x = l->forward(x, mask, drop_rng);
  Tensor y = out.forward(slice(x, 1, pmax + extra, pmax + extra + Q));            // (B, Q, D or 1)
  return reshape(y, {B, cfg_.chunk, cfg_.action_dim});
}

}  // namespace rynn::nn
