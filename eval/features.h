#pragma once
// The FIXED feature extractor behind lpips_proxy and fvd_proxy. No pretrained network exists here, so the
// features are a hand-designed filter bank with no learned or random weights (the same on every machine):
//
//   1. colour-opponent channels of the RGB image: L = (R+G+B)/3, RG = R-G, BY = (R+G)/2 - B
//      (grey images: L = value, RG = BY = 0);
//   2. a 3-scale pyramid: scale 0 is the input, each next scale a 2x2 average pool (odd edges dropped);
//   3. at every scale one feature layer of 11 channels:
//        [0..2]  L, RG, BY                                   (colour / intensity)
//        [3..6]  even Gabor of L, orientations 0, 45, 90, 135 degrees
//        [7..10] odd Gabor of L, same orientations
//      Gabor: sigma 1.5 px, wavelength 4 px, 9x9 taps, even part made DC-free, each kernel scaled to an L1
//      norm of 1 (so responses lie in [-0.5, 0.5] for inputs in [0, 1]); borders replicate the edge pixel.
//
// The layers play the part of LPIPS's AlexNet/VGG stages (fine to coarse). Numbers built on them are
// proxies: never compare them with published LPIPS / FVD.
#include <vector>

#include "eval/image.h"

namespace rynn::eval {

// One layer: C x H x W floats, channel outermost.
struct FeatureMap {
  int c = 0, h = 0, w = 0;
  std::vector<float> v;  // (C, H, W)
  FeatureMap() = default;
  FeatureMap(int c_, int h_, int w_) : c(c_), h(h_), w(w_), v(size_t(c_) * h_ * w_, 0.f) {}
  float& at(int ch, int y, int x) { return v[(size_t(ch) * h + y) * w + x]; }
  float at(int ch, int y, int x) const { return v[(size_t(ch) * h + y) * w + x]; }
};

struct FeatureOptions {
  int scales = 3;
  int orientations = 4;
  double gabor_sigma = 1.5;       // px
  double gabor_wavelength = 4.0;  // px
  int gabor_radius = 4;           // 9x9 taps
};

inline constexpr int kColourChannels = 3;  // L, RG, BY come first in every layer

// Layers fine to coarse; a scale is skipped when the pooled image would be smaller than 1x1.
// Images must have 1 or 3 channels (RYNN_CHECK).
std::vector<FeatureMap> image_features(const Image& img, const FeatureOptions& o = {});

}  // namespace rynn::eval
