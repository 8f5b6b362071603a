// rynn sweep: grid expansion and run names, clear errors for bad sweep files, skip/failure bookkeeping with fake
// train/eval steps (no training), and the real CLI on configs/sweeps/tiny_smoke.yaml: 4 runs trained and evaluated
// into a temporary directory, a table with the override values and numeric metrics, and a second invocation that
// skips every run.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "core/check.h"
#include "train/sweep.h"
#include "train/sweep_schedule.h"
#include "train/trainer.h"

namespace fs = std::filesystem;
using namespace rynn::train;

static std::string src() { return RYNN_SOURCE_DIR; }
static std::string bin() { return std::getenv("RYNN_BIN") ? std::getenv("RYNN_BIN") : "rynn"; }
static fs::path work() {
  static fs::path d = fs::temp_directory_path() / ("rynn_sweep_" + std::to_string(::getpid()));
  fs::create_directories(d);
  return d;
}
static std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}
// What a run would make on first use, as first_use_missing names it, when nothing is on disk yet.
static std::vector<std::string> nothing_made(const RunConfig& c) { return {"data " + c.data.path, "vq " + vq_dir(c)}; }

// Writes a sweep file based on configs/tiny.yaml; `body` follows the base line.
static std::string sweep_file(const std::string& name, const std::string& body) {
  fs::path p = work() / (name + ".yaml");
  std::ofstream(p) << "base: " << src() << "/configs/tiny.yaml\n" << body;
  return p.string();
}
static std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const rynn::Error& e) {
    return e.what();
  }
  return "(no error)";
}
static std::vector<std::vector<std::string>> read_csv(const fs::path& p) {
  std::vector<std::vector<std::string>> rows;
  std::ifstream in(p);
  for (std::string line; std::getline(in, line);) {
    std::vector<std::string> cells;
    std::string cell;
    bool quoted = false;
    for (char c : line) {
      if (c == '"') quoted = !quoted;
      else if (c == ',' && !quoted) cells.push_back(cell), cell.clear();
      else cell += c;
    }
    cells.push_back(cell);
    rows.push_back(cells);
  }
  return rows;
}

TEST(Sweep, GridIsTheCartesianProductFirstKeyOutermost) {
  std::string f = sweep_file("g", "name: g\nout_dir: /tmp/x\ngrid:\n  sequence.chunk: [1, 3, 4]\n  sequence.wrist: [true, false]\n");
  SweepSpec s = load_sweep(f, {"train.steps=7"});
  ASSERT_EQ(s.runs.size(), 6u);
  EXPECT_EQ(s.keys, (std::vector<std::string>{"sequence.chunk", "sequence.wrist"}));
  EXPECT_EQ(s.dir, "/tmp/x/g");
  const char* names[] = {"g-chunk=1-wrist=true", "g-chunk=1-wrist=false", "g-chunk=3-wrist=true",
                         "g-chunk=3-wrist=false", "g-chunk=4-wrist=true", "g-chunk=4-wrist=false"};
  const int64_t chunks[] = {1, 1, 3, 3, 4, 4};
  for (int i = 0; i < 6; ++i) {
    EXPECT_EQ(s.runs[i].name, names[i]);
    EXPECT_EQ(s.runs[i].dir, "/tmp/x/g/" + std::string(names[i]));
    EXPECT_EQ(s.runs[i].cfg.sequence.chunk, chunks[i]);
    EXPECT_EQ(s.runs[i].cfg.sequence.wrist, i % 2 == 0);
    EXPECT_EQ(s.runs[i].cfg.train.steps, 7);            // command line, every run
    EXPECT_EQ(s.runs[i].cfg.model.d_model, 64);         // from the base
    EXPECT_EQ(s.runs[i].cfg.name, names[i]);            // the run's own name in its config.yaml
    EXPECT_EQ(s.runs[i].cfg.out_dir, "/tmp/x/g");
  }
  // name= and out_dir= on the command line are the sweep's.
  SweepSpec t = load_sweep(f, {"name=other", "out_dir=/tmp/y"});
  EXPECT_EQ(t.runs[0].dir, "/tmp/y/other/other-chunk=1-wrist=true");
  // Keys sharing a last part are named in full.
  std::string f2 = sweep_file("g2", "grid:\n  train.image_weight: [1]\n  model.image_weight: [0.5]\n");
  EXPECT_EQ(load_sweep(f2).runs[0].name, "g2-train.image_weight=1-model.image_weight=0.5");
}

TEST(Sweep, RunsListNamedEntriesNestedOverridesAndColumns) {
  std::string f = sweep_file("l", "name: l\noverrides: {eval.trials: 3}\nruns:\n"
                                  "  - {name: off, overrides: {train: {wm_ratio: 0.0}}}\n"
                                  "  - overrides: {train.wm_ratio: 0.5, sequence.state: false}\n"
                                  "  - {}\n"
                                  "  - {name: disc, overrides: {model.head: discrete}}\n");
  SweepSpec s = load_sweep(f);
  ASSERT_EQ(s.runs.size(), 4u);
  EXPECT_EQ(s.runs[0].name, "l-off");
  EXPECT_EQ(s.runs[1].name, "l-wm_ratio=0.5-state=false");
  EXPECT_EQ(s.runs[2].name, "l-base");
  EXPECT_EQ(s.keys, (std::vector<std::string>{"train.wm_ratio", "sequence.state", "model.head"}));
  EXPECT_DOUBLE_EQ(s.runs[0].cfg.train.wm_ratio, 0.0);
  EXPECT_DOUBLE_EQ(s.runs[1].cfg.train.wm_ratio, 0.5);
  EXPECT_FALSE(s.runs[1].cfg.sequence.state);
  EXPECT_TRUE(s.runs[0].cfg.sequence.state);
  for (auto& r : s.runs) EXPECT_EQ(r.cfg.eval.trials, 3);
  // The table shows each run's resolved values as written in a config, strings without YAML quotes.
  EXPECT_EQ(collect_row(s, s.runs[3]).values, (std::vector<std::string>{"0.5", "true", "discrete"}));
  EXPECT_EQ(collect_row(s, s.runs[1]).values, (std::vector<std::string>{"0.5", "false", "continuous"}));
}

TEST(Sweep, OnlyPicksRunsByEitherNameInFileOrder) {
  std::string f = sweep_file("only", "name: o\nruns:\n  - {name: a}\n  - {name: b, overrides: {sequence.chunk: 3}}\n"
                                     "  - {name: c, overrides: {sequence.chunk: 4}}\n");
  SweepSpec s = load_sweep(f);
  EXPECT_EQ(select_runs(s, "c,a"), (std::vector<size_t>{0, 2}));  // file order, not the order given
  EXPECT_EQ(select_runs(s, "o-b"), (std::vector<size_t>{1}));      // the whole run name
  EXPECT_EQ(select_runs(s, "b,"), (std::vector<size_t>{1}));
  std::string e = error_of([&] { select_runs(s, "a,d"); });
  EXPECT_NE(e.find(f), std::string::npos) << e;
  EXPECT_NE(e.find("no run named d (runs: o-a, o-b, o-c)"), std::string::npos) << e;
  EXPECT_NE(error_of([&] { select_runs(s, "a,o-a"); }).find("a is named twice"), std::string::npos);
  EXPECT_NE(error_of([&] { select_runs(s, ","); }).find("--only: no run named"), std::string::npos);
  // Only the chosen runs are scheduled; the first missing data set is made by the first chosen run.
  auto one = schedule_sweep(s, 1, first_use_missing, {1, 2});
  EXPECT_TRUE(one.waves.empty());
  EXPECT_EQ(one.per_rank[0], (std::vector<size_t>{1, 2}));
  auto two = schedule_sweep(s, 2, nothing_made, {1, 2});
  ASSERT_EQ(two.waves.size(), 1u);
  EXPECT_EQ(two.waves[0][0], (std::vector<size_t>{1}));
  EXPECT_TRUE(two.waves[0][1].empty());
  EXPECT_EQ(two.per_rank[0], (std::vector<size_t>{2}));
  EXPECT_TRUE(two.per_rank[1].empty());
}

TEST(Sweep, BadSweepFilesGiveOneClearError) {
  auto err = [&](const std::string& name, const std::string& body, std::vector<std::string> cli = {}) {
    std::string f = sweep_file(name, body);
    return error_of([&] { load_sweep(f, cli); });
  };
  std::string e = err("bad1", "grid:\n  sequence.chunkk: [1, 2]\n");
  EXPECT_NE(e.find("bad1.yaml:3: run bad1-chunkk=1: sequence.chunkk=1: unknown key sequence.chunkk"), std::string::npos) << e;
  e = err("bad12", "runs:\n  - {name: a}\n  - {name: b, overrides: {train.lr: fast}}\n");
  EXPECT_NE(e.find("bad12.yaml:4: run bad12-b: train.lr=fast: train.lr: expected a number, got 'fast'"), std::string::npos) << e;
  e = err("bad2", "grid: {}\n");
  EXPECT_NE(e.find("bad2.yaml:2: grid: is empty"), std::string::npos) << e;
  e = err("bad3", "grid:\n  sequence.chunk: []\n");
  EXPECT_NE(e.find("bad3.yaml:3: grid: sequence.chunk: empty list of values"), std::string::npos) << e;
  e = err("bad4", "gird:\n  sequence.chunk: [1]\n");
  EXPECT_NE(e.find("bad4.yaml:2: unknown key gird"), std::string::npos) << e;
  e = err("bad5", "grid:\n  sequence.chunk: 2\n");
  EXPECT_NE(e.find("bad5.yaml:3: grid: sequence.chunk: expected a list of values"), std::string::npos) << e;
  e = err("bad6", "grid:\n  sequence.chunk: [two]\n");
  EXPECT_NE(e.find("sequence.chunk: expected an integer"), std::string::npos) << e;
  e = err("bad7", "name: x\n");
  EXPECT_NE(e.find("bad7.yaml: no grid: or runs:"), std::string::npos) << e;
  e = err("bad8", "runs:\n  - {name: a}\n  - {name: a}\n");
  EXPECT_NE(e.find("two runs are named bad8-a"), std::string::npos) << e;
  e = err("bad9", "grid:\n  sequence.chunk: [1, 2]\n", {"sequence.chunk=3"});
  EXPECT_NE(e.find("sequence.chunk is set for every run"), std::string::npos) << e;
  e = err("bad10", "grid:\n  sequence.chunk: [1, 2]\nruns: []\n");
  EXPECT_NE(e.find("either grid: or runs:"), std::string::npos) << e;
  fs::path nobase = work() / "bad11.yaml";
  std::ofstream(nobase) << "base: missing.yaml\ngrid: {sequence.chunk: [1]}\n";
  e = error_of([&] { load_sweep(nobase.string()); });
  EXPECT_NE(e.find("bad11.yaml:1: base: cannot open"), std::string::npos) << e;
}

TEST(Sweep, ScheduleSpreadsRunsOverRanksAfterOneRunPerMissingDataSet) {
  std::string f = sweep_file("sched", "grid:\n  sequence.chunk: [1, 2, 3, 4, 5]\n");
  SweepSpec s = load_sweep(f);
  auto one = schedule_sweep(s, 1);
  EXPECT_TRUE(one.waves.empty());
  EXPECT_EQ(one.per_rank[0], (std::vector<size_t>{0, 1, 2, 3, 4}));
  // One missing data set: its first run makes it alone, the other rank waits; then the rest round-robin.
  auto two = schedule_sweep(s, 2, nothing_made);
  ASSERT_EQ(two.waves.size(), 1u);
  EXPECT_EQ(two.waves[0][0], (std::vector<size_t>{0}));
  EXPECT_TRUE(two.waves[0][1].empty());
  EXPECT_EQ(two.per_rank[0], (std::vector<size_t>{1, 3}));
  EXPECT_EQ(two.per_rank[1], (std::vector<size_t>{2, 4}));
  // Data set and tokenizer already made: nothing to make first, both ranks start at once.
  auto made = schedule_sweep(s, 2, [](const RunConfig&) { return std::vector<std::string>{}; });
  EXPECT_TRUE(made.waves.empty());
  EXPECT_EQ(made.per_rank[0], (std::vector<size_t>{0, 2, 4}));
  EXPECT_EQ(made.per_rank[1], (std::vector<size_t>{1, 3}));
  // The default asks the disk: a data set (here a LeRobot meta/info.json) and the tokenizer's vq.json.
  fs::path data = work() / "sched_data", vq = work() / "sched_vq";
  fs::remove_all(data);
  fs::remove_all(vq);
  for (auto& r : s.runs) r.cfg.data.path = data.string(), r.cfg.vq.dir = vq.string();
  EXPECT_EQ(first_use_missing(s.runs[0].cfg), (std::vector<std::string>{"data " + data.string(), "vq " + vq.string()}));
  EXPECT_EQ(schedule_sweep(s, 2).waves.at(0)[0], (std::vector<size_t>{0}));
  fs::create_directories(data / "meta");
  std::ofstream(data / "meta" / "info.json") << "{}";
  EXPECT_EQ(first_use_missing(s.runs[0].cfg), (std::vector<std::string>{"vq " + vq.string()})) << "no tokenizer yet";
  fs::create_directories(vq);
  std::ofstream(vq / "vq.json") << "{}";
  EXPECT_TRUE(first_use_missing(s.runs[0].cfg).empty());
  EXPECT_TRUE(schedule_sweep(s, 2).waves.empty());
}

// configs/sweeps/suites_t0.yaml: one run per suite, each on its own data set, sharing one tokenizer.
TEST(Sweep, RunsOnTheirOwnDataSetsMakeThemAtOnceAndShareAMissingTokenizerInTurn) {
  std::string f = sweep_file("suites", "name: su\noverrides: {vq.dir: shared_vq}\nruns:\n  - {name: a, overrides: {data.path: da}}\n"
                                       "  - {name: b, overrides: {data.path: db}}\n  - {name: c, overrides: {data.path: dc}}\n"
                                       "  - {name: a2, overrides: {data.path: da, sequence.chunk: 3}}\n");
  SweepSpec s = load_sweep(f);
  // Tokenizer trained, no data set made: a, b, c make theirs side by side (a2 waits for a's), then a2.
  auto only_data = [](const RunConfig& c) { return std::vector<std::string>{"data " + c.data.path}; };
  auto p = schedule_sweep(s, 2, only_data);
  ASSERT_EQ(p.waves.size(), 1u);
  EXPECT_EQ(p.waves[0][0], (std::vector<size_t>{0, 2}));
  EXPECT_EQ(p.waves[0][1], (std::vector<size_t>{1}));
  EXPECT_EQ(p.per_rank[0], (std::vector<size_t>{3}));
  EXPECT_TRUE(p.per_rank[1].empty());
  // Nothing made: the tokenizer they share is made by a alone, then b and c make their data sets at once, then
  // a2 (whose data set a made).
  p = schedule_sweep(s, 2, nothing_made);
  ASSERT_EQ(p.waves.size(), 2u);
  EXPECT_EQ(p.waves[0][0], (std::vector<size_t>{0}));
  EXPECT_TRUE(p.waves[0][1].empty());
  EXPECT_EQ(p.waves[1][0], (std::vector<size_t>{1}));
  EXPECT_EQ(p.waves[1][1], (std::vector<size_t>{2}));
  EXPECT_EQ(p.per_rank[0], (std::vector<size_t>{3}));
  // On three ranks a2 fills the second wave's idle rank.
  p = schedule_sweep(s, 3, nothing_made);
  ASSERT_EQ(p.waves.size(), 2u);
  EXPECT_EQ(p.waves[1][0], (std::vector<size_t>{1}));
  EXPECT_EQ(p.waves[1][1], (std::vector<size_t>{2}));
  EXPECT_EQ(p.waves[1][2], (std::vector<size_t>{3}));
  EXPECT_TRUE(p.per_rank[0].empty() && p.per_rank[1].empty() && p.per_rank[2].empty());
  // Every run is scheduled exactly once, at any world size.
  for (int world : {1, 2, 3, 5}) {
    auto q = schedule_sweep(s, world, nothing_made);
    std::vector<size_t> all;
    for (auto& w : q.waves)
      for (auto& r : w) all.insert(all.end(), r.begin(), r.end());
    for (auto& r : q.per_rank) all.insert(all.end(), r.begin(), r.end());
    std::sort(all.begin(), all.end());
    EXPECT_EQ(all, (std::vector<size_t>{0, 1, 2, 3})) << "world " << world;
  }
}

// Fake steps: "training" writes what a finished run leaves (config.yaml, a complete checkpoint, metrics.jsonl),
// "evaluation" a report.json; the run with chunk 2 fails to train.
TEST(Sweep, FailedRunsAreReportedFinishedRunsSkippedStaleDirsLeftAlone) {
  std::string f = sweep_file("fake", "name: fake\nout_dir: " + (work() / "fake_runs").string() +
                                         "\ngrid:\n  sequence.chunk: [1, 2, 3]\n");
  SweepSpec s = load_sweep(f);
  int trained = 0, evaluated = 0;
  SweepHooks h;
  h.train = [&](const SweepRun& r, bool resume) -> StepResult {
    EXPECT_FALSE(resume);
    ++trained;
    if (r.cfg.sequence.chunk == 2) throw rynn::Error("data.path: boom");
    fs::path ck = fs::path(r.dir) / "checkpoints" / "step_00000020";
    fs::create_directories(ck);
    std::ofstream(ck / "trainer.json") << "{}\n";
    std::ofstream(fs::path(r.dir) / "config.yaml") << to_yaml(r.cfg);
    std::ofstream(fs::path(r.dir) / "metrics.jsonl") << "{\"step\": 19, \"loss\": 9.0}\n{\"step\": 20, \"loss\": "
                                                      << 2.5 + r.cfg.sequence.chunk << "}\n";
    return {true, ""};
  };
  std::vector<std::vector<std::string>> table_before_last;  // table.csv as the last run starts its evaluation
  h.eval = [&](const SweepRun& r) -> StepResult {
    ++evaluated;
    if (r.cfg.sequence.chunk == 3 && fs::exists(fs::path(s.dir) / "table.csv")) table_before_last = read_csv(fs::path(s.dir) / "table.csv");
    nlohmann::json j{{"success_rate", 0.25 * r.cfg.sequence.chunk}, {"psnr", 20.0}, {"ssim", 0.5}, {"lpips_proxy", 0.1},
                     {"fvd_proxy", 3.0}, {"hz", {{"policy", 40.0}, {"total", 30.0}}}};
    std::ofstream(fs::path(r.dir) / "report.json") << j.dump();
    return {true, ""};
  };
  SweepOptions opt;
  opt.quiet = true;
  opt.tables = true;
  auto out = run_sweep(s, {0, 1, 2}, h, opt);
  // The tables were rewritten after each run, the failed one too: as the last run is evaluated, the table holds
  // the first two rows and the last one not yet.
  ASSERT_EQ(table_before_last.size(), 4u);
  EXPECT_EQ(table_before_last[1][2], "ok");
  EXPECT_EQ(table_before_last[2][2], "failed: train: data.path: boom");
  EXPECT_EQ(table_before_last[3][2], "not run");
  EXPECT_EQ(trained, 3);
  EXPECT_EQ(evaluated, 2);
  EXPECT_EQ(out[0].train, "trained");
  EXPECT_EQ(out[1].train, "failed");
  EXPECT_EQ(out[2].eval, "evaluated");
  auto rows = write_sweep_tables(s);
  EXPECT_EQ(rows[0].status, "ok");
  EXPECT_EQ(rows[1].status, "failed: train: data.path: boom");
  EXPECT_DOUBLE_EQ(rows[2].metrics.at("success_rate"), 0.75);
  EXPECT_DOUBLE_EQ(rows[2].metrics.at("hz"), 40.0);
  EXPECT_DOUBLE_EQ(rows[2].metrics.at("final_loss"), 5.5);  // the line of the last step, not the last logged
  EXPECT_EQ(rows[1].metrics.count("final_loss"), 0u);
  auto csv = read_csv(fs::path(s.dir) / "table.csv");
  ASSERT_EQ(csv.size(), 4u);
  EXPECT_EQ(csv[0][0], "run");
  EXPECT_EQ(csv[0][1], "sequence.chunk");
  EXPECT_EQ(csv[3][1], "3");
  EXPECT_EQ(csv[2][2], "failed: train: data.path: boom");

  // Again: only the failed run is tried; the finished ones are skipped without calling train or eval.
  trained = evaluated = 0;
  out = run_sweep(s, {0, 1, 2}, h, opt);
  EXPECT_EQ(trained, 1);
  EXPECT_EQ(evaluated, 0);
  EXPECT_EQ(out[0].train, "skipped");
  EXPECT_EQ(out[0].eval, "skipped");
  // More trials asked for: evaluated again, not trained again.
  SweepSpec more = load_sweep(f, {"eval.trials=9"});
  out = run_sweep(more, {0}, h, opt);
  EXPECT_EQ(out[0].train, "skipped");
  EXPECT_EQ(out[0].eval, "evaluated");
  // Another config in a run's directory: left alone, marked stale.
  SweepSpec other = load_sweep(f, {"train.lr=0.5"});
  trained = 0;
  out = run_sweep(other, {0}, h, opt);
  EXPECT_EQ(trained, 0);
  EXPECT_EQ(out[0].train, "stale");
  EXPECT_NE(collect_row(other, other.runs[0]).status.find("stale: "), std::string::npos);
  EXPECT_NE(collect_row(other, other.runs[0]).status.find("lr"), std::string::npos);
}

// The real thing: `rynn sweep configs/sweeps/tiny_smoke.yaml` (2x2: wrist x action mask), shortened.
TEST(SweepCli, TinySmokeTrainsEvaluatesTabulatesThenSkips) {
  const std::string args = " " + src() + "/configs/sweeps/tiny_smoke.yaml out_dir=" + (work() / "runs").string() +
                           " data.path=" + (work() / "data").string() +
                           " data.demos=2 vq.steps=30 train.steps=8 train.ckpt_every=8 train.threads=1 data.val_fraction=0.5 'eval.tasks=[0]'"
                           " eval.trials=1 eval.wm_episodes=2 eval.wm_steps=2 eval.videos=0";
  const fs::path dir = work() / "runs" / "tiny_smoke";
  const std::string out = (work() / "out.json").string(), err = (work() / "err.txt").string();
  int rc = std::system((bin() + " sweep" + args + " > " + out + " 2> " + err).c_str());
  ASSERT_EQ(rc, 0) << slurp(err);
  auto csv = read_csv(dir / "table.csv");
  ASSERT_EQ(csv.size(), 5u) << slurp(dir / "table.csv");
  const std::vector<std::string> head{"run", "sequence.wrist", "sequence.action_mask", "status", "success_rate", "psnr",
                                      "ssim", "lpips_proxy", "fvd_proxy", "hz", "final_loss", "train_s", "eval_s", "wall_s"};
  EXPECT_EQ(csv[0], head);
  const char* wrist[] = {"true", "true", "false", "false"};
  const char* mask[] = {"true", "false", "true", "false"};
  for (int i = 0; i < 4; ++i) {
    const auto& r = csv[i + 1];
    ASSERT_EQ(r.size(), head.size());
    EXPECT_EQ(r[0], "tiny_smoke-wrist=" + std::string(wrist[i]) + "-action_mask=" + mask[i]);
    EXPECT_EQ(r[1], wrist[i]);
    EXPECT_EQ(r[2], mask[i]);
    EXPECT_EQ(r[3], "ok");
    for (size_t c = 4; c < head.size(); ++c) {
      ASSERT_FALSE(r[c].empty()) << r[0] << " " << head[c];
      double v = std::stod(r[c]);
      EXPECT_TRUE(std::isfinite(v)) << head[c];
      if (head[c] == "success_rate") {
        EXPECT_TRUE(v >= 0 && v <= 1);
      }
      if (head[c] == "ssim") {
        EXPECT_TRUE(v > -1 && v <= 1);
      }
      if (head[c] == "hz" || head[c] == "final_loss" || head[c] == "train_s" || head[c] == "eval_s") {
        EXPECT_GT(v, 0);
      }
    }
    EXPECT_NEAR(std::stod(r[13]), std::stod(r[11]) + std::stod(r[12]), 1e-3 * std::stod(r[13]));
    // The row's numbers are the run's: final loss = its metrics.jsonl at step 8, success = its report.json.
    fs::path run = dir / r[0];
    auto rep = nlohmann::json::parse(slurp(run / "report.json"));
    EXPECT_NEAR(std::stod(r[4]), rep["success_rate"].get<double>(), 1e-6);
    EXPECT_NEAR(std::stod(r[5]), rep["psnr"].get<double>(), 1e-4 * std::abs(rep["psnr"].get<double>()));
    std::ifstream m(run / "metrics.jsonl");
    double last = NAN;
    for (std::string l; std::getline(m, l);)
      if (auto j = nlohmann::json::parse(l); j["step"] == 8) last = j["loss"];
    EXPECT_NEAR(std::stod(r[10]), last, 1e-5 * last);
    EXPECT_NE(slurp(run / "config.yaml").find("wrist: " + std::string(wrist[i])), std::string::npos);
  }
  auto j = nlohmann::json::parse(slurp(out));
  EXPECT_EQ(j["failed"], 0);
  EXPECT_TRUE(fs::exists(dir / "table.md"));
  EXPECT_NE(slurp(dir / "table.md").find("| tiny_smoke-wrist=false-action_mask=true | false | true | ok |"),
            std::string::npos) << slurp(dir / "table.md");

  // Second invocation: every run skipped (no training, no evaluation), same table.
  const std::string before = slurp(dir / "table.csv");
  auto t0 = std::chrono::steady_clock::now();
  rc = std::system((bin() + " sweep" + args + " > " + out + " 2> " + err).c_str());
  double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  ASSERT_EQ(rc, 0) << slurp(err);
  EXPECT_LT(secs, 10.0);
  std::string e = slurp(err);
  for (int i = 0; i < 4; ++i)
    EXPECT_NE(e.find("tiny_smoke-wrist=" + std::string(wrist[i]) + "-action_mask=" + mask[i] +
                     ": skipped (finished at step 8, evaluated)"), std::string::npos) << e;
  EXPECT_EQ(e.find("training"), std::string::npos) << e;
  EXPECT_EQ(slurp(dir / "table.csv"), before);
  j = nlohmann::json::parse(slurp(out));
  for (auto& r : j["runs"]) EXPECT_EQ(r["action"]["train"], "skipped");

  // --table-only writes the same tables from the run directories alone.
  fs::remove(dir / "table.csv");
  rc = std::system((bin() + " sweep" + args + " --table-only > " + out + " 2> " + err).c_str());
  ASSERT_EQ(rc, 0) << slurp(err);
  EXPECT_EQ(slurp(dir / "table.csv"), before);
  EXPECT_EQ(slurp(err).find("skipped"), std::string::npos) << slurp(err);

  // --dry-run reports the state without doing anything.
  rc = std::system((bin() + " sweep" + args + " --dry-run > " + out + " 2> " + err).c_str());
  ASSERT_EQ(rc, 0) << slurp(err);
  j = nlohmann::json::parse(slurp(out));
  ASSERT_EQ(j["runs"].size(), 4u);
  for (auto& r : j["runs"]) EXPECT_EQ(r["state"], "evaluated");
}

TEST(SweepCli, FailedRunDoesNotStopTheOthers) {
  // Run 1 has a data path with nothing in it and no generator: `rynn train` fails; run 2 is fine but --no-eval.
  fs::path empty = work() / "empty_data";
  fs::create_directories(empty);
  fs::path f = work() / "fail.yaml";
  std::ofstream(f) << "base: " << src() << "/configs/tiny.yaml\nname: fail\nruns:\n"
                   << "  - {name: broken, overrides: {data.path: " << empty.string() << ", data.generate_suite: \"\"}}\n"
                   << "  - {name: fine, overrides: {data.path: " << (work() / "data").string() << "}}\n";
  const std::string err = (work() / "fail_err.txt").string(), out = (work() / "fail_out.json").string();
  int rc = std::system((bin() + " sweep " + f.string() + " out_dir=" + (work() / "runs").string() +
                        " train.steps=2 train.ckpt_every=2 train.threads=1 --no-eval > " + out + " 2> " + err).c_str());
  EXPECT_NE(rc, 0);
  std::string e = slurp(err);
  EXPECT_NE(e.find("fail-broken: FAILED: train: error: "), std::string::npos) << e;
  EXPECT_NE(e.find("holds no LIBERO or LeRobot dataset"), std::string::npos) << e;
  EXPECT_NE(e.find("fail-fine: trained in"), std::string::npos) << e;
  auto csv = read_csv(work() / "runs" / "fail" / "table.csv");
  ASSERT_EQ(csv.size(), 3u);
  EXPECT_EQ(csv[1][0], "fail-broken");
  EXPECT_EQ(csv[1][3].rfind("failed: train: error: ", 0), 0u) << csv[1][3];
  EXPECT_EQ(csv[2][3], "trained");
  EXPECT_FALSE(csv[2][csv[0].size() - 4].empty());  // final_loss of the run that trained

  // --only: the exit status counts the chosen runs; the table keeps every run.
  const std::string common = " sweep " + f.string() + " out_dir=" + (work() / "runs").string() +
                             " train.steps=2 train.ckpt_every=2 train.threads=1 --no-eval";
  rc = std::system((bin() + common + " --only fine > " + out + " 2> " + err).c_str());
  EXPECT_EQ(rc, 0) << slurp(err);
  EXPECT_NE(slurp(err).find("sweep fail: 1 runs into"), std::string::npos) << slurp(err);
  EXPECT_EQ(slurp(err).find("fail-broken"), std::string::npos) << "broken was not chosen: " << slurp(err);
  EXPECT_EQ(read_csv(work() / "runs" / "fail" / "table.csv").size(), 3u);
  rc = std::system((bin() + common + " --only broken > " + out + " 2> " + err).c_str());
  EXPECT_NE(rc, 0);
  EXPECT_NE(slurp(err).find("1 of 1 runs did not finish"), std::string::npos) << slurp(err);
  rc = std::system((bin() + common + " --only nope > " + out + " 2> " + err).c_str());
  EXPECT_NE(rc, 0);
  EXPECT_NE(slurp(err).find("--only: no run named nope (runs: fail-broken, fail-fine)"), std::string::npos) << slurp(err);
}

// A sweep outlives a rebuild of its executable: the children are started from the running image
// (/proc/self/exe), not from the path, which after `make` names a new file or, as here, none.
TEST(SweepCli, ExecutableReplacedMidSweepStillStartsEveryRun) {
  ASSERT_TRUE(fs::exists(work() / "data")) << "run SweepCli.TinySmokeTrainsEvaluatesTabulatesThenSkips first";
  fs::path copy = work() / "rynn_copy";
  ASSERT_EQ(std::system(("cp \"$(command -v " + bin() + ")\" " + copy.string()).c_str()), 0);
  fs::path f = work() / "replaced.yaml";
  std::ofstream(f) << "base: " << src() << "/configs/tiny.yaml\nname: replaced\nruns:\n"
                   << "  - {name: a, overrides: {train.seed: 1}}\n  - {name: b, overrides: {train.seed: 2}}\n";
  fs::path runs = work() / "runs_replaced";
  fs::remove_all(runs);
  const std::string err = (work() / "replaced_err.txt").string();
  // Delete the copy as soon as the first run's log exists, i.e. before the second run is started.
  std::string cmd = "sh -c '" + copy.string() + " sweep " + f.string() + " out_dir=" + runs.string() + " data.path=" +
                    (work() / "data").string() + " train.steps=2 train.ckpt_every=2 train.threads=1 --no-eval > /dev/null 2> " +
                    err + " & pid=$!; while [ ! -e " + (runs / "replaced" / "replaced-a" / "train.log").string() +
                    " ]; do sleep 0.02; done; rm " + copy.string() + "; wait $pid'";
  int rc = std::system(cmd.c_str());
  EXPECT_FALSE(fs::exists(copy));
  EXPECT_EQ(rc, 0) << slurp(err);
  std::string e = slurp(err);
  EXPECT_NE(e.find("replaced-a: trained in"), std::string::npos) << e;
  EXPECT_NE(e.find("replaced-b: trained in"), std::string::npos) << e;
}
