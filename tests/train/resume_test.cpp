// Kill a configs/tiny.yaml run with SIGKILL mid-way, resume it: every metrics.jsonl line equals, bit for bit,
// the line of an uninterrupted run (the kernels are address-independent, core/ops/row_math.h, so buffers that sit
// elsewhere after a restart give the same numbers). Also: bad configs fail before any work starts, and `rynn eval`
// on something that is not a run is one clear error. Runs the real `rynn` (RYNN_BIN).
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <thread>
#include <algorithm>

#include "data/libero.h"

namespace fs = std::filesystem;

static std::string bin() { return std::getenv("RYNN_BIN") ? std::getenv("RYNN_BIN") : "rynn"; }
static std::string src() { return RYNN_SOURCE_DIR; }
static fs::path work() {
  static fs::path d = fs::temp_directory_path() / ("rynn_resume_" + std::to_string(::getpid()));
  fs::create_directories(d);
  return d;
}
static std::string common() {
  return " out_dir=" + (work() / "runs").string() + " data.path=" + (work() / "data").string() + " train.threads=1 --quiet";
}

static std::vector<nlohmann::json> metrics(const fs::path& run) {
  std::vector<nlohmann::json> v;
  std::ifstream in(run / "metrics.jsonl");
  for (std::string l; std::getline(in, l);)
    if (!l.empty()) v.push_back(nlohmann::json::parse(l));
  return v;
}

static std::string slurp(const fs::path& p) {
  std::ifstream f(p);
  return std::string((std::istreambuf_iterator<char>(f)), {});
}

static int sh(const std::string& cmd) { return std::system((cmd + " > /dev/null 2>&1").c_str()); }

TEST(TrainCli, BadConfigFailsBeforeAnyWork) {
  fs::path bad = work() / "bad.yaml";
  std::ofstream(bad) << "base: " << src() << "/configs/tiny.yaml\ntrain:\n  stepz: 3\n";
  std::string out = (work() / "err.txt").string();
  int rc = std::system((bin() + " train " + bad.string() + common() + " 2> " + out).c_str());
  EXPECT_NE(rc, 0);
  std::ifstream in(out);
  std::string err((std::istreambuf_iterator<char>(in)), {});
  EXPECT_NE(err.find("bad.yaml:3: unknown key train.stepz"), std::string::npos) << err;
  rc = std::system((bin() + " train " + src() + "/configs/tiny.yaml train.lr=fast" + common() + " 2> " + out).c_str());
  EXPECT_NE(rc, 0);
  std::ifstream in2(out);
  err.assign((std::istreambuf_iterator<char>(in2)), {});
  EXPECT_NE(err.find("train.lr: expected a number, got 'fast'"), std::string::npos) << err;
  rc = std::system((bin() + " train " + src() + "/configs/tiny.yaml 'data.generate_suite=\"\"' data.path=/nonexistent/x" +
                    " out_dir=" + (work() / "runs").string() + " 2> " + out).c_str());
  EXPECT_NE(rc, 0);
  std::ifstream in3(out);
  err.assign((std::istreambuf_iterator<char>(in3)), {});
  EXPECT_NE(err.find("data.path: /nonexistent/x holds no LIBERO or LeRobot dataset"), std::string::npos) << err;
  EXPECT_FALSE(fs::exists(work() / "runs" / "tiny"));  // no run directory was started
}

TEST(TrainCli, KilledRunResumesToTheSameNumbers) {
  const std::string cfg = src() + "/configs/tiny.yaml";
  // Uninterrupted reference (also makes the shared demos and image tokenizer).
  ASSERT_EQ(sh(bin() + " train " + cfg + common() + " name=straight"), 0);
  auto ref = metrics(work() / "runs" / "straight");
  ASSERT_EQ(ref.size(), 20u);
  // Each line splits the chunk's L1 per action dimension; their mean is loss_l1 (both 0 in an all-WM batch).
  for (const auto& j : ref) {
    ASSERT_TRUE(j.contains("loss_l1_dim") && j["loss_l1_dim"].size() == 7u) << j.dump();
    double mean = 0;
    for (const auto& v : j["loss_l1_dim"]) mean += v.get<double>() / 7.0;
    EXPECT_NEAR(mean, j["loss_l1"].get<double>(), 1e-5 + 1e-5 * j["loss_l1"].get<double>()) << j.dump();
  }
  for (const char* png : {"loss.png", "l1_per_dim.png"}) {
    fs::path f = work() / "runs" / "straight" / "plots" / png;
    ASSERT_TRUE(fs::exists(f) && fs::file_size(f) > 1000) << f;
  }
  // Second run: SIGKILL once it has passed the step-10 checkpoint, then --resume.
  pid_t pid = fork();
  if (pid == 0) {
    std::string c = bin() + " train " + cfg + common() + " name=killed > /dev/null 2>&1";
    execl("/bin/sh", "sh", "-c", ("exec " + c).c_str(), (char*)nullptr);
    _exit(127);
  }
  fs::path run = work() / "runs" / "killed";
  for (int i = 0; i < 1200; ++i) {
    if (metrics(run).size() >= 12) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  ASSERT_GE(metrics(run).size(), 12u) << "the run did not get past its first checkpoint";
  kill(pid, SIGKILL);
  waitpid(pid, nullptr, 0);
  ASSERT_EQ(sh(bin() + " train " + cfg + common() + " name=killed --resume"), 0);
  auto got = metrics(run);
  ASSERT_EQ(got.size(), ref.size());
  for (size_t i = 0; i < ref.size(); ++i) {
    for (const char* k : {"step", "loss", "loss_action", "loss_image", "loss_l1", "lr", "grad_norm"})
      EXPECT_EQ(got[i][k].get<double>(), ref[i][k].get<double>()) << "line " << i << " key " << k;
    EXPECT_EQ(got[i]["loss_l1_dim"], ref[i]["loss_l1_dim"]) << "line " << i;
  }
}

// The open-loop action error of rynn eval on the run trained above: held-out and training episodes, disjoint,
// every dim measured, the Markdown table written; --open-loop 0 leaves it out.
TEST(EvalCli, ReportHasTheOpenLoopActionErrorOfHeldOutAndTrainingEpisodes) {
  fs::path run = work() / "runs" / "straight";
  ASSERT_TRUE(fs::exists(run / "config.yaml")) << "run TrainCli.KilledRunResumesToTheSameNumbers first";
  fs::path out = work() / "eval_open_loop";
  fs::remove_all(out);
  ASSERT_EQ(sh(bin() + " eval " + run.string() + " --policy-only --tasks 0 --trials 1 --videos 0 --threads 1 --open-loop 2 --out " +
               out.string()),
            0);
  auto j = nlohmann::json::parse(std::ifstream(out / "report.json"));
  const auto& ol = j.at("meta").at("open_loop");
  std::vector<int64_t> seen;
  for (const char* split : {"val", "train"}) {
    const auto& s = ol.at(split);
    EXPECT_GT(s.at("chunks").get<int>(), 0) << split;
    EXPECT_EQ(s.at("stride").get<int>(), 5) << split;
    ASSERT_EQ(s.at("l1_per_dim").size(), 7u) << split;
    double mean = 0;
    for (const auto& d : s.at("l1_per_dim")) {
      EXPECT_GE(d.get<double>(), 0.0);
      EXPECT_LE(d.get<double>(), 2.0);
      mean += d.get<double>() / 7;
    }
    EXPECT_NEAR(s.at("l1").get<double>(), mean, 1e-9) << split;
    EXPECT_GT(s.at("l1").get<double>(), 0.0) << split;  // a 20-step model does not reproduce its demos
    EXPECT_GE(s.at("gripper_agree").get<double>(), 0.0);
    EXPECT_LE(s.at("gripper_agree").get<double>(), 1.0);
    // The observation-blind floor on the same chunks (its own unit test checks the values).
    const double floor = s.at("median_trajectory").at("l1").get<double>();
    EXPECT_GT(floor, 0.0) << split;
    EXPECT_LE(floor, 2.0) << split;
    EXPECT_NE(floor, s.at("l1").get<double>()) << split;
    // ... and per dimension, whose mean it is.
    const auto& floor_dims = s.at("median_trajectory").at("l1_per_dim");
    ASSERT_EQ(floor_dims.size(), 7u) << split;
    double floor_mean = 0;
    for (const auto& d : floor_dims) floor_mean += d.get<double>() / 7;
    EXPECT_NEAR(floor_mean, floor, 1e-9) << split;
    for (const auto& e : s.at("episodes")) {
      EXPECT_EQ(std::count(seen.begin(), seen.end(), e.get<int64_t>()), 0) << "episode " << e << " in both splits";
      seen.push_back(e.get<int64_t>());
    }
  }
  EXPECT_DOUBLE_EQ(j.at("open_loop_l1").get<double>(), ol.at("val").at("l1").get<double>());
  std::ifstream md(out / "report.md");
  std::string text((std::istreambuf_iterator<char>(md)), {});
  EXPECT_NE(text.find("## Open-loop actions"), std::string::npos);
  EXPECT_NE(text.find("median trajectory L1"), std::string::npos);
  EXPECT_NE(text.find("recorded chunk, every 5th step;"), std::string::npos) << text;
  ASSERT_EQ(sh(bin() + " eval " + run.string() + " --policy-only --tasks 0 --trials 1 --videos 0 --threads 1 --open-loop 0 --out " +
               out.string()),
            0);
  auto j0 = nlohmann::json::parse(std::ifstream(out / "report.json"));
  EXPECT_FALSE(j0.at("meta").contains("open_loop"));
  EXPECT_TRUE(j0.at("success_rate").is_number());
  // --trials 0: the open-loop probe alone, no closed loop in the report.
  const fs::path dump = work() / "open_loop_dump.jsonl";
  ASSERT_EQ(sh(bin() + " eval " + run.string() + " --policy-only --trials 0 --open-loop 1 --out " + out.string() +
               " --open-loop-dump " + dump.string()),
            0);
  auto jt = nlohmann::json::parse(std::ifstream(out / "report.json"));
  EXPECT_GT(jt.at("open_loop_l1").get<double>(), 0.0);
  // --open-loop-dump: every compared chunk of the policy and of the median trajectory, one JSON line each. The
  // two predictors see the same recorded chunk; the median trajectory, blind, predicts the same at the same t.
  {
    std::ifstream in(dump);
    std::map<std::string, nlohmann::json> truth;        // split/episode/t -> recorded chunk
    std::map<int64_t, nlohmann::json> median_at;         // t -> the median trajectory's chunk
    int64_t lines = 0, policy = 0, differs = 0;
    for (std::string l; std::getline(in, l); ++lines) {
      auto r = nlohmann::json::parse(l);
      const std::string key = r.at("split").get<std::string>() + "/" + std::to_string(r.at("episode").get<int64_t>()) +
                              "/" + std::to_string(r.at("t").get<int64_t>());
      ASSERT_EQ(r.at("pred").size(), r.at("truth").size()) << l;
      ASSERT_EQ(r.at("pred").at(0).size(), 7u) << l;
      if (truth.count(key)) {
        EXPECT_EQ(truth[key], r.at("truth")) << key;
      }
      truth[key] = r.at("truth");
      if (r.at("predictor") == "median_trajectory") {
        const int64_t t = r.at("t");
        if (median_at.count(t)) {
          EXPECT_EQ(median_at[t], r.at("pred")) << "t " << t;
        }
        median_at[t] = r.at("pred");
      } else {
        EXPECT_EQ(r.at("predictor"), "policy");
        ++policy;
        differs += r.at("pred") != r.at("truth");
      }
    }
    const int64_t chunks = jt.at("meta").at("open_loop").at("val").at("chunks").get<int64_t>() +
                           jt.at("meta").at("open_loop").at("train").at("chunks").get<int64_t>();
    EXPECT_EQ(policy, chunks);
    EXPECT_EQ(lines, 2 * chunks);
    EXPECT_GT(differs, 0);
  }
  EXPECT_TRUE(jt.at("success_rate").is_null()) << jt.dump();
  EXPECT_TRUE(jt.at("suites").empty()) << jt.dump();
  EXPECT_FALSE(jt.contains("protocol")) << jt.dump();
  EXPECT_TRUE(j0.contains("protocol"));
  EXPECT_NE(sh(bin() + " eval " + run.string() + " --trials -1"), 0);
}

// --starts train: the closed loop starts from the training episodes' first recorded states (the unit test
// RolloutEval.StartsFromRecordedStates checks the episodes); the report says so, and each trial has its progress.
TEST(EvalCli, StartsFromTrainingEpisodes) {
  fs::path run = work() / "runs" / "straight";
  ASSERT_TRUE(fs::exists(run / "config.yaml")) << "run TrainCli.KilledRunResumesToTheSameNumbers first";
  fs::path out = work() / "eval_starts";
  fs::remove_all(out);
  ASSERT_EQ(sh(bin() + " eval " + run.string() + " --policy-only --tasks 0 --trials 1 --videos 0 --threads 1 --open-loop 0" +
               " --starts train --out " + out.string()),
            0);
  auto j = nlohmann::json::parse(std::ifstream(out / "report.json"));
  EXPECT_EQ(j.at("protocol").at("starts"), "recorded states");
  EXPECT_EQ(j.at("meta").at("starts"), "train episodes' first recorded states");
  const auto& suites = j.at("suites");
  ASSERT_EQ(suites.size(), 1u);
  const auto& task = suites.begin().value().at("tasks").at(0);
  ASSERT_EQ(task.at("episodes").size(), 1u);
  const auto& p = task.at("episodes").at(0).at("progress");
  EXPECT_TRUE(p.contains("stage") && p.contains("first_moved") && p.contains("goals")) << p.dump();
  EXPECT_TRUE(task.contains("reached") && task.contains("lifted") && task.contains("wrong_first"));
  std::ifstream md(out / "report.md");
  std::string text((std::istreambuf_iterator<char>(md)), {});
  EXPECT_NE(text.find("trials per task from recorded start states"), std::string::npos) << text;
  std::string err = (work() / "starts_err.txt").string();
  int rc = std::system((bin() + " eval " + run.string() + " --policy-only --trials 1 --open-loop 0 --starts everywhere --out " +
                        out.string() + " 2> " + err).c_str());
  EXPECT_EQ(WEXITSTATUS(rc), 1);
  std::ifstream in(err);
  std::string e((std::istreambuf_iterator<char>(in)), {});
  EXPECT_NE(e.find("--starts must be eval, train or val, got 'everywhere'"), std::string::npos) << e;
}

// --ensemble m: ACT's temporal ensembling (the averaging itself: ChunkPolicy.TemporalEnsemblingWeightsOldestFirst,
// through the same sim::TemporalEnsemble). The closed loop then takes other actions than open-loop chunks, so the
// trial's nearest approach to its item differs; the report records m; bad values and --replan with it are errors.
TEST(EvalCli, TemporalEnsembling) {
  fs::path run = work() / "runs" / "straight";
  ASSERT_TRUE(fs::exists(run / "config.yaml")) << "run TrainCli.KilledRunResumesToTheSameNumbers first";
  auto reach = [&](const std::string& flags, const std::string& name) {
    fs::path out = work() / name;
    fs::remove_all(out);
    EXPECT_EQ(sh(bin() + " eval " + run.string() + " --policy-only --tasks 0 --trials 1 --videos 0 --threads 1 --open-loop 0 " +
                 flags + " --out " + out.string()),
              0);
    auto j = nlohmann::json::parse(std::ifstream(out / "report.json"));
    const auto& ep = j.at("suites").begin().value().at("tasks").at(0).at("episodes").at(0);
    return std::pair{j.at("meta").at("ensemble").get<double>(), ep.at("progress").at("goals").at(0).at("reach_m").get<double>()};
  };
  const auto [m_open, reach_open] = reach("", "eval_open");
  const auto [m_ens, reach_ens] = reach("--ensemble 0.01", "eval_ens");
  EXPECT_EQ(m_open, -1.0);
  EXPECT_EQ(m_ens, 0.01);
  EXPECT_NE(reach_open, reach_ens);
  const auto [m_again, reach_again] = reach("--ensemble 0.01", "eval_ens2");
  EXPECT_EQ(reach_again, reach_ens);  // deterministic
  std::string err = (work() / "ens_err.txt").string();
  for (const std::string& bad : {"--ensemble -0.5", "--ensemble 0.01 --replan 2"}) {
    int rc = std::system((bin() + " eval " + run.string() + " --policy-only --trials 1 --open-loop 0 " + bad + " --out " +
                          (work() / "eval_bad").string() + " 2> " + err).c_str());
    EXPECT_EQ(WEXITSTATUS(rc), 1) << bad;
    std::ifstream in(err);
    std::string e((std::istreambuf_iterator<char>(in)), {});
    EXPECT_NE(e.find("--ensemble"), std::string::npos) << bad << ": " << e;
  }
}

// train.init_from on other data (task 2 alone; the source trained on tasks 0 and 1): the new run takes the source
// run's text BPE and bins, so its vocabulary is the source's and the weights load (built from task 2's
// instruction alone, the BPE would differ and the same ids would mean other text).
TEST(TrainCli, InitFromAnotherRunKeepsItsTokenizers) {
  fs::path src_run = work() / "runs" / "straight";
  ASSERT_TRUE(fs::exists(src_run / "config.yaml")) << "run TrainCli.KilledRunResumesToTheSameNumbers first";
  const std::string other = " data.path=" + (work() / "data_task2").string() + " data.tasks=[2] vq.dir=" +
                            (work() / "tokenizer_data_32").string() + " train.steps=2 train.ckpt_every=2";
  const std::string err = (work() / "init_err.txt").string();
  int rc = std::system((bin() + " train " + src() + "/configs/tiny.yaml" + common() + other + " name=from_straight" +
                        " train.init_from=" + src_run.string() + " 2> " + err).c_str());
  ASSERT_EQ(WEXITSTATUS(rc), 0) << slurp(err);
  const fs::path got = work() / "runs" / "from_straight" / "tokenizer";
  for (const char* f : {"tokenizer.json", "state_bins.json", "action_bins.json", "vocab.json"})
    EXPECT_EQ(slurp(got / f), slurp(src_run / "tokenizer" / f)) << f;
  // A fresh run on the same data builds its own BPE from task 2's instruction: another text vocabulary.
  ASSERT_EQ(sh(bin() + " train " + src() + "/configs/tiny.yaml" + common() + other + " name=task2_fresh"), 0);
  EXPECT_NE(slurp(work() / "runs" / "task2_fresh" / "tokenizer" / "tokenizer.json"),
            slurp(src_run / "tokenizer" / "tokenizer.json"));
  // train.init_bins=widen: the source's BPE and vocabulary, bins widened to the union of the source's range and
  // task 2's own (the fresh run's), bound by bound.
  ASSERT_EQ(sh(bin() + " train " + src() + "/configs/tiny.yaml" + common() + other + " name=from_straight_widen" +
               " train.init_bins=widen train.init_from=" + src_run.string()),
            0);
  const fs::path wid = work() / "runs" / "from_straight_widen" / "tokenizer";
  for (const char* f : {"tokenizer.json", "vocab.json"}) EXPECT_EQ(slurp(wid / f), slurp(src_run / "tokenizer" / f)) << f;
  int moved = 0;
  for (const char* f : {"state_bins.json", "action_bins.json"}) {
    const auto a = nlohmann::json::parse(slurp(src_run / "tokenizer" / f));
    const auto b = nlohmann::json::parse(slurp(work() / "runs" / "task2_fresh" / "tokenizer" / f));
    const auto w = nlohmann::json::parse(slurp(wid / f));
    ASSERT_EQ(w.at("min").size(), a.at("min").size()) << f;
    for (size_t d = 0; d < a.at("min").size(); ++d) {
      const double lo_a = a["min"][d], lo_b = b["min"][d], hi_a = a["max"][d], hi_b = b["max"][d];
      EXPECT_FLOAT_EQ(w["min"][d].get<double>(), std::min(lo_a, lo_b)) << f << " min " << d;
      EXPECT_FLOAT_EQ(w["max"][d].get<double>(), std::max(hi_a, hi_b)) << f << " max " << d;
      moved += (lo_b < lo_a) + (hi_b > hi_a);
    }
  }
  EXPECT_GT(moved, 0) << "task 2's data should reach past some bound of the source's bins";
  // widen without a source: one clear error, before any work.
  rc = std::system((bin() + " train " + src() + "/configs/tiny.yaml" + common() + other + " name=widen_alone" +
                    " train.init_bins=widen 2> " + err).c_str());
  EXPECT_EQ(WEXITSTATUS(rc), 1);
  EXPECT_NE(slurp(err).find("train.init_bins: widen widens the bins of train.init_from, which is not set"),
            std::string::npos)
      << slurp(err);
  EXPECT_FALSE(fs::exists(work() / "runs" / "widen_alone"));
  // Not a run directory: one clear error.
  rc = std::system((bin() + " train " + src() + "/configs/tiny.yaml" + common() + other + " name=from_nowhere" +
                    " train.init_from=" + (work() / "nowhere").string() + " 2> " + err).c_str());
  EXPECT_EQ(WEXITSTATUS(rc), 1);
  EXPECT_NE(slurp(err).find("train.init_from: " + (work() / "nowhere").string() + " has no tokenizer/tokenizer.json"),
            std::string::npos)
      << slurp(err);
}

// A run records the image tokenizer its codes came from (tokenizer/image_tokenizer.json); starting from it, or
// evaluating it or printing its tokens, with another tokenizer in vq.dir is one clear error (its image-code rows
// would read other codes).
TEST(TrainCli, InitFromAndEvalRefuseAnotherImageTokenizer) {
  const fs::path src_run = work() / "runs" / "straight";
  ASSERT_TRUE(fs::exists(src_run / "config.yaml")) << "run TrainCli.KilledRunResumesToTheSameNumbers first";
  const auto rec = nlohmann::json::parse(slurp(src_run / "tokenizer" / "image_tokenizer.json"));
  const fs::path vq = work() / "tokenizer_data_32";
  EXPECT_EQ(rec.at("vq_dir").get<std::string>(), vq.string());
  EXPECT_EQ(rec.at("fingerprint").get<std::string>().size(), 16u);
  // Another tokenizer: the same files with the last weight byte changed.
  const fs::path other = work() / "tokenizer_other";
  fs::remove_all(other);
  fs::copy(vq, other, fs::copy_options::recursive);
  {
    std::fstream f(other / "vq.safetensors", std::ios::in | std::ios::out | std::ios::binary);
    f.seekg(-1, std::ios::end);
    char c = 0;
    f.read(&c, 1);
    c = (char)(c ^ 1);
    f.seekp(-1, std::ios::end);
    f.write(&c, 1);
  }
  const std::string err = (work() / "vq_err.txt").string();
  int rc = std::system((bin() + " train " + src() + "/configs/tiny.yaml" + common() + " name=from_other_vq vq.dir=" +
                        other.string() + " train.steps=2 train.init_from=" + src_run.string() + " 2> " + err).c_str());
  EXPECT_EQ(WEXITSTATUS(rc), 1);
  const std::string want = "train.init_from: " + src_run.string() + " was trained with the image tokenizer " +
                           vq.string() + " (fingerprint " + rec.at("fingerprint").get<std::string>() + "); vq.dir " +
                           other.string() + " holds another";
  EXPECT_NE(slurp(err).find(want), std::string::npos) << slurp(err);
  EXPECT_FALSE(fs::exists(work() / "runs" / "from_other_vq"));
  // A vq.dir with no tokenizer at all would train a new one: refused the same way.
  rc = std::system((bin() + " train " + src() + "/configs/tiny.yaml" + common() + " name=from_no_vq vq.dir=" +
                    (work() / "no_vq").string() + " train.steps=2 train.init_from=" + src_run.string() + " 2> " + err).c_str());
  EXPECT_EQ(WEXITSTATUS(rc), 1);
  EXPECT_NE(slurp(err).find("holds none"), std::string::npos) << slurp(err);
  EXPECT_FALSE(fs::exists(work() / "no_vq"));
  // The run itself, its config's vq.dir pointed at the other tokenizer: rynn eval refuses it.
  const fs::path moved = work() / "runs" / "straight_other_vq";
  fs::remove_all(moved);
  fs::copy(src_run, moved, fs::copy_options::recursive);
  std::string y = slurp(moved / "config.yaml");
  const size_t d = y.find("  dir: ", y.find("\nvq:\n"));
  ASSERT_NE(d, std::string::npos) << y;
  y.replace(d, y.find('\n', d) - d, "  dir: " + other.string());
  std::ofstream(moved / "config.yaml") << y;
  rc = std::system((bin() + " eval " + moved.string() + " --policy-only --trials 1 --videos 0 --threads 1 --out " +
                    (work() / "eval_other_vq").string() + " 2> " + err).c_str());
  EXPECT_EQ(WEXITSTATUS(rc), 1);
  EXPECT_NE(slurp(err).find(moved.string() + " was trained with the image tokenizer " + vq.string()), std::string::npos)
      << slurp(err);
  // rynn data tokens on that config reads the run's tokenizer/ (its name is still "straight"): refused too.
  rc = std::system((bin() + " data tokens " + (moved / "config.yaml").string() + " --episode 0 --t 0 2> " + err).c_str());
  EXPECT_EQ(WEXITSTATUS(rc), 1);
  EXPECT_NE(slurp(err).find(src_run.string() + " was trained with the image tokenizer " + vq.string()), std::string::npos)
      << slurp(err);
}

// The world-model stage draws a progress bar (a tick per predicted frame) like the closed loop, and --threads
// below 1 is refused before any evaluation starts.
TEST(EvalCli, WorldModelStageShowsProgressAndThreadsAreChecked) {
  fs::path run = work() / "runs" / "straight";
  ASSERT_TRUE(fs::exists(run / "config.yaml")) << "run TrainCli.KilledRunResumesToTheSameNumbers first";
  fs::path out = work() / "eval_wm";
  const std::string err = (work() / "wm_err.txt").string();
  auto read_err = [&] { return slurp(err); };
  int rc = std::system((bin() + " eval " + run.string() + " --wm-only --videos 0 --threads 1 --out " + out.string() +
                        " 2> " + err).c_str());
  ASSERT_EQ(WEXITSTATUS(rc), 0) << read_err();
  const std::string e = read_err();
  EXPECT_NE(e.find("world model "), std::string::npos) << e;
  EXPECT_NE(e.find("(100%)"), std::string::npos) << e;
  auto j = nlohmann::json::parse(std::ifstream(out / "report.json"));
  EXPECT_TRUE(j.at("psnr").is_number()) << j.dump();
  rc = std::system((bin() + " eval " + run.string() + " --threads 0 --out " + out.string() + " 2> " + err).c_str());
  EXPECT_EQ(WEXITSTATUS(rc), 1);
  EXPECT_NE(read_err().find("--threads must be >= 1, got 0"), std::string::npos) << read_err();
}

TEST(EvalCli, RunDirectoryWithoutCheckpointsIsOneClearError) {
  fs::path empty = work() / "not_a_run";
  fs::create_directories(empty);
  std::string out = (work() / "eval_err.txt").string();
  int rc = std::system((bin() + " eval " + empty.string() + " 2> " + out).c_str());
  EXPECT_EQ(WEXITSTATUS(rc), 1);
  std::ifstream in(out);
  std::string err((std::istreambuf_iterator<char>(in)), {});
  EXPECT_NE(err.find("not a run directory (no config.yaml)"), std::string::npos) << err;
  // A run directory with its config but no checkpoint yet.
  fs::path run = work() / "no_ckpt";
  fs::create_directories(run);
  fs::copy_file(src() + "/configs/tiny.yaml", run / "config.yaml", fs::copy_options::overwrite_existing);
  std::ofstream(run / "config.yaml", std::ios::app) << "";
  rc = std::system((bin() + " eval " + run.string() + " 2> " + out).c_str());
  EXPECT_EQ(WEXITSTATUS(rc), 1);
  std::ifstream in2(out);
  err.assign((std::istreambuf_iterator<char>(in2)), {});
  EXPECT_NE(err.find("no checkpoint"), std::string::npos) << err;
  EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1) << err;  // one line
  EXPECT_FALSE(fs::exists(run / "report.json"));
}

// The tensor names in a checkpoint's model.safetensors (its JSON header).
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
  ASSERT_TRUE(fs::exists(run / "config.yaml")) << "run TrainCli.KilledRunResumesToTheSameNumbers first";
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
  ASSERT_TRUE(fs::exists(work() / "runs" / "straight" / "config.yaml")) << "run TrainCli.KilledRunResumesToTheSameNumbers first";
  const std::string cfg = src() + "/configs/tiny.yaml";
  ASSERT_EQ(sh(bin() + " train " + cfg + common() + " name=head_state model.head_state=true train.steps=4 train.ckpt_every=4"), 0);
  fs::path run = work() / "runs" / "head_state";
  EXPECT_NE(weight_names(run).find("action_head.state_proj.weight"), std::string::npos);
  EXPECT_EQ(weight_names(work() / "runs" / "straight").find("state_proj"), std::string::npos);
  fs::path out = work() / "eval_head_state";
  ASSERT_EQ(sh(bin() + " eval " + run.string() + " --policy-only --tasks 0 --trials 1 --videos 0 --threads 1 --open-loop 1 --out " +
               out.string()),
            0);
  auto j = nlohmann::json::parse(std::ifstream(out / "report.json"));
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
  ASSERT_TRUE(fs::exists(work() / "runs" / "straight" / "config.yaml")) << "run TrainCli.KilledRunResumesToTheSameNumbers first";
  const std::string cfg = src() + "/configs/tiny.yaml";
  ASSERT_EQ(sh(bin() + " train " + cfg + common() + " name=state_drop 'sequence.state_drop=[6,7]' train.steps=4 train.ckpt_every=4"), 0);
  fs::path run = work() / "runs" / "state_drop";
  const std::string yaml = slurp(run / "config.yaml");
  EXPECT_NE(yaml.find("state_drop: [6, 7]"), std::string::npos) << yaml;
  fs::path out = work() / "eval_state_drop";
  ASSERT_EQ(sh(bin() + " eval " + run.string() + " --policy-only --tasks 0 --trials 1 --videos 0 --threads 1 --open-loop 1 --out " +
               out.string()),
            0);
  EXPECT_GT(nlohmann::json::parse(std::ifstream(out / "report.json")).at("open_loop_l1").get<double>(), 0.0);

  auto fails_with = [&](const std::string& args, const std::string& name, const std::string& want) {
    const fs::path err_file = work() / ("err_" + name + ".txt");
    int rc = std::system((bin() + " train " + cfg + common() + " name=" + name + " " + args + " 2> " + err_file.string()).c_str());
    EXPECT_NE(rc, 0) << args;
    const std::string err = slurp(err_file);
    EXPECT_NE(err.find(want), std::string::npos) << err;
    EXPECT_FALSE(fs::exists(work() / "runs" / name / "checkpoints")) << args;
  };
  fails_with("'sequence.state_drop=[8]' train.steps=4", "state_drop_past", "state_drop dim 8 is outside the state's 0..7");
  fails_with("'sequence.state_drop=[6]' sequence.state=false train.steps=4", "state_drop_nostate",
             "sequence.state_drop needs sequence.state: true");
}

// model.head_text: the Action Transformer's queries get the pooled instruction. A run trains with it, its
// checkpoint holds action_head.text_proj, rynn eval acts with it (a head with the text path that gets no pooled
// text is an error), and `rynn model info` counts d_model * head_d + head_d = (64 + 1) * 32 more parameters.
TEST(TrainCli, HeadTextRunTrainsAndActs) {
  ASSERT_TRUE(fs::exists(work() / "runs" / "straight" / "config.yaml")) << "run TrainCli.KilledRunResumesToTheSameNumbers first";
  const std::string cfg = src() + "/configs/tiny.yaml";
  ASSERT_EQ(sh(bin() + " train " + cfg + common() + " name=head_text model.head_text=true train.steps=4 train.ckpt_every=4"), 0);
  fs::path run = work() / "runs" / "head_text";
  EXPECT_NE(weight_names(run).find("action_head.text_proj.weight"), std::string::npos);
  EXPECT_EQ(weight_names(work() / "runs" / "straight").find("text_proj"), std::string::npos);
  fs::path out = work() / "eval_head_text";
  ASSERT_EQ(sh(bin() + " eval " + run.string() + " --policy-only --tasks 0 --trials 1 --videos 0 --threads 1 --open-loop 1 --out " +
               out.string()),
            0);
  auto j = nlohmann::json::parse(std::ifstream(out / "report.json"));
  EXPECT_GT(j.at("open_loop_l1").get<double>(), 0.0);
  EXPECT_TRUE(j.at("success_rate").is_number());
  EXPECT_EQ(head_params(run) - head_params(work() / "runs" / "straight"), (64 + 1) * 32);
}

// A discrete run trained without the action mask (sequence.action_mask=false, the causal rows of the chunk-length
// ablation) acts by decoding block by block under the causal mask it was trained with; one trained with the mask
// decodes all blocks at once (tests/nn/action_decoding_test.cpp checks both decoders). report.json says which.
TEST(TrainCli, DiscreteCausalRunDecodesAsItWasTrained) {
  ASSERT_TRUE(fs::exists(work() / "runs" / "straight" / "config.yaml")) << "run TrainCli.KilledRunResumesToTheSameNumbers first";
  const std::string cfg = src() + "/configs/tiny.yaml";
  for (const char* mask : {"false", "true"}) {
    const std::string name = std::string("discrete_mask_") + mask;
    ASSERT_EQ(sh(bin() + " train " + cfg + common() + " name=" + name + " model.head=discrete model.alpha=0 sequence.action_mask=" +
                 mask + " train.steps=4 train.ckpt_every=4"),
              0);
    fs::path out = work() / ("eval_" + name);
    ASSERT_EQ(sh(bin() + " eval " + (work() / "runs" / name).string() +
                 " --policy-only --tasks 0 --trials 1 --videos 0 --threads 1 --open-loop 1 --out " + out.string()),
              0);
    auto j = nlohmann::json::parse(std::ifstream(out / "report.json"));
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
  ASSERT_TRUE(fs::exists(work() / "runs" / "straight" / "config.yaml")) << "run TrainCli.KilledRunResumesToTheSameNumbers first";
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
  fails_with("--out " + fresh.string() + " --tasks 0 --base " + expert_dir.string(), "dagger_same_seed",
             "has the name this run would write (the same --seed)");
  // Nothing to keep (the tiny policy alone succeeds nowhere, failures not kept): an error, no directory.
  fails_with("--out " + fresh.string() + " --episodes 1 --tasks 0 --expert-share 0", "dagger_none", "no episode to keep");
  EXPECT_FALSE(fs::exists(fresh));
  EXPECT_FALSE(fs::exists(fresh.string() + ".partial"));
}
