// The core ops against PyTorch: fixtures written by tests/reference/core_make_fixtures.py (float64 references
// from float32 inputs). Tolerances: forward max|a - b| <= 1e-5 * max(1, max|b|); gradients the same with 1e-4.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <map>
#include <string>

#include "core/autograd.h"
#include "core/ops/attention.h"
#include "core/ops/conv.h"
#include "core/ops/elementwise.h"
#include "core/ops/loss.h"
#include "core/ops/matmul.h"
#include "core/ops/norm.h"
#include "core/ops/reduce.h"
#include "core/ops/rope.h"
#include "core/ops/shape_ops.h"
#include "core/ops/unary.h"
#include "core/safetensors.h"

using namespace rynn;

namespace {

using Fixture = std::map<std::string, Tensor>;

Fixture load_fixture(const std::string& name) {
  return load_safetensors(std::string(RYNN_SOURCE_DIR) + "/tests/fixtures/core/" + name);
}

const Tensor& get(const Fixture& f, const std::string& name) {
  auto it = f.find(name);
  if (it == f.end()) ADD_FAILURE() << "fixture has no tensor '" << name << "'";
  static Tensor none;
  return it == f.end() ? none : it->second;
}

// max|a - b| <= tol * max(1, max|b|), shapes equal.
void expect_close(const Tensor& a, const Tensor& b, double tol, const std::string& what) {
  ASSERT_TRUE(a.defined()) << what << ": no value";
  ASSERT_EQ(a.shape(), b.shape()) << what;
  auto x = a.to_vector(), y = b.to_vector();
  double diff = 0, mag = 1;
  for (size_t i = 0; i < x.size(); ++i) {
    diff = std::max(diff, (double)std::fabs(x[i] - y[i]));
    mag = std::max(mag, (double)std::fabs(y[i]));
  }
  EXPECT_LE(diff, tol * mag) << what << ": max |diff| " << diff << ", max |ref| " << mag;
}

Tensor leaf(const Tensor& t) {
  Tensor c = t.clone();
  c.requires_grad_();
  return c;
}

using AttentionFn = std::function<Tensor(const Tensor&, const Tensor&, const Tensor&, const Tensor&)>;

void check_decoder_block(const AttentionFn& attn, const char* which) {
  Fixture f = load_fixture("core_decoder_block.safetensors");
  const int64_t B = 2, T = 12, d = 16, H = 2, dh = d / H;
  std::map<std::string, Tensor> p;
  for (auto& [name, t] : f)
    if (name.rfind("param.", 0) == 0) p[name.substr(6)] = leaf(t);
  ASSERT_EQ(p.size(), 13u);
  Tensor x = leaf(get(f, "x"));
  Tensor mask = get(f, "mask");
  ASSERT_EQ(mask.dtype(), DType::U8);

  // Chameleon pre-norm block (REFERENCE.md section 6).
  Tensor h = rms_norm(x, p["input_layernorm.weight"]);
  auto heads = [&](const char* proj) { return reshape(linear(h, p[std::string("self_attn.") + proj]), {B, T, H, dh}); };
  Tensor q = layer_norm(heads("q_proj.weight"), p["self_attn.q_norm.weight"], p["self_attn.q_norm.bias"]);
  Tensor k = layer_norm(heads("k_proj.weight"), p["self_attn.k_norm.weight"], p["self_attn.k_norm.bias"]);
  Tensor v = heads("v_proj.weight");
  Tensor pos = Tensor::arange(T);
  q = rope(permute(q, {0, 2, 1, 3}), pos);
  k = rope(permute(k, {0, 2, 1, 3}), pos);
  Tensor a = attn(q, k, permute(v, {0, 2, 1, 3}), mask);  // (B, H, T, dh)
  a = reshape(permute(a, {0, 2, 1, 3}), {B, T, d});
  Tensor x1 = add(x, linear(a, p["self_attn.o_proj.weight"]));
  Tensor h2 = rms_norm(x1, p["post_attention_layernorm.weight"]);
  Tensor m = mul(silu(linear(h2, p["mlp.gate_proj.weight"])), linear(h2, p["mlp.up_proj.weight"]));
  Tensor out = add(x1, linear(m, p["mlp.down_proj.weight"]));

  expect_close(out, get(f, "out"), 1e-5, std::string(which) + " out");
  sum(mul(out, get(f, "R"))).backward();
  expect_close(x.grad(), get(f, "grad.x"), 1e-4, std::string(which) + " grad.x");
  for (auto& [name, t] : p) expect_close(t.grad(), get(f, "grad." + name), 1e-4, std::string(which) + " grad." + name);
}

}  // namespace

TEST(Reference, ChameleonDecoderBlockWithActionMask) {
  check_decoder_block([](const Tensor& q, const Tensor& k, const Tensor& v, const Tensor& m) { return attention(q, k, v, m); },
                      "fused attention");
  check_decoder_block(
      [](const Tensor& q, const Tensor& k, const Tensor& v, const Tensor& m) { return attention_reference(q, k, v, m); },
      "reference attention");
}

TEST(Reference, CrossEntropyWithIgnoreIndexAndWeights) {
  Fixture f = load_fixture("core_cross_entropy.safetensors");
  CrossEntropyOptions opt;
  opt.ignore_index = -100;
  opt.class_weights = get(f, "weights");
  Tensor x = leaf(get(f, "logits"));
  Tensor loss = cross_entropy(x, get(f, "targets"), opt);
  expect_close(reshape(loss, {1}), get(f, "loss"), 1e-5, "loss");
  loss.backward();
  expect_close(x.grad(), get(f, "grad.logits"), 1e-4, "grad.logits");

  x.zero_grad();
  opt.z_loss = get(f, "z_coef").item();
  Tensor lz = cross_entropy(x, get(f, "targets"), opt);
  expect_close(reshape(lz, {1}), get(f, "loss_z"), 1e-5, "loss_z");
  lz.backward();
  expect_close(x.grad(), get(f, "grad_z.logits"), 1e-4, "grad_z.logits");
}

TEST(Reference, ConvGroupNormSiluConvStack) {
  Fixture f = load_fixture("core_conv_stack.safetensors");
  std::map<std::string, Tensor> p;
  for (auto& [name, t] : f)
    if (name.rfind("param.", 0) == 0) p[name.substr(6)] = leaf(t);
  ASSERT_EQ(p.size(), 6u);
  Tensor x = leaf(get(f, "x"));
  Conv2dOptions down;  // Chameleon's downsample: stride 2, zero pad right 1 and bottom 1
  down.stride = 2;
  down.pad_bottom = 1;
  down.pad_right = 1;
  Tensor h = conv2d(x, p["conv1.weight"], p["conv1.bias"], down);
  h = silu(group_norm(h, 4, p["norm.weight"], p["norm.bias"], 1e-6f));
  Tensor out = conv2d(h, p["conv2.weight"], p["conv2.bias"], Conv2dOptions::same(1));
  expect_close(out, get(f, "out"), 1e-5, "out");
  sum(mul(out, get(f, "R"))).backward();
  expect_close(x.grad(), get(f, "grad.x"), 1e-4, "grad.x");
  for (auto& [name, t] : p) expect_close(t.grad(), get(f, "grad." + name), 1e-4, "grad." + name);
}
