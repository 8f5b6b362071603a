// The decoder (action mask) and the Action Transformer head against PyTorch fixtures: outputs and every gradient.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "core/ops/elementwise.h"
#include "core/ops/loss.h"
#include "core/ops/reduce.h"
#include "core/ops/shape_ops.h"
#include "nn/action_head.h"
#include "nn/decoder.h"
#include "nn_fixture.h"

using namespace rynn;
using namespace rynn::nn;
using rynn::test::expect_close;

TEST(Reference, TinyDecoderWithActionMaskMatchesTorch) {
  std::map<std::string, std::string> meta;
  auto fx = load_safetensors(rynn::test::nn_fixture("decoder_action_mask.safetensors"), &meta);
  auto j = nlohmann::json::parse(meta.at("config"));
  DecoderConfig c;
  c.vocab = j["vocab"];
  c.d_model = j["d"];
  c.layers = j["layers"];
  c.heads = j["heads"];
  c.ffn = j["ffn"];
  Rng rng(0);
  Decoder m(c, rng);
  m.load_state_dict(rynn::test::with_prefix(fx, "weight."));
  Tensor ids = fx.at("ids"), mask = fx.at("mask"), pos = fx.at("positions");
  // The fixture's mask must really be the action mask (sample 0's block 1 hides block 0).
  ASSERT_EQ(mask.data_u8()[11 * 14 + 7], 0);
  ASSERT_EQ(mask.data_u8()[11 * 14 + 5], 1);
  auto out = m.forward(ids, mask, pos);
  expect_close(out.logits, fx.at("logits"), 1e-4, 1e-4, "logits");
  expect_close(out.hidden, fx.at("hidden"), 1e-4, 1e-4, "hidden");
  int64_t B = ids.size(0), T = ids.size(1), V = c.vocab;
  Tensor lg = reshape(slice(out.logits, 1, 0, T - 1), {B * (T - 1), V});
  Tensor tg = reshape(slice(ids, 1, 1, T).contiguous(), {B * (T - 1)});
  Tensor loss = cross_entropy(lg, tg);
  EXPECT_NEAR(loss.item(), fx.at("loss").to_vector()[0], 1e-5);
  loss.backward();
  auto grads = rynn::test::with_prefix(fx, "grad.");
  ASSERT_EQ(grads.size(), m.named_parameters().size());
  for (auto& [n, p] : m.named_parameters()) expect_close(p.grad(), grads.at(n), 1e-5, 1e-4, "grad " + n);
}

namespace {
void check_head(const std::string& file) {
  std::map<std::string, std::string> meta;
  auto fx = load_safetensors(rynn::test::nn_fixture(file), &meta);
  auto j = nlohmann::json::parse(meta.at("config"));
  ActionHeadConfig c;
  c.d_model = j["d_model"];
  c.d_head = j["d_head"];
  c.heads = j["heads"];
  c.ffn = j["ffn"];
  c.chunk = j["chunk"];
  c.action_dim = j["action_dim"];
  c.mlp_hidden = j["mlp_hidden"];
  c.mlp_blocks = j["mlp_blocks"];
  c.query_per_scalar = j["query_per_scalar"];
  c.dropout = 0.1f;  // dropout active in training mode: the fixture uses 0, so compare in eval mode
  Rng rng(0);
  ActionHead h(c, rng);
  h.load_state_dict(rynn::test::with_prefix(fx, "weight."));
  h.eval();
  Tensor hidden = fx.at("hidden").clone();
  hidden.requires_grad_(true);
  auto pl = fx.at("prefix_len").to_vector_i64();
  Tensor y = h.forward(hidden, pl, rng);
  expect_close(y, fx.at("out"), 1e-5, 1e-4, file + " out");
  sum(mul(y, fx.at("R"))).backward();
  expect_close(hidden.grad(), fx.at("grad_hidden"), 1e-5, 1e-4, file + " grad hidden");
  // Context rows past a sample's prefix are padding: no gradient may reach them.
  auto gh = hidden.grad().to_vector();
  int64_t T = hidden.size(1), d = hidden.size(2);
  for (int64_t t = pl[1]; t < T; ++t)
    for (int64_t k = 0; k < d; ++k) EXPECT_EQ(gh[(T + t) * d + k], 0.0f);
  auto grads = rynn::test::with_prefix(fx, "grad.");
  ASSERT_EQ(grads.size(), h.named_parameters().size());
  for (auto& [n, p] : h.named_parameters()) expect_close(p.grad(), grads.at(n), 1e-5, 1e-4, file + " grad " + n);
}
}  // namespace

TEST(Reference, ActionHeadQueryPerScalarMatchesTorch) { check_head("action_head_scalar.safetensors"); }
TEST(Reference, ActionHeadQueryPerStepMatchesTorch) { check_head("action_head_step.safetensors"); }
