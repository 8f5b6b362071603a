#pragma once
// Frame stacks (T,H,W,3) uint8: the 180-degree rotation LIBERO needs, and resizing.
#include <cstdint>
#include <vector>

namespace rynn::data {

// In place: img[::-1, ::-1] for every frame (OpenGL <-> upright; the rotation is its own inverse).
void rotate180(std::vector<uint8_t>* frames, int64_t T, int H, int W);
// Area-averaging (downscale) or bilinear (upscale) resize of every frame: (T,H,W,3) -> (T,h,w,3).
std::vector<uint8_t> resize_frames(const std::vector<uint8_t>& frames, int64_t T, int H, int W, int h, int w);

}  // namespace rynn::data
