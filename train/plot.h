#pragma once
// Line plots as PNG (OpenCV drawing): training curves in <run>/plots/.
#include <string>
#include <vector>

namespace rynn::train {

struct Series {
  std::string name;
  std::vector<double> x, y;
};

struct PlotOptions {
  std::string title;
  std::string x_label = "step";
  std::string y_label;
  bool log_y = true;
  int width = 800, height = 480;
};

// Writes the PNG atomically; series with no finite points are skipped.
void line_plot(const std::string& path, const std::vector<Series>& series, const PlotOptions& opt);

}  // namespace rynn::train
