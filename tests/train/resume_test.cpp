// Kill a configs/tiny.yaml run with SIGKILL mid-way, resume it: every metrics.jsonl line equals, bit for bit,
// the line of an uninterrupted run (the kernels are address-independent, core/ops/row_math.h, so buffers that sit
// elsewhere after a restart give the same numbers). Also: bad configs fail before any work starts, and `rynn eval`
// on something that is not a run is one clear error. Runs the real `rynn` (RYNN_BIN).
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <thread>

#include "tests/train/cli_helpers.h"

using namespace rynn_test;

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
  EXPECT_NE(err.find(src() + "/configs/tiny.yaml: data.path: /nonexistent/x holds no LIBERO or LeRobot dataset"),
            std::string::npos) << err;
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
  ASSERT_TRUE(straight_ready());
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
  ASSERT_TRUE(straight_ready());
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

// rynn eval checks the closed loop's suite and task ids before it loads the datasets or runs the open-loop
// probe: an id past the suite (2^32 used to be cast to int and evaluate task 0), a negative one and an unknown
// suite each give one error and write no report.
TEST(EvalCli, BadTasksFailBeforeAnyWork) {
  fs::path run = work() / "runs" / "straight";
  ASSERT_TRUE(straight_ready());
  fs::path out = work() / "eval_bad_tasks";
  fs::remove_all(out);
  auto fails_with = [&](const std::string& flags, const std::string& want) {
    const std::string err = (work() / "bad_tasks_err.txt").string();
    const fs::path dump = work() / "bad_tasks_dump.jsonl";  // what the open-loop probe writes
    fs::remove(dump);
    int rc = std::system((bin() + " eval " + run.string() + " --trials 1 --videos 0 --threads 1 --open-loop 1 --open-loop-dump " +
                          dump.string() + " " + flags + " --out " + out.string() + " 2> " + err).c_str());
    EXPECT_EQ(WEXITSTATUS(rc), 1) << flags;
    std::ifstream in(err);
    const std::string e((std::istreambuf_iterator<char>(in)), {});
    EXPECT_NE(e.find(want), std::string::npos) << flags << ": " << e;
    EXPECT_FALSE(fs::exists(dump)) << flags << ": the open-loop probe ran first";
    EXPECT_FALSE(fs::exists(out / "report.json")) << flags;
  };
  fails_with("--tasks 4294967296", "rynn eval: --tasks: suite 'spatial' has tasks 0..9, got 4294967296");
  fails_with("--tasks 0,-1", "suite 'spatial' has tasks 0..9, got -1");
  fails_with("--suite nowhere --tasks 0", "unknown sim suite 'nowhere'");
}

// --ensemble m: ACT's temporal ensembling (the averaging itself: ChunkPolicy.TemporalEnsemblingWeightsOldestFirst,
// through the same sim::TemporalEnsemble). The closed loop then takes other actions than open-loop chunks, so the
// trial's nearest approach to its item differs; the report records m; bad values and --replan with it are errors.
TEST(EvalCli, TemporalEnsembling) {
  fs::path run = work() / "runs" / "straight";
  ASSERT_TRUE(straight_ready());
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
  for (const char* bad : {"--ensemble -0.5", "--ensemble 0.01 --replan 2"}) {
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
  ASSERT_TRUE(straight_ready());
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
  ASSERT_TRUE(straight_ready());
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
  ASSERT_TRUE(straight_ready());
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
