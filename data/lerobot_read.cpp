// Reading LeRobot v2.1 and v3.0 datasets (layout in lerobot.h).
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "core/check.h"
#include "data/lerobot.h"
#include "data/parquet/reader.h"
#include "data/video.h"

namespace rynn::data {

namespace fs = std::filesystem;
using nlohmann::json;

std::string format_path(const std::string& pattern, const std::map<std::string, int64_t>& ints,
                        const std::map<std::string, std::string>& strs, const std::string& where) {
  std::string out;
  for (size_t i = 0; i < pattern.size();) {
    if (pattern[i] != '{') {
      out += pattern[i++];
      continue;
    }
    size_t close = pattern.find('}', i);
    if (close == std::string::npos) throw_error(where, ": unbalanced '{' in \"", pattern, "\"");
    std::string spec = pattern.substr(i + 1, close - i - 1), name = spec, fmt;
    if (size_t c = spec.find(':'); c != std::string::npos) {
      name = spec.substr(0, c);
      fmt = spec.substr(c + 1);
    }
    if (auto it = ints.find(name); it != ints.end()) {
      int width = 0;
      if (!fmt.empty()) {
        if (fmt.size() < 2 || fmt[0] != '0' || fmt.back() != 'd') throw_error(where, ": unsupported format {", spec, "}");
        width = std::atoi(fmt.substr(1, fmt.size() - 2).c_str());
      }
      std::string v = std::to_string(it->second);
      if (int(v.size()) < width) v.insert(0, size_t(width) - v.size(), '0');
      out += v;
    } else if (auto is = strs.find(name); is != strs.end()) {
      out += is->second;
    } else {
      throw_error(where, ": unknown key {", name, "} in \"", pattern, "\"");
    }
    i = close + 1;
  }
  return out;
}

namespace {

json read_json(const fs::path& p) {
  std::ifstream f(p);
  if (!f) throw_error(p.string(), ": missing file");
  std::stringstream ss;
  ss << f.rdbuf();
  json j = json::parse(ss.str(), nullptr, false);
  if (j.is_discarded()) throw_error(p.string(), ": not valid JSON");
  return j;
}

std::vector<json> read_jsonl(const fs::path& p) {
  std::ifstream f(p);
  if (!f) throw_error(p.string(), ": missing file");
  std::vector<json> rows;
  std::string line;
  int n = 0;
  while (std::getline(f, line)) {
    ++n;
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    json j = json::parse(line, nullptr, false);
    if (j.is_discarded() || !j.is_object()) throw_error(p.string(), ": line ", n, ": not a JSON object");
    rows.push_back(std::move(j));
  }
  return rows;
}

int64_t get_int(const json& j, const char* key, const std::string& where) {
  if (!j.contains(key) || !j[key].is_number_integer()) throw_error(where, ": ", key, ": missing or not an integer");
  return j[key].get<int64_t>();
}

}  // namespace

LerobotDataset::LerobotDataset(const std::string& dir) : dir_(dir) {
  const fs::path info_path = fs::path(dir) / "meta/info.json";
  const std::string w = info_path.string();
  if (!fs::is_directory(dir)) throw_error(dir, ": not a directory");
  json info = read_json(info_path);
  if (!info.is_object() || !info.contains("codebase_version") || !info["codebase_version"].is_string())
    throw_error(w, ": codebase_version: missing");
  version_ = info["codebase_version"].get<std::string>();
  if (!info.contains("fps") || !info["fps"].is_number() || !(info["fps"].get<double>() > 0)) throw_error(w, ": fps: missing or not > 0");
  fps_ = info["fps"].get<double>();
  robot_type_ = info.value("robot_type", json("")).is_string() ? info.value("robot_type", std::string()) : std::string();
  total_frames_ = get_int(info, "total_frames", w);
  if (info.contains("chunks_size")) chunks_size_ = get_int(info, "chunks_size", w);
  if (chunks_size_ <= 0) throw_error(w, ": chunks_size: must be > 0");
  if (!info.contains("data_path") || !info["data_path"].is_string()) throw_error(w, ": data_path: missing");
  data_path_ = info["data_path"].get<std::string>();
  if (info.contains("video_path") && info["video_path"].is_string()) video_path_ = info["video_path"].get<std::string>();
  if (!info.contains("features") || !info["features"].is_object()) throw_error(w, ": features: missing");
  const json& feats = info["features"];
  auto dim_of = [&](const char* key) {
    if (!feats.contains(key)) throw_error(w, ": features.", key, ": missing");
    const json& f = feats[key];
    if (!f.contains("shape") || !f["shape"].is_array() || f["shape"].size() != 1 || !f["shape"][0].is_number_integer())
      throw_error(w, ": features.", key, ".shape: expected [D]");
    return f["shape"][0].get<int>();
  };
  state_dim_ = dim_of("observation.state");
  action_dim_ = dim_of("action");
  for (auto it = feats.begin(); it != feats.end(); ++it) {
    if (!it->is_object() || it->value("dtype", std::string()) != "video") continue;
    const json& sh = (*it)["shape"];
    if (!sh.is_array() || sh.size() != 3 || !sh[0].is_number_integer() || !sh[1].is_number_integer() || sh[2] != 3)
      throw_error(w, ": features.", it.key(), ".shape: expected [H, W, 3]");
    const int h = sh[0].get<int>(), wd = sh[1].get<int>();
    if (h <= 0 || wd <= 0 || h > 8192 || wd > 8192) throw_error(w, ": features.", it.key(), ".shape: bad size");
    if (!cameras_.empty() && (h != height_ || wd != width_)) throw_error(w, ": features.", it.key(), ".shape: cameras differ in size");
    height_ = h;
    width_ = wd;
    cameras_.push_back(it.key());
  }
  if (cameras_.size() > 2) {
    // Keep the front camera (first non-wrist key) and the wrist camera.
    std::vector<std::string> keep;
    for (const auto& c : cameras_)
      if (c.find("wrist") == std::string::npos && keep.empty()) keep.push_back(c);
    for (const auto& c : cameras_)
      if (c.find("wrist") != std::string::npos) {
        keep.push_back(c);
        break;
      }
    cameras_ = keep;
  }
  if (!cameras_.empty() && video_path_.empty()) throw_error(w, ": video_path: missing although features has videos");

  if (version_ == "v2.0" || version_ == "v2.1") open_v21();
  else if (version_ == "v3.0") open_v30();
  else throw_error(w, ": codebase_version: ", version_, " not supported (v2.1, v3.0)");

  int64_t sum = 0;
  for (const auto& r : refs_) sum += r.length;
  if (sum != total_frames_) throw_error(w, ": total_frames: says ", total_frames_, " but the episodes hold ", sum, " frames");
  if (info.contains("total_episodes") && get_int(info, "total_episodes", w) != int64_t(refs_.size()))
    throw_error(w, ": total_episodes: says ", info["total_episodes"].dump(), " but the episode list has ", refs_.size());
}

void LerobotDataset::open_v21() {
  const fs::path meta = fs::path(dir_) / "meta";
  std::map<int64_t, std::string> tasks;
  if (fs::exists(meta / "tasks.jsonl"))
    for (const auto& t : read_jsonl(meta / "tasks.jsonl"))
      tasks[get_int(t, "task_index", (meta / "tasks.jsonl").string())] = t.value("task", std::string());
  const std::string ew = (meta / "episodes.jsonl").string();
  for (const auto& e : read_jsonl(meta / "episodes.jsonl")) {
    LerobotEpisodeRef r;
    r.index = get_int(e, "episode_index", ew);
    r.length = get_int(e, "length", ew);
    if (r.length <= 0) throw_error(ew, ": episode ", r.index, ": length: must be > 0");
    if (e.contains("tasks") && e["tasks"].is_array() && !e["tasks"].empty() && e["tasks"][0].is_string())
      r.task = e["tasks"][0].get<std::string>();
    else if (!tasks.empty()) r.task = tasks.begin()->second;
    refs_.push_back(std::move(r));
  }
  std::sort(refs_.begin(), refs_.end(), [](const auto& a, const auto& b) { return a.index < b.index; });
}

void LerobotDataset::open_v30() {
  const fs::path meta = fs::path(dir_) / "meta";
  // Tasks: meta/tasks.parquet with task_index and the task text ("task", or the pandas index column).
  std::map<int64_t, std::string> tasks;
  if (fs::exists(meta / "tasks.parquet")) {
    parquet::ParquetFile tf((meta / "tasks.parquet").string());
    auto idx = tf.read_ints("task_index");
    std::string col = tf.has_column("task") ? "task" : "__index_level_0__";
    auto text = tf.read_strings(col);
    if (text.size() != idx.size()) throw_error(tf.path(), ": ", col, ": ", text.size(), " rows, task_index has ", idx.size());
    for (size_t i = 0; i < idx.size(); ++i) tasks[idx[i]] = text[i];
  }
  std::vector<fs::path> files;
  if (fs::is_directory(meta / "episodes"))
    for (const auto& e : fs::recursive_directory_iterator(meta / "episodes"))
      if (e.is_regular_file() && e.path().extension() == ".parquet") files.push_back(e.path());
  std::sort(files.begin(), files.end());
  if (files.empty()) throw_error((meta / "episodes").string(), ": no episode metadata parquet files");
  for (const auto& p : files) {
    parquet::ParquetFile f(p.string());
    auto ep = f.read_ints("episode_index");
    auto len = f.read_ints("length");
    auto dchunk = f.read_ints("data/chunk_index");
    auto dfile = f.read_ints("data/file_index");
    auto from = f.read_ints("dataset_from_index");
    auto to = f.read_ints("dataset_to_index");
    parquet::Column tcol = f.read("tasks");
    const size_t n = ep.size();
    std::map<std::string, std::vector<int64_t>> vchunk, vfile;
    std::map<std::string, std::vector<double>> vfrom;
    for (const auto& cam : cameras_) {
      vchunk[cam] = f.read_ints("videos/" + cam + "/chunk_index");
      vfile[cam] = f.read_ints("videos/" + cam + "/file_index");
      vfrom[cam] = f.read_reals("videos/" + cam + "/from_timestamp");
    }
    for (size_t i = 0; i < n; ++i) {
      LerobotEpisodeRef r;
      r.index = ep[i];
      r.length = len[i];
      r.data_chunk = dchunk[i];
      r.data_file = dfile[i];
      r.from_index = from[i];
      r.to_index = to[i];
      if (r.length <= 0 || r.to_index - r.from_index != r.length)
        throw_error(p.string(), ": episode ", r.index, ": length ", r.length, " disagrees with dataset_from/to_index");
      if (tcol.is_list && tcol.offsets[i + 1] > tcol.offsets[i]) r.task = tcol.strs.at(size_t(tcol.offsets[i]));
      else if (!tcol.is_list && i < tcol.strs.size()) r.task = tcol.strs[i];
      for (const auto& cam : cameras_) {
        r.video_file[cam] = {vchunk[cam][i], vfile[cam][i]};
        r.video_from_s[cam] = vfrom[cam][i];
      }
      refs_.push_back(std::move(r));
    }
  }
  std::sort(refs_.begin(), refs_.end(), [](const auto& a, const auto& b) { return a.index < b.index; });
  (void)tasks;
}

std::string LerobotDataset::video_file(const LerobotEpisodeRef& r, const std::string& key, int64_t* first) const {
  const std::string where = dir_ + ": meta/info.json: video_path";
  std::string rel;
  *first = 0;
  if (version_ == "v3.0") {
    auto [chunk, file] = r.video_file.at(key);
    rel = format_path(video_path_, {{"chunk_index", chunk}, {"file_index", file}}, {{"video_key", key}}, where);
    *first = int64_t(std::llround(r.video_from_s.at(key) * fps_));
  } else {
    rel = format_path(video_path_, {{"episode_chunk", r.index / chunks_size_}, {"episode_index", r.index}},
                      {{"video_key", key}}, where);
  }
  return (fs::path(dir_) / rel).string();
}

std::vector<std::string> LerobotDataset::video_files(size_t i) const {
  std::vector<std::string> out;
  int64_t first;
  for (const auto& key : cameras_) out.push_back(video_file(refs_.at(i), key, &first));
  return out;
}

Episode LerobotDataset::episode(size_t i, bool with_video) const {
  if (i >= refs_.size()) throw_error(dir_, ": episode ", i, " of ", refs_.size());
  const LerobotEpisodeRef& r = refs_[i];
  const std::string where = dir_ + ": meta/info.json: data_path";
  Episode e;
  e.instruction = r.task;
  e.length = r.length;
  e.state_dim = state_dim_;
  e.action_dim = action_dim_;
  std::string data_file;
  if (version_ == "v3.0") {
    data_file = format_path(data_path_, {{"chunk_index", r.data_chunk}, {"file_index", r.data_file}}, {}, where);
  } else {
    data_file = format_path(data_path_, {{"episode_chunk", r.index / chunks_size_}, {"episode_index", r.index}}, {}, where);
  }
  const std::string data_abs = (fs::path(dir_) / data_file).string();
  if (!fs::is_regular_file(data_abs)) throw_error(data_abs, ": missing data file for episode ", r.index);
  parquet::ParquetFile pf(data_abs);
  int sd = state_dim_, ad = action_dim_;
  // Row group by row group; in v3.0 files (many episodes) only the groups whose `index` range overlaps
  // [from_index, to_index) are decoded, so memory stays at one row group whatever the file size.
  const bool by_index = version_ == "v3.0" && pf.has_column("index");
  const bool has_frame = pf.has_column("frame_index");
  for (int g = 0; g < pf.num_row_groups(); ++g) {
    if (by_index) {
      auto idx = pf.read_ints("index", g);
      bool overlap = false;
      for (int64_t v : idx) overlap |= (v >= r.from_index && v < r.to_index);
      if (!overlap) continue;
    }
    auto ep_col = pf.read_ints("episode_index", g);
    auto state = pf.read_float_rows("observation.state", &sd, g);
    auto action = pf.read_float_rows("action", &ad, g);
    if (sd != state_dim_) throw_error(data_abs, ": observation.state: ", sd, " values per row, info.json says ", state_dim_);
    if (ad != action_dim_) throw_error(data_abs, ": action: ", ad, " values per row, info.json says ", action_dim_);
    std::vector<int64_t> frame_idx = has_frame ? pf.read_ints("frame_index", g) : std::vector<int64_t>();
    for (size_t row = 0; row < ep_col.size(); ++row) {
      if (ep_col[row] != r.index) continue;
      if (!frame_idx.empty() && frame_idx[row] != int64_t(e.state.size() / sd))
        throw_error(data_abs, ": frame_index: row ", row, " is ", frame_idx[row], ", expected ", e.state.size() / sd);
      e.state.insert(e.state.end(), state.begin() + row * sd, state.begin() + (row + 1) * sd);
      e.actions.insert(e.actions.end(), action.begin() + row * ad, action.begin() + (row + 1) * ad);
    }
  }
  const int64_t rows = int64_t(e.actions.size() / std::max(ad, 1));
  if (rows != r.length)
    throw_error(data_abs, ": episode_index ", r.index, ": ", rows, " rows, meta/episodes says length ", r.length);
  if (with_video && !cameras_.empty()) {
    e.height = height_;
    e.width = width_;
    for (size_t c = 0; c < cameras_.size(); ++c) {
      const std::string& key = cameras_[c];
      int64_t first = 0;
      const std::string vabs = video_file(r, key, &first);
      int H = height_, W = width_;
      auto frames = read_video(vabs, first, version_ == "v3.0" ? r.length : -1, &H, &W);
      const int64_t got = int64_t(frames.size() / (size_t(H) * W * 3));
      if (got != r.length) throw_error(vabs, ": holds ", got, " frames, episode ", r.index, " has length ", r.length);
      const bool wrist = key.find("wrist") != std::string::npos || (c == 1 && cameras_[0].find("wrist") == std::string::npos);
      (wrist ? e.wrist : e.front) = std::move(frames);
    }
    if (e.wrist.empty()) e.wrist = e.front;  // one camera: both views are that camera
    if (e.front.empty()) e.front = e.wrist;
  }
  validate_episode(e, data_abs);
  return e;
}

}  // namespace rynn::data
