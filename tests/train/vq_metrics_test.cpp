// The tokenizer's detail PSNR (train/vq_trainer.h): the PSNR over the top decile of local contrast, which
// sees a small object erased where the plain PSNR barely moves.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "train/vq_trainer.h"

using rynn::train::detail_psnr;

namespace {
double psnr(const std::vector<uint8_t>& a, const std::vector<uint8_t>& b) {
  double mse = 0;
  for (size_t i = 0; i < a.size(); ++i) mse += std::pow((a[i] - b[i]) / 255.0, 2);
  return 10 * std::log10(a.size() / mse);
}
}  // namespace

TEST(VqMetrics, DetailPsnrSeesAnErasedSmallObjectThePlainPsnrHides) {
  const int H = 32, W = 32;
  std::vector<uint8_t> orig(H * W * 3, 150);  // a flat table
  for (int y = 14; y < 17; ++y)
    for (int x = 20; x < 23; ++x) orig[(y * W + x) * 3 + 0] = 250, orig[(y * W + x) * 3 + 1] = 30;  // a 3x3 red can
  rynn::tok::ImageView view{orig.data(), H, W, 3};
  // Reconstructions: the can erased (table colour), or everything at 150 off by 12 (the table, the can's blue).
  std::vector<uint8_t> erased(orig.size(), 150), offset = orig;
  for (auto& p : offset)
    if (p == 150) p = 162;
  // The plain PSNR prefers the erased can ...
  EXPECT_GT(psnr(orig, erased), psnr(orig, offset));
  // ... the detail decile (102 of 1024 pixels: the can, its 40-pixel rim, then flat pixels by index, which
  // both reconstructions leave exact or off by 12) sees it gone.
  const double can = 9 * (std::pow(100 / 255.0, 2) + std::pow(120 / 255.0, 2));
  EXPECT_NEAR(detail_psnr(view, erased.data()), 10 * std::log10(102 * 3 / can), 1e-6);
  const double off = (93 * 3 + 9) * std::pow(12 / 255.0, 2);  // 93 pixels off in 3 channels, the can in blue only
  EXPECT_NEAR(detail_psnr(view, offset.data()), 10 * std::log10(102 * 3 / off), 1e-6);
  EXPECT_LT(detail_psnr(view, erased.data()) + 5, detail_psnr(view, offset.data()));
  EXPECT_EQ(detail_psnr(view, orig.data()), 100.0);
  rynn::tok::ImageView grey{orig.data(), H, W, 1};
  EXPECT_THROW(detail_psnr(grey, orig.data()), std::exception);
}
