#include "eval/overlay.h"

#include <algorithm>
#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>
#include <sstream>

#include "core/check.h"

namespace rynn::eval {

namespace fs = std::filesystem;

cv::Mat rgb_to_mat(const uint8_t* rgb, int h, int w) {
  cv::Mat in(h, w, CV_8UC3, const_cast<uint8_t*>(rgb));
  cv::Mat out;
  cv::cvtColor(in, out, cv::COLOR_RGB2BGR);
  return out;
}

cv::Mat hstack_panels(const std::vector<cv::Mat>& panels, int panel) {
  constexpr int gap = 4;
  const int n = static_cast<int>(panels.size());
  cv::Mat out(panel, n * panel + (n - 1) * gap, CV_8UC3, cv::Scalar(96, 96, 96));
  for (int i = 0; i < n; ++i) {
    cv::Mat roi = out(cv::Rect(i * (panel + gap), 0, panel, panel));
    if (panels[i].empty()) {
      roi.setTo(cv::Scalar(0, 0, 0));
    } else {
      cv::resize(panels[i], roi, roi.size(), 0, 0, cv::INTER_NEAREST);
    }
  }
  return out;
}

cv::Mat vstack(const std::vector<cv::Mat>& rows) {
  cv::Mat out;
  cv::vconcat(rows, out);
  return out;
}

cv::Mat add_caption(const cv::Mat& img, const std::vector<std::string>& lines, const cv::Scalar& color) {
  const int font = cv::FONT_HERSHEY_SIMPLEX, line_h = 18;
  const double scale = 0.45;
  int base = 0;
  auto fits = [&](const std::string& s) { return cv::getTextSize(s, font, scale, 1, &base).width <= img.cols - 8; };
  // Word-wrap every line to the image width (a single over-long word is cut).
  std::vector<std::string> wrapped;
  for (const auto& line : lines) {
    std::string cur, word;
    std::istringstream words(line);
    while (words >> word) {
      const std::string next = cur.empty() ? word : cur + " " + word;
      if (fits(next) || cur.empty()) {
        cur = next;
      } else {
        wrapped.push_back(cur);
        cur = word;
      }
    }
    while (cur.size() > 1 && !fits(cur)) cur.pop_back();
    wrapped.push_back(cur);
  }
  cv::Mat out(img.rows + line_h * static_cast<int>(wrapped.size()) + 6, img.cols, CV_8UC3, cv::Scalar(40, 40, 40));
  img.copyTo(out(cv::Rect(0, out.rows - img.rows, img.cols, img.rows)));
  for (size_t i = 0; i < wrapped.size(); ++i)
    cv::putText(out, wrapped[i], cv::Point(4, line_h * static_cast<int>(i + 1)), font, scale, color, 1, cv::LINE_AA);
  return out;
}

namespace {
std::string tmp_path(const std::string& path) {
  const fs::path p(path);
  return (p.parent_path() / (".tmp-" + p.filename().string())).string();
}
}  // namespace

void write_mp4_atomic(const std::string& path, const std::vector<cv::Mat>& frames, double fps) {
  RYNN_CHECK(!frames.empty()) << "write_mp4_atomic: no frames for " << path;
  const std::string tmp = tmp_path(path);
  {
    cv::VideoWriter w(tmp, cv::VideoWriter::fourcc('m', 'p', '4', 'v'), fps, frames[0].size(), true);
    if (!w.isOpened()) throw_error(path, ": OpenCV cannot open an mp4v video writer");
    for (const auto& f : frames) {
      RYNN_CHECK(f.size() == frames[0].size()) << "frame sizes differ in " << path;
      w.write(f);
    }
  }
  fs::rename(tmp, path);
}

void write_png_atomic(const std::string& path, const cv::Mat& img) {
  const std::string tmp = tmp_path(path);  // keeps the .png extension for imwrite
  if (!cv::imwrite(tmp, img)) throw_error(path, ": cannot write PNG");
  fs::rename(tmp, path);
}

}  // namespace rynn::eval
