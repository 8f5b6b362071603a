#include "eval/video_io.h"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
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

// Checks the container signature first, so that a file that is not a video gets one clear error instead
// of FFmpeg's log lines: MP4/MOV ("ftyp" box; also "moov"/"mdat"/"free"/"wide" first boxes), AVI ("RIFF"),
// Matroska/WebM (EBML 1A 45 DF A3).
void check_signature(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) throw_error(path, ": cannot open file");
  char b[12] = {};
  f.read(b, sizeof b);
  const std::string box(b + 4, 4);
  const bool mp4 = f.gcount() >= 8 && (box == "ftyp" || box == "moov" || box == "mdat" || box == "free" || box == "wide");
  const bool avi = f.gcount() >= 4 && std::string(b, 4) == "RIFF";
  const bool mkv = f.gcount() >= 4 && uint8_t(b[0]) == 0x1a && uint8_t(b[1]) == 0x45 && uint8_t(b[2]) == 0xdf &&
                   uint8_t(b[3]) == 0xa3;
  if (!mp4 && !avi && !mkv) throw_error(path, ": not a readable video (no MP4, AVI or Matroska signature)");
}

Clip read_video_file(const std::string& path) {
  check_signature(path);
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

void write_mp4(const std::string& path, const Clip& clip, double fps) {
  RYNN_CHECK(!clip.empty()) << "write_mp4: " << path << ": no frames";
  const int h = clip[0].h, w = clip[0].w;
  cv::VideoWriter vw;
  try {
    vw.open(path, cv::CAP_FFMPEG, cv::VideoWriter::fourcc('m', 'p', '4', 'v'), fps, cv::Size(w, h));
  } catch (const cv::Exception& e) {
    throw_error(path, ": cannot write video (", e.what(), ")");
  }
  if (!vw.isOpened()) throw_error(path, ": cannot write video (FFmpeg could not open it for writing)");
  cv::Mat bgr(h, w, CV_8UC3);
  for (const Image& img : clip) {
    RYNN_CHECK(img.h == h && img.w == w && img.c == 3) << "write_mp4: frame " << img.size_str();
    for (int y = 0; y < h; ++y) {
      uint8_t* row = bgr.ptr<uint8_t>(y);
      for (int x = 0; x < w; ++x)
        for (int c = 0; c < 3; ++c) row[x * 3 + 2 - c] = uint8_t(std::clamp(img.at(y, x, c), 0.f, 1.f) * 255.f + 0.5f);
    }
    vw.write(bgr);
  }
  vw.release();
}

void write_frame_folder(const std::string& dir, const Clip& clip) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw_error(dir, ": cannot create folder (", ec.message(), ")");
  for (size_t t = 0; t < clip.size(); ++t) {
    char name[32];
    std::snprintf(name, sizeof name, "frame_%05zu.png", t);
    save_png((fs::path(dir) / name).string(), clip[t]);
  }
}

}  // namespace rynn::eval
