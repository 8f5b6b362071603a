// `rynn data inspect` / `rynn data convert` on good and bad datasets, through the real executable (RYNN_BIN).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "tests/data/cli_util.h"
#include "tests/data/fixture_formulas.h"

namespace rynn::data {
namespace {

using namespace rynn::data::fixture;
using test::run_cmd;
using nlohmann::json;
namespace fs = std::filesystem;

json inspect(const std::string& path, const test::ScratchDir& dir) {
  auto r = run_cmd(test::rynn_bin() + " data inspect '" + path + "'", dir);
  EXPECT_EQ(r.rc, 0) << r.err;
  return json::parse(r.out);
}

// A failure: exit 1, nothing on stdout, one stderr line "error: ..." with every needle.
void expect_cli_error(const std::string& args, const std::vector<std::string>& needles, const test::ScratchDir& dir) {
  auto r = run_cmd(test::rynn_bin() + " " + args, dir);
  EXPECT_EQ(r.rc, 1) << args << "\n" << r.err;
  EXPECT_EQ(r.out, "") << args;
  EXPECT_EQ(r.err.rfind("error: ", 0), 0u) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  for (const auto& n : needles) EXPECT_NE(r.err.find(n), std::string::npos) << r.err << "\nmissing: " << n;
}

TEST(DataCli, InspectLiberoFileMatchesTheFormulas) {
  test::ScratchDir dir("cli1");
  json j = inspect(test::fixture("libero/put_the_bowl_on_the_plate_demo.hdf5"), dir);
  EXPECT_EQ(j["format"], "libero");
  EXPECT_EQ(j["episodes"], 4);
  EXPECT_EQ(j["frames"], 6 + 8 + 11 + 16);
  EXPECT_EQ(j["action_dim"], 7);
  EXPECT_EQ(j["state_dim"], 8);
  EXPECT_EQ(j["instructions"], json::array({kLiberoInstruction}));
  EXPECT_EQ(j["cameras"], json::array({"agentview_rgb", "eye_in_hand_rgb"}));
  for (int k = 0; k < 7; ++k) {
    double sum = 0, mn = 1e9, mx = -1e9;
    for (int d : {0, 2, 5, 10})
      for (int t = 0; t < libero_length(d); ++t) {
        const double a = float(libero_action(d, t, k));
        sum += a;
        mn = std::min(mn, a);
        mx = std::max(mx, a);
      }
    EXPECT_NEAR(j["action_mean"][k].get<double>(), sum / 41, 1e-12);
    EXPECT_EQ(j["action_min"][k].get<double>(), mn);
    EXPECT_EQ(j["action_max"][k].get<double>(), mx);
  }
  json nn = inspect(test::fixture("libero/no_noops"), dir);
  EXPECT_EQ(nn["instructions"], json::array({"turn on the stove and put the moka pot on it"}));
  EXPECT_EQ(nn["frames"], 7 + 9);
}

TEST(DataCli, InspectLerobotV30) {
  test::ScratchDir dir("cli2");
  json j = inspect(test::fixture("lerobot_v30"), dir);
  EXPECT_EQ(j["format"], "lerobot");
  EXPECT_EQ(j["episodes"], 3);
  EXPECT_EQ(j["frames"], 16);
  EXPECT_EQ(j["state_dim"], 6);
  EXPECT_EQ(j["cameras"], json::array({"observation.images.front", "observation.images.wrist"}));
  for (int k = 0; k < 6; ++k) {
    double sum = 0;
    for (int g = 0; g < 16; ++g) sum += lr_action(g, k);
    EXPECT_NEAR(j["action_mean"][k].get<double>(), sum / 16, 1e-12);
  }
}

TEST(DataCli, BadInputsGiveOneErrorLineAndExitOne) {
  test::ScratchDir dir("cli3");
  const std::string b = test::fixture("libero/bad/");
  expect_cli_error("data inspect " + b + "truncated.hdf5", {"truncated.hdf5"}, dir);
  expect_cli_error("data inspect " + b + "missing_dataset.hdf5", {"missing_dataset.hdf5", "gripper_states"}, dir);
  expect_cli_error("data inspect " + b + "wrong_shape.hdf5", {"wrong_shape.hdf5", "actions", "shape"}, dir);
  expect_cli_error("data inspect " + b + "wrong_dtype.hdf5", {"wrong_dtype.hdf5", "actions", "dtype"}, dir);
  expect_cli_error("data inspect " + b + "nan_actions.hdf5", {"nan_actions.hdf5", "actions", "non-finite"}, dir);
  expect_cli_error("data inspect " + dir.path.string() + "/absent", {"absent"}, dir);

  // LeRobot: info.json lying about frames, a missing video, a truncated parquet file.
  const std::string lie = dir / "lie";
  fs::copy(test::fixture("lerobot_v21"), lie, fs::copy_options::recursive);
  auto info = json::parse(std::ifstream(lie + "/meta/info.json"));
  info["total_frames"] = 30;
  std::ofstream(lie + "/meta/info.json") << info.dump();
  expect_cli_error("data inspect " + lie, {"meta/info.json", "total_frames"}, dir);

  const std::string nov = dir / "novideo";
  fs::copy(test::fixture("lerobot_v21"), nov, fs::copy_options::recursive);
  fs::remove(nov + "/videos/chunk-000/observation.images.laptop/episode_000000.mp4");
  expect_cli_error("data inspect " + nov, {"observation.images.laptop/episode_000000.mp4", "missing video"}, dir);
  expect_cli_error("data convert " + nov + " " + (dir / "out_nov") + " --to lerobot", {"episode_000000.mp4", "missing video"}, dir);
  EXPECT_FALSE(fs::exists(dir / "out_nov"));

  const std::string cut = dir / "cut";
  fs::copy(test::fixture("lerobot_v21"), cut, fs::copy_options::recursive);
  auto bytes = test::read_file(cut + "/data/chunk-000/episode_000001.parquet");
  bytes.resize(bytes.size() / 2);
  test::write_file(cut + "/data/chunk-000/episode_000001.parquet", bytes);
  expect_cli_error("data inspect " + cut, {"episode_000001.parquet"}, dir);

  // Failed conversions leave nothing behind: no DST, no temporary.
  expect_cli_error("data convert " + b + "nan_actions.hdf5 " + (dir / "o1") + " --to lerobot", {"nan_actions.hdf5"}, dir);
  expect_cli_error("data convert " + test::fixture("lerobot_v21") + " " + (dir / "o2") + " --to libero", {"LIBERO needs the 8-D state"}, dir);
  for (auto& p : fs::directory_iterator(dir.path)) {
    const std::string name = p.path().filename().string();
    EXPECT_TRUE(name == "lie" || name == "novideo" || name == "cut") << "left behind: " << name;
  }
}

TEST(DataCli, ConvertLiberoToLerobotAndBack) {
  test::ScratchDir dir("cli4");
  const std::string src = test::fixture("libero/put_the_bowl_on_the_plate_demo.hdf5");
  auto r = run_cmd(test::rynn_bin() + " data convert " + src + " " + (dir / "lr") + " --to lerobot --fps 20", dir);
  ASSERT_EQ(r.rc, 0) << r.err;
  EXPECT_EQ(json::parse(r.out)["frames"], 41);
  r = run_cmd(test::rynn_bin() + " data convert " + (dir / "lr") + " " + (dir / "back.hdf5") + " --to libero", dir);
  ASSERT_EQ(r.rc, 0) << r.err;
  json a = inspect(src, dir), l = inspect(dir / "lr", dir), c = inspect(dir / "back.hdf5", dir);
  EXPECT_EQ(l["format"], "lerobot");
  EXPECT_EQ(l["fps"], 20.0);
  for (const char* key : {"episodes", "frames", "action_mean", "action_min", "action_max", "instructions", "state_dim"}) {
    EXPECT_EQ(a[key], l[key]) << key;
    EXPECT_EQ(a[key], c[key]) << key;
  }
  // Existing destination: refused, untouched.
  const auto before = test::read_file(dir / "back.hdf5");
  expect_cli_error("data convert " + src + " " + (dir / "back.hdf5") + " --to libero", {"back.hdf5", "already exists"}, dir);
  EXPECT_EQ(test::read_file(dir / "back.hdf5"), before);
  expect_cli_error("data convert " + src + " " + (dir / "x") + " --to csv", {"--to"}, dir);
}

}  // namespace
}  // namespace rynn::data
