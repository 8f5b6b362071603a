// rynn writes; independent readers read back: h5py (LIBERO) and DuckDB + ffprobe (LeRobot v2.1).
// The tools are test oracles only: each test is skipped when /usr/bin/python3 with h5py, or node with
// tests/reference/node_modules/@duckdb/node-api, is not installed (the suite passes without them).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "data/lerobot.h"
#include "data/libero.h"
#include "tests/data/cli_util.h"

namespace rynn::data {
namespace {

using nlohmann::json;
namespace fs = std::filesystem;
const std::string kRef = std::string(RYNN_SOURCE_DIR) + "/tests/reference/";

std::vector<Episode> sample_episodes() {
  std::vector<Episode> eps(2);
  for (int e = 0; e < 2; ++e) {
    Episode& ep = eps[e];
    ep.instruction = "pick up the red block";
    ep.length = 5 + e;
    ep.height = ep.width = 32;
    for (int64_t t = 0; t < ep.length; ++t) {
      for (int k = 0; k < 8; ++k) ep.state.push_back(float(std::cos(0.3 * double(t * 8 + k + e))));
      for (int k = 0; k < 7; ++k) ep.actions.push_back(float(t) / 7.0f - float(k) * 0.1f + float(e));
      for (int p = 0; p < 32 * 32 * 3; ++p) {
        ep.front.push_back(uint8_t((p / 3 + t * 9 + e) % 251));
        ep.wrist.push_back(uint8_t((p * 7 + t) % 253));
      }
      for (int k = 0; k < 7; ++k) ep.joint_states.push_back(float(k) - float(t) * 0.5f);
    }
  }
  return eps;
}

TEST(RoundTripTools, H5pyReadsWhatRynnWrote) {
  test::ScratchDir dir("rt_h5");
  if (test::run_cmd("/usr/bin/python3 -c 'import h5py'", dir).rc != 0) GTEST_SKIP() << "/usr/bin/python3 with h5py not installed";
  auto eps = sample_episodes();
  write_libero(dir / "t_demo.hdf5", eps, {"Env", "problem", "t.bddl"});
  auto r = test::run_cmd("/usr/bin/python3 " + kRef + "data_verify_libero.py " + (dir / "t_demo.hdf5"), dir);
  ASSERT_EQ(r.rc, 0) << r.err;
  json j = json::parse(r.out);
  EXPECT_EQ(j["problem_info"]["language_instruction"], "pick up the red block");
  EXPECT_EQ(j["attrs"]["num_demos"], 2);
  EXPECT_EQ(j["attrs"]["total"], 11);
  EXPECT_EQ(j["attrs"]["env_name"], "Env");
  for (int e = 0; e < 2; ++e) {
    const json& d = j["demos"]["demo_" + std::to_string(e)];
    const Episode& ep = eps[e];
    const int64_t T = ep.length;
    EXPECT_EQ(d["num_samples"], T);
    EXPECT_EQ(d["actions"]["dtype"], "float64");
    EXPECT_EQ(d["actions"]["shape"], json::array({T, 7}));
    for (int64_t i = 0; i < T * 7; ++i) ASSERT_EQ(d["actions"]["values"][i].get<double>(), double(ep.actions[i]));
    for (int64_t t = 0; t < T; ++t) {
      for (int k = 0; k < 3; ++k) {
        ASSERT_EQ(d["obs/ee_pos"]["values"][t * 3 + k].get<double>(), double(ep.state[t * 8 + k]));
        ASSERT_EQ(d["obs/ee_ori"]["values"][t * 3 + k].get<double>(), double(ep.state[t * 8 + 3 + k]));
      }
      for (int k = 0; k < 2; ++k) ASSERT_EQ(d["obs/gripper_states"]["values"][t * 2 + k].get<double>(), double(ep.state[t * 8 + 6 + k]));
      EXPECT_EQ(d["dones"]["values"][t].get<double>(), t == T - 1 ? 1.0 : 0.0);
      // robot_states: gripper(2) + ee_pos(3) + quaternion(4) of unit norm
      double qn = 0;
      for (int k = 5; k < 9; ++k) qn += std::pow(d["robot_states"]["values"][t * 9 + k].get<double>(), 2);
      EXPECT_NEAR(qn, 1.0, 1e-9);
    }
    EXPECT_EQ(d["obs/agentview_rgb"]["dtype"], "uint8");
    EXPECT_EQ(d["obs/agentview_rgb"]["shape"], json::array({T, 32, 32, 3}));
    std::vector<int> up = d["obs/agentview_rgb"]["upright"].get<std::vector<int>>(), wr = d["obs/eye_in_hand_rgb"]["upright"].get<std::vector<int>>();
    EXPECT_EQ(std::vector<int>(ep.front.begin(), ep.front.end()), up);
    EXPECT_EQ(std::vector<int>(ep.wrist.begin(), ep.wrist.end()), wr);
  }
}

TEST(RoundTripTools, DuckdbAndFfprobeReadWhatRynnWrote) {
  test::ScratchDir dir("rt_duck");
  if (!fs::exists(kRef + "node_modules/@duckdb/node-api") || test::run_cmd("node --version", dir).rc != 0 ||
      test::run_cmd("ffprobe -version", dir).rc != 0)
    GTEST_SKIP() << "node + tests/reference/node_modules/@duckdb/node-api + ffprobe not installed";
  auto eps = sample_episodes();
  write_lerobot(dir / "ds", eps, 15, "panda");
  auto r = test::run_cmd("node " + kRef + "data_verify_lerobot.mjs " + (dir / "ds"), dir);
  ASSERT_EQ(r.rc, 0) << r.err;
  json j = json::parse(r.out);
  ASSERT_EQ(j["episodes"].size(), 2u);
  int64_t index = 0;
  for (int e = 0; e < 2; ++e) {
    const json& rows = j["episodes"][e]["rows"];
    const Episode& ep = eps[e];
    ASSERT_EQ(int64_t(rows.size()), ep.length);
    for (int64_t t = 0; t < ep.length; ++t, ++index) {
      const json& row = rows[t];
      for (int k = 0; k < 8; ++k) ASSERT_EQ(row["state"][k].get<double>(), double(ep.state[t * 8 + k]));
      for (int k = 0; k < 7; ++k) ASSERT_EQ(row["action"][k].get<double>(), double(ep.actions[t * 7 + k]));
      EXPECT_EQ(row["frame_index"], t);
      EXPECT_EQ(row["episode_index"], e);
      EXPECT_EQ(row["index"], index);
      EXPECT_EQ(row["task_index"], 0);
      EXPECT_EQ(row["timestamp"].get<double>(), double(float(double(t) / 15)));
    }
    for (const char* key : {"observation.images.front", "observation.images.wrist"}) {
      const json& v = j["episodes"][e]["videos"][key];
      EXPECT_EQ(v["frames"], ep.length) << key;
      EXPECT_EQ(v["width"], 32);
      EXPECT_TRUE(v["codec"] == "h264" || v["codec"] == "mpeg4") << v.dump();
    }
  }
}

}  // namespace
}  // namespace rynn::data
