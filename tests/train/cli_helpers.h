// Helpers of the command-line tests that run the real `rynn` (RYNN_BIN) on configs/tiny.yaml: a scratch
// directory per test process, the overrides every run takes, and the shared 20-step `straight` run that the
// evaluation and run-feature tests read (trained once per process, on first use).
#pragma once

#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace rynn_test {

namespace fs = std::filesystem;

inline std::string bin() { return std::getenv("RYNN_BIN") ? std::getenv("RYNN_BIN") : "rynn"; }
inline std::string src() { return RYNN_SOURCE_DIR; }

// This process's scratch directory (runs, demos and the image tokenizer of configs/tiny.yaml go under it).
inline fs::path work() {
  static fs::path d = fs::temp_directory_path() / ("rynn_cli_" + std::to_string(::getpid()));
  fs::create_directories(d);
  return d;
}

// Overrides of every test run: outputs and data under work(), one thread, no progress bar.
inline std::string common() {
  return " out_dir=" + (work() / "runs").string() + " data.path=" + (work() / "data").string() + " train.threads=1 --quiet";
}

// The lines of a run's metrics.jsonl.
inline std::vector<nlohmann::json> metrics(const fs::path& run) {
  std::vector<nlohmann::json> v;
  std::ifstream in(run / "metrics.jsonl");
  for (std::string l; std::getline(in, l);)
    if (!l.empty()) v.push_back(nlohmann::json::parse(l));
  return v;
}

inline std::string slurp(const fs::path& p) {
  std::ifstream f(p);
  return std::string((std::istreambuf_iterator<char>(f)), {});
}

// Runs a shell command with its output discarded; its exit status.
inline int sh(const std::string& cmd) { return std::system((cmd + " > /dev/null 2>&1").c_str()); }

// The 20-step configs/tiny.yaml run `straight` (it also makes the shared demos and image tokenizer): trained on
// first use in this process, or the one TrainCli.KilledRunResumesToTheSameNumbers made. False if it failed.
inline bool straight_ready() {
  const fs::path run = work() / "runs" / "straight";
  if (metrics(run).size() == 20u && fs::exists(run / "checkpoints")) return true;
  if (fs::exists(run)) return false;  // a half-made run: do not train over it
  return sh(bin() + " train " + src() + "/configs/tiny.yaml" + common() + " name=straight") == 0 && metrics(run).size() == 20u;
}

}  // namespace rynn_test
