// Every config and sweep shipped under configs/ loads and resolves (base: chains, key names, types, ranges), so a
// renamed key or a broken base: is caught here rather than by a user an hour into a job.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "core/check.h"
#include "train/run_config.h"
#include "train/sweep.h"

namespace fs = std::filesystem;
using namespace rynn::train;

TEST(ShippedConfigs, EveryRunConfigAndSweepLoads) {
  fs::path root = fs::path(RYNN_SOURCE_DIR) / "configs";
  int configs = 0, sweeps = 0;
  for (const auto& e : fs::recursive_directory_iterator(root)) {
    if (!e.is_regular_file() || e.path().extension() != ".yaml") continue;
    std::string p = e.path().string();
    bool is_sweep = e.path().parent_path().filename() == "sweeps";
    // configs/paper/ use `rynn model info`'s schema (docs/model.md: vocab, action_dim, ...); tests/nn/cli_test.cpp
    // loads each of them there.
    if (e.path().parent_path().filename() == "paper") continue;
    try {
      if (is_sweep) {
        SweepSpec s = load_sweep(p);
        EXPECT_GE(s.runs.size(), 2u) << p;
        ++sweeps;
      } else {
        RunConfig c = load_run_config(p);
        EXPECT_FALSE(c.name.empty()) << p;
        ++configs;
      }
    } catch (const std::exception& ex) {
      ADD_FAILURE() << p << ": " << ex.what();
    }
  }
  EXPECT_GE(configs, 11);  // tiny, quickstart, small/* (8 suites x heads + vq)
  EXPECT_GE(sweeps, 5);
}

TEST(ShippedConfigs, SmallDiscreteAndContinuousDifferOnlyInTheHead) {
  fs::path small = fs::path(RYNN_SOURCE_DIR) / "configs" / "small";
  for (const char* suite : {"spatial", "object", "goal", "long"}) {
    RunConfig c = load_run_config((small / (std::string(suite) + "_continuous.yaml")).string());
    RunConfig d = load_run_config((small / (std::string(suite) + "_discrete.yaml")).string());
    EXPECT_NE(c.name, d.name) << suite;  // two runs must not share a run directory
    EXPECT_EQ(c.data.path, d.data.path) << suite;
    EXPECT_EQ(c.sequence.chunk, d.sequence.chunk) << suite;
    EXPECT_EQ(c.data.image_size, 64) << suite;
  }
}
