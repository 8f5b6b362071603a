#pragma once
// Bar charts drawn with OpenCV and saved as PNG (no plotting library needed).
#include <optional>
#include <string>
#include <vector>

namespace rynn::eval {

struct Bar {
  std::string label;  // short: printed under the bar
  double value = 0;
  std::optional<double> lo, hi;  // whisker (e.g. a 95% interval), drawn when both are set
};

struct BarChartOptions {
  std::string title, y_label;
  double y_max = 0;       // 0: from the data (largest value or whisker, +10%)
  int width = 0;          // 0: 80 px per bar, at least 480
  int height = 360;
  bool percent = false;   // values in [0, 1] printed as percentages
};

// Writes the chart to `path` (PNG, atomic). Values that are not finite are drawn as missing bars ("n/a").
void write_bar_chart(const std::string& path, const std::vector<Bar>& bars, const BarChartOptions& opt);

}  // namespace rynn::eval
