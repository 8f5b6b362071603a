#pragma once
// 2-D convolution (im2col + GEMM) and nearest-neighbour upsampling, NCHW.
#include "core/tensor.h"

namespace rynn {

struct Conv2dOptions {
  int64_t stride = 1;
  // Zero padding; asymmetric allowed, e.g. Chameleon's downsample pads (left 0, right 1, top 0, bottom 1).
  int64_t pad_top = 0, pad_bottom = 0, pad_left = 0, pad_right = 0;
  static Conv2dOptions same(int64_t p, int64_t stride = 1) { return {stride, p, p, p, p}; }
};
// x (N, C, H, W), weight (O, C, kh, kw), bias (O) optional -> (N, O, H', W').
Tensor conv2d(const Tensor& x, const Tensor& weight, const Tensor& bias, const Conv2dOptions& opt = {});
// x (N, C, H, W) -> (N, C, H*factor, W*factor).
Tensor upsample_nearest(const Tensor& x, int64_t factor = 2);

}  // namespace rynn
