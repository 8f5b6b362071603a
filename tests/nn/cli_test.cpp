// `rynn model score` reproduces torch's NLL of the tiny HF checkpoint; `rynn model info` on the paper configs.
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>

#include "nn_fixture.h"

namespace {
std::string rynn_bin() {
  // RYNN_BIN, else the build tree's apps/rynn (tests run in the build directory).
  const char* env = std::getenv("RYNN_BIN");
  return env && std::ifstream(env).good() ? env : "./apps/rynn";
}
bool have_rynn() { return std::ifstream(rynn_bin()).good(); }
// stdout of `rynn ARGS` (with stderr too when `with_stderr`).
std::string run_rynn(const std::string& args, int* rc, bool with_stderr = false) {
  std::string cmd = rynn_bin() + " " + args + (with_stderr ? " 2>&1" : " 2>/dev/null");
  FILE* p = popen(cmd.c_str(), "r");
  std::string out;
  std::array<char, 4096> buf;
  while (size_t n = fread(buf.data(), 1, buf.size(), p)) out.append(buf.data(), n);
  *rc = pclose(p);
  return out;
}
#define REQUIRE_RYNN() \
  if (!have_rynn()) GTEST_SKIP() << "rynn executable not built (apps/ not configured)"
}  // namespace

TEST(Cli, ModelScoreReproducesTorchNll) {
  REQUIRE_RYNN();
  std::string d = rynn::test::nn_fixture("tiny_chameleon/");
  int rc = 0;
  std::string out = run_rynn("model score --hf-config " + d + "config.json --weights " + d +
                                 "model.safetensors.index.json --tokens " + d + "ids.txt", &rc);
  ASSERT_EQ(rc, 0) << out;
  auto got = nlohmann::json::parse(out);
  std::ifstream f(d + "expected.json");
  auto want = nlohmann::json::parse(f);
  EXPECT_NEAR(got["nll"].get<double>(), want["nll"].get<double>(), 1e-4);
  EXPECT_EQ(got["tokens"], want["tokens"]);
  // --threads is honoured (and the score does not depend on it).
  out = run_rynn("model score --hf-config " + d + "config.json --weights " + d + "model.safetensors.index.json --tokens " +
                     d + "ids.txt --threads 1", &rc);
  ASSERT_EQ(rc, 0) << out;
  auto one = nlohmann::json::parse(out);
  EXPECT_EQ(one["threads"], 1);
  EXPECT_NEAR(one["nll"].get<double>(), want["nll"].get<double>(), 1e-4);
}

TEST(Cli, ModelScoreNamesTheMissingTensor) {
  REQUIRE_RYNN();
  std::string d = rynn::test::nn_fixture("tiny_chameleon/");
  int rc = 0;
  std::string out = run_rynn("model score --hf-config " + d + "config.json --weights " + d +
                                 "model-00001-of-00002.safetensors --tokens " + d + "ids.txt", &rc, true);
  EXPECT_NE(rc, 0);
  EXPECT_NE(out.find("missing tensor"), std::string::npos) << out;
}

TEST(Cli, ModelInfoReportsChameleon7BParameters) {
  REQUIRE_RYNN();
  for (const char* cfg : {"libero_k5.yaml", "libero_k10.yaml"}) {
    int rc = 0;
    std::string out = run_rynn(std::string("model info ") + RYNN_SOURCE_DIR + "/configs/paper/" + cfg, &rc);
    ASSERT_EQ(rc, 0) << out;
    auto j = nlohmann::json::parse(out);
    // Chameleon-7B decoder: 2 * 65536 * 4096 + 32 * 202399744 + 4096.
    EXPECT_EQ(j["params"]["decoder"].get<int64_t>(), 7013666816);
    double p = j["params_total"].get<double>();
    EXPECT_GT(p, 6.95e9);
    EXPECT_LT(p, 7.1e9);
    EXPECT_EQ(j["tokens_per_image"].get<int64_t>(), 276);  // 16x16 codes, reference layout
    int64_t K = std::string(cfg) == "libero_k5.yaml" ? 5 : 10;
    // 1 BOS + 24 text + 10 state + 2 frames x 2 cameras x 276 + K x 9
    EXPECT_EQ(j["tokens_per_vla_sample"].get<int64_t>(), 1 + 24 + 10 + 4 * 276 + K * 9);
    EXPECT_EQ(j["train_memory_bytes"]["adamw_state"].get<int64_t>(), 8 * j["params_total"].get<int64_t>());
  }
}

TEST(Cli, BenchInferReportsEveryFigure) {
  REQUIRE_RYNN();
  int rc = 0;
  std::string out =
      run_rynn(std::string("bench infer --threads 1 --reps 1 --config ") + RYNN_SOURCE_DIR + "/tests/fixtures/nn/tiny_infer.yaml", &rc);
  ASSERT_EQ(rc, 0) << out;
  auto j = nlohmann::json::parse(out);
  for (const char* k : {"continuous_hz", "discrete_block_by_block_hz", "discrete_parallel_hz", "wm_frame_ms"})
    EXPECT_GT(j[k].get<double>(), 0.0) << k;
  EXPECT_EQ(j["chunk"], 3);
  EXPECT_EQ(j["wm_frame_tokens"], 4 + 4 * 5);  // one camera, 4x4 codes with row breaks
}

// A run config: `base:` is followed (configs/small/*.yaml take their VQ-GAN from vq.yaml) and key=value
// overrides apply as for `rynn train`; a bad override is one error naming the command line.
TEST(Cli, ModelInfoFollowsBaseAndOverrides) {
  REQUIRE_RYNN();
  const std::string small = std::string(RYNN_SOURCE_DIR) + "/configs/small/";
  auto info = [&](const std::string& args) {
    int rc = 0;
    std::string out = run_rynn("model info " + args, &rc);
    EXPECT_EQ(rc, 0) << out;
    return nlohmann::json::parse(out);
  };
  auto run = info(small + "spatial_continuous.yaml model.vocab=1902");
  EXPECT_EQ(run["vocab"], 1902);
  EXPECT_EQ(run["vocab_source"], "model.vocab");
  // Without model.vocab and outside a run directory: the most the run's tokenizers can make, text_vocab 512 +
  // 10 special + 1024 codes (vq.yaml) + 256 state + 256 action bins.
  auto bound = info(small + "spatial_continuous.yaml");
  EXPECT_EQ(bound["vocab"], 512 + 10 + 1024 + 512);
  EXPECT_EQ(bound["vocab_source"].get<std::string>().rfind("upper bound", 0), 0u) << bound["vocab_source"];
  auto base = info(small + "vq.yaml");
  auto narrower = info(small + "vq.yaml vq.channels=8");
  EXPECT_EQ(run["params"]["vq_gan_frozen"], base["params"]["vq_gan_frozen"]);
  EXPECT_LT(narrower["params"]["vq_gan_frozen"].get<int64_t>(), base["params"]["vq_gan_frozen"].get<int64_t>());
  // 1 BOS + 24 text + 10 state + 2 frames x 2 cameras x (4 + 8 x 9) + K x 9, K = 10 in the file, 5 overridden.
  EXPECT_EQ(run["tokens_per_vla_sample"].get<int64_t>(), 1 + 24 + 10 + 4 * 76 + 10 * 9);
  auto k5 = info(small + "spatial_continuous.yaml model.vocab=1902 sequence.chunk=5");
  EXPECT_EQ(k5["tokens_per_vla_sample"].get<int64_t>(), 1 + 24 + 10 + 4 * 76 + 5 * 9);
  auto big = info(small + "spatial_continuous.yaml model.vocab=4000");
  // embed_tokens and lm_head each grow by (4000 - 1902) x d_model 256.
  EXPECT_EQ(big["params"]["decoder"].get<int64_t>() - run["params"]["decoder"].get<int64_t>(), 2 * (4000 - 1902) * 256);

  int rc = 0;
  std::string out = run_rynn("model info " + small + "spatial_continuous.yaml model.bogus=1", &rc, true);
  EXPECT_NE(rc, 0);
  EXPECT_NE(out.find("command line model.bogus=1"), std::string::npos) << out;
  out = run_rynn("model info " + small + "spatial_continuous.yaml model.d_model", &rc, true);
  EXPECT_NE(rc, 0);
  EXPECT_NE(out.find("key.sub=value"), std::string::npos) << out;
}

TEST(Cli, BenchInferTakesOverrides) {
  REQUIRE_RYNN();
  int rc = 0;
  std::string out = run_rynn(std::string("bench infer --threads 1 --reps 1 --config ") + RYNN_SOURCE_DIR +
                                 "/tests/fixtures/nn/tiny_infer.yaml sequence.chunk=2 sequence.wrist=true",
                             &rc);
  ASSERT_EQ(rc, 0) << out;
  auto j = nlohmann::json::parse(out);
  EXPECT_EQ(j["chunk"], 2);
  EXPECT_EQ(j["wm_frame_tokens"], 2 * (4 + 4 * 5));  // two cameras now
}

// model.head_context: act_start gives the head one more context token (the first block's start); a value other
// than prefix / act_start is one error naming the key.
TEST(Cli, BenchInferReadsTheHeadContext) {
  REQUIRE_RYNN();
  const std::string cmd = std::string("bench infer --threads 1 --reps 1 --config ") + RYNN_SOURCE_DIR +
                          "/tests/fixtures/nn/tiny_infer.yaml";
  int rc = 0;
  auto prefix = nlohmann::json::parse(run_rynn(cmd, &rc));
  ASSERT_EQ(rc, 0);
  EXPECT_EQ(prefix["head_context"], "prefix");
  EXPECT_EQ(prefix["head_context_tokens"], prefix["prompt_tokens"]);
  std::string out = run_rynn(cmd + " model.head_context=act_start", &rc);
  ASSERT_EQ(rc, 0) << out;
  auto start = nlohmann::json::parse(out);
  EXPECT_EQ(start["head_context"], "act_start");
  EXPECT_EQ(start["head_context_tokens"].get<int64_t>(), start["prompt_tokens"].get<int64_t>() + 1);
  EXPECT_GT(start["continuous_hz"].get<double>(), 0.0);
  out = run_rynn(std::string("model info ") + RYNN_SOURCE_DIR + "/tests/fixtures/nn/tiny_infer.yaml model.head_context=act_start", &rc);
  ASSERT_EQ(rc, 0) << out;
  EXPECT_EQ(nlohmann::json::parse(out)["head_context"], "act_start");
  out = run_rynn(cmd + " model.head_context=suffix", &rc, true);
  EXPECT_NE(rc, 0);
  EXPECT_NE(out.find("model.head_context"), std::string::npos) << out;
  out = run_rynn(cmd + " model.head_queries=per_token", &rc, true);  // the list of rynn train's choices
  EXPECT_NE(rc, 0);
  EXPECT_NE(out.find("model.head_queries: one of per_step, per_scalar, got 'per_token'"), std::string::npos) << out;
}
