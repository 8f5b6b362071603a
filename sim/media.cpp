#include "sim/media.h"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "core/check.h"

namespace rynn::sim {

namespace {
cv::Mat to_bgr(const Image& img) {
  RYNN_CHECK(img.rgb.size() == static_cast<size_t>(img.height) * img.width * 3)
      << "image " << img.height << "x" << img.width << " has " << img.rgb.size() << " bytes";
  cv::Mat rgb(img.height, img.width, CV_8UC3, const_cast<uint8_t*>(img.rgb.data()));
  cv::Mat bgr;
  cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);
  return bgr;
}
}  // namespace

void write_png(const std::string& path, const Image& img) {
  if (!cv::imwrite(path, to_bgr(img))) throw_error(path, ": cannot write PNG");
}

Image tile(const std::vector<Image>& tiles, int cols) {
  RYNN_CHECK(!tiles.empty() && cols > 0) << "tile: nothing to tile";
  const int h = tiles[0].height, w = tiles[0].width;
  const int rows = (static_cast<int>(tiles.size()) + cols - 1) / cols;
  Image out{rows * h, cols * w, {}};
  out.rgb.assign(static_cast<size_t>(out.height) * out.width * 3, 0);
  for (size_t i = 0; i < tiles.size(); ++i) {
    RYNN_CHECK(tiles[i].height == h && tiles[i].width == w) << "tile " << i << " has another size";
    const int r = static_cast<int>(i) / cols, c = static_cast<int>(i) % cols;
    for (int y = 0; y < h; ++y)
      std::copy(tiles[i].rgb.begin() + static_cast<size_t>(y) * w * 3, tiles[i].rgb.begin() + static_cast<size_t>(y + 1) * w * 3,
                out.rgb.begin() + (static_cast<size_t>(r * h + y) * out.width + c * w) * 3);
  }
  return out;
}

Image hstack(const Image& a, const Image& b) { return tile({a, b}, 2); }

struct VideoWriter::Impl {
  cv::VideoWriter w;
};

VideoWriter::VideoWriter(const std::string& path, int width, int height, double fps) : impl_(new Impl), path_(path) {
  for (const char* codec : {"avc1", "mp4v"}) {
    if (impl_->w.open(path, cv::VideoWriter::fourcc(codec[0], codec[1], codec[2], codec[3]), fps,
                      cv::Size(width, height)))
      break;
  }
  if (!impl_->w.isOpened()) {
    delete impl_;
    throw_error(path, ": cannot open a video writer (mp4)");
  }
}

VideoWriter::~VideoWriter() {
  close();
  delete impl_;
}

void VideoWriter::write(const Image& frame) { impl_->w.write(to_bgr(frame)); }

void VideoWriter::close() {
  if (impl_->w.isOpened()) impl_->w.release();
}

}  // namespace rynn::sim
