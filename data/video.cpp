#include "data/video.h"

#include <filesystem>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "core/check.h"

namespace rynn::data {

std::vector<uint8_t> read_video(const std::string& path, int64_t first, int64_t count, int* H, int* W) {
  if (!std::filesystem::is_regular_file(path)) throw_error(path, ": missing video file");
  cv::VideoCapture cap(path, cv::CAP_FFMPEG);
  if (!cap.isOpened()) throw_error(path, ": cannot open video (corrupt, or no decoder)");
  cap.set(cv::CAP_PROP_CONVERT_RGB, 1);
  std::vector<uint8_t> out;
  cv::Mat bgr, rgb;
  int64_t index = 0, got = 0;
  while (count < 0 || got < count) {
    if (index < first) {
      if (!cap.grab()) break;
      ++index;
      continue;
    }
    if (!cap.read(bgr) || bgr.empty()) break;
    ++index;
    if (bgr.type() != CV_8UC3) throw_error(path, ": frame ", index - 1, ": not 8-bit 3-channel");
    if (*H == 0 && *W == 0) {
      *H = bgr.rows;
      *W = bgr.cols;
    }
    if (bgr.rows != *H || bgr.cols != *W)
      throw_error(path, ": frame size ", bgr.cols, "x", bgr.rows, ", expected ", *W, "x", *H);
    cv::cvtColor(bgr, rgb, cv::COLOR_BGR2RGB);
    if (!rgb.isContinuous()) rgb = rgb.clone();
    out.insert(out.end(), rgb.data, rgb.data + size_t(rgb.rows) * rgb.cols * 3);
    ++got;
  }
  if (count >= 0 && got < count)
    throw_error(path, ": holds ", first + got, " frames, need frames ", first, "..", first + count - 1);
  return out;
}

std::string write_video(const std::string& path, const std::vector<uint8_t>& frames, int64_t T, int H, int W, double fps) {
  RYNN_CHECK(frames.size() == size_t(T) * H * W * 3) << frames.size() << " bytes for " << T << "x" << H << "x" << W << "x3";
  cv::VideoWriter vw;
  std::string codec = "h264";
  if (!vw.open(path, cv::CAP_FFMPEG, cv::VideoWriter::fourcc('a', 'v', 'c', '1'), fps, cv::Size(W, H))) {
    codec = "mpeg4";
    if (!vw.open(path, cv::CAP_FFMPEG, cv::VideoWriter::fourcc('m', 'p', '4', 'v'), fps, cv::Size(W, H)))
      throw_error(path, ": cannot open a video writer (no H.264 or MPEG-4 encoder)");
  }
  cv::Mat bgr;
  for (int64_t t = 0; t < T; ++t) {
    cv::Mat rgb(H, W, CV_8UC3, const_cast<uint8_t*>(frames.data() + size_t(t) * H * W * 3));
    cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);
    vw.write(bgr);
  }
  vw.release();
  if (!std::filesystem::is_regular_file(path) || std::filesystem::file_size(path) == 0) throw_error(path, ": video writer produced no file");
  return codec;
}

}  // namespace rynn::data
