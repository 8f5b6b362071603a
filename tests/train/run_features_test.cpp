// The run features of `rynn train` and `rynn eval` on configs/tiny.yaml, each a few steps from the shared
// `straight` run's data and tokenizers (tests/train/cli_helpers.h trains it on first use): `rynn model info` on a
// run's own vocabulary, model.head_state, sequence.state_drop, model.head_text, the discrete head decoded under the
// mask it was trained with, and `rynn dagger`. Runs the real `rynn` (RYNN_BIN).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "data/libero.h"
#include "tests/train/cli_helpers.h"

using namespace rynn_test;

// The tensor names in a run's last checkpoint's model.safetensors (its JSON header).
static std::string weight_names(const fs::path& run) {
  fs::path last;
  for (const auto& e : fs::directory_iterator(run / "checkpoints")) last = std::max(last, e.path());
  std::ifstream f(last / "model.safetensors", std::ios::binary);
  uint64_t n = 0;
  f.read(reinterpret_cast<char*>(&n), 8);
  std::string header(n, '\0');
  f.read(header.data(), (std::streamsize)n);
  return header;
}

// Trains configs/tiny.yaml as runs/<name> for 4 steps with the given overrides (on the shared run's data and
// tokenizers), then runs `rynn eval --policy-only` on task 0 for one trial; its report.json into *report. A
// failed train or eval stops the calling test there (call it inside ASSERT_NO_FATAL_FAILURE).
static void train_and_eval(const std::string& name, const std::string& overrides, nlohmann::json* report) {
  ASSERT_EQ(sh(bin() + " train " + src() + "/configs/tiny.yaml" + common() + " name=" + name + " " + overrides +
               " train.steps=4 train.ckpt_every=4"),
            0) << name;
  const fs::path out = work() / ("eval_" + name);
  ASSERT_EQ(sh(bin() + " eval " + (work() / "runs" / name).string() +
               " --policy-only --tasks 0 --trials 1 --videos 0 --threads 1 --open-loop 1 --out " + out.string()),
            0) << name;
  *report = nlohmann::json::parse(slurp(out / "report.json"));
}

// The Action Transformer's parameter count that `rynn model info` gives for a run's config.yaml.
static int64_t head_params(const fs::path& run) {
  fs::path o = work() / ("info_" + run.filename().string() + ".json");
  EXPECT_EQ(std::system((bin() + " model info " + (run / "config.yaml").string() + " model.vocab=1000 > " + o.string() +
                         " 2> /dev/null").c_str()),
            0);
  return nlohmann::json::parse(std::ifstream(o)).at("params").at("action_head").get<int64_t>();
}

// Without model.vocab, `rynn model info` on a run's config.yaml takes the run's own vocabulary (the rows of its
// embedding table, tokenizer/vocab.json); its decoder parameters then equal those of the run's checkpoint.
TEST(TrainCli, ModelInfoTakesARunsOwnVocabulary) {
  fs::path run = work() / "runs" / "straight";
  ASSERT_TRUE(straight_ready());
  const int64_t size = nlohmann::json::parse(std::ifstream(run / "tokenizer" / "vocab.json")).at("size").get<int64_t>();
  fs::path o = work() / "info_own_vocab.json";
  ASSERT_EQ(std::system((bin() + " model info " + (run / "config.yaml").string() + " > " + o.string() + " 2> /dev/null").c_str()), 0);
  auto j = nlohmann::json::parse(std::ifstream(o));
  EXPECT_EQ(j.at("vocab").get<int64_t>(), size);
  EXPECT_EQ(j.at("vocab_source").get<std::string>(), (run / "tokenizer" / "vocab.json").string());
  // The embedding table and the LM head are vocab x d_model each; the checkpoint's header names their shape.
  const std::string header = weight_names(run);
  const std::string want = "\"shape\":[" + std::to_string(size) + ",";
  const auto at = header.find("model.embed_tokens.weight");
  ASSERT_NE(at, std::string::npos) << header.substr(0, 300);
  const std::string entry = header.substr(at, header.find('}', at) - at);  // this tensor's own fields
  EXPECT_NE(entry.find(want), std::string::npos) << entry;
  EXPECT_EQ(j.at("params").at("decoder_embed_tokens").get<int64_t>() % size, 0);
}

// model.head_state: the Action Transformer gets the normalised state as a token. A run trains with it, its
// checkpoint holds action_head.state_proj, and rynn eval acts with it (the policy passes the state: a head that
// takes the state and gets none is an error). Without sequence.state it is one config error.
TEST(TrainCli, HeadStateRunTrainsAndActs) {
  ASSERT_TRUE(straight_ready());
  const std::string cfg = src() + "/configs/tiny.yaml";
  nlohmann::json j;
  ASSERT_NO_FATAL_FAILURE(train_and_eval("head_state", "model.head_state=true", &j));
  fs::path run = work() / "runs" / "head_state";
  EXPECT_NE(weight_names(run).find("action_head.state_proj.weight"), std::string::npos);
  EXPECT_EQ(weight_names(work() / "runs" / "straight").find("state_proj"), std::string::npos);
  EXPECT_GT(j.at("open_loop_l1").get<double>(), 0.0);
  EXPECT_TRUE(j.at("success_rate").is_number());  // the closed loop ran too

  // `rynn model info` reads a run's config.yaml (every key rynn train writes) and counts state_proj:
  // S * head_d + head_d = (8 + 1) * 32 more head parameters than the plain run (both tiny).
  EXPECT_EQ(head_params(run) - head_params(work() / "runs" / "straight"), (8 + 1) * 32);

  std::string err_file = (work() / "err_head_state.txt").string();
  int rc = std::system((bin() + " train " + cfg + common() + " name=head_state_bad model.head_state=true sequence.state=false 2> " +
                        err_file).c_str());
  EXPECT_NE(rc, 0);
  std::ifstream in(err_file);
  std::string err((std::istreambuf_iterator<char>(in)), {});
  EXPECT_NE(err.find("model.head_state needs sequence.state"), std::string::npos) << err;
}

// sequence.state_drop: state dims held at their midpoint (tokenizers/sequence_test.cpp checks the tokens). The
// list reaches the run's config.yaml and the sequence builder of training and of rynn eval; a dim past the
// state (8 on the Panda) and a drop without the state block are one clear error each.
TEST(TrainCli, StateDropRunTrainsAndActs) {
  ASSERT_TRUE(straight_ready());
  const std::string cfg = src() + "/configs/tiny.yaml";
  nlohmann::json j;
  ASSERT_NO_FATAL_FAILURE(train_and_eval("state_drop", "'sequence.state_drop=[6,7]'", &j));
  const std::string yaml = slurp(work() / "runs" / "state_drop" / "config.yaml");
  EXPECT_NE(yaml.find("state_drop: [6, 7]"), std::string::npos) << yaml;
  EXPECT_GT(j.at("open_loop_l1").get<double>(), 0.0);

  auto fails_with = [&](const std::string& args, const std::string& name, const std::string& want) {
    const fs::path err_file = work() / ("err_" + name + ".txt");
    int rc = std::system((bin() + " train " + cfg + common() + " name=" + name + " " + args + " 2> " + err_file.string()).c_str());
    EXPECT_NE(rc, 0) << args;
    const std::string err = slurp(err_file);
    EXPECT_NE(err.find(want), std::string::npos) << err;
    EXPECT_FALSE(fs::exists(work() / "runs" / name / "checkpoints")) << args;
  };
  fails_with("'sequence.state_drop=[8]' train.steps=4", "state_drop_past",
             cfg + ": sequence.state_drop: dim 8 is outside the state's 0..7");
  fails_with("'sequence.state_drop=[6]' sequence.state=false train.steps=4", "state_drop_nostate",
             "sequence.state_drop needs sequence.state: true");
}

// model.head_text: the Action Transformer's queries get the pooled instruction. A run trains with it, its
// checkpoint holds action_head.text_proj, rynn eval acts with it (a head with the text path that gets no pooled
// text is an error), and `rynn model info` counts d_model * head_d + head_d = (64 + 1) * 32 more parameters.
TEST(TrainCli, HeadTextRunTrainsAndActs) {
  ASSERT_TRUE(straight_ready());
  nlohmann::json j;
  ASSERT_NO_FATAL_FAILURE(train_and_eval("head_text", "model.head_text=true", &j));
  fs::path run = work() / "runs" / "head_text";
  EXPECT_NE(weight_names(run).find("action_head.text_proj.weight"), std::string::npos);
  EXPECT_EQ(weight_names(work() / "runs" / "straight").find("text_proj"), std::string::npos);
  EXPECT_GT(j.at("open_loop_l1").get<double>(), 0.0);
  EXPECT_TRUE(j.at("success_rate").is_number());
  EXPECT_EQ(head_params(run) - head_params(work() / "runs" / "straight"), (64 + 1) * 32);
}

// A discrete run trained without the action mask (sequence.action_mask=false, the causal rows of the chunk-length
// ablation) acts by decoding block by block under the causal mask it was trained with; one trained with the mask
// decodes all blocks at once (tests/nn/action_decoding_test.cpp checks both decoders). report.json says which.
TEST(TrainCli, DiscreteCausalRunDecodesAsItWasTrained) {
  ASSERT_TRUE(straight_ready());
  for (const char* mask : {"false", "true"}) {
    nlohmann::json j;
    ASSERT_NO_FATAL_FAILURE(train_and_eval(std::string("discrete_mask_") + mask,
                                           std::string("model.head=discrete model.alpha=0 sequence.action_mask=") + mask, &j));
    EXPECT_EQ(j.at("meta").at("action_decode").get<std::string>(), std::string(mask) == "false" ? "causal" : "parallel") << mask;
    EXPECT_EQ(j.at("meta").at("action_mask").get<bool>(), std::string(mask) == "true");
    EXPECT_GT(j.at("open_loop_l1").get<double>(), 0.0);
    EXPECT_TRUE(j.at("success_rate").is_number());
  }
  // --decode forces one decoding (the causal run decoded under the action mask), and rejects anything else.
  fs::path out = work() / "eval_discrete_forced";
  ASSERT_EQ(sh(bin() + " eval " + (work() / "runs" / "discrete_mask_false").string() +
               " --policy-only --trials 0 --open-loop 1 --decode parallel --out " + out.string()),
            0);
  EXPECT_EQ(nlohmann::json::parse(std::ifstream(out / "report.json")).at("meta").at("action_decode"), "parallel");
  EXPECT_NE(sh(bin() + " eval " + (work() / "runs" / "discrete_mask_false").string() + " --decode sideways --out " + out.string()), 0);
  EXPECT_NE(sh(bin() + " eval " + (work() / "runs" / "straight").string() + " --decode causal --out " + out.string()), 0);  // continuous
}

// rynn dagger: with --expert-share 1 its episodes are the expert's own demos from the same layouts and seeds (the
// arrays of `rynn sim gen --seed 1`, value for value); with 0 the tiny run's policy drives every step from the same
// first state while the labels stay the expert's; the aggregate (with --base) trains. Bad options fail before
// anything is written, and an existing --out is left as it was.
TEST(TrainCli, DaggerLabelsThePolicysStatesWithTheExpert) {
  ASSERT_TRUE(straight_ready());
  const std::string run = (work() / "runs" / "straight").string();
  const fs::path expert_dir = work() / "dagger_expert", policy_dir = work() / "dagger_policy", gen_dir = work() / "gen_seed1";
  ASSERT_EQ(sh(bin() + " dagger " + run + " --out " + expert_dir.string() + " --episodes 2 --tasks 0 --expert-share 1 --seed 1 --base " +
               (work() / "data").string()),
            0);
  ASSERT_EQ(sh(bin() + " sim gen --suite spatial --tasks 0 --demos 2 --res 64 --seed 1 --out " + gen_dir.string()), 0);
  auto only = [](const fs::path& dir, const std::string& suffix) {
    std::vector<fs::path> v;
    for (const auto& e : fs::directory_iterator(dir)) {
      const std::string n = e.path().filename().string();
      if (n.size() > suffix.size() && n.compare(n.size() - suffix.size(), suffix.size(), suffix) == 0) v.push_back(e.path());
    }
    return v;
  };
  const auto dagger_files = only(expert_dir, "_dagger1.hdf5"), gen_files = only(gen_dir, "_demo.hdf5");
  ASSERT_EQ(dagger_files.size(), 1u);
  ASSERT_EQ(gen_files.size(), 1u);
  EXPECT_EQ(only(expert_dir, "_demo.hdf5").size(), only(work() / "data", "_demo.hdf5").size());  // --base linked in
  const auto by_expert = rynn::data::read_libero(dagger_files[0].string()), gen = rynn::data::read_libero(gen_files[0].string());
  ASSERT_EQ(by_expert.size(), 2u);
  ASSERT_EQ(gen.size(), 2u);
  for (int i = 0; i < 2; ++i) {
    EXPECT_EQ(by_expert[i].actions, gen[i].actions) << i;
    EXPECT_EQ(by_expert[i].state, gen[i].state) << i;
    EXPECT_EQ(by_expert[i].front, gen[i].front) << i;
    EXPECT_EQ(by_expert[i].instruction, gen[i].instruction);
  }

  const fs::path summary = work() / "dagger_policy.json";
  ASSERT_EQ(std::system((bin() + " dagger " + run + " --out " + policy_dir.string() +
                         " --episodes 1 --tasks 0 --expert-share 0 --seed 1 --keep-failed > " + summary.string() + " 2> /dev/null")
                            .c_str()),
            0);
  const auto j = nlohmann::json::parse(slurp(summary));
  EXPECT_EQ(j.at("tasks").at(0).at("policy_step_share").get<double>(), 1.0);
  EXPECT_EQ(j.at("tasks").at(0).at("written").get<int>(), 1);
  const auto driven = rynn::data::read_libero(only(policy_dir, "_dagger1.hdf5").at(0).string());
  ASSERT_EQ(driven.size(), 1u);
  const auto& d = driven[0];
  ASSERT_GT(d.length, 1);
  EXPECT_EQ(std::vector<float>(d.state.begin(), d.state.begin() + 8), std::vector<float>(gen[0].state.begin(), gen[0].state.begin() + 8));
  const int64_t n = std::min(d.length, gen[0].length);
  EXPECT_NE(std::vector<float>(d.state.begin(), d.state.begin() + 8 * n), std::vector<float>(gen[0].state.begin(), gen[0].state.begin() + 8 * n));
  EXPECT_EQ(std::vector<float>(d.actions.begin(), d.actions.begin() + 7), std::vector<float>(gen[0].actions.begin(), gen[0].actions.begin() + 7));
  for (int64_t t = 0; t < d.length; ++t) {  // the expert's commands: in [-1, 1], the gripper one of its levels
    const float g = d.actions[t * 7 + 6];
    EXPECT_TRUE(g == -1.0f || g == 0.0f || g == 1.0f) << t << " " << g;
    for (int k = 0; k < 6; ++k) EXPECT_LE(std::abs(d.actions[t * 7 + k]), 1.0f);
  }

  // The aggregate trains from the driving run's weights (and its image tokenizer).
  ASSERT_EQ(sh(bin() + " train " + src() + "/configs/tiny.yaml" + common() + " data.path=" + expert_dir.string() +
               " vq.dir=" + (work() / "tokenizer_data_32").string() + " name=dagger_ft train.init_from=" + run +
               " train.steps=2 train.ckpt_every=2"),
            0);
  EXPECT_EQ(metrics(work() / "runs" / "dagger_ft").size(), 2u);

  auto fails_with = [&](const std::string& args, const std::string& name, const std::string& want) {
    const fs::path err_file = work() / ("err_" + name + ".txt");
    int rc = std::system((bin() + " dagger " + run + " " + args + " > /dev/null 2> " + err_file.string()).c_str());
    EXPECT_NE(rc, 0) << args;
    const std::string err = slurp(err_file);
    EXPECT_NE(err.find(want), std::string::npos) << err;
  };
  const auto before = fs::last_write_time(dagger_files[0]);
  fails_with("--out " + expert_dir.string() + " --episodes 1", "dagger_exists", "exists; DAgger data go to a new directory");
  EXPECT_EQ(fs::last_write_time(dagger_files[0]), before);
  EXPECT_EQ(rynn::data::read_libero(dagger_files[0].string()).size(), 2u);
  const fs::path fresh = work() / "dagger_never";
  fails_with("--out " + fresh.string() + " --expert-share 2", "dagger_share", "--expert-share must be in 0..1, got 2");
  fails_with("--out " + fresh.string() + " --base " + (work() / "no_such").string(), "dagger_base", "no_such: no such file or directory");
  fails_with("--out " + fresh.string() + " --tasks 70", "dagger_task", "suite spatial has tasks 0..");
  fails_with("--out " + fresh.string() + " --tasks 0,x", "dagger_task_text", "--tasks: 'x' is not an integer");
  // The checks that need no model come before it loads: a run whose checkpoints are gone still gets the task error.
  const fs::path bare = work() / "runs" / "straight_config_only";
  fs::create_directories(bare);
  fs::copy_file(fs::path(run) / "config.yaml", bare / "config.yaml", fs::copy_options::overwrite_existing);
  {
    const fs::path err_file = work() / "err_dagger_bare.txt";
    EXPECT_NE(std::system((bin() + " dagger " + bare.string() + " --out " + fresh.string() + " --tasks 4294967296 > /dev/null 2> " +
                           err_file.string()).c_str()),
              0);
    const std::string err = slurp(err_file);
    EXPECT_NE(err.find("suite spatial has tasks 0..9, got 4294967296"), std::string::npos) << err;
    EXPECT_NE(std::system((bin() + " dagger " + bare.string() + " --out " + fresh.string() + " --tasks 0 > /dev/null 2> " +
                           err_file.string()).c_str()),
              0);
    EXPECT_NE(slurp(err_file).find("no checkpoint"), std::string::npos) << slurp(err_file);
  }
  fails_with("--out " + fresh.string() + " --tasks 0 --base " + expert_dir.string(), "dagger_same_seed",
             "has the name this run would write (the same --seed)");
  // Nothing to keep (the tiny policy alone succeeds nowhere, failures not kept): an error, no directory.
  fails_with("--out " + fresh.string() + " --episodes 1 --tasks 0 --expert-share 0", "dagger_none", "no episode to keep");
  EXPECT_FALSE(fs::exists(fresh));
  EXPECT_FALSE(fs::exists(fresh.string() + ".partial"));
}
