#include "eval/image.h"

#include <algorithm>
#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "core/check.h"

namespace rynn::eval {

std::string Image::size_str() const { return std::to_string(h) + "x" + std::to_string(w) + "x" + std::to_string(c); }

Image load_image(const std::string& path) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!fs::exists(path, ec)) throw_error(path, ": no such file");
  if (fs::is_directory(path, ec)) throw_error(path, ": is a directory, not an image");
  cv::Mat m;
  try {
    m = cv::imread(path, cv::IMREAD_UNCHANGED);
  } catch (const cv::Exception& e) {
    throw_error(path, ": not an image (", e.what(), ")");
  }
  if (m.empty()) throw_error(path, ": not an image (could not decode it as PNG/JPEG/BMP)");
  double scale;
  if (m.depth() == CV_8U) {
    scale = 1.0 / 255.0;
  } else if (m.depth() == CV_16U) {
    scale = 1.0 / 65535.0;
  } else {
    throw_error(path, ": unsupported pixel depth (need 8-bit or 16-bit)");
  }
  cv::Mat rgb;
  switch (m.channels()) {
    case 1: cv::cvtColor(m, rgb, cv::COLOR_GRAY2RGB); break;
    case 3: cv::cvtColor(m, rgb, cv::COLOR_BGR2RGB); break;
    case 4: cv::cvtColor(m, rgb, cv::COLOR_BGRA2RGB); break;
    default: throw_error(path, ": unsupported channel count ", m.channels());
  }
  cv::Mat f;
  rgb.convertTo(f, CV_32FC3, scale);
  Image img(f.rows, f.cols, 3);
  for (int y = 0; y < f.rows; ++y) {
    const float* row = f.ptr<float>(y);
    std::copy(row, row + size_t(f.cols) * 3, img.px.begin() + size_t(y) * f.cols * 3);
  }
  return img;
}

void save_png(const std::string& path, const Image& img) {
  RYNN_CHECK(img.c == 1 || img.c == 3) << "save_png: " << path << ": need 1 or 3 channels, got " << img.c;
  cv::Mat m(img.h, img.w, img.c == 3 ? CV_8UC3 : CV_8UC1);
  for (int y = 0; y < img.h; ++y) {
    uint8_t* row = m.ptr<uint8_t>(y);
    for (int x = 0; x < img.w; ++x)
      for (int ch = 0; ch < img.c; ++ch) {
        float v = std::clamp(img.at(y, x, ch), 0.f, 1.f) * 255.f + 0.5f;
        // OpenCV stores BGR: reverse the channel order.
        row[x * img.c + (img.c == 3 ? 2 - ch : 0)] = uint8_t(v);
      }
  }
  bool ok = false;
  try {
    ok = cv::imwrite(path, m);
  } catch (const cv::Exception& e) {
    throw_error(path, ": cannot write PNG (", e.what(), ")");
  }
  if (!ok) throw_error(path, ": cannot write PNG");
}

void check_same_size(const Image& a, const std::string& name_a, const Image& b, const std::string& name_b) {
  if (a.h != b.h || a.w != b.w || a.c != b.c)
    throw_error(name_b, ": size ", b.size_str(), " differs from ", name_a, ": ", a.size_str(), " (H x W x C)");
}

}  // namespace rynn::eval
