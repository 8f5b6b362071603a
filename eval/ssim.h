#pragma once
// SSIM as in Wang et al. 2004 and REFERENCE.md 5, equal to skimage 0.19
//   structural_similarity(a, b, gaussian_weights=True, sigma=1.5, use_sample_covariance=False,
//                         data_range=1, channel_axis=-1)
// skimage filters the whole image (Gaussian, truncate 3.5 -> radius int(3.5*1.5+0.5) = 5, an 11-tap
// window), then crops (win-1)/2 = 5 pixels from every border before the mean. The cropped region only
// ever sees interior pixels, so this is exactly a "valid" correlation: the output is (H-10) x (W-10).
// Local (co)variances are population ones (weights sum to 1, no N/(N-1)). SSIM is the mean over the valid
// map, per channel, then the mean over channels. Computed in double.
#include "eval/image.h"

namespace rynn::eval {

struct SsimOptions {
  double sigma = 1.5;
  double truncate = 3.5;  // skimage's value for gaussian_weights=True
  double k1 = 0.01;
  double k2 = 0.03;
  double data_range = 1.0;
};

// Window radius used by skimage: int(truncate * sigma + 0.5).
int ssim_radius(const SsimOptions& o = {});

// Mean SSIM; images must have the same shape and be at least (2r+1) x (2r+1), else rynn::Error.
double ssim(const Image& a, const Image& b, const SsimOptions& o = {});

}  // namespace rynn::eval
