#pragma once
// LeRobot datasets (REFERENCE.md section 3).
// v2.1 (read + write):  meta/info.json, meta/episodes.jsonl, meta/tasks.jsonl, meta/episodes_stats.jsonl,
//   data/chunk-{episode_chunk:03d}/episode_{episode_index:06d}.parquet  (one episode per file)
//   videos/chunk-{episode_chunk:03d}/{video_key}/episode_{episode_index:06d}.mp4
// v3.0 (read): meta/info.json, meta/tasks.parquet, meta/episodes/chunk-XXX/file-XXX.parquet,
//   data/chunk-XXX/file-XXX.parquet and videos/{video_key}/chunk-XXX/file-XXX.mp4 (many episodes per file).
// Parquet columns: observation.state, action LIST<float>; timestamp float; frame_index, episode_index, index,
// task_index int64. Cameras: the "video" features; the one whose key contains "wrist" is Episode::wrist.
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "data/episode.h"

namespace rynn::data {

// Writes a v2.1 dataset into `dir`, which must not exist yet: everything goes to `dir`.tmp.<pid> first and is
// renamed into place when complete. Cameras "observation.images.front" / ".wrist"; video codec h264 when
// OpenCV's FFmpeg can encode it, else mpeg4 (recorded in info.json features.*.info["video.codec"]).
void write_lerobot(const std::string& dir, const std::vector<Episode>& eps, double fps, const std::string& robot_type);

// "{episode_chunk:03d}/x_{episode_index:06d}" with {"episode_chunk": 0, "episode_index": 7} -> "000/x_000007".
// String values replace "{name}". Throws rynn::Error naming `where` on an unknown key.
std::string format_path(const std::string& pattern, const std::map<std::string, int64_t>& ints,
                        const std::map<std::string, std::string>& strs, const std::string& where);

struct LerobotEpisodeRef {
  int64_t index = 0, length = 0;
  std::string task;
  // v3.0 locations
  int64_t data_chunk = 0, data_file = 0, from_index = 0, to_index = 0;
  std::map<std::string, std::pair<int64_t, int64_t>> video_file;  // key -> (chunk, file)
  std::map<std::string, double> video_from_s;                      // key -> from_timestamp
};

// A dataset opened from its metadata; episodes are decoded one at a time (datasets larger than memory).
class LerobotDataset {
 public:
  explicit LerobotDataset(const std::string& dir);
  const std::string& dir() const { return dir_; }
  const std::string& version() const { return version_; }  // "v2.1" or "v3.0"
  double fps() const { return fps_; }
  const std::string& robot_type() const { return robot_type_; }
  size_t num_episodes() const { return refs_.size(); }
  int64_t total_frames() const { return total_frames_; }
  int state_dim() const { return state_dim_; }
  int action_dim() const { return action_dim_; }
  const std::vector<std::string>& cameras() const { return cameras_; }
  const LerobotEpisodeRef& ref(size_t i) const { return refs_.at(i); }
  // Decodes episode i: parquet rows and (with_video) its frames. Checks lengths against the metadata.
  Episode episode(size_t i, bool with_video = true) const;
  // Absolute paths of episode i's video files, one per camera (not checked for existence).
  std::vector<std::string> video_files(size_t i) const;

 private:
  void open_v21();
  void open_v30();
  std::string video_file(const LerobotEpisodeRef& r, const std::string& key, int64_t* first_frame) const;
  std::string dir_, version_, robot_type_, data_path_, video_path_;
  double fps_ = 0;
  int64_t total_frames_ = 0, chunks_size_ = 1000;
  int state_dim_ = 0, action_dim_ = 0, height_ = 0, width_ = 0;
  std::vector<std::string> cameras_;
  std::vector<LerobotEpisodeRef> refs_;
};

}  // namespace rynn::data
