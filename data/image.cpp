#include "data/image.h"

#include <algorithm>
#include <cmath>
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

PixelBox crop_pixels(const CropBox& b, int H, int W) {
  if (!b.inside())
    throw_error("crop [top ", b.top, ", left ", b.left, ", height ", b.height, ", width ", b.width,
                "] must lie inside the frame (fractions, top + height <= 1, left + width <= 1)");
  PixelBox p;
  p.y = (int)std::lround(b.top * H);
  p.x = (int)std::lround(b.left * W);
  p.h = std::min((int)std::lround((b.top + b.height) * H), H) - p.y;
  p.w = std::min((int)std::lround((b.left + b.width) * W), W) - p.x;
  if (p.h < 1 || p.w < 1)
    throw_error("crop [top ", b.top, ", left ", b.left, ", height ", b.height, ", width ", b.width, "] of a ", H, "x",
                W, " frame keeps no pixel");
  return p;
}

namespace {
// The pixels of box p of every frame: (T,H,W,3) -> (T,p.h,p.w,3).
std::vector<uint8_t> cut(const std::vector<uint8_t>& frames, int64_t T, int H, int W, const PixelBox& p) {
  RYNN_CHECK(frames.size() == size_t(T) * H * W * 3) << frames.size() << " bytes for " << T << "x" << H << "x" << W << "x3";
  std::vector<uint8_t> out(size_t(T) * p.h * p.w * 3);
  for (int64_t t = 0; t < T; ++t)
    for (int r = 0; r < p.h; ++r) {
      const uint8_t* src = frames.data() + ((size_t(t) * H + p.y + r) * W + p.x) * 3;
      std::copy(src, src + size_t(p.w) * 3, out.data() + (size_t(t) * p.h + r) * p.w * 3);
    }
  return out;
}
}  // namespace

std::vector<uint8_t> crop_frames(const std::vector<uint8_t>& frames, int64_t T, int H, int W, const CropBox& box) {
  return cut(frames, T, H, W, crop_pixels(box, H, W));
}

std::vector<uint8_t> crop_resize_frames(const std::vector<uint8_t>& frames, int64_t T, int H, int W, const CropBox& box,
                                        int h, int w) {
  RYNN_CHECK(frames.size() == size_t(T) * H * W * 3) << frames.size() << " bytes for " << T << "x" << H << "x" << W << "x3";
  if (box.whole()) return H == h && W == w ? frames : resize_frames(frames, T, H, W, h, w);
  const PixelBox p = crop_pixels(box, H, W);
  return resize_frames(cut(frames, T, H, W, p), T, p.h, p.w, h, w);
}

}  // namespace rynn::data
