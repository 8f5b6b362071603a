#pragma once
// Writing what the sim renders: PNG images and MP4 videos (OpenCV), and contact sheets of frames.
// All images are (H,W,3) RGB, top row first.
#include <cstdint>
#include <string>
#include <vector>

namespace rynn::sim {

struct Image {
  int height = 0, width = 0;
  std::vector<uint8_t> rgb;  // (H,W,3)
};

void write_png(const std::string& path, const Image& img);  // throws rynn::Error naming path
// Frames side by side: a grid with `cols` columns (row-major), padded with black.
Image tile(const std::vector<Image>& tiles, int cols);
Image hstack(const Image& a, const Image& b);

class VideoWriter {
 public:
  // mp4 (mp4v codec; H.264 when OpenCV's FFmpeg offers it). Throws rynn::Error if it cannot open path.
  VideoWriter(const std::string& path, int width, int height, double fps);
  ~VideoWriter();
  void write(const Image& frame);
  void close();

 private:
  struct Impl;
  Impl* impl_;
  std::string path_;
};

}  // namespace rynn::sim
