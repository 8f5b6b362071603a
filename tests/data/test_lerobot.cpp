// LeRobot v2.1 / v3.0 readers against DuckDB + ffmpeg fixtures (H.264 and AV1), the v2.1 writer, bad datasets.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "data/lerobot.h"
#include "data/parquet/reader.h"
#include "data/parquet/writer.h"
#include "tests/data/fixture_formulas.h"
#include "tests/data/test_util.h"

namespace rynn::data {
namespace {

using namespace rynn::data::fixture;
using test::expect_error;
namespace fs = std::filesystem;

struct FrameError {
  double mean = 0, max = 0;
};
FrameError frame_error(const std::vector<uint8_t>& got, int64_t T, int phase, int shift = 0) {
  FrameError e;
  const int S = kVideoHW;
  EXPECT_EQ(got.size(), size_t(T) * S * S * 3);
  if (got.size() != size_t(T) * S * S * 3) return {1e9, 1e9};
  size_t i = 0;
  for (int t = 0; t < T; ++t)
    for (int y = 0; y < S; ++y)
      for (int x = 0; x < S; ++x)
        for (int c = 0; c < 3; ++c, ++i) {
          const double d = std::abs(double(got[i]) - lr_pixel(t + shift, y, x, c, phase));
          e.mean += d;
          e.max = std::max(e.max, d);
        }
  e.mean /= double(got.size());
  return e;
}

void expect_numbers(const Episode& e, int64_t from, int64_t T) {
  ASSERT_EQ(e.length, T);
  ASSERT_EQ(e.state_dim, 6);
  ASSERT_EQ(e.action_dim, 6);
  int bad = 0;
  for (int64_t t = 0; t < T; ++t)
    for (int k = 0; k < 6; ++k) {
      bad += e.state[t * 6 + k] != lr_state(from + t, k);
      bad += e.actions[t * 6 + k] != lr_action(from + t, k);
    }
  EXPECT_EQ(bad, 0);
}

// Codec tolerance: yuv420p (chroma at half resolution) on a pattern whose channels differ in phase.
// Measured: mean 3.3-3.5 (ffmpeg fixtures), about 4.5 (OpenCV's H.264 writer); a frame off by one is ~25 away.
void expect_video_close(const std::vector<uint8_t>& frames, int64_t T, int phase, const char* what) {
  FrameError err = frame_error(frames, T, phase);
  EXPECT_LT(err.mean, 6) << what;
  EXPECT_LT(err.max, 64) << what;
  FrameError off = frame_error(frames, T, phase, 1);  // the same check would catch a one-frame shift
  EXPECT_GT(off.mean, 3 * err.mean) << what;
}

TEST(Lerobot, ReadsV21DatasetFromDuckdbAndFfmpeg) {
  LerobotDataset ds(test::fixture("lerobot_v21"));
  EXPECT_EQ(ds.version(), "v2.1");
  EXPECT_EQ(ds.fps(), 30);
  EXPECT_EQ(ds.robot_type(), "so100");
  ASSERT_EQ(ds.num_episodes(), 2u);
  EXPECT_EQ(ds.total_frames(), 21);
  EXPECT_EQ(ds.cameras(), (std::vector<std::string>{"observation.images.laptop", "observation.images.wrist"}));
  const int64_t lens[] = {12, 9}, from[] = {0, 12};
  const char* tasks[] = {"place the block inside the circle", "place the strawberries into the cup"};
  for (int e = 0; e < 2; ++e) {
    SCOPED_TRACE(e);
    Episode ep = ds.episode(e);
    EXPECT_EQ(ep.instruction, tasks[e]);
    expect_numbers(ep, from[e], lens[e]);
    ASSERT_EQ(ep.height, kVideoHW);
    expect_video_close(ep.front, lens[e], e, "h264 laptop");
    expect_video_close(ep.wrist, lens[e], e + 2, "av1 wrist");
  }
}

TEST(Lerobot, ReadsV30DatasetWithEpisodesSharingFiles) {
  LerobotDataset ds(test::fixture("lerobot_v30"));
  EXPECT_EQ(ds.version(), "v3.0");
  ASSERT_EQ(ds.num_episodes(), 3u);
  EXPECT_EQ(ds.total_frames(), 16);
  const int64_t lens[] = {5, 7, 4}, from[] = {0, 5, 12};
  const char* tasks[] = {"place the block inside the circle", "place the strawberries into the cup", "place the block inside the circle"};
  // Out of order on purpose: each episode is found by its own offsets.
  for (int e : {2, 0, 1}) {
    SCOPED_TRACE(e);
    Episode ep = ds.episode(e);
    EXPECT_EQ(ep.instruction, tasks[e]);
    EXPECT_EQ(ds.ref(e).from_index, from[e]);
    expect_numbers(ep, from[e], lens[e]);
    expect_video_close(ep.front, lens[e], e, "av1 front");
    expect_video_close(ep.wrist, lens[e], e + 2, "h264 wrist");
  }
  Episode no_video = ds.episode(1, false);
  EXPECT_TRUE(no_video.front.empty());
  expect_numbers(no_video, 5, 7);
}

TEST(Lerobot, V30EpisodesAcrossSeveralRowGroups) {
  // The DuckDB data file rewritten with 3-row groups: episodes straddle group boundaries.
  test::ScratchDir dir("lrv3rg");
  const std::string ds = dir / "v30";
  fs::copy(test::fixture("lerobot_v30"), ds, fs::copy_options::recursive);
  const std::string file = ds + "/data/chunk-000/file-000.parquet";
  std::vector<parquet::WriteColumn> cols;
  {
    parquet::ParquetFile src(file);
    int w = 0;
    cols.push_back({"observation.state", parquet::WriteColumn::kFloatList, {}, {}, {}, 6});
    for (float v : src.read_float_rows("observation.state", &w)) cols.back().reals.push_back(v);
    cols.push_back({"action", parquet::WriteColumn::kFloatList, {}, {}, {}, 6});
    w = 0;
    for (float v : src.read_float_rows("action", &w)) cols.back().reals.push_back(v);
    for (const char* c : {"frame_index", "episode_index", "index", "task_index"})
      cols.push_back({c, parquet::WriteColumn::kInt64, src.read_ints(c), {}, {}, 0});
  }
  parquet::write_parquet(file, cols, 16, 3);
  ASSERT_EQ(parquet::ParquetFile(file).num_row_groups(), 6);
  LerobotDataset d(ds);
  expect_numbers(d.episode(1, false), 5, 7);
  expect_numbers(d.episode(2, false), 12, 4);
  expect_numbers(d.episode(0, false), 0, 5);
}

std::vector<Episode> smooth_episodes() {
  std::vector<Episode> eps(2);
  for (int e = 0; e < 2; ++e) {
    Episode& ep = eps[e];
    ep.instruction = e ? "stack the cups" : "open the drawer";
    ep.length = 10 + e;
    ep.height = ep.width = kVideoHW;
    ep.state_dim = 8;
    ep.action_dim = 7;
    for (int64_t t = 0; t < ep.length; ++t) {
      for (int k = 0; k < 8; ++k) ep.state.push_back(float(t) * 0.1f - float(k) / 3.0f + float(e));
      for (int k = 0; k < 7; ++k) ep.actions.push_back(float(std::sin(double(t + k + e))));
      for (int y = 0; y < kVideoHW; ++y)
        for (int x = 0; x < kVideoHW; ++x)
          for (int c = 0; c < 3; ++c) {
            ep.front.push_back(uint8_t(lr_pixel(int(t), y, x, c, e)));
            ep.wrist.push_back(uint8_t(lr_pixel(int(t), y, x, c, e + 2)));
          }
    }
  }
  return eps;
}

TEST(Lerobot, WriteV21ThenReadBack) {
  test::ScratchDir dir("lrw");
  auto eps = smooth_episodes();
  const std::string out = dir / "ds";
  write_lerobot(out, eps, 20, "panda");
  LerobotDataset ds(out);
  ASSERT_EQ(ds.num_episodes(), 2u);
  EXPECT_EQ(ds.total_frames(), 21);
  EXPECT_EQ(ds.fps(), 20);
  for (int e = 0; e < 2; ++e) {
    Episode back = ds.episode(e);
    EXPECT_EQ(back.instruction, eps[e].instruction);
    EXPECT_EQ(back.state, eps[e].state);
    EXPECT_EQ(back.actions, eps[e].actions);
    expect_video_close(back.front, eps[e].length, e, "front");
    expect_video_close(back.wrist, eps[e].length, e + 2, "wrist");
  }
  std::ifstream info(out + "/meta/info.json");
  auto j = nlohmann::json::parse(info);
  EXPECT_EQ(j["total_frames"], 21);
  EXPECT_EQ(j["features"]["action"]["shape"][0], 7);
  const std::string codec = j["features"]["observation.images.front"]["info"]["video.codec"];
  EXPECT_TRUE(codec == "h264" || codec == "mpeg4") << codec;
  // The destination exists now: a second write is refused and changes nothing.
  expect_error([&] { write_lerobot(out, eps, 20, "panda"); }, {"ds", "already exists"});
  EXPECT_TRUE(fs::exists(out + "/meta/episodes.jsonl"));
  // Bad episode: nothing is created.
  eps[1].actions[3] = NAN;
  expect_error([&] { write_lerobot(dir / "ds2", eps, 20, "panda"); }, {"episode 1", "actions", "non-finite"});
  int entries = 0;
  for (auto it = fs::directory_iterator(dir.path); it != fs::directory_iterator(); ++it) ++entries;
  EXPECT_EQ(entries, 1);
}

// A copy of the v2.1 fixture to break.
std::string copy_v21(const test::ScratchDir& dir) {
  const std::string dst = dir / "v21";
  fs::copy(test::fixture("lerobot_v21"), dst, fs::copy_options::recursive);
  return dst;
}

TEST(Lerobot, InfoJsonLyingAboutFramesIsAnError) {
  test::ScratchDir dir("lrlie");
  const std::string ds = copy_v21(dir);
  auto j = nlohmann::json::parse(std::ifstream(ds + "/meta/info.json"));
  j["total_frames"] = 25;
  std::ofstream(ds + "/meta/info.json") << j.dump();
  expect_error([&] { LerobotDataset d(ds); }, {"meta/info.json", "total_frames", "25", "21"});
}

TEST(Lerobot, EpisodeLengthDisagreeingWithParquetIsAnError) {
  test::ScratchDir dir("lrlen");
  const std::string ds = copy_v21(dir);
  std::ofstream(ds + "/meta/episodes.jsonl") << R"({"episode_index": 0, "tasks": ["a"], "length": 13})" << "\n"
                                             << R"({"episode_index": 1, "tasks": ["b"], "length": 8})" << "\n";
  LerobotDataset d(ds);  // totals still add up to 21
  expect_error([&] { d.episode(0); }, {"episode_000000.parquet", "12 rows", "length 13"});
}

TEST(Lerobot, MissingVideoAndTruncatedParquetAreErrors) {
  test::ScratchDir dir("lrmiss");
  const std::string ds = copy_v21(dir);
  fs::remove(ds + "/videos/chunk-000/observation.images.wrist/episode_000001.mp4");
  const std::string pq = ds + "/data/chunk-000/episode_000000.parquet";
  auto bytes = test::read_file(pq);
  bytes.resize(bytes.size() - 40);
  test::write_file(pq, bytes);
  LerobotDataset d(ds);
  expect_error([&] { d.episode(1); }, {"observation.images.wrist/episode_000001.mp4", "missing video"});
  expect_error([&] { d.episode(0); }, {"episode_000000.parquet", "PAR1"});
  expect_error([&] { LerobotDataset x(dir / "nothing"); }, {"nothing", "not a directory"});
}

TEST(Lerobot, FormatPathFillsTemplates) {
  EXPECT_EQ(format_path("videos/chunk-{episode_chunk:03d}/{video_key}/episode_{episode_index:06d}.mp4",
                        {{"episode_chunk", 1}, {"episode_index", 1234}}, {{"video_key", "observation.images.top"}}, "w"),
            "videos/chunk-001/observation.images.top/episode_001234.mp4");
  expect_error([&] { format_path("{nope}", {}, {}, "info.json: data_path"); }, {"info.json: data_path", "unknown key {nope}"});
}

}  // namespace
}  // namespace rynn::data
