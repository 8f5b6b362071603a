#include "data/image.h"

#include <algorithm>
#include <opencv2/imgproc.hpp>

#include "core/check.h"

namespace rynn::data {

void rotate180(std::vector<uint8_t>* frames, int64_t T, int H, int W) {
  const size_t frame = size_t(H) * W;
  RYNN_CHECK(frames->size() == size_t(T) * frame * 3) << frames->size() << " bytes for " << T << "x" << H << "x" << W << "x3";
  for (int64_t t = 0; t < T; ++t) {
    uint8_t* f = frames->data() + size_t(t) * frame * 3;
    for (size_t i = 0, j = frame - 1; i < j; ++i, --j)
      for (int c = 0; c < 3; ++c) std::swap(f[i * 3 + c], f[j * 3 + c]);
  }
}

std::vector<uint8_t> resize_frames(const std::vector<uint8_t>& frames, int64_t T, int H, int W, int h, int w) {
  RYNN_CHECK(frames.size() == size_t(T) * H * W * 3 && h > 0 && w > 0);
  std::vector<uint8_t> out(size_t(T) * h * w * 3);
  const int interp = (h < H || w < W) ? cv::INTER_AREA : cv::INTER_LINEAR;
  for (int64_t t = 0; t < T; ++t) {
    cv::Mat src(H, W, CV_8UC3, const_cast<uint8_t*>(frames.data() + size_t(t) * H * W * 3));
    cv::Mat dst(h, w, CV_8UC3, out.data() + size_t(t) * h * w * 3);
    cv::resize(src, dst, cv::Size(w, h), 0, 0, interp);
  }
  return out;
}

}  // namespace rynn::data
