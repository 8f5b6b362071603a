#include "train/plot.h"

#include <algorithm>
#include <cmath>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "core/check.h"
#include "core/safetensors.h"

namespace rynn::train {

namespace {
std::string fmt(double v) {
  char b[32];
  if (v != 0 && (std::fabs(v) >= 1e6 || std::fabs(v) < 1e-2))
    std::snprintf(b, sizeof b, "%.1e", v);
  else if (std::fabs(v) >= 100)  // steps and other counts: 2500, not %.3g's 2.5e+03
    std::snprintf(b, sizeof b, "%.0f", v);
  else
    std::snprintf(b, sizeof b, "%.3g", v);
  return b;
}
const cv::Scalar kColours[] = {{180, 119, 31}, {14, 127, 255}, {44, 160, 44}, {40, 39, 214}, {189, 103, 148}, {75, 86, 140},
                                {194, 119, 227}, {127, 127, 127}, {34, 189, 188}, {207, 190, 23}};  // tab10 (BGR)
}  // namespace

void line_plot(const std::string& path, const std::vector<Series>& series, const PlotOptions& opt) {
  cv::Mat img(opt.height, opt.width, CV_8UC3, cv::Scalar(255, 255, 255));
  const int L = 80, R = 20, T = 40, B = 50;
  double x0 = 1e300, x1 = -1e300, y0 = 1e300, y1 = -1e300;
  auto ty = [&](double y) { return opt.log_y ? std::log10(y) : y; };
  for (auto& s : series)
    for (size_t i = 0; i < s.x.size() && i < s.y.size(); ++i) {
      if (!std::isfinite(s.y[i]) || (opt.log_y && s.y[i] <= 0)) continue;
      x0 = std::min(x0, s.x[i]);
      x1 = std::max(x1, s.x[i]);
      y0 = std::min(y0, ty(s.y[i]));
      y1 = std::max(y1, ty(s.y[i]));
    }
  if (x0 > x1) {  // nothing to draw: an empty frame still says so
    x0 = 0, x1 = 1, y0 = 0, y1 = 1;
  }
  if (x1 == x0) x1 = x0 + 1;
  if (y1 == y0) y1 = y0 + 1;
  double pad = 0.05 * (y1 - y0);
  y0 -= pad;
  y1 += pad;
  auto px = [&](double x) { return L + (int)((x - x0) / (x1 - x0) * (opt.width - L - R)); };
  auto py = [&](double y) { return opt.height - B - (int)((ty(y) - y0) / (y1 - y0) * (opt.height - T - B)); };
  cv::rectangle(img, {L, T}, {opt.width - R, opt.height - B}, {0, 0, 0}, 1);
  for (int k = 0; k <= 4; ++k) {
    double yv = y0 + (y1 - y0) * k / 4, xv = x0 + (x1 - x0) * k / 4;
    int yy = opt.height - B - (int)((double)k / 4 * (opt.height - T - B));
    int xx = L + (int)((double)k / 4 * (opt.width - L - R));
    cv::line(img, {L, yy}, {opt.width - R, yy}, {225, 225, 225}, 1);
    cv::putText(img, fmt(opt.log_y ? std::pow(10, yv) : yv), {4, yy + 4}, cv::FONT_HERSHEY_SIMPLEX, 0.4, {0, 0, 0}, 1,
                cv::LINE_AA);
    // x labels centred under their tick, kept inside the image (the last one sits at the right edge).
    const std::string xs = fmt(xv);
    int base = 0;
    const int w = cv::getTextSize(xs, cv::FONT_HERSHEY_SIMPLEX, 0.4, 1, &base).width;
    const int left = std::clamp(xx - w / 2, 2, opt.width - w - 2);
    cv::putText(img, xs, {left, opt.height - B + 18}, cv::FONT_HERSHEY_SIMPLEX, 0.4, {0, 0, 0}, 1, cv::LINE_AA);
  }
  cv::putText(img, opt.title, {L, 25}, cv::FONT_HERSHEY_SIMPLEX, 0.6, {0, 0, 0}, 1, cv::LINE_AA);
  cv::putText(img, opt.x_label, {opt.width / 2 - 20, opt.height - 12}, cv::FONT_HERSHEY_SIMPLEX, 0.45, {0, 0, 0}, 1,
              cv::LINE_AA);
  int legend_y = T + 18;
  for (size_t si = 0; si < series.size(); ++si) {
    const auto& s = series[si];
    cv::Scalar c = kColours[si % (sizeof kColours / sizeof kColours[0])];
    std::vector<cv::Point> pts;
    for (size_t i = 0; i < s.x.size() && i < s.y.size(); ++i)
      if (std::isfinite(s.y[i]) && !(opt.log_y && s.y[i] <= 0)) pts.push_back({px(s.x[i]), py(s.y[i])});
    if (pts.empty()) continue;
    cv::polylines(img, pts, false, c, 2, cv::LINE_AA);
    cv::line(img, {opt.width - R - 150, legend_y - 4}, {opt.width - R - 125, legend_y - 4}, c, 2);
    cv::putText(img, s.name, {opt.width - R - 120, legend_y}, cv::FONT_HERSHEY_SIMPLEX, 0.45, {0, 0, 0}, 1, cv::LINE_AA);
    legend_y += 18;
  }
  std::vector<uchar> buf;
  if (!cv::imencode(".png", img, buf)) throw_error(path, ": PNG encoding failed");
  write_file_atomic(path, std::string(buf.begin(), buf.end()));
}

}  // namespace rynn::train
