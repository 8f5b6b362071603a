// train/plot.cpp: the x axis's labels stay inside the image and print steps as integers. A training curve to
// step 2500 used to print its last label as "2.5e+03" from 15 px left of the right frame line, so it ran off the
// image's edge (R = 20 px of margin); the labels are now centred on their ticks and clamped to the image.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <opencv2/imgcodecs.hpp>

#include "train/plot.h"

namespace fs = std::filesystem;

namespace {

// Dark pixels in columns [c0, c1) of the band of rows where the x labels are drawn (height - 50 + 5 .. + 22).
int dark_in(const cv::Mat& img, int c0, int c1) {
  int n = 0;
  for (int r = img.rows - 45; r < img.rows - 28; ++r)
    for (int c = c0; c < c1; ++c) {
      const cv::Vec3b p = img.at<cv::Vec3b>(r, c);
      n += p[0] < 128 && p[1] < 128 && p[2] < 128;
    }
  return n;
}

TEST(LinePlot, LastStepLabelStaysInsideTheImage) {
  const fs::path png = fs::temp_directory_path() / ("rynn_plot_" + std::to_string(::getpid()) + ".png");
  rynn::train::Series s{"loss", {0, 500, 1000, 1500, 2000, 2500}, {4, 3, 2.5, 2.2, 2.1, 2.0}};
  rynn::train::PlotOptions opt;
  opt.title = "loss";
  rynn::train::line_plot(png.string(), {s}, opt);
  cv::Mat img = cv::imread(png.string(), cv::IMREAD_COLOR);
  fs::remove(png);
  ASSERT_EQ(img.cols, opt.width);
  ASSERT_EQ(img.rows, opt.height);
  // The last label ("2500") is drawn near the right edge and ends before it: ink in the right margin's
  // inner part, none in the last three columns (text cut by the edge leaves ink there).
  EXPECT_GT(dark_in(img, img.cols - 60, img.cols - 3), 20);
  EXPECT_EQ(dark_in(img, img.cols - 3, img.cols), 0);
  // The first label ("0") is centred on the left frame line (x = 80), not started at it.
  EXPECT_GT(dark_in(img, 70, 80), 0);
}

}  // namespace
