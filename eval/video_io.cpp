#include "eval/video_io.h"

#include <algorithm>
#include <filesystem>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>
#include <vector>

#include "core/check.h"

namespace rynn::eval {

namespace fs = std::filesystem;

namespace {

bool is_video_file(const fs::path& p) {
  std::string ext = p.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char ch) { return char(std::tolower(ch)); });
  return ext == ".mp4" || ext == ".avi" || ext == ".mkv" || ext == ".mov" || ext == ".webm";
}

bool is_png(const fs::path& p) {
  std::string ext = p.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char ch) { return char(std::tolower(ch)); });
  return ext == ".png";
}

Clip read_frame_folder(const std::string& dir) {
  std::vector<std::string> files;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec))
    if (e.is_regular_file() && is_png(e.path())) files.push_back(e.path().string());
  if (ec) throw_error(dir, ": cannot list frames (", ec.message(), ")");
  if (files.empty()) throw_error(dir, ": folder has no .png frames");
  std::sort(files.begin(), files.end());
  Clip clip;
  for (const auto& f : files) {
    clip.push_back(load_image(f));
    if (clip.size() > 1) check_same_size(clip.front(), files.front(), clip.back(), f);
  }
  return clip;
}

Clip read_video_file(const std::string& path) {
  cv::VideoCapture cap;
  try {
    cap.open(path, cv::CAP_FFMPEG);
  } catch (const cv::Exception& e) {
    throw_error(path, ": not a readable video (", e.what(), ")");
  }
  if (!cap.isOpened()) throw_error(path, ": not a readable video (FFmpeg could not open it)");
  Clip clip;
  cv::Mat bgr, rgb, f;
  while (cap.read(bgr) && !bgr.empty()) {
    if (bgr.type() != CV_8UC3) throw_error(path, ": unsupported frame format (need 8-bit colour)");
    cv::cvtColor(bgr, rgb, cv::COLOR_BGR2RGB);
    rgb.convertTo(f, CV_32FC3, 1.0 / 255.0);
    Image img(f.rows, f.cols, 3);
    for (int y = 0; y < f.rows; ++y) {
      const float* row = f.ptr<float>(y);
      std::copy(row, row + size_t(f.cols) * 3, img.px.begin() + size_t(y) * f.cols * 3);
    }
    if (!clip.empty() && (img.h != clip[0].h || img.w != clip[0].w))
      throw_error(path, ": frame ", clip.size(), " is ", img.size_str(), ", frame 0 is ", clip[0].size_str());
    clip.push_back(std::move(img));
  }
  if (clip.empty()) throw_error(path, ": not a readable video (no frames decoded)");
  return clip;
}

}  // namespace

Clip read_video(const std::string& path) {
  std::error_code ec;
  if (!fs::exists(path, ec)) throw_error(path, ": no such file or folder");
  if (fs::is_directory(path, ec)) return read_frame_folder(path);
  return read_video_file(path);
}

std::map<std::string, std::string> list_videos(const std::string& dir) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) throw_error(dir, ": not a directory");
  std::map<std::string, std::string> out;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    const fs::path& p = e.path();
    if (p.filename().string().rfind('.', 0) == 0) continue;  // hidden entries
    const bool folder = e.is_directory(), file = e.is_regular_file() && is_video_file(p);
    if (!folder && !file) continue;
    const std::string key = folder ? p.filename().string() : p.stem().string();
    if (out.count(key)) throw_error(dir, ": two videos named '", key, "' (", out[key], " and ", p.string(), ")");
    out[key] = p.string();
  }
  if (ec) throw_error(dir, ": cannot list directory (", ec.message(), ")");
  if (out.empty()) throw_error(dir, ": no videos (.mp4 files or folders of .png frames)");
  return out;
}

}  // namespace rynn::eval
