#include "eval/plots.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <opencv2/imgproc.hpp>

#include "eval/overlay.h"

namespace rynn::eval {

namespace {
std::string fmt(double v, bool percent) {
  char buf[32];
  if (percent)
    std::snprintf(buf, sizeof buf, "%.0f%%", 100 * v);
  else
    std::snprintf(buf, sizeof buf, std::fabs(v) >= 100 ? "%.0f" : "%.3g", v);
  return buf;
}
}  // namespace

void write_bar_chart(const std::string& path, const std::vector<Bar>& bars, const BarChartOptions& opt) {
  const int n = std::max<int>(1, static_cast<int>(bars.size()));
  const int W = opt.width > 0 ? opt.width : std::max(480, 80 * n + 100), H = opt.height;
  const int left = 70, right = 20, top = 40, bottom = 60;
  double ymax = opt.y_max;
  if (ymax <= 0) {
    for (const auto& b : bars) {
      if (std::isfinite(b.value)) ymax = std::max(ymax, b.value);
      if (b.hi && std::isfinite(*b.hi)) ymax = std::max(ymax, *b.hi);
    }
    ymax = ymax > 0 ? ymax * 1.1 : 1.0;
  }
  cv::Mat img(H, W, CV_8UC3, cv::Scalar(255, 255, 255));
  const int font = cv::FONT_HERSHEY_SIMPLEX;
  const int ph = H - top - bottom, pw = W - left - right;
  auto y_of = [&](double v) { return top + ph - static_cast<int>(std::lround(std::clamp(v / ymax, 0.0, 1.0) * ph)); };
  // Grid and y ticks.
  for (int k = 0; k <= 4; ++k) {
    const double v = ymax * k / 4;
    const int y = y_of(v);
    cv::line(img, {left, y}, {W - right, y}, cv::Scalar(225, 225, 225), 1);
    cv::putText(img, fmt(v, opt.percent), {4, y + 4}, font, 0.4, cv::Scalar(60, 60, 60), 1, cv::LINE_AA);
  }
  cv::line(img, {left, top}, {left, top + ph}, cv::Scalar(0, 0, 0), 1);
  cv::line(img, {left, top + ph}, {W - right, top + ph}, cv::Scalar(0, 0, 0), 1);
  cv::putText(img, opt.title, {left, 24}, font, 0.55, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
  if (!opt.y_label.empty())
    cv::putText(img, opt.y_label, {4, top - 8}, font, 0.4, cv::Scalar(60, 60, 60), 1, cv::LINE_AA);
  const double slot = static_cast<double>(pw) / n;
  for (size_t i = 0; i < bars.size(); ++i) {
    const Bar& b = bars[i];
    const int x0 = left + static_cast<int>(slot * i + slot * 0.15), x1 = left + static_cast<int>(slot * (i + 1) - slot * 0.15);
    const int cx = (x0 + x1) / 2;
    if (std::isfinite(b.value)) {
      cv::rectangle(img, {x0, y_of(b.value)}, {x1, top + ph}, cv::Scalar(180, 120, 60), cv::FILLED);
      if (b.lo && b.hi && std::isfinite(*b.lo) && std::isfinite(*b.hi)) {
        const int ylo = y_of(*b.lo), yhi = y_of(*b.hi), cap = std::max(3, (x1 - x0) / 4);
        cv::line(img, {cx, ylo}, {cx, yhi}, cv::Scalar(0, 0, 0), 1);
        cv::line(img, {cx - cap, ylo}, {cx + cap, ylo}, cv::Scalar(0, 0, 0), 1);
        cv::line(img, {cx - cap, yhi}, {cx + cap, yhi}, cv::Scalar(0, 0, 0), 1);
      }
      const int ytxt = std::max(top + 10, y_of(b.hi && std::isfinite(*b.hi) ? *b.hi : b.value) - 4);
      cv::putText(img, fmt(b.value, opt.percent), {x0, ytxt}, font, 0.38, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
    } else {
      cv::putText(img, "n/a", {x0, top + ph - 4}, font, 0.38, cv::Scalar(0, 0, 160), 1, cv::LINE_AA);
    }
    // Label under the bar, cut to the slot width.
    std::string s = b.label;
    int base = 0;
    while (s.size() > 2 && cv::getTextSize(s, font, 0.38, 1, &base).width > static_cast<int>(slot) - 2) s.pop_back();
    cv::putText(img, s, {left + static_cast<int>(slot * i) + 2, top + ph + 16}, font, 0.38, cv::Scalar(0, 0, 0), 1,
                cv::LINE_AA);
  }
  write_png_atomic(path, img);
}

}  // namespace rynn::eval
