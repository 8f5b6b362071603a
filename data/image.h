#pragma once
// Frame stacks (T,H,W,3) uint8: the 180-degree rotation LIBERO needs, cropping and resizing.
#include <cstdint>
#include <vector>

namespace rynn::data {

// In place: img[::-1, ::-1] for every frame (OpenGL <-> upright; the rotation is its own inverse).
void rotate180(std::vector<uint8_t>* frames, int64_t T, int H, int W);
// Area-averaging (downscale) or bilinear (upscale) resize of every frame: (T,H,W,3) -> (T,h,w,3).
std::vector<uint8_t> resize_frames(const std::vector<uint8_t>& frames, int64_t T, int H, int W, int h, int w);

// A sub-rectangle of an upright frame as fractions of its height and width (top row, left column first), so
// one box means the same view at any resolution. The default is the whole frame.
struct CropBox {
  double top = 0, left = 0, height = 1, width = 1;
  bool whole() const { return top == 0 && left == 0 && height == 1 && width == 1; }
  // Non-empty and inside the frame: top + height <= 1 and left + width <= 1 (to 1e-9), none negative.
  bool inside() const {
    return top >= 0 && left >= 0 && height > 0 && width > 0 && top + height <= 1 + 1e-9 && left + width <= 1 + 1e-9;
  }
};
struct PixelBox {
  int y = 0, x = 0, h = 0, w = 0;
};
// The box in pixels of an H x W frame: rows round(top * H) .. round((top + height) * H), columns likewise.
// Throws rynn::Error when the box leaves the frame or is empty at that size.
PixelBox crop_pixels(const CropBox& box, int H, int W);
// Crops every frame of (T,H,W,3) to the box: (T,h,w,3) with (h, w) of crop_pixels.
std::vector<uint8_t> crop_frames(const std::vector<uint8_t>& frames, int64_t T, int H, int W, const CropBox& box);
// Crops every frame to the box, then resizes to h x w (as resize_frames): (T,H,W,3) -> (T,h,w,3). A whole box is
// the resize alone (the frames themselves when already h x w).
std::vector<uint8_t> crop_resize_frames(const std::vector<uint8_t>& frames, int64_t T, int H, int W, const CropBox& box,
                                        int h, int w);

}  // namespace rynn::data
