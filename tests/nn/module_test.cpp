// Module registry: HF names, state-dict loading and its errors.
#include <gtest/gtest.h>

#include "core/check.h"
#include "core/rng.h"
#include "nn/decoder.h"

using namespace rynn;
using namespace rynn::nn;

namespace {
DecoderConfig tiny() {
  DecoderConfig c;
  c.vocab = 50;
  c.d_model = 16;
  c.layers = 2;
  c.heads = 2;
  c.ffn = 24;
  return c;
}
}  // namespace

TEST(Module, DecoderHasHuggingFaceChameleonNames) {
  Rng rng(1);
  Decoder m(tiny(), rng);
  auto sd = m.state_dict();
  EXPECT_EQ(sd.size(), 3u + 2u * 13u);
  EXPECT_EQ(sd.at("model.embed_tokens.weight").shape(), (Shape{50, 16}));
  EXPECT_EQ(sd.at("model.layers.1.self_attn.q_proj.weight").shape(), (Shape{16, 16}));
  EXPECT_EQ(sd.at("model.layers.0.self_attn.k_norm.bias").shape(), (Shape{2, 8}));
  EXPECT_EQ(sd.at("model.layers.0.self_attn.q_norm.weight").shape(), (Shape{2, 8}));
  EXPECT_EQ(sd.at("model.layers.0.mlp.gate_proj.weight").shape(), (Shape{24, 16}));
  EXPECT_EQ(sd.at("model.layers.0.mlp.down_proj.weight").shape(), (Shape{16, 24}));
  EXPECT_EQ(sd.at("model.layers.1.post_attention_layernorm.weight").shape(), (Shape{16}));
  EXPECT_EQ(sd.at("model.norm.weight").shape(), (Shape{16}));
  EXPECT_EQ(sd.at("lm_head.weight").shape(), (Shape{50, 16}));
  EXPECT_EQ(m.num_parameters(), tiny().num_parameters());
}

TEST(Module, SeededInitIsDeterministicAndLoadCopiesValues) {
  Rng r1(7), r2(7), r3(8);
  Decoder a(tiny(), r1), b(tiny(), r2), c(tiny(), r3);
  auto wa = a.state_dict().at("model.layers.0.self_attn.v_proj.weight").to_vector();
  EXPECT_EQ(wa, b.state_dict().at("model.layers.0.self_attn.v_proj.weight").to_vector());
  Tensor held = c.model.layers[0]->self_attn.v_proj.weight;  // a handle taken before loading
  EXPECT_NE(wa, held.to_vector());
  c.load_state_dict(a.state_dict());
  EXPECT_EQ(wa, held.to_vector());
  EXPECT_TRUE(held.requires_grad());
}

TEST(Module, LoadStateDictNamesTheBadTensor) {
  Rng rng(1);
  Decoder m(tiny(), rng);
  auto sd = m.state_dict();
  auto missing = sd;
  missing.erase("model.norm.weight");
  try {
    m.load_state_dict(missing, true, "w.safetensors");
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("w.safetensors: missing tensor 'model.norm.weight'"), std::string::npos)
        << e.what();
  }
  EXPECT_NO_THROW(m.load_state_dict(missing, false));
  auto extra = sd;
  extra["model.layers.9.mlp.up_proj.weight"] = Tensor::zeros({3});
  try {
    m.load_state_dict(extra, true);
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("unexpected tensor 'model.layers.9.mlp.up_proj.weight'"), std::string::npos);
  }
  auto bad = sd;
  bad["lm_head.weight"] = Tensor::zeros({16, 50});
  try {
    m.load_state_dict(bad, false);
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("'lm_head.weight' has shape (16,50)"), std::string::npos) << e.what();
  }
}

TEST(Module, TrainEvalPropagates) {
  Rng rng(1);
  Decoder m(tiny(), rng);
  m.eval();
  EXPECT_FALSE(m.model.layers[1]->mlp.training());
  m.train();
  EXPECT_TRUE(m.model.layers[1]->mlp.training());
}
