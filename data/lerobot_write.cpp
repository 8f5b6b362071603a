// Writing LeRobot v2.1 datasets (layout in lerobot.h), atomically.
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "core/check.h"
#include "data/lerobot.h"
#include "data/parquet/writer.h"
#include "data/video.h"

namespace rynn::data {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

void write_text(const fs::path& p, const std::string& text) {
  std::ofstream f(p, std::ios::trunc);
  f << text;
  if (!f) throw_error(p.string(), ": write failed");
}

json feature(const char* dtype, std::vector<int> shape, json names) {
  return json{{"dtype", dtype}, {"shape", shape}, {"names", names}};
}

// min / max / mean / std / count per dimension of a (T, D) array, as episodes_stats.jsonl stores them.
json stats(const float* x, int64_t T, int D) {
  std::vector<double> mn(D, INFINITY), mx(D, -INFINITY), sum(D, 0), sq(D, 0);
  for (int64_t t = 0; t < T; ++t)
    for (int d = 0; d < D; ++d) {
      double v = x[t * D + d];
      mn[d] = std::min(mn[d], v);
      mx[d] = std::max(mx[d], v);
      sum[d] += v;
      sq[d] += v * v;
    }
  std::vector<double> mean(D), sd(D);
  for (int d = 0; d < D; ++d) {
    mean[d] = sum[d] / double(T);
    sd[d] = std::sqrt(std::max(0.0, sq[d] / double(T) - mean[d] * mean[d]));
  }
  return json{{"min", mn}, {"max", mx}, {"mean", mean}, {"std", sd}, {"count", {T}}};
}

std::vector<std::string> motor_names(const std::string& prefix, int n) {
  std::vector<std::string> v;
  for (int i = 0; i < n; ++i) v.push_back(prefix + std::to_string(i));
  return v;
}

}  // namespace

void write_lerobot(const std::string& dir, const std::vector<Episode>& eps, double fps, const std::string& robot_type) {
  if (eps.empty()) throw_error(dir, ": no episodes to write");
  if (!(fps > 0)) throw_error(dir, ": fps must be > 0");
  if (fs::exists(dir)) throw_error(dir, ": already exists (refusing to overwrite a dataset)");
  const Episode& e0 = eps[0];
  for (size_t i = 0; i < eps.size(); ++i) {
    validate_episode(eps[i], dir + ": episode " + std::to_string(i));
    if (eps[i].state_dim != e0.state_dim || eps[i].action_dim != e0.action_dim || eps[i].height != e0.height ||
        eps[i].width != e0.width || eps[i].front.empty() != e0.front.empty())
      throw_error(dir, ": episode ", i, ": state/action dims and image size must match episode 0");
  }
  const bool video = !e0.front.empty();
  const std::vector<std::pair<std::string, bool>> cams = {{"observation.images.front", false}, {"observation.images.wrist", true}};

  std::vector<std::string> tasks;
  auto task_index = [&](const std::string& t) {
    for (size_t i = 0; i < tasks.size(); ++i)
      if (tasks[i] == t) return int64_t(i);
    tasks.push_back(t);
    return int64_t(tasks.size() - 1);
  };

  const fs::path tmp = dir + ".tmp." + std::to_string(::getpid());
  try {
    fs::remove_all(tmp);
    fs::create_directories(tmp / "meta");
    const int64_t chunks_size = 1000;
    std::string codec = "none";
    std::string episodes_jsonl, stats_jsonl;
    int64_t index = 0;
    for (size_t i = 0; i < eps.size(); ++i) {
      const Episode& e = eps[i];
      const int64_t T = e.length, chunk = int64_t(i) / chunks_size, ti = task_index(e.instruction);
      char rel[128];
      std::snprintf(rel, sizeof rel, "data/chunk-%03lld/episode_%06zu.parquet", (long long)chunk, i);
      fs::create_directories((tmp / rel).parent_path());
      std::vector<parquet::WriteColumn> cols(7);
      cols[0] = {"observation.state", parquet::WriteColumn::kFloatList, {}, std::vector<double>(e.state.begin(), e.state.end()), {}, e.state_dim};
      cols[1] = {"action", parquet::WriteColumn::kFloatList, {}, std::vector<double>(e.actions.begin(), e.actions.end()), {}, e.action_dim};
      cols[2] = {"timestamp", parquet::WriteColumn::kFloat, {}, {}, {}, 0};
      cols[3] = {"frame_index", parquet::WriteColumn::kInt64, {}, {}, {}, 0};
      cols[4] = {"episode_index", parquet::WriteColumn::kInt64, {}, {}, {}, 0};
      cols[5] = {"index", parquet::WriteColumn::kInt64, {}, {}, {}, 0};
      cols[6] = {"task_index", parquet::WriteColumn::kInt64, {}, {}, {}, 0};
      std::vector<float> ts(T);
      for (int64_t t = 0; t < T; ++t) {
        ts[t] = float(double(t) / fps);
        cols[2].reals.push_back(ts[t]);
        cols[3].ints.push_back(t);
        cols[4].ints.push_back(int64_t(i));
        cols[5].ints.push_back(index + t);
        cols[6].ints.push_back(ti);
      }
      parquet::write_parquet((tmp / rel).string(), cols, T);
      if (video) {
        for (const auto& [key, wrist] : cams) {
          char vrel[256];
          std::snprintf(vrel, sizeof vrel, "videos/chunk-%03lld/%s/episode_%06zu.mp4", (long long)chunk, key.c_str(), i);
          fs::create_directories((tmp / vrel).parent_path());
          codec = write_video((tmp / vrel).string(), wrist ? e.wrist : e.front, T, e.height, e.width, fps);
        }
      }
      episodes_jsonl += json{{"episode_index", i}, {"tasks", {e.instruction}}, {"length", T}}.dump() + "\n";
      json st = {{"observation.state", stats(e.state.data(), T, e.state_dim)},
                 {"action", stats(e.actions.data(), T, e.action_dim)},
                 {"timestamp", stats(ts.data(), T, 1)}};
      stats_jsonl += json{{"episode_index", i}, {"stats", st}}.dump() + "\n";
      index += T;
    }
    std::string tasks_jsonl;
    for (size_t i = 0; i < tasks.size(); ++i) tasks_jsonl += json{{"task_index", i}, {"task", tasks[i]}}.dump() + "\n";

    json features = {
        {"observation.state", feature("float32", {e0.state_dim}, {{"motors", motor_names("state_", e0.state_dim)}})},
        {"action", feature("float32", {e0.action_dim}, {{"motors", motor_names("action_", e0.action_dim)}})},
        {"timestamp", feature("float32", {1}, nullptr)},
        {"frame_index", feature("int64", {1}, nullptr)},
        {"episode_index", feature("int64", {1}, nullptr)},
        {"index", feature("int64", {1}, nullptr)},
        {"task_index", feature("int64", {1}, nullptr)}};
    if (video)
      for (const auto& [key, wrist] : cams) {
        json f = feature("video", {e0.height, e0.width, 3}, {"height", "width", "channels"});
        f["info"] = {{"video.height", e0.height}, {"video.width", e0.width}, {"video.codec", codec},
                     {"video.pix_fmt", "yuv420p"}, {"video.is_depth_map", false}, {"video.fps", fps},
                     {"video.channels", 3}, {"has_audio", false}};
        features[key] = f;
      }
    const int64_t chunks = (int64_t(eps.size()) + chunks_size - 1) / chunks_size;
    json info = {{"codebase_version", "v2.1"},
                 {"robot_type", robot_type},
                 {"total_episodes", eps.size()},
                 {"total_frames", index},
                 {"total_tasks", tasks.size()},
                 {"total_videos", video ? eps.size() * cams.size() : 0},
                 {"total_chunks", chunks},
                 {"chunks_size", chunks_size},
                 {"fps", fps},
                 {"splits", {{"train", "0:" + std::to_string(eps.size())}}},
                 {"data_path", "data/chunk-{episode_chunk:03d}/episode_{episode_index:06d}.parquet"},
                 {"video_path", video ? json("videos/chunk-{episode_chunk:03d}/{video_key}/episode_{episode_index:06d}.mp4") : json(nullptr)},
                 {"features", features}};
    write_text(tmp / "meta/info.json", info.dump(4) + "\n");
    write_text(tmp / "meta/episodes.jsonl", episodes_jsonl);
    write_text(tmp / "meta/tasks.jsonl", tasks_jsonl);
    write_text(tmp / "meta/episodes_stats.jsonl", stats_jsonl);
    std::error_code ec;
    fs::rename(tmp, dir, ec);
    if (ec) throw_error(dir, ": cannot move the finished dataset into place: ", ec.message());
  } catch (const fs::filesystem_error& err) {
    std::error_code ec;
    fs::remove_all(tmp, ec);
    throw_error(dir, ": ", err.what());
  } catch (...) {
    std::error_code ec;
    fs::remove_all(tmp, ec);
    throw;
  }
}

}  // namespace rynn::data
